/* cpl_uq.h - uncertainty of the ranking (issue 17): the inputs of a config's
 * `uncertainty:` section and their distributions, the sample designs (Latin
 * hypercube with GSL's RNG, Sobol' quasi-random with gsl_qrng_sobol), order
 * statistics, and Sobol' sensitivity indices from the A / B / AB_i matrices
 * (Saltelli et al. 2010, first order; Jansen 1999, total) with bootstrap
 * intervals. Pure numerics: no config or model types (cpl_rank.h holds the
 * spec in cpl_study and runs the samples). docs/study.md says how they are
 * used. */
#ifndef CPL_UQ_H
#define CPL_UQ_H
#include <stddef.h>

#include "pc_core.h"

#define CPL_UQ_PI          3.14159265358979323846
#define CPL_UQ_MAX_INPUTS  20 /* 2 x 20 = 40: gsl_qrng_sobol's largest dimension (A and B side by side) */
#define CPL_UQ_MIN_SAMPLES 4
#define CPL_UQ_MAX_SAMPLES 65536

typedef enum {
  CPL_DIST_UNIFORM = 0,
  CPL_DIST_NORMAL,
  CPL_DIST_LOGNORMAL,
  CPL_DIST_TRIANGULAR,
  CPL_NDIST
} cpl_dist;
extern const char *const cpl_dist_names[CPL_NDIST]; /* "uniform", "normal", "lognormal", "triangular" */

/* What an input moves (cpl_rank.c applies it): a config key (set like --set),
 * a factor on one field of every candidate, or a standard-normal score of the
 * pack response's stated error / of the DEM seed-to-seed scatter, or one
 * field of one phase of the schedule (schedule[i].pressure, ...). */
typedef enum { CPL_UQ_KEY = 0, CPL_UQ_CANDIDATE, CPL_UQ_Z_ERROR, CPL_UQ_Z_SEED, CPL_UQ_PHASE } cpl_uq_target;

typedef struct {
  char key[128]; /* config key path ("site.shmin", "candidates.sigma0", "response.z_error") */
  cpl_uq_target target;
  cpl_dist dist;
  /* uniform: a = low, b = high; normal: a = mean, b = sd; lognormal: a = median,
   * b = sd of ln; triangular: a = low, b = high, c = mode. SI units. */
  double a, b, c;
  double lo, hi; /* truncation: the key's allowed range (SI) */
  char unit[32]; /* SI unit of the key ("" dimensionless) */
  size_t
      offset; /* CPL_UQ_CANDIDATE: offsetof(cpl_proppant, field); CPL_UQ_PHASE: offsetof(cpl_phase, field) */
  int phase;  /* CPL_UQ_PHASE: the phase's index in the schedule */
  /* 1: one independent draw per candidate (targets CPL_UQ_CANDIDATE,
   * CPL_UQ_Z_ERROR, CPL_UQ_Z_SEED): ncand design columns that the Sobol'
   * analysis swaps together (a group input); 0: one draw shared by every
   * candidate (common random numbers) */
  int per_candidate;
} cpl_uq_input;

enum { CPL_UQ_LHS = 0, CPL_UQ_SOBOL = 1 };

typedef struct {
  int n; /* inputs; 0: no uncertainty section (the ranking is the nominal one) */
  cpl_uq_input in[CPL_UQ_MAX_INPUTS];
  long samples;    /* N: rows of A and of B */
  int method;      /* CPL_UQ_LHS | CPL_UQ_SOBOL */
  long seed;       /* RNG seed (LHS strata, the bootstrap) */
  double level;    /* a pair is "separated" when P(A > B) > level */
  int sensitivity; /* 1: also the d x N AB_i rows for the Sobol' indices */
  long bootstrap;  /* bootstrap resamples of the indices' intervals (0: none) */
} cpl_uq_spec;

/* Design columns of the inputs for ncand candidates (an input drawn per
 * candidate has ncand, the others 1); off[i] (if off) the first column of
 * input i. */
int cpl_uq_columns(const cpl_uq_spec *uq, int ncand, int *off);

/* The value of input `in` at probability u in (0, 1) (inverse CDF), the
 * normal and lognormal truncated to [in->lo, in->hi]: u maps into the CDF's
 * share of that range, so every sample is a value the key accepts. */
double cpl_uq_quantile(const cpl_uq_input *in, double u);

/* Unit-cube design, n rows x d columns, row-major, every entry in (0, 1):
 * CPL_UQ_LHS: each column an independent Latin hypercube (one point in each
 * of the n strata, at a uniform place in it; GSL mt19937 from seed);
 * CPL_UQ_SOBOL: the Sobol' sequence (gsl_qrng_sobol, d <= 40; GSL starts it
 * at (1/2, ..., 1/2), the origin is never drawn; the seed is not used). */
pc_status cpl_uq_design(pc_ctx *ctx, int method, int d, long n, unsigned long seed, double *u);

/* Percentile p in [0, 1] of n values (NANs skipped; linear between order
 * statistics, the type-7 rule of R); v is sorted in place. NAN when none. */
double cpl_uq_percentile(double *v, long n, double p);

/* Sobol' indices of one output from fA[j], fB[j] (j < n) and fAB[i * n + j]
 * (f at row j of A with column i taken from B), d inputs:
 *   V = variance of the fA and fB values together,
 *   S1_i = mean(fB (fAB_i - fA)) / V   (Saltelli et al. 2010, eq. (b) of table 2),
 *   ST_i = mean((fA - fAB_i)^2) / (2 V) (Jansen 1999).
 * Rows where any of fA, fB, fAB_i is not finite are left out of input i's
 * means (counted in nused); with fewer than half the rows left the indices
 * are NAN. se: the standard error of each mean over V
 * (the estimator's own sampling error, used by the tests for a tolerance
 * that follows from N). With nboot > 0, lo/hi: the 5 and 95 % percentiles of
 * nboot bootstrap resamples of the rows (GSL mt19937 from seed). */
typedef struct {
  double S1, ST;
  double S1_se, ST_se;
  double S1_lo, S1_hi, ST_lo, ST_hi; /* NAN without bootstrap */
  long nused;
} cpl_sobol_index;
pc_status cpl_uq_sobol(pc_ctx *ctx, int d, long n, const double *fA, const double *fB, const double *fAB,
                       long nboot, unsigned long seed, cpl_sobol_index *out, double *variance);

/* The Ishigami function f = sin x1 + a sin^2 x2 + b x3^4 sin x1 on [-pi, pi]^3,
 * its exact indices (Sobol' & Levitan 1999), for the tests and `propcond`'s
 * own check of the estimators. */
double cpl_uq_ishigami(const double x[3], double a, double b);
void cpl_uq_ishigami_indices(double a, double b, double S1[3], double ST[3]);

#endif
