/* sur_check.c - the held-out check of a fitted model (sur.h,
 * sur_model_check_holdout): what a user of sur_query gets at DEM points the
 * fit never saw, measured with the query's own answers and stated sigma (the
 * error table's held-out row uses the direct interpolator, not the tensor
 * grid, and says nothing about the sigma). */
#include "sur_internal.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <string.h>

pc_status sur_model_check_holdout(const sur_model *m, const sur_dataset *ds, sur_check_cell out[SUR_NBANDS])
{
  if (!m || !ds || !out) return PC_ERR_INVALID;
  memset(out, 0, SUR_NBANDS * sizeof *out);
  double lo[3], hi[3], smax;
  sur_model_domain(m, lo, hi, &smax);
  double ss[SUR_NBANDS][SUR_NQ] = {{0}};
  for (size_t c = 0; c < sur_dataset_ncurves(ds); c++) {
    sur_curve_info in;
    size_t n = 0;
    const double *s, *e, *eps, *k;
    if (sur_dataset_curve(ds, c, &in, &n, &s, &e, &eps, &k) != PC_OK || !in.holdout) continue;
    sur_point p = {in.diameter, in.sigma0, in.weibull_m};
    double cs[SUR_NBANDS][SUR_NQ] = {{0}}; /* this curve's summed error per band */
    long cn[SUR_NBANDS] = {0};
    for (size_t i = 0; i < n; i++) {
      if (s[i] > smax) continue; /* beyond every fitted curve: not a question the model takes */
      sur_check_cell *cell = &out[sur_band_of(s[i])];
      sur_answer a;
      if (sur_query(m, &p, s[i], &a) != PC_OK) {
        cell->outside++;
        continue;
      }
      const double pred[SUR_NQ] = {a.k_ratio, a.strain, a.void_ratio};
      const double sig[SUR_NQ] = {a.k_ratio_err, a.strain_err, a.void_ratio_err};
      const double dem[SUR_NQ] = {k[i], eps[i], e[i]};
      cell->n++;
      cn[sur_band_of(s[i])]++;
      for (int q = 0; q < SUR_NQ; q++) {
        double d = pred[q] - dem[q];
        cs[sur_band_of(s[i])][q] += d;
        cell->bias[q] += d;
        ss[sur_band_of(s[i])][q] += d * d;
        cell->cover1[q] += fabs(d) <= sig[q];
        cell->cover2[q] += fabs(d) <= 2 * sig[q];
      }
    }
    for (int b = 0; b < SUR_NBANDS; b++)
      for (int q = 0; cn[b] > 0 && q < SUR_NQ; q++) {
        out[b].above[q] += cs[b][q] > 0;
        out[b].below[q] += cs[b][q] < 0;
      }
  }
  for (int b = 0; b < SUR_NBANDS; b++)
    for (int q = 0; q < SUR_NQ; q++) {
      double nn = (double)out[b].n;
      out[b].bias[q] = nn > 0 ? out[b].bias[q] / nn : NAN;
      out[b].rmse[q] = nn > 0 ? sqrt(ss[b][q] / nn) : NAN;
      out[b].cover1[q] = nn > 0 ? out[b].cover1[q] / nn : NAN;
      out[b].cover2[q] = nn > 0 ? out[b].cover2[q] / nn : NAN;
      long ns = out[b].above[q] + out[b].below[q];
      long kmin = out[b].above[q] < out[b].below[q] ? out[b].above[q] : out[b].below[q];
      out[b].sign_p[q] = ns > 0 ? fmin(1.0, 2 * gsl_cdf_binomial_P((unsigned)kmin, 0.5, (unsigned)ns)) : NAN;
    }
  return PC_OK;
}
