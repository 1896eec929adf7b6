# Benchmarks (not tests): built with PC_BUILD_BENCH, run by hand; figures in docs/performance.md.
add_executable(dem_throughput dem_throughput.c)
target_link_libraries(dem_throughput PRIVATE pcdem pccore)
set_target_properties(dem_throughput PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# coupling: integrator work-precision (docs/performance.md, section "Coupling")
add_executable(work_precision work_precision.c)
target_link_libraries(work_precision PRIVATE pccpl pcsur pcdem pccore)
set_target_properties(work_precision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
