# Thesis §9.1.3: mean rank of the true database point, PC_cum features vs Tactile-Image features
# (Eq 9.1) on recorded sessions: prints figures, not a timed benchmark.
haptoscope_bench(feature_rank DEPS haptoscope_engine haptoscope_database haptoscope_mapping haptoscope_session)
