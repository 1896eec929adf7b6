/* util_scenes.c - scenes the DEM tests share: the tiny pack of
 * configs/tiny-dem.yaml, in C so the tests do not depend on the config reader. */
#include "util_scenes.h"

void dem_test_tiny_params(dem_params *p)
{
  dem_params_default(p);
  p->seed = 7;
  p->cell_diameter = 3.3e-3;
  p->cell_height = 1.6e-3;
  p->particle_diameter = 0.6e-3;
  p->void_ratio = 1.05;
  p->pack_growth_steps = 4000;
  p->pack_max_steps = 10000;
  p->target_stress = 3e6;
  p->strain_increment = 0.002;
  p->snapshot_stresses.n = 0;
}

dem_scene *dem_test_tiny_pack(pc_ctx *ctx, const dem_params *p)
{
  dem_scene *s = NULL;
  if (dem_scene_create(ctx, p, &s) != PC_OK) return NULL;
  dem_pack_info in;
  if (dem_pack_prepare(s, &in) != PC_OK) dem_scene_destroy(&s);
  return s;
}
