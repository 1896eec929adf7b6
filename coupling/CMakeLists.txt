# pccpl: time-dependent closure stress and conductivity on SUNDIALS CVODE. Depends on pcsur.
file(GLOB PC_CPL_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(pccpl STATIC ${PC_CPL_SRC})
target_include_directories(pccpl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pccpl PUBLIC pcsur pccore SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
                      SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband GSL::gsl m)
