# Query normals and feature correspondences on recorded sessions against the ground truth
# (docs/accuracy.md, cause 2): prints figures, not a timed benchmark.
haptoscope_bench(query_normals DEPS haptoscope_recognition haptoscope_database haptoscope_mapping haptoscope_session)
