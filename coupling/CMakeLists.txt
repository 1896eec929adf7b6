# pccpl: time-dependent closure stress and conductivity on SUNDIALS CVODE. Depends on pcsur.
file(GLOB PC_CPL_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# A folder without sources yet still gives an (interface) target, so the tree
# configures while a module is being written.
if(PC_CPL_SRC)
  add_library(pccpl STATIC ${PC_CPL_SRC})
  set(_SCOPE PUBLIC)
else()
  add_library(pccpl INTERFACE)
  set(_SCOPE INTERFACE)
endif()
target_include_directories(pccpl ${_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pccpl ${_SCOPE} pcsur pccore SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
                      SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband GSL::gsl m)
