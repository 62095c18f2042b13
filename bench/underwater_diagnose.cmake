# Diagnosis of the underwater preset on recorded sessions against their ground truth, and copies of
# sessions with the EEF error scaled (docs/accuracy.md, "Session 7: underwater"): figures, not timed.
haptoscope_bench(underwater_diagnose DEPS haptoscope_recognition haptoscope_database haptoscope_mapping haptoscope_session)
