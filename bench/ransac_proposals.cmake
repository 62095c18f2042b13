# Batch RANSAC proposals of the true object on recorded sessions, per parameter variant
# (docs/accuracy.md, session 5): prints figures, not a timed benchmark.
haptoscope_bench(ransac_proposals DEPS haptoscope_recognition haptoscope_database haptoscope_mapping haptoscope_session)
