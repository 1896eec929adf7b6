/* cpl_uq.c - distributions, sample designs, percentiles and Sobol' indices
 * of the ranking's uncertainty (cpl_uq.h). */
#include "cpl_uq.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const cpl_dist_names[CPL_NDIST] = {"uniform", "normal", "lognormal", "triangular"};

/* u kept off 0 and 1: a design point on the cube's face would be an infinite
 * normal score. */
static double clamp_u(double u)
{
  return u < 1e-12 ? 1e-12 : u > 1 - 1e-12 ? 1 - 1e-12 : u;
}

/* Inverse CDF of N(mu, sd) truncated to [lo, hi] (either may be infinite). */
static double trunc_normal(double u, double mu, double sd, double lo, double hi)
{
  double plo = isfinite(lo) ? gsl_cdf_gaussian_P(lo - mu, sd) : 0.0;
  double phi = isfinite(hi) ? gsl_cdf_gaussian_P(hi - mu, sd) : 1.0;
  double p = clamp_u(plo + u * (phi - plo));
  double x = mu + gsl_cdf_gaussian_Pinv(p, sd);
  return fmin(fmax(x, lo), hi);
}

int cpl_uq_columns(const cpl_uq_spec *uq, int ncand, int *off)
{
  int k = 0;
  for (int i = 0; i < uq->n; i++) {
    if (off) off[i] = k;
    k += uq->in[i].per_candidate && ncand > 0 ? ncand : 1;
  }
  return k;
}

double cpl_uq_quantile(const cpl_uq_input *in, double u)
{
  u = clamp_u(u);
  double x;
  switch (in->dist) {
  case CPL_DIST_UNIFORM:
    x = in->a + u * (in->b - in->a);
    break;
  case CPL_DIST_NORMAL:
    x = trunc_normal(u, in->a, in->b, in->lo, in->hi);
    break;
  case CPL_DIST_LOGNORMAL: {
    /* ln x normal around ln(median); the truncation in ln space (x > 0) */
    double llo = in->lo > 0 ? log(in->lo) : -INFINITY,
           lhi = isfinite(in->hi) && in->hi > 0 ? log(in->hi) : INFINITY;
    x = exp(trunc_normal(u, log(in->a), in->b, llo, lhi));
    break;
  }
  case CPL_DIST_TRIANGULAR: {
    double lo = in->a, hi = in->b, m = in->c, w = hi - lo;
    if (!(w > 0)) return lo;
    double fm = (m - lo) / w;
    x = u < fm ? lo + sqrt(u * w * (m - lo)) : hi - sqrt((1 - u) * w * (hi - m));
    break;
  }
  default:
    x = NAN;
  }
  return fmin(fmax(x, in->lo), in->hi);
}

pc_status cpl_uq_design(pc_ctx *ctx, int method, int d, long n, unsigned long seed, double *u)
{
  if (d < 1 || n < 1) return pc_raise(ctx, PC_ERR_INVALID, "design of %d inputs x %ld samples", d, n);
  if (method == CPL_UQ_SOBOL) {
    if (d > 40)
      return pc_raise(ctx, PC_ERR_INVALID, "a Sobol' design has at most 40 dimensions (asked %d)", d);
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)d);
    if (!q) return pc_raise(ctx, PC_ERR_NOMEM, "gsl_qrng_alloc");
    double *row = u; /* GSL's sequence starts at (1/2, ...): the origin is not drawn */
    for (long j = 0; j < n; j++, row += d) {
      gsl_qrng_get(q, row);
      for (int i = 0; i < d; i++)
        row[i] = clamp_u(row[i]);
    }
    gsl_qrng_free(q);
    return PC_OK;
  }
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  long *perm = pc_malloc(ctx, (size_t)n * sizeof *perm);
  if (!r || !perm) {
    if (r) gsl_rng_free(r);
    pc_free(ctx, perm, (size_t)n * sizeof *perm);
    return pc_raise(ctx, PC_ERR_NOMEM, "Latin hypercube of %ld samples", n);
  }
  gsl_rng_set(r, seed);
  for (int i = 0; i < d; i++) {
    for (long j = 0; j < n; j++)
      perm[j] = j;
    for (long j = n - 1; j > 0; j--) { /* Fisher-Yates */
      long k = (long)gsl_rng_uniform_int(r, (unsigned long)j + 1);
      long t = perm[j];
      perm[j] = perm[k];
      perm[k] = t;
    }
    for (long j = 0; j < n; j++)
      u[j * d + i] = clamp_u((perm[j] + gsl_rng_uniform_pos(r)) / (double)n);
  }
  pc_free(ctx, perm, (size_t)n * sizeof *perm);
  gsl_rng_free(r);
  return PC_OK;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y ? 1 : 0;
}

