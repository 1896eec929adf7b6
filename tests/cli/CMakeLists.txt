# Shell-level tests of the propcond executable. Each tests/cli/test_*.sh takes
# the build directory as $1 and the source directory as $2.
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.sh)
foreach(t ${_cli_tests})
  get_filename_component(_n ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" _n ${_n})
  add_test(NAME cli.${_n} COMMAND bash ${t} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_configs.sh)
  add_test(NAME cli.bad_configs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_configs.sh
           ${CMAKE_BINARY_DIR}/propcond ${CMAKE_SOURCE_DIR}/tests/bad-configs
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
