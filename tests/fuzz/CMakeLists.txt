# Fuzz harnesses (tests/fuzz/fuzz_<name>.c). The normal build links each with
# replay.c (a plain main) into fuzz_replay_<name> and registers ctest
# fuzz.replay.<name>, which feeds the committed corpus (corpus/<name>/) once:
# fast, no libFuzzer runtime needed. tools/fuzz builds the same harnesses with
# clang -fsanitize=fuzzer,address,undefined to actually fuzz.
set(_fuzz_link_config pcdem pccore)
set(_fuzz_link_units pccore)
set(_fuzz_link_store pccore)
foreach(h config units store)
  add_executable(fuzz_replay_${h} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${h}.c ${CMAKE_CURRENT_SOURCE_DIR}/replay.c)
  target_link_libraries(fuzz_replay_${h} PRIVATE ${_fuzz_link_${h}})
  add_test(NAME fuzz.replay.${h} COMMAND fuzz_replay_${h} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz.replay.${h} PROPERTIES ENVIRONMENT
                        "TMPDIR=${CMAKE_CURRENT_BINARY_DIR};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
# tools/fuzz configures a clang build with -DPC_FUZZ_LIBFUZZER=ON (and
# PC_SANITIZE=ON): the harnesses are then also linked with libFuzzer's main.
option(PC_FUZZ_LIBFUZZER "Build the libFuzzer executables fuzz_<name> (clang)" OFF)
if(PC_FUZZ_LIBFUZZER)
  foreach(h config units store)
    add_executable(fuzz_${h} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${h}.c)
    target_link_libraries(fuzz_${h} PRIVATE ${_fuzz_link_${h}})
    target_compile_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
