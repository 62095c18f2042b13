# Diagnosis of bricpsf-movable on recorded movable sessions against their ground truth (docs/accuracy.md,
# "Session 5: movable"): prints figures, not a timed benchmark.
haptoscope_bench(movable_diagnose DEPS haptoscope_engine haptoscope_recognition haptoscope_database haptoscope_mapping haptoscope_session)
