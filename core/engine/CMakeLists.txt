# The recognition engine (DESIGN.md "Threads"): worker thread, immutable per-step snapshots, results cache.
haptoscope_module(engine
  DEPS haptoscope_recognition haptoscope_mapping haptoscope_session haptoscope_database Threads::Threads)
