# haptoscope_module(NAME [DEPS ...] [PRIVATE_DEPS ...])
# One static library per core module: every .cpp in the calling folder. Headers are included as
# "core/<module>/<file>.hpp" from the project root.
function(haptoscope_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)  # header-only so far
    add_library(haptoscope_${name} INTERFACE)
    target_include_directories(haptoscope_${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(haptoscope_${name} INTERFACE ${M_DEPS})
    return()
  endif()
  add_library(haptoscope_${name} STATIC ${sources})
  target_include_directories(haptoscope_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(haptoscope_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  set_target_properties(haptoscope_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  haptoscope_warnings(haptoscope_${name})
endfunction()

# haptoscope_test_suite(NAME DEPS ...): every .cpp in tests/NAME/ becomes the executable test_NAME.
function(haptoscope_test_suite name)
  cmake_parse_arguments(T "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    HAPTOSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HAPTOSCOPE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    HAPTOSCOPE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  haptoscope_warnings(test_${name})
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()
