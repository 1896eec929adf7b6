# The propcond executable: option tables, commands, exit codes.
file(GLOB PC_CLI_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(propcond ${PC_CLI_SRC})
target_link_libraries(propcond PRIVATE pccpl pcsur pcdem pccore)
if(PC_HAVE_MPI)
  target_link_libraries(propcond PRIVATE MPI::MPI_C)
  target_compile_definitions(propcond PRIVATE PC_USE_MPI=1)
endif()
set_target_properties(propcond PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
