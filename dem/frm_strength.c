/* frm_strength.c - particle strength with the Weibull size effect,
 * sigma_s(d) = sigma0 (d/d_ref)^(-3/m), and per-particle strength draws
 * (deterministic, or Weibull sigma_s(d) (-ln U)^(1/m) from a seeded rng). */
#include <math.h>

#include "frm.h"

double dem_frm_strength(const dem_frm_params *p, double d)
{
  return p->sigma0 * pow(d / p->d_ref, -3.0 / p->weibull_m);
}

double dem_frm_draw_strength(const dem_frm_params *p, double d, pc_rng *rng)
{
  double s = dem_frm_strength(p, d);
  if (p->strength_mode != DEM_STRENGTH_WEIBULL || !rng) return s;
  /* U in (0,1) strictly, so -ln U is finite and positive. */
  return s * pow(-log(pc_rng_uniform(rng)), 1.0 / p->weibull_m);
}
