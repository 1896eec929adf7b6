# Generates pc_buildinfo.h: version from git, compiler, flags, library versions.
find_package(Git QUIET)
set(PC_GIT_VERSION "${PROJECT_VERSION}")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE _pc_git OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _pc_git_rc ERROR_QUIET)
  if(_pc_git_rc EQUAL 0 AND _pc_git)
    set(PC_GIT_VERSION "${PROJECT_VERSION}-${_pc_git}")
  endif()
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _pc_bt)
set(PC_BUILD_FLAGS "${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${_pc_bt}}")
if(PC_WERROR)
  string(APPEND PC_BUILD_FLAGS " -Werror")
endif()
if(PC_SANITIZE)
  string(APPEND PC_BUILD_FLAGS " -fsanitize=address,undefined")
endif()
set(PC_SUNDIALS_VERSION "${SUNDIALS_VERSION}")
set(PC_GSL_VERSION "${GSL_VERSION}")
set(PC_HDF5_VERSION "${HDF5_VERSION}")
configure_file(${CMAKE_SOURCE_DIR}/cmake/pc_buildinfo.h.in ${CMAKE_BINARY_DIR}/generated/pc_buildinfo.h @ONLY)
