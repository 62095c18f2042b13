haptoscope_bench(features DEPS haptoscope_features haptoscope_geometry)
target_link_libraries(bench_features PRIVATE nanoflann::nanoflann)  # 33-d k-d tree alternative to FeatureIndex
