/* sur.h - the surrogate: a reduced model of a proppant pack's response
 * (K/K0, void ratio, axial strain against axial stress) fitted to DEM curves
 * and interpolated across proppant parameters.
 *
 * QUERY CONTRACT (used by coupling/; keep stable):
 *   sur_query(model, &point, stress, &answer) fills answer with values and
 *   1-sigma error estimates, or returns PC_ERR_OUT_OF_DOMAIN (never a number)
 *   when point or stress lies outside the fitted domain. Thread-safe: a fitted
 *   model is read-only during queries. Units SI. */
#ifndef SUR_H
#define SUR_H
#include "pc_core.h"

/* The proppant a query is about. */
typedef struct {
  double diameter;   /* median grain diameter, m */
  double sigma0;     /* characteristic grain strength at the reference size, Pa */
  double weibull_m;  /* Weibull modulus, - */
} sur_point;

typedef struct {
  double k_ratio, k_ratio_err;         /* K/K0 at the stress, - ; K0 = permeability at e0 */
  double strain, strain_err;           /* axial (oedometric) strain, - */
  double void_ratio, void_ratio_err;   /* e, - */
  double permeability;                 /* K, m^2 (K/K0 x Kozeny-Carman K0 of the point) */
} sur_answer;

typedef struct sur_model sur_model;

pc_status sur_query(const sur_model *m, const sur_point *p, double stress, sur_answer *out);

#endif
