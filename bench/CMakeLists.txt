# Benchmarks print figures and ratios against a baseline measured in the same run; never run by ctest.
find_package(benchmark REQUIRED)

function(haptoscope_bench name)
  cmake_parse_arguments(B "" "" "DEPS" ${ARGN})
  add_executable(bench_${name} ${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE ${B_DEPS} benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE HAPTOSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  haptoscope_warnings(bench_${name})
endfunction()

file(GLOB bench_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${bench_cmake})
  include(${f})
endforeach()
