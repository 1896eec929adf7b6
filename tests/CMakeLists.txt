# Each tests/<module>/test_<name>.c is one test executable test_<module>_<name>
# linked against its module. Its cases are named on a line of the source
#   /* pc-test-cases: case_a case_b case_c */
# and each becomes one ctest test <module>.<name>.<case> (the executable runs
# the cases named on its command line; all of them when none is named).
# Shell-level CLI tests are registered by tests/cli/CMakeLists.txt.
set(PC_TEST_LINK_core pccore)
set(PC_TEST_LINK_dem pcdem pccore)
set(PC_TEST_LINK_surrogate pcsur pcdem pccore)
set(PC_TEST_LINK_coupling pccpl pcsur pcdem pccore)
foreach(mod core dem surrogate coupling)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/test_*.c)
  file(GLOB _helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/util_*.c)
  foreach(src ${_srcs})
    get_filename_component(_name ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "" _short ${_name})
    set(_exe test_${mod}_${_short})
    add_executable(${_exe} ${src} ${_helpers})
    target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${mod})
    target_link_libraries(${_exe} PRIVATE ${PC_TEST_LINK_${mod}})
    target_compile_definitions(${_exe} PRIVATE PC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               PC_BINARY_DIR="${CMAKE_BINARY_DIR}")
    file(STRINGS ${src} _line REGEX "pc-test-cases:")
    string(REGEX REPLACE ".*pc-test-cases:[ ]*" "" _line "${_line}")
    string(REGEX REPLACE "[ ]*\\*/.*" "" _line "${_line}")
    separate_arguments(_cases UNIX_COMMAND "${_line}")
    if(_cases)
      foreach(c ${_cases})
        add_test(NAME ${mod}.${_short}.${c} COMMAND ${_exe} ${c} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      endforeach()
    else()
      add_test(NAME ${mod}.${_short} COMMAND ${_exe} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
  endforeach()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