double cpl_uq_percentile(double *v, long n, double p)
{
  long m = 0;
  for (long j = 0; j < n; j++) /* NANs out, in place */
    if (!isnan(v[j])) v[m++] = v[j];
  if (m == 0) return NAN;
  qsort(v, (size_t)m, sizeof *v, cmp_double);
  double h = (m - 1) * p;
  long k = (long)floor(h);
  if (k >= m - 1) return v[m - 1];
  if (k < 0) return v[0];
  double f = h - k;
  /* equal neighbours (infinite ones included) give themselves, not inf - inf */
  return v[k] == v[k + 1] ? v[k] : v[k] + f * (v[k + 1] - v[k]);
}

/* The two means of input i over the rows in idx (m of them), over V. */
static void sobol_means(int i, long n, const double *fA, const double *fB, const double *fAB, const long *idx,
                        long m, double V, double *s1, double *st, double *s1_se, double *st_se, long *nused)
{
  double a1 = 0, a2 = 0, b1 = 0, b2 = 0;
  long k = 0;
  for (long r = 0; r < m; r++) {
    long j = idx[r];
    double a = fA[j], b = fB[j], ab = fAB[(size_t)i * n + j];
    if (!isfinite(a) || !isfinite(b) || !isfinite(ab)) continue;
    double t1 = b * (ab - a), t2 = 0.5 * (a - ab) * (a - ab);
    a1 += t1;
    a2 += t1 * t1;
    b1 += t2;
    b2 += t2 * t2;
    k++;
  }
  *nused = k;
  /* fewer than half the rows usable (failed runs): the estimate would rest on
   * a handful of rows and read as an index; NAN, with the count shown */
  if (k < 2 || 2 * k < m || !(V > 0)) {
    *s1 = *st = NAN;
    if (s1_se) *s1_se = NAN;
    if (st_se) *st_se = NAN;
    return;
  }
  double m1 = a1 / k, m2 = b1 / k;
  *s1 = m1 / V;
  *st = m2 / V;
  if (s1_se) *s1_se = sqrt(fmax(0.0, (a2 / k - m1 * m1) / (k - 1))) / V;
  if (st_se) *st_se = sqrt(fmax(0.0, (b2 / k - m2 * m2) / (k - 1))) / V;
}

/* Variance of the finite fA and fB values of the rows in idx. */
static double variance_of(const double *fA, const double *fB, const long *idx, long m)
{
  double s = 0, s2 = 0;
  long k = 0;
  for (long r = 0; r < m; r++)
    for (int w = 0; w < 2; w++) {
      double v = (w ? fB : fA)[idx[r]];
      if (!isfinite(v)) continue;
      s += v;
      k++;
    }
  if (k < 2) return NAN;
  double mean = s / k;
  for (long r = 0; r < m; r++)
    for (int w = 0; w < 2; w++) {
      double v = (w ? fB : fA)[idx[r]];
      if (isfinite(v)) s2 += (v - mean) * (v - mean);
    }
  return s2 / (k - 1);
}

