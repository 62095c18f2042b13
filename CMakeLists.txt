cmake_minimum_required(VERSION 3.25)
# C must be enabled: find_package(VTK) / find_package(PCL) fail on MPI::MPI_C otherwise (DESIGN.md).
project(Haptoscope VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HAPTOSCOPE_BUILD_TESTS "Build the unit and integration tests" ON)
option(HAPTOSCOPE_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(HAPTOSCOPE_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(HaptoscopeWarnings)
include(HaptoscopeModule)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)  # header-only k-d tree, private to geometry
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features)  # private to core/features
find_package(octomap REQUIRED)  # occupancy octree, private to core/mapping
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)  # heat map figures (core/features)

add_subdirectory(core)
add_subdirectory(widgets)  # the viewer's panels (ImGui + VTK)
add_subdirectory(app)

if(HAPTOSCOPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(HAPTOSCOPE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(HAPTOSCOPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
