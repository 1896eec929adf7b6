/* test_query.c - the fitted surrogate on the synthetic 4 x 4 x 3 grid: domain
 * checks, consistency of the answer, recovery of the known truth at held-out
 * points, automatic choice by measured LOO error, thread safety, and the
 * round trips through the packed form, a store, and a grid store reader. */
#include "pc_test.h"
#include "sur_internal.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

/* pc-test-cases: out_of_domain consistency recovers_truth auto_choice two_threads pack_roundtrip
 * store_roundtrip read_grid_store read_runner_store refine_spread alloc_failures read_current_grid
 * holdout_check holdout_sign */
/* pc-test-cases-frm: read_runner_store */
/* (its stored configs are breakable: they resolve as dem scenes only with the FRM module) */

static const double hold_d[] = {0.5e-3}, hold_s[] = {75e6};

/* the brief's grid plus one held-out point (3 seeds) */
static sur_dataset *make_data(pc_ctx *ctx)
{
  sur_dataset *ds = NULL;
  if (sur_dataset_create(ctx, &ds) != PC_OK) return NULL;
  sur_synth_params p;
  sur_synth_defaults(&p);
  if (sur_synth_grid(ctx, ds, &p) != PC_OK) goto fail;
  p.nd = 1;
  p.ns = 1;
  p.diameters = hold_d;
  p.sigma0s = hold_s;
  p.holdout = 1;
  p.seed = 4242;
  if (sur_synth_grid(ctx, ds, &p) != PC_OK) goto fail;
  return ds;
fail:
  sur_dataset_destroy(&ds);
  return NULL;
}

static sur_model *make_model(pc_ctx *ctx, const char *form, const char *interp)
{
  sur_dataset *ds = make_data(ctx);
  if (!ds) return NULL;
  sur_fit_params fp;
  sur_fit_defaults(&fp);
  fp.form = form;
  fp.interp = interp;
  sur_model *m = NULL;
  if (sur_fit(ctx, ds, &fp, &m) != PC_OK) fprintf(stderr, "  fit: %s\n", ctx->msg);
  sur_dataset_destroy(&ds);
  return m;
}

static int out_of_domain(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "loglin");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  double lo[3], hi[3], smax;
  sur_model_domain(m, lo, hi, &smax);
  CHECK(lo[0] < 0.3e-3 && hi[0] > 0.73e-3 && lo[0] > 0.29e-3 && hi[0] < 0.75e-3, "d box [%g, %g]", lo[0],
        hi[0]);
  CHECK_ABS(smax, 70e6, 1e-6);
  const sur_point in = {0.5e-3, 75e6, 3};
  sur_answer a;
  CHECK(sur_query(m, &in, 20e6, &a) == PC_OK, "inside");
  const struct {
    sur_point p;
    double s;
    const char *what;
  } out[] = {
      {{0.2e-3, 75e6, 3}, 20e6, "small grains"},
      {{1.0e-3, 75e6, 3}, 20e6, "large grains"},
      {{0.5e-3, 20e6, 3}, 20e6, "weak grains"},
      {{0.5e-3, 300e6, 3}, 20e6, "strong grains"},
      {{0.5e-3, 75e6, 4.2}, 20e6, "another m"},
      {{0.5e-3, 75e6, 2.5}, 20e6, "lower m"},
      {{0.5e-3, 75e6, 3}, 71e6, "stress beyond"},
      {{0.5e-3, 75e6, 3}, -1.0, "negative stress"},
      {{0.5e-3, 75e6, 3}, NAN, "NaN stress"},
      {{NAN, 75e6, 3}, 20e6, "NaN size"},
      {{0.5e-3, 75e6, NAN}, 20e6, "NaN m"},
      {{0, 75e6, 3}, 20e6, "zero size"},
      {{hi[0] * 1.001, 75e6, 3}, 20e6, "just beyond the tolerance"},
  };
  for (size_t i = 0; i < sizeof out / sizeof out[0]; i++) {
    sur_answer b;
    memset(&b, 0x5a, sizeof b);
    sur_answer sentinel = b;
    CHECK(sur_query(m, &out[i].p, out[i].s, &b) == PC_ERR_OUT_OF_DOMAIN, "%s", out[i].what);
    CHECK(memcmp(&b, &sentinel, sizeof b) == 0, "%s: no number written", out[i].what);
  }
  /* within the documented tolerance: still answered */
  const sur_point edge = {hi[0] * 0.999, lo[1] * 1.001, 3};
  CHECK(sur_query(m, &edge, smax, &a) == PC_OK, "inside the tolerance band");
  CHECK(sur_query(NULL, &in, 1e6, &a) == PC_ERR_INVALID, "NULL model");
  sur_model_destroy(&m);
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

