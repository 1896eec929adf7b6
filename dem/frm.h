/* frm.h - particle breakage by fragment replacement (FRM), DESIGN.md section 2.
 * Pure parts (strength and its size effect, Weibull draws and fit, the table of
 * replacement schemes) are usable without a scene; dem_frm_check is the hook
 * that the engine's step loop calls every breakage.check_every steps when
 * breakage.enabled (and never otherwise). Documentation: docs/breakage.md. */
#ifndef DEM_FRM_H
#define DEM_FRM_H
#include <stddef.h>

#include "frm_params.h"
#include "pc_core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The engine's scene (dem/dem.h); repeated here so this header stands alone. */
typedef struct dem_scene dem_scene;

/* ---- strength ------------------------------------------------------------ */

/* Characteristic strength at diameter d (m): sigma_s(d) = sigma0 (d/d_ref)^(-3/m),
 * Pa, the strength at 37 % survival. Pure; thread safe. */
double dem_frm_strength(const dem_frm_params *p, double d);
/* One particle's strength (Pa): sigma_s(d) when strength_mode is deterministic,
 * else sigma_s(d) (-ln U)^(1/m) with U drawn from rng (one draw per call, so a
 * seeded rng gives a reproducible sequence; children draw anew). */
double dem_frm_draw_strength(const dem_frm_params *p, double d, pc_rng *rng);

/* ---- Weibull fit ----------------------------------------------------------- */

/* Maximum-likelihood fit of a two-parameter Weibull distribution
 * P(survive s) = exp(-(s/sigma0)^m) to n >= 3 positive strengths, with
 * profile-likelihood confidence intervals at `level` (e.g. 0.95): the set of
 * values whose profile log-likelihood lies within chi2_1(level)/2 of the maximum. */
typedef struct {
  double m;                  /* fitted Weibull modulus, - */
  double sigma0;             /* fitted characteristic strength (same unit as the data) */
  double m_lo, m_hi;         /* confidence interval of m, - */
  double sigma0_lo, sigma0_hi; /* confidence interval of sigma0 */
  double loglik;             /* maximum log-likelihood */
  int n;                     /* sample size */
} dem_weibull_fit;
/* `x` is borrowed. Returns PC_ERR_INVALID (n < 3, a value <= 0 or not finite,
 * all values equal), PC_ERR_NUMERIC when a root cannot be bracketed. */
pc_status dem_frm_weibull_fit(pc_ctx *ctx, const double *x, int n, double level,
                              dem_weibull_fit *fit);

/* ---- replacement schemes (STYLE section 8: a const table, found by name) ---- */

#define DEM_FRM_MAX_CHILDREN 4

/* Where the children of one parent go. The parent (centre x, radius r, m) is
 * loaded hardest along the unit contact normal `n`; `s` is the unit splitting
 * direction, perpendicular to n. Children i get centre c[i], radius r0[i] at
 * placement and r1[i] once grown (r0 == r1 except for growing schemes). */
typedef struct {
  int n;                               /* number of children */
  double c[DEM_FRM_MAX_CHILDREN][3];   /* centres, m */
  double r0[DEM_FRM_MAX_CHILDREN];     /* radius at placement, m */
  double r1[DEM_FRM_MAX_CHILDREN];     /* final radius (volume kept: sum r1^3 = r^3), m */
} dem_frm_children;

typedef struct {
  const char *name;   /* "two_equal", ... */
  const char *help;   /* one line for docs and `check` */
  int nchildren;
  /* Placement kernel: cannot fail. */
  void (*place)(const double x[3], double r, const double n[3], const double s[3],
                dem_frm_children *out);
} dem_frm_scheme;

/* The scheme called `name`, NULL if none. */
const dem_frm_scheme *dem_frm_scheme_find(const char *name);
/* The i-th scheme of the list (NULL past the end), for listings. */
const dem_frm_scheme *dem_frm_scheme_at(int i);
/* "two_equal|three_equal|..." for config enums and messages. */
const char *dem_frm_scheme_names(void);

/* Unit vector perpendicular to unit n: the projection of `hint` onto the plane
 * normal to n when that is not degenerate, else a direction drawn from rng in
 * that plane (rng may be NULL: then a fixed axis is used). Pure kernel. */
void dem_frm_split_direction(const double n[3], const double hint[3], pc_rng *rng, double s[3]);

/* ---- engine hook ----------------------------------------------------------- */

/* Breakage check: called by the engine's step loop every breakage.check_every
 * steps, only when breakage.enabled. Finds every particle whose
 * F_max / d^2 exceeds its strength, and when there are any holds the platen,
 * replaces them all and re-equilibrates (see docs/breakage.md). *n_broken is
 * the number of particles replaced by this call. Returns PC_ERR_NOMEM when the
 * scene cannot grow, PC_ERR_UNSTABLE when fragments cannot be placed. */
pc_status dem_frm_check(dem_scene *s, int *n_broken);

#ifdef __cplusplus
}
#endif
#endif
