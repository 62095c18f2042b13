# Recognition step vs the stock-PCL baseline (pcl::KdTreeFLANN, pcl::IterativeClosestPoint): PCL's
# registration component is found and linked for this bench only, its headers confined to the one .cpp
# (SYSTEM, as in core/features; the per-component library files, not ${PCL_LIBRARIES}).
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search registration)
haptoscope_bench(recognition_step
  DEPS haptoscope_recognition haptoscope_engine haptoscope_database haptoscope_mapping haptoscope_recording haptoscope_session
       haptoscope_assets)
set(bench_pcl_dirs ${PCL_INCLUDE_DIRS})
list(FILTER bench_pcl_dirs INCLUDE REGEX "pcl")
target_include_directories(bench_recognition_step SYSTEM PRIVATE ${bench_pcl_dirs})
target_link_libraries(bench_recognition_step PRIVATE
  ${PCL_REGISTRATION_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
target_compile_definitions(bench_recognition_step PRIVATE
  HAPTOSCOPE_BENCH_CACHE="${PROJECT_BINARY_DIR}/bench_cache")
# GCC 12 -Warray-bounds false positive in Eigen's SSE loads inside PCL's ICP templates (instantiated here).
target_compile_options(bench_recognition_step PRIVATE -Wno-array-bounds)
