# pcdem: the 3-D DEM oedometer with fragment-replacement breakage. Depends on pccore only.
file(GLOB PC_DEM_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# -DPC_FRM=OFF leaves the fragment-replacement module (frm*.c) out; frm.h then
# gives the engine no-op hooks (PC_WITH_FRM=0), so the engine sources need no #if.
if(NOT PC_FRM)
  list(FILTER PC_DEM_SRC EXCLUDE REGEX "/frm[^/]*\\.c$")
endif()
# frm.h is public: frm_single.h (the crush test) needs its Weibull fit and
# params, and the engine hooks take the opaque dem_scene. dem_internal.h (the
# scene struct, kernels, counters) is the engine's own.
pc_library(pcdem SOURCES ${PC_DEM_SRC}
           PUBLIC_HEADERS crush.h dem.h dem_run.h frm.h frm_params.h frm_single.h proppant.h
           INTERNAL_HEADERS dem_internal.h params_table.h servo.h
           LINK pccore GSL::gsl m)
target_compile_definitions(pcdem PUBLIC PC_WITH_FRM=${PC_HAVE_FRM})
# One scene's step loop on threads (dem_params.threads; results do not depend
# on the thread count). Without OpenMP the pragmas are ignored: serial.
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  target_link_libraries(pcdem PUBLIC OpenMP::OpenMP_C)
endif()
