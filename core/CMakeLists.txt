# pccore: status, error context, units, configs, logging, timers, progress, HDF5 store.
file(GLOB PC_CORE_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(pccore STATIC ${PC_CORE_SRC})
target_include_directories(pccore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(pccore PUBLIC HDF5::HDF5 PkgConfig::YAML udunits2 Threads::Threads m)
