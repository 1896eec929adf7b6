# pcsur: reduced model fitted to DEM curves (GSL). Depends on pcdem (records) and pccore.
file(GLOB PC_SUR_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(pcsur STATIC ${PC_SUR_SRC})
target_include_directories(pcsur PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcsur PUBLIC pcdem pccore GSL::gsl m)
