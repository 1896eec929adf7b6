/* test_oedometer.c - the reference scene of DESIGN.md section 1: the pack
 * preparation reaches e0 = 0.9 within 0.01; loading (to 5 MPa here, to keep
 * the case short; `propcond dem configs/reference-unbreakable.yaml` goes to
 * 35 MPa) gives a stress that rises with strain and, with frictionless walls,
 * platen and base stresses within 5 %. Also: same seed, same records; a run
 * alone and the same run beside another in a second thread agree bit for bit. */
/* pc-test-cases: reference_pack_and_loading same_seed_same_records two_threads_identical */
#include <math.h>
#include <pthread.h>
#include <string.h>

#include "pc_test.h"
#include "util_scenes.h"

enum { C_STRAIN = 0, C_SP = 1, C_SB = 2, C_E = 3 };

static int reference_pack_and_loading(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  dem_params p;
  dem_params_default(&p);
  p.target_stress = 5e6;
  p.snapshot_stresses.n = 0;
  CHECK(p.wall_friction == 0, "reference walls are frictionless");
  double *rows = NULL;
  long n = 0;
  dem_summary sum;
  pc_status st = dem_run_records(&ctx, &p, &rows, &n, &sum);
  CHECK(st == PC_OK, "%s", ctx.msg);
  CHECK(sum.particles == 460, "N from D, H, d0, e0: %ld", sum.particles);
  CHECK_ABS(sum.e0, 0.9, 0.01);
  CHECK(n > 10, "%ld records", n);
  if (n > 10) {
    CHECK_ABS(rows[C_E], sum.e0, 1e-12);
    /* stress rises with strain: over every 5 rows, and from start to end */
    long bad = 0, checked = 0;
    for (long k = 5; k < n; k++, checked++) bad += rows[k * DEM_NCOLS + C_SP] <= rows[(k - 5) * DEM_NCOLS + C_SP];
    CHECK(bad == 0, "stress fell over %ld of %ld 5-row spans", bad, checked);
    CHECK(rows[(n - 1) * DEM_NCOLS + C_SP] >= 5.0, "final stress %.4g MPa", rows[(n - 1) * DEM_NCOLS + C_SP]);
    /* void ratio follows the platen: e = (1 + e0)(1 - strain) - 1 */
    const double *last = rows + (n - 1) * DEM_NCOLS;
    CHECK_REL(last[C_E], (1 + sum.e0) * (1 - last[C_STRAIN]) - 1, 1e-9);
    /* platen against base above 0.5 MPa (below, gravity is a visible share) */
    double worst = 0;
    for (long k = 0; k < n; k++) {
      const double *r = rows + k * DEM_NCOLS;
      if (r[C_SP] < 0.5) continue;
      double d = fabs(r[C_SP] - r[C_SB]) / r[C_SP];
      if (d > worst) worst = d;
    }
    CHECK(worst < 0.05, "platen and base differ by %.3g", worst);
    /* quasi-static above 2 MPa: inertial number (v/h) d sqrt(rho/sigma) under 1e-3 */
    for (long k = 0; k < n; k++) {
      const double *r = rows + k * DEM_NCOLS;
      if (r[C_SP] > 2.0) CHECK(r[15] < 1e-3, "inertial number %.3g at %.3g MPa", r[15], r[C_SP]);
    }
  }
  pc_free(&ctx, rows, (size_t)n * DEM_NCOLS * sizeof(double));
  return PC_TEST_RESULT;
}

typedef struct {
  dem_params p;
  double *rows;
  long n;
  pc_status st;
  pc_ctx ctx;
} job;

static void *run_job(void *arg)
{
  job *j = arg;
  pc_ctx_init(&j->ctx);
  dem_summary sum;
  j->st = dem_run_records(&j->ctx, &j->p, &j->rows, &j->n, &sum);
  return NULL;
}

static int same_rows(const job *a, const job *b)
{
  if (a->n != b->n || a->n == 0) return 0;
  /* step counts and times are part of the rows: everything must match */
  return memcmp(a->rows, b->rows, (size_t)a->n * DEM_NCOLS * sizeof(double)) == 0;
}

static int same_seed_same_records(void)
{
  job a, b, c;
  memset(&a, 0, sizeof a);
  dem_test_tiny_params(&a.p);
  b = a, c = a;
  c.p.seed = a.p.seed + 1;
  run_job(&a);
  run_job(&b);
  run_job(&c);
  CHECK(a.st == PC_OK && b.st == PC_OK && c.st == PC_OK, "%s / %s / %s", a.ctx.msg, b.ctx.msg, c.ctx.msg);
  CHECK(same_rows(&a, &b), "same seed gave different records (%ld vs %ld rows)", a.n, b.n);
  CHECK(!same_rows(&a, &c), "another seed gave the same records");
  pc_free(&a.ctx, a.rows, (size_t)a.n * DEM_NCOLS * sizeof(double));
  pc_free(&b.ctx, b.rows, (size_t)b.n * DEM_NCOLS * sizeof(double));
  pc_free(&c.ctx, c.rows, (size_t)c.n * DEM_NCOLS * sizeof(double));
  return PC_TEST_RESULT;
}

static int two_threads_identical(void)
{
  job alone, t1, t2;
  memset(&alone, 0, sizeof alone);
  dem_test_tiny_params(&alone.p);
  t1 = alone;
  t2 = alone;
  t2.p.seed = 11;          /* the neighbour runs a different scene */
  t2.p.size_spread = 0.1;
  run_job(&alone);
  pthread_t h1, h2;
  CHECK(pthread_create(&h1, NULL, run_job, &t1) == 0, "thread 1");
  CHECK(pthread_create(&h2, NULL, run_job, &t2) == 0, "thread 2");
  pthread_join(h1, NULL);
  pthread_join(h2, NULL);
  CHECK(alone.st == PC_OK && t1.st == PC_OK, "%s / %s", alone.ctx.msg, t1.ctx.msg);
  CHECK(same_rows(&alone, &t1), "the run beside another thread differs from the run alone");
  pc_free(&alone.ctx, alone.rows, (size_t)alone.n * DEM_NCOLS * sizeof(double));
  pc_free(&t1.ctx, t1.rows, (size_t)t1.n * DEM_NCOLS * sizeof(double));
  pc_free(&t2.ctx, t2.rows, (size_t)t2.n * DEM_NCOLS * sizeof(double));
  return PC_TEST_RESULT;
}

int main(int argc, char **argv)
{
  static const pc_test_case cases[] = {
      {"reference_pack_and_loading", reference_pack_and_loading},
      {"same_seed_same_records", same_seed_same_records},
      {"two_threads_identical", two_threads_identical},
  };
  return pc_test_main(argc, argv, cases, 3);
}
