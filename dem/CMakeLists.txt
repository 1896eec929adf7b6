# pcdem: the 3-D DEM oedometer with fragment-replacement breakage. Depends on pccore only.
file(GLOB PC_DEM_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(pcdem STATIC ${PC_DEM_SRC})
target_include_directories(pcdem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcdem PUBLIC pccore GSL::gsl m)
