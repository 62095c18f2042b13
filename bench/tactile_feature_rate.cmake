# Recognition rate with PC_cum features vs Tactile-Image features (§9.1) on the same sessions through
# the engine (as `haptoscope eval`): prints figures and the ratio, not a timed benchmark.
haptoscope_bench(tactile_feature_rate DEPS haptoscope_eval haptoscope_engine haptoscope_database haptoscope_session)
