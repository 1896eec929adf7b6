# pcdem: the 3-D DEM oedometer with fragment-replacement breakage. Depends on pccore only.
file(GLOB PC_DEM_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# -DPC_FRM=OFF leaves the fragment-replacement module (frm*.c) out; frm.h then
# gives the engine no-op hooks (PC_WITH_FRM=0), so the engine sources need no #if.
if(NOT PC_FRM)
  list(FILTER PC_DEM_SRC EXCLUDE REGEX "/frm[^/]*\\.c$")
endif()
# A folder without sources yet still gives an (interface) target, so the tree
# configures while a module is being written.
if(PC_DEM_SRC)
  add_library(pcdem STATIC ${PC_DEM_SRC})
  set(_SCOPE PUBLIC)
else()
  add_library(pcdem INTERFACE)
  set(_SCOPE INTERFACE)
endif()
target_include_directories(pcdem ${_SCOPE} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcdem ${_SCOPE} pccore GSL::gsl m)
target_compile_definitions(pcdem ${_SCOPE} PC_WITH_FRM=${PC_HAVE_FRM})
# One scene's step loop on threads (dem_params.threads; results do not depend
# on the thread count). Without OpenMP the pragmas are ignored: serial.
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND AND PC_DEM_SRC)
  target_link_libraries(pcdem PUBLIC OpenMP::OpenMP_C)
endif()
