#Evaluation over many sessions(issue 4 §3, METHOD.md §11) : per - run records, per - step aggregates
#with 95 % confidence intervals, shards and their merge, the parallel runner over the engine; the
#part metrics and the runner hooks of recognition by parts (issue 6).
haptoscope_module(eval DEPS haptoscope_engine haptoscope_annotation haptoscope_session haptoscope_database
                      haptoscope_parts PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