static int consistency(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell_elastic", "gp");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  const sur_point p = {0.47e-3, 110e6, 3};
  sur_answer a0, a;
  CHECK(sur_query(m, &p, 0.0, &a0) == PC_OK, "zero stress");
  CHECK_ABS(a0.k_ratio, 1.0, 1e-14);
  CHECK_ABS(a0.strain, 0.0, 1e-15);
  double e0 = a0.void_ratio, prev_e = e0;
  double k0 = e0 * e0 * e0 / ((1 + e0) * 5 * (6 / p.diameter) * (6 / p.diameter));
  CHECK_REL(a0.permeability, k0, 1e-12);
  for (double s = 2.385e6; s <= 70e6; s += 4.1e6) {
    CHECK(sur_query(m, &p, s, &a) == PC_OK, "query at %g", s);
    CHECK_REL(a.strain, (e0 - a.void_ratio) / (1 + e0), 1e-12); /* oedometer: eps = (e0-e)/(1+e0) */
    CHECK_REL(a.permeability, a.k_ratio * k0, 1e-12);
    CHECK(a.void_ratio < prev_e, "e falls with stress");
    CHECK(a.k_ratio_err > 0 && a.strain_err > 0 && a.void_ratio_err > 0, "errors positive");
    prev_e = a.void_ratio;
  }
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

static int recovers_truth(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "gp");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  const sur_form *f = sur_form_find("mcdowell");
  int nbad = 0, ntot = 0;
  const double pts[][2] = {{0.5e-3, 75e6}, {0.35e-3, 120e6}, {0.66e-3, 40e6}};
  for (int ip = 0; ip < 3; ip++) {
    double e0, th[SUR_MAX_PARAM + 1];
    int np;
    sur_synth_truth("mcdowell", pts[ip][0], pts[ip][1], 3, &e0, th, &np);
    const sur_point p = {pts[ip][0], pts[ip][1], 3};
    for (double s = 5e6; s <= 70e6; s += 5e6) {
      sur_answer a;
      CHECK(sur_query(m, &p, s, &a) == PC_OK, "query");
      double lr = f->ln_ratio(th, s / p.sigma0), e = e0 * exp(lr);
      double k = exp((3 + 2 * th[f->np]) * lr + log((1 + e0) / (1 + e)));
      ntot++;
      if (fabs(a.k_ratio - k) > 2 * a.k_ratio_err || fabs(a.void_ratio - e) > 2 * a.void_ratio_err) nbad++;
      /* the stated error is meant as a 1-sigma scale: 3 sigma is a hard bound */
      CHECK(fabs(a.k_ratio - k) <= 3 * a.k_ratio_err, "K/K0 %g vs truth %g (err %g)", a.k_ratio, k,
            a.k_ratio_err);
      CHECK(fabs(a.strain - (e0 - e) / (1 + e0)) <= 3 * a.strain_err, "strain");
    }
  }
  CHECK(nbad <= ntot / 10, "%d of %d beyond 2 sigma", nbad, ntot);
  /* the held-out curves were measured */
  const sur_err_row *row = sur_model_row(m, sur_model_chosen(m));
  long nh = 0;
  for (int b = 0; b < SUR_NBANDS; b++)
    nh += row->hold[b].n;
  CHECK(nh == 3 * 60, "held-out residuals %ld (3 curves x 60 records)", nh);
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

static int auto_choice(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, NULL, NULL);
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  int n = sur_model_nrows(m), c = sur_model_chosen(m);
  CHECK(n == sur_form_count() * sur_interp_count(), "%d candidates", n);
  for (int i = 0; i < n; i++) {
    const sur_err_row *r = sur_model_row(m, i);
    CHECK(r->ok, "%s/%s fitted", r->form, r->interp);
    CHECK(r->score >= sur_model_row(m, c)->score, "chosen has the smallest LOO score");
    /* score is the RMSE of K/K0 over all bands: recompute from the bands */
    double ss = 0;
    long nn = 0;
    for (int b = 0; b < SUR_NBANDS; b++) {
      ss += r->loo[b].rmse[SUR_Q_K] * r->loo[b].rmse[SUR_Q_K] * (double)r->loo[b].n;
      nn += r->loo[b].n;
    }
    CHECK_REL(r->score, sqrt(ss / (double)nn), 1e-9);
    CHECK(nn == 16 * 3 * 60, "LOO residuals %ld", nn);
  }
  /* seed scatter: 16 points, 60 nodes each */
  const sur_err_cell *sc = sur_model_seed_scatter(m);
  long ns = 0;
  for (int b = 0; b < SUR_NBANDS; b++)
    ns += sc[b].n;
  CHECK(ns == 16 * 60, "seed-scatter nodes %ld", ns);
  CHECK(sur_model_tensor_error(m) < 1e-3, "tensor-grid error %g", sur_model_tensor_error(m));
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

typedef struct {
  const sur_model *m;
  int n;
  sur_answer *out;
  pc_status *st;
} qjob;

static void point_of(int i, sur_point *p, double *s)
{
  p->diameter = 0.3e-3 + 0.43e-3 * ((i * 37) % 101) / 100.0;
  p->sigma0 = 30e6 + 120e6 * ((i * 53) % 97) / 96.0;
  p->weibull_m = 3;
  *s = 70e6 * ((i * 29) % 89) / 88.0;
}

static void *qrun(void *arg)
{
  qjob *j = arg;
  for (int i = 0; i < j->n; i++) {
    sur_point p;
    double s;
    point_of(i, &p, &s);
    j->st[i] = sur_query(j->m, &p, s, &j->out[i]);
  }
  return NULL;
}

static int two_threads(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "loglin");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  enum { N = 20000 };
  sur_answer *a = calloc(3 * N, sizeof *a);
  pc_status *s = calloc(3 * N, sizeof *s);
  qjob one = {m, N, a, s}, t1 = {m, N, a + N, s + N}, t2 = {m, N, a + 2 * N, s + 2 * N};
  qrun(&one);
  pthread_t h1, h2;
  CHECK(pthread_create(&h1, NULL, qrun, &t1) == 0, "thread 1");
  CHECK(pthread_create(&h2, NULL, qrun, &t2) == 0, "thread 2");
  pthread_join(h1, NULL);
  pthread_join(h2, NULL);
  int diff = 0, ok = 0;
  for (int i = 0; i < N; i++) {
    if (s[i] == PC_OK) ok++;
    if (s[i] != s[N + i] || s[i] != s[2 * N + i] || memcmp(&a[i], &a[N + i], sizeof a[i]) ||
        memcmp(&a[i], &a[2 * N + i], sizeof a[i]))
      diff++;
  }
  CHECK(diff == 0, "%d answers differ between threads", diff);
  CHECK(ok == N, "%d of %d inside", ok, N);
  free(a);
  free(s);
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

static int same_answers(const sur_model *a, const sur_model *b)
{
  int diff = 0;
  for (int i = 0; i < 5000; i++) {
    sur_point p;
    double s;
    point_of(i, &p, &s);
    if (i % 7 == 0) p.diameter *= 1.5; /* some out of domain */
    sur_answer x, y;
    memset(&x, 0, sizeof x);
    memset(&y, 0, sizeof y);
    pc_status sx = sur_query(a, &p, s, &x), sy = sur_query(b, &p, s, &y);
    if (sx != sy || memcmp(&x, &y, sizeof x)) diff++;
  }
  return diff;
}

static int pack_roundtrip(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "gp"), *m2 = NULL;
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  sur_pack pk;
  CHECK(sur_model_pack(&ctx, m, &pk) == PC_OK, "pack");
  CHECK(sur_model_unpack(&ctx, &pk, &m2) == PC_OK, "unpack: %s", ctx.msg);
  CHECK(m2 && same_answers(m, m2) == 0, "identical answers");
  CHECK(m2 && sur_model_inputs_hash(m2) == sur_model_inputs_hash(m), "hash kept");
  CHECK(m2 && sur_model_chosen(m2) == sur_model_chosen(m), "chosen kept");
  CHECK(m2 && memcmp(sur_model_row(m2, 0), sur_model_row(m, 0), sizeof(sur_err_row)) == 0,
        "error table kept");
  sur_model_destroy(&m2);
  /* a corrupt meta table is refused */
  pk.t[0].data[0] = 99;
  CHECK(sur_model_unpack(&ctx, &pk, &m2) == PC_ERR_FORMAT && m2 == NULL, "version check");
  sur_pack_free(&ctx, &pk);
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

static int store_roundtrip(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell_elastic", "gp"), *m2 = NULL;
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  char path[128];
  snprintf(path, sizeof path, "sur_roundtrip_%ld.h5", (long)getpid());
  pc_store *st = NULL;
  CHECK(pc_store_create(&ctx, path, &st) == PC_OK, "create: %s", ctx.msg);
  CHECK(sur_save(m, st, "/surrogate") == PC_OK, "save: %s", ctx.msg);
  CHECK(pc_store_commit(&st) == PC_OK, "commit: %s", ctx.msg);
  CHECK(pc_store_open(&ctx, path, PC_STORE_READ, &st) == PC_OK, "open: %s", ctx.msg);
  CHECK(sur_load(&ctx, st, "/surrogate", &m2) == PC_OK, "load: %s", ctx.msg);
  CHECK(m2 && same_answers(m, m2) == 0, "identical answers after the store");
  CHECK(m2 && sur_model_inputs_hash(m2) == sur_model_inputs_hash(m), "hash kept");
  sur_model_destroy(&m2);
  CHECK(sur_load(&ctx, st, "/", &m2) != PC_OK && m2 == NULL, "a group that is not a surrogate is refused");
  pc_store_close(&st);
  remove(path);
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

/* A grid store as assumed in docs/surrogate.md, read back into a dataset. */
static int read_grid_store(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_dataset *src = make_data(&ctx), *back = NULL;
  CHECK(src != NULL, "data");
  if (!src) return PC_TEST_RESULT;
  char path[128];
  snprintf(path, sizeof path, "sur_grid_%ld.h5", (long)getpid());
  pc_store *st = NULL;
  CHECK(pc_store_create(&ctx, path, &st) == PC_OK, "create: %s", ctx.msg);
  /* a hand-made store in MPa: the reader converts by the column's unit */
  static const char *const cols[] = {"strain", "stress_platen", "void_ratio", "k_over_k0"};
  static const char *const mpa[] = {"", "MPa", "", ""};
  for (size_t c = 0; c < sur_dataset_ncurves(src); c++) {
    sur_curve_info in;
    size_t n;
    const double *s, *e, *eps, *k;
    sur_dataset_curve(src, c, &in, &n, &s, &e, &eps, &k);
    char g[64], t[80];
    snprintf(g, sizeof g, "/points/p%04zu", c);
    snprintf(t, sizeof t, "%s/records", g);
    double *tab = malloc(4 * n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
      tab[4 * i] = eps[i];
      tab[4 * i + 1] = s[i] / 1e6;
      tab[4 * i + 2] = e[i];
      tab[4 * i + 3] = k[i];
    }
    CHECK(pc_store_group(st, g) == PC_OK, "group");
    pc_store_attr_double(st, g, "diameter", in.diameter);
    pc_store_attr_double(st, g, "sigma0", in.sigma0);
    pc_store_attr_double(st, g, "weibull_m", in.weibull_m);
    pc_store_attr_double(st, g, "e0", in.e0);
    pc_store_attr_long(st, g, "seed", in.seed);
    if (in.holdout) pc_store_attr_long(st, g, "holdout", 1);
    CHECK(pc_store_write_table(st, t, 4, cols, mpa, n, tab) == PC_OK, "table: %s", ctx.msg);
    free(tab);
  }
  /* an unfinished point is skipped */
  pc_store_group(st, "/points/zz_unfinished");
  pc_store_attr_long(st, "/points/zz_unfinished", "complete", 0);
  CHECK(pc_store_commit(&st) == PC_OK, "commit");
  CHECK(pc_store_open(&ctx, path, PC_STORE_READ, &st) == PC_OK, "open");
  CHECK(sur_dataset_create(&ctx, &back) == PC_OK, "dataset");
  CHECK(sur_dataset_read_store(back, st, "/points") == PC_OK, "read: %s", ctx.msg);
  CHECK(sur_dataset_ncurves(back) == sur_dataset_ncurves(src), "%zu curves", sur_dataset_ncurves(back));
  /* stress went through MPa: compare values, not bits */
  double worst = 0;
  for (size_t c = 0; c < sur_dataset_ncurves(back) && c < sur_dataset_ncurves(src); c++) {
    sur_curve_info a, b;
    size_t na, nb;
    const double *sa, *sb, *ea, *eb;
    sur_dataset_curve(src, c, &a, &na, &sa, &ea, NULL, NULL);
    sur_dataset_curve(back, c, &b, &nb, &sb, &eb, NULL, NULL);
    CHECK(na == nb && a.diameter == b.diameter && a.seed == b.seed && a.holdout == b.holdout,
          "curve %zu inputs", c);
    for (size_t i = 0; i < na && i < nb; i++) {
      if (fabs(sa[i] - sb[i]) > worst) worst = fabs(sa[i] - sb[i]);
      CHECK(ea[i] == eb[i], "e bit-identical");
    }
  }
  CHECK(worst <= 70e6 * 1e-15, "stress round trip %g Pa", worst);
  pc_store_close(&st);
  remove(path);
  sur_dataset_destroy(&back);
  sur_dataset_destroy(&src);
  return PC_TEST_RESULT;
}

/* A grid store read takes only the points its /index_points lists (the
 * current grid): the others are stale cached points of an earlier grid and
 * are counted, as are failed and unresolved ones. */
static int read_current_grid(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_dataset *src = make_data(&ctx), *back = NULL;
  CHECK(src != NULL, "data");
  if (!src) return PC_TEST_RESULT;
  char path[128];
  snprintf(path, sizeof path, "sur_cur_%ld.h5", (long)getpid());
  pc_store *st = NULL;
  CHECK(pc_store_create(&ctx, path, &st) == PC_OK, "create: %s", ctx.msg);
  /* a hand-made store in MPa: the reader converts by the column's unit */
  static const char *const cols[] = {"strain", "stress_platen", "void_ratio", "k_over_k0"};
  static const char *const mpa[] = {"", "MPa", "", ""};
  size_t nc = sur_dataset_ncurves(src), half = nc / 2;
  char *index = calloc(nc + 3, 32);
  size_t il = 0;
  for (size_t c = 0; c < nc; c++) {
    sur_curve_info in;
    size_t n;
    const double *sg, *e, *eps, *k;
    sur_dataset_curve(src, c, &in, &n, &sg, &e, &eps, &k);
    char g[64], t[80];
    snprintf(g, sizeof g, "/points/p%04zu", c);
    snprintf(t, sizeof t, "%s/records", g);
    double *tab = malloc(4 * n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
      tab[4 * i] = eps[i], tab[4 * i + 1] = sg[i] / 1e6, tab[4 * i + 2] = e[i], tab[4 * i + 3] = k[i];
    }
    pc_store_group(st, g);
    pc_store_attr_double(st, g, "diameter", in.diameter);
    pc_store_attr_double(st, g, "sigma0", in.sigma0);
    pc_store_attr_double(st, g, "weibull_m", in.weibull_m);
    pc_store_attr_double(st, g, "e0", in.e0);
    pc_store_attr_long(st, g, "seed", in.seed);
    CHECK(pc_store_write_table(st, t, 4, cols, mpa, n, tab) == PC_OK, "table: %s", ctx.msg);
    free(tab);
    if (c < half && index) il += (size_t)sprintf(index + il, "p%04zu\n", c); /* the rest: an earlier grid's */
  }
  /* points of the current grid that did not give a curve */
  static const char *const bad[][2] = {{"/points/unres", "unresolved"}, {"/points/failed", "failed"}};
  for (int b = 0; b < 2; b++) {
    pc_store_group(st, bad[b][0]);
    pc_store_attr_long(st, bad[b][0], "complete", 1);
    pc_store_attr_str(st, bad[b][0], "status", bad[b][1]);
    if (index) il += (size_t)sprintf(index + il, "%s\n", bad[b][0] + 8);
  }
  CHECK(index && pc_store_write_text(st, "/index_points", index) == PC_OK, "index: %s", ctx.msg);
  free(index);
  CHECK(pc_store_commit(&st) == PC_OK, "commit");
  CHECK(pc_store_open(&ctx, path, PC_STORE_READ, &st) == PC_OK, "open");
  CHECK(sur_dataset_create(&ctx, &back) == PC_OK, "dataset");
  sur_read_stats rs;
  CHECK(sur_dataset_read_store_stats(back, st, "/points", &rs) == PC_OK, "read: %s", ctx.msg);
  CHECK(sur_dataset_ncurves(back) == half && rs.used == (int)half, "%zu curves, %d used of %zu",
        sur_dataset_ncurves(back), rs.used, half);
  CHECK(rs.stale == (int)(nc - half), "%d stale, expected %zu", rs.stale, nc - half);
  CHECK(rs.unresolved == 1 && rs.failed == 1 && rs.incomplete == 0, "%d unresolved, %d failed, %d incomplete",
        rs.unresolved, rs.failed, rs.incomplete);
  CHECK(rs.points == (int)nc + 2 && rs.current == (int)half + 2, "%d points, %d current", rs.points,
        rs.current);
  pc_store_close(&st);
  remove(path);
  sur_dataset_destroy(&back);
  sur_dataset_destroy(&src);
  return PC_TEST_RESULT;
}

/* The grid runner's layout: inputs only in the point's config text, stress in
 * Pa, permeability instead of K/K0, e0 from the first record, failed and
 * half-written points skipped. */
static int read_runner_store(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  char path[128];
  snprintf(path, sizeof path, "sur_runner_%ld.h5", (long)getpid());
  pc_store *st = NULL;
  CHECK(pc_store_create(&ctx, path, &st) == PC_OK, "create: %s", ctx.msg);
  static const char *const cols[] = {"strain", "stress_platen", "void_ratio", "permeability"};
  static const char *const units[] = {"", "Pa", "", "m^2"};
  const double dia[2] = {0.42, 0.59}, sig[2] = {60, 150};
  for (int p = 0; p < 2; p++) {
    char g[64], t[80], c[80], yaml[1024];
    snprintf(g, sizeof g, "/points/%016x", 0xabc0 + p);
    snprintf(t, sizeof t, "%s/records", g);
    snprintf(c, sizeof c, "%s/config", g);
    snprintf(yaml, sizeof yaml,
             "kind: dem\nseed: %d\ncell:\n  diameter: 3 mm\n  height: 1.5 mm\nparticles:\n  diameter: %g mm\n"
             "  void_ratio: 0.9\nloading:\n  target_stress: 20 MPa\nbreakage:\n  enabled: true\n"
             "  sigma0: %g MPa\n  d_ref: 0.5 mm\n  weibull_m: 3.5\n  min_diameter: 0.2 mm\n",
             p + 2, dia[p], sig[p]);
    double tab[4 * 5];
    for (int i = 0; i < 5; i++) {
      double e = 0.913 - 0.02 * i;
      tab[4 * i] = (0.913 - e) / 1.913;
      tab[4 * i + 1] = 4.1e6 * i;
      tab[4 * i + 2] = e;
      tab[4 * i + 3] = 2.0e-10 * (1 - 0.1 * i);
    }
    CHECK(pc_store_group(st, g) == PC_OK, "group");
    CHECK(pc_store_write_text(st, c, yaml) == PC_OK, "config: %s", ctx.msg);
    CHECK(pc_store_write_table(st, t, 4, cols, units, 5, tab) == PC_OK, "table");
    pc_store_attr_long(st, g, "seed", p + 2);
    pc_store_attr_str(st, g, "status", "complete");
    pc_store_attr_long(st, g, "complete", 1);
  }
  pc_store_group(st, "/points/failed_one");
  pc_store_attr_str(st, "/points/failed_one", "status", "failed");
  pc_store_attr_long(st, "/points/failed_one", "complete", 1);
  CHECK(pc_store_commit(&st) == PC_OK, "commit");
  CHECK(pc_store_open(&ctx, path, PC_STORE_READ, &st) == PC_OK, "open");
  sur_dataset *ds = NULL;
  CHECK(sur_dataset_create(&ctx, &ds) == PC_OK, "dataset");
  CHECK(sur_dataset_read_store(ds, st, "/points") == PC_OK, "read: %s", ctx.msg);
  CHECK(sur_dataset_ncurves(ds) == 2, "%zu curves", sur_dataset_ncurves(ds));
  for (size_t p = 0; p < sur_dataset_ncurves(ds) && p < 2; p++) {
    sur_curve_info in;
    size_t n;
    const double *s, *e, *k;
    sur_dataset_curve(ds, p, &in, &n, &s, &e, NULL, &k);
    CHECK_REL(in.diameter, dia[p] * 1e-3, 1e-12);
    CHECK_REL(in.sigma0, sig[p] * 1e6, 1e-12);
    CHECK_REL(in.weibull_m, 3.5, 1e-15);
    CHECK(in.seed == (long)p + 2, "seed %ld", in.seed);
    CHECK_REL(in.e0, 0.913, 1e-15);
    CHECK(n == 5 && s[4] == 4 * 4.1e6, "stress in Pa");
    CHECK_REL(k[3], 0.7, 1e-12);
  }
  pc_store_close(&st);
  remove(path);
  sur_dataset_destroy(&ds);
  return PC_TEST_RESULT;
}

static int refine_spread(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "gp");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  sur_point pts[5];
  double err[5];
  int n = 0;
  CHECK(sur_model_refine(&ctx, m, 30e6, 5, pts, err, &n) == PC_OK, "refine: %s", ctx.msg);
  CHECK(n == 5, "%d proposals", n);
  for (int i = 0; i < n; i++) {
    CHECK(pts[i].diameter >= 0.3e-3 * (1 - 1e-12) && pts[i].diameter <= 0.73e-3 * (1 + 1e-12),
          "inside the grid (d)");
    CHECK(pts[i].sigma0 >= 30e6 * (1 - 1e-12) && pts[i].sigma0 <= 150e6 * (1 + 1e-12),
          "inside the grid (sigma0)");
    if (i) CHECK(err[i] <= err[i - 1], "largest first");
    sur_answer a;
    CHECK(sur_query(m, &pts[i], 30e6, &a) == PC_OK && a.k_ratio_err == err[i], "err is the query's 1-sigma");
    for (int j = 0; j < i; j++) {
      double dd = log(pts[i].diameter / pts[j].diameter) / log(0.73 / 0.3);
      double ds = log(pts[i].sigma0 / pts[j].sigma0) / log(150.0 / 30.0);
      CHECK(dd * dd + ds * ds >= 0.2 * 0.2 * 0.999, "picks %d and %d apart", i, j);
    }
  }
  CHECK(sur_model_refine(&ctx, m, 80e6, 5, pts, err, &n) == PC_ERR_OUT_OF_DOMAIN, "stress beyond the data");
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

/* The n-th allocation fails, for every n the fit makes: a clean error (or
 * success) every time, nothing leaked (the sanitizer build checks leaks). */
static int alloc_failures(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_dataset *ds = NULL;
  CHECK(sur_dataset_create(&ctx, &ds) == PC_OK, "dataset");
  sur_synth_params p;
  sur_synth_defaults(&p);
  p.nd = 3;
  p.ns = 2;
  p.nseeds = 2;
  p.nrec = 12;
  CHECK(sur_synth_grid(&ctx, ds, &p) == PC_OK, "synth");
  sur_fit_params fp;
  sur_fit_defaults(&fp);
  fp.form = "mcdowell";
  fp.interp = "loglin";
  fp.fine_n = 5;
  sur_model *m = NULL;
  long before = ctx.alloc_count;
  CHECK(sur_fit(&ctx, ds, &fp, &m) == PC_OK, "fit: %s", ctx.msg);
  long total = ctx.alloc_count - before;
  sur_model_destroy(&m);
  int nomem = 0;
  for (long k = 1; k <= total + 1; k++) {
    pc_ctx_clear(&ctx);
    ctx.alloc_fail_at = k;
    pc_status s = sur_fit(&ctx, ds, &fp, &m);
    ctx.alloc_fail_at = 0;
    CHECK(s == PC_OK || s == PC_ERR_NOMEM, "allocation %ld: %s", k, pc_status_name(s));
    CHECK((s == PC_OK) == (m != NULL), "model only on success");
    if (s == PC_ERR_NOMEM) nomem++;
    sur_model_destroy(&m);
  }
  CHECK(nomem >= 1, "some failures seen (%d of %ld)", nomem, total);
  sur_dataset_destroy(&ds);
  return PC_TEST_RESULT;
}

/* sur_model_check_holdout on held-out curves built from the model's own
 * answers: exact ones (bias and RMSE 0, both coverages 1), ones 1.5 stated
 * sigma above the answer in every quantity (bias -1.5 sigma, RMSE 1.5 sigma,
 * +-1 sigma covers none, +-2 sigma all), a held-out point outside the domain
 * (counted apart), a fitted curve (ignored). */
static int holdout_check(void)
{
  PC_TEST_BEGIN();
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "loglin");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  enum { NR = 69 };
  const sur_point p = {0.5e-3, 75e6, 3};
  double s[NR], e[2][NR], k[2][NR], eps[2][NR], sig[SUR_NQ][NR];
  for (int i = 0; i < NR; i++) {
    s[i] = (i + 1) * 1e6;
    sur_answer a;
    CHECK(sur_query(m, &p, s[i], &a) == PC_OK, "query at %g", s[i]);
    k[0][i] = a.k_ratio, eps[0][i] = a.strain, e[0][i] = a.void_ratio;
    k[1][i] = a.k_ratio + 1.5 * a.k_ratio_err, eps[1][i] = a.strain + 1.5 * a.strain_err;
    e[1][i] = a.void_ratio + 1.5 * a.void_ratio_err;
    sig[SUR_Q_K][i] = a.k_ratio_err, sig[SUR_Q_STRAIN][i] = a.strain_err, sig[SUR_Q_E][i] = a.void_ratio_err;
  }
  const long want_n[SUR_NBANDS] = {9, 10, 15, 35};
  for (int off = 0; off < 2; off++) {
    sur_dataset *ds = NULL;
    CHECK(sur_dataset_create(&ctx, &ds) == PC_OK, "dataset");
    sur_curve_info in = {p.diameter, p.sigma0, p.weibull_m, 1, 0.9, 1};
    CHECK(sur_dataset_add(ds, &in, NR, s, e[off], eps[off], k[off]) == PC_OK, "add: %s", ctx.msg);
    sur_curve_info far = {1.0e-3, 75e6, 3, 1, 0.9, 1}; /* held out, outside the box */
    CHECK(sur_dataset_add(ds, &far, NR, s, e[1], eps[1], k[1]) == PC_OK, "add: %s", ctx.msg);
    sur_curve_info fitted = {p.diameter, p.sigma0, p.weibull_m, 2, 0.9, 0}; /* not held out */
    CHECK(sur_dataset_add(ds, &fitted, NR, s, e[1 - off], eps[1 - off], k[1 - off]) == PC_OK, "add");
    sur_check_cell c[SUR_NBANDS];
    CHECK(sur_model_check_holdout(m, ds, c) == PC_OK, "check");
    for (int b = 0; b < SUR_NBANDS; b++) {
      CHECK(c[b].n == want_n[b] && c[b].outside == want_n[b], "band %d: n %ld, outside %ld", b, c[b].n,
            c[b].outside);
      int i0 = b == 0 ? 0 : b == 1 ? 9 : b == 2 ? 19 : 34;
      for (int q = 0; q < SUR_NQ; q++) {
        double mb = 0, ms = 0;
        for (int i = i0; i < i0 + want_n[b]; i++) {
          mb += -1.5 * sig[q][i];
          ms += 2.25 * sig[q][i] * sig[q][i];
        }
        mb /= (double)want_n[b];
        ms = sqrt(ms / (double)want_n[b]);
        if (off == 0) {
          CHECK(fabs(c[b].bias[q]) < 1e-12 && c[b].rmse[q] < 1e-12, "exact: band %d q %d bias %g rmse %g", b,
                q, c[b].bias[q], c[b].rmse[q]);
          CHECK(c[b].cover1[q] == 1 && c[b].cover2[q] == 1, "exact: coverage %g %g", c[b].cover1[q],
                c[b].cover2[q]);
        } else {
          CHECK_REL(c[b].bias[q], mb, 1e-9);
          CHECK_REL(c[b].rmse[q], ms, 1e-9);
          CHECK(c[b].cover1[q] == 0 && c[b].cover2[q] == 1, "1.5 sigma off: band %d q %d coverage %g %g", b,
                q, c[b].cover1[q], c[b].cover2[q]);
        }
      }
    }
    sur_dataset_destroy(&ds);
  }
  /* no held-out curve: n 0 and NAN */
  sur_dataset *ds = NULL;
  sur_dataset_create(&ctx, &ds);
  sur_check_cell c[SUR_NBANDS];
  CHECK(sur_model_check_holdout(m, ds, c) == PC_OK && c[0].n == 0 && isnan(c[0].bias[0]), "empty");
  CHECK(sur_model_check_holdout(NULL, ds, c) == PC_ERR_INVALID, "NULL model");
  sur_dataset_destroy(&ds);
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

/* The sign test of the held-out check is per curve: six held-out curves
 * inside the box, each 1.5 stated sigma above the model's answer at every
 * record (the DEM above the surrogate: every error negative), give 0 above,
 * 6 below and the exact two-sided p = 2 (1/2)^6 = 0.03125 in every band;
 * alternating +-1.5 sigma gives 3 / 3 and p = 1. */
static int holdout_sign(void)
{
  PC_TEST_BEGIN();
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  sur_model *m = make_model(&ctx, "mcdowell", "loglin");
  CHECK(m != NULL, "model");
  if (!m) return PC_TEST_RESULT;
  enum { NR = 69, NCURVE = 6 };
  for (int alt = 0; alt < 2; alt++) {
    sur_dataset *ds = NULL;
    CHECK(sur_dataset_create(&ctx, &ds) == PC_OK, "dataset");
    for (int c = 0; c < NCURVE; c++) {
      const sur_point p = {(0.35 + 0.05 * c) * 1e-3, 75e6, 3};
      double s[NR], e[NR], k[NR], eps[NR];
      double z = alt && c % 2 ? -1.5 : 1.5;
      for (int i = 0; i < NR; i++) {
        s[i] = (i + 1) * 1e6;
        sur_answer a;
        CHECK(sur_query(m, &p, s[i], &a) == PC_OK, "query at d %g, %g", p.diameter, s[i]);
        k[i] = a.k_ratio + z * a.k_ratio_err, eps[i] = a.strain + z * a.strain_err;
        e[i] = a.void_ratio + z * a.void_ratio_err;
      }
      sur_curve_info in = {p.diameter, p.sigma0, p.weibull_m, c + 1, 0.9, 1};
      CHECK(sur_dataset_add(ds, &in, NR, s, e, eps, k) == PC_OK, "add: %s", ctx.msg);
    }
    sur_check_cell cc[SUR_NBANDS];
    CHECK(sur_model_check_holdout(m, ds, cc) == PC_OK, "check");
    for (int b = 0; b < SUR_NBANDS; b++)
      for (int q = 0; q < SUR_NQ; q++) {
        if (!alt) {
          CHECK(cc[b].above[q] == 0 && cc[b].below[q] == NCURVE, "band %d q %d: %ld above, %ld below", b, q,
                cc[b].above[q], cc[b].below[q]);
          CHECK_REL(cc[b].sign_p[q], 0.03125, 1e-12);
        } else {
          CHECK(cc[b].above[q] == 3 && cc[b].below[q] == 3, "alternating: %ld / %ld", cc[b].above[q],
                cc[b].below[q]);
          CHECK_REL(cc[b].sign_p[q], 1.0, 1e-12);
        }
      }
    sur_dataset_destroy(&ds);
  }
  sur_model_destroy(&m);
  return PC_TEST_RESULT;
}

int main(int argc, char **argv)
{
  static const pc_test_case cases[] = {{"out_of_domain", out_of_domain},
                                       {"consistency", consistency},
                                       {"recovers_truth", recovers_truth},
                                       {"auto_choice", auto_choice},
                                       {"two_threads", two_threads},
                                       {"pack_roundtrip", pack_roundtrip},
                                       {"store_roundtrip", store_roundtrip},
                                       {"read_grid_store", read_grid_store},
                                       {"read_runner_store", read_runner_store},
                                       {"refine_spread", refine_spread},
                                       {"alloc_failures", alloc_failures},
                                       {"read_current_grid", read_current_grid},
                                       {"holdout_check", holdout_check},
                                       {"holdout_sign", holdout_sign}};
  return pc_test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