pc_status cpl_uq_sobol(pc_ctx *ctx, int d, long n, const double *fA, const double *fB, const double *fAB,
                       long nboot, unsigned long seed, cpl_sobol_index *out, double *variance)
{
  long *idx = pc_malloc(ctx, (size_t)n * sizeof *idx);
  double *bs1 = nboot > 0 ? pc_malloc(ctx, (size_t)nboot * sizeof *bs1) : NULL;
  double *bst = nboot > 0 ? pc_malloc(ctx, (size_t)nboot * sizeof *bst) : NULL;
  double *bV = nboot > 0 ? pc_malloc(ctx, (size_t)nboot * sizeof *bV) : NULL;
  long *bidx = nboot > 0 ? pc_malloc(ctx, (size_t)nboot * n * sizeof *bidx) : NULL;
  gsl_rng *r = nboot > 0 ? gsl_rng_alloc(gsl_rng_mt19937) : NULL;
  pc_status st = PC_OK;
  if (!idx || (nboot > 0 && (!bs1 || !bst || !bV || !bidx || !r))) {
    st = pc_raise(ctx, PC_ERR_NOMEM, "Sobol' indices of %ld samples", n);
    goto out;
  }
  for (long j = 0; j < n; j++)
    idx[j] = j;
  double V = variance_of(fA, fB, idx, n);
  if (variance) *variance = V;
  if (r) { /* the same resamples for every input, so the intervals are comparable */
    gsl_rng_set(r, seed);
    for (long b = 0; b < nboot; b++) {
      for (long j = 0; j < n; j++)
        bidx[b * n + j] = (long)gsl_rng_uniform_int(r, (unsigned long)n);
      bV[b] = variance_of(fA, fB, bidx + b * n, n);
    }
  }
  for (int i = 0; i < d; i++) {
    cpl_sobol_index *o = &out[i];
    sobol_means(i, n, fA, fB, fAB, idx, n, V, &o->S1, &o->ST, &o->S1_se, &o->ST_se, &o->nused);
    o->S1_lo = o->S1_hi = o->ST_lo = o->ST_hi = NAN;
    if (!r) continue;
    for (long b = 0; b < nboot; b++) {
      long nu;
      sobol_means(i, n, fA, fB, fAB, bidx + b * n, n, bV[b], &bs1[b], &bst[b], NULL, NULL, &nu);
    }
    o->S1_lo = cpl_uq_percentile(bs1, nboot, 0.05);
    o->S1_hi = cpl_uq_percentile(bs1, nboot, 0.95);
    o->ST_lo = cpl_uq_percentile(bst, nboot, 0.05);
    o->ST_hi = cpl_uq_percentile(bst, nboot, 0.95);
  }
out:
  if (r) gsl_rng_free(r);
  pc_free(ctx, idx, (size_t)n * sizeof *idx);
  pc_free(ctx, bs1, nboot > 0 ? (size_t)nboot * sizeof *bs1 : 0);
  pc_free(ctx, bst, nboot > 0 ? (size_t)nboot * sizeof *bst : 0);
  pc_free(ctx, bV, nboot > 0 ? (size_t)nboot * sizeof *bV : 0);
  pc_free(ctx, bidx, nboot > 0 ? (size_t)nboot * n * sizeof *bidx : 0);
  return st;
}

double cpl_uq_ishigami(const double x[3], double a, double b)
{
  double s2 = sin(x[1]);
  return sin(x[0]) + a * s2 * s2 + b * pow(x[2], 4) * sin(x[0]);
}

void cpl_uq_ishigami_indices(double a, double b, double S1[3], double ST[3])
{
  const double pi4 = pow(CPL_UQ_PI, 4), pi8 = pow(CPL_UQ_PI, 8);
  double V1 = 0.5 * (1 + b * pi4 / 5) * (1 + b * pi4 / 5), V2 = a * a / 8, V13 = 8 * b * b * pi8 / 225;
  double V = a * a / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5;
  S1[0] = V1 / V;
  S1[1] = V2 / V;
  S1[2] = 0;
  ST[0] = (V1 + V13) / V;
  ST[1] = V2 / V;
  ST[2] = V13 / V;
}
