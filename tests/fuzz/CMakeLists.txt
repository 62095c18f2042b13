# Fuzz targets: tests/fuzz/<name>_fuzzer.cpp define LLVMFuzzerTestOneInput.
# With clang (preset "fuzz") they link libFuzzer; with any compiler a replay executable runs the
# committed corpus (tests/fuzz/corpus/<name>/) as a ctest, so regressions are caught everywhere.
# Every target links the session and annotation libraries (scripts/fuzz-session-reader TARGET runs one).
file(GLOB fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cpp)
foreach(src ${fuzzers})
  get_filename_component(name ${src} NAME_WE)
  if(HAPTOSCOPE_BUILD_FUZZERS)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE haptoscope_session haptoscope_annotation)
  elseif(HAPTOSCOPE_BUILD_TESTS)
    add_executable(${name}_replay ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    target_link_libraries(${name}_replay PRIVATE haptoscope_session haptoscope_annotation)
    string(REPLACE "_fuzzer" "" corpus ${name})
    add_test(NAME fuzz_replay_${corpus}
             COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  endif()
endforeach()
