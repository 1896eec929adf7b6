/* util_scenes.h - shared scenes of the DEM tests (util_scenes.c). */
#ifndef DEM_TEST_UTIL_SCENES_H
#define DEM_TEST_UTIL_SCENES_H
#include "dem_internal.h"

/* The tiny scene of configs/tiny-dem.yaml (59 spheres, 3 MPa). */
void dem_test_tiny_params(dem_params *p);
/* Create and prepare it; NULL on failure (message in ctx). */
dem_scene *dem_test_tiny_pack(pc_ctx *ctx, const dem_params *p);
#endif
