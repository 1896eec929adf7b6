/* strength_readings.c - the reference breakable scene's figures at given
 * stresses over several DEM runs (docs/breakage.md, "The two strength
 * readings"; bench/strength_readings.sh runs the scenes). For each store
 * RUN.h5 (kind dem): K/K0, particles and broken at each stress, read by
 * pc_curve_at from /run/records (the equilibrated value, the one
 * definition the grid summary, the fit and fidelity use: core/pc_curve.h),
 * and the strain and platen stress of the first break (/run/breakage's
 * attributes). Prints one row per run, then the mean and sample standard
 * deviation over the runs of a label (runs are grouped by the LABEL= prefix
 * of their argument). "broken" is the records' count of replaced particles
 * (every event, children included); "broken / grains" divides it by the
 * particles at the start of loading; "grains broken" is the share of those
 * grains broken at least once (generation-0 events up to the strain of the
 * stress's record position).
 * Usage: strength_readings "STRESS_MPA[,...]" LABEL=RUN.h5 [LABEL=RUN.h5 ...] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pc_core.h"
#include "pc_curve.h"
#include "pc_store.h"

#define MAXS 16
#define MAXR 64
#define NQ   5 /* K/K0, particles, broken, broken / grains, grains broken / grains */

typedef struct {
  char label[64];
  double q[MAXS][NQ]; /* NAN: not reached */
  double first_strain, first_stress;
} run;

static int col_of(char **cols, int nc, const char *name)
{
  for (int c = 0; c < nc; c++)
    if (strcmp(cols[c], name) == 0) return c;
  return -1;
}

static int read_run(const char *path, int ns, const double *stress, run *r)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  pc_store *st = NULL;
  if (pc_store_open(&ctx, path, PC_STORE_READ, &st) != PC_OK) {
    fprintf(stderr, "strength_readings: %s: %s\n", path, ctx.msg);
    return -1;
  }
  size_t nr = 0;
  int nc = 0;
  double *d = NULL;
  char **cols = NULL, **units = NULL;
  if (pc_store_read_table(st, "/run/records", &nr, &nc, &d, &cols, &units) != PC_OK || nr == 0) {
    fprintf(stderr, "strength_readings: %s: no /run/records: %s\n", path, ctx.msg);
    pc_store_close(&st);
    return -1;
  }
  int cs = col_of(cols, nc, "stress_platen"), ck = col_of(cols, nc, "k_over_k0"),
      cp = col_of(cols, nc, "particles"), cb = col_of(cols, nc, "broken");
  int ok = cs >= 0 && ck >= 0 && cp >= 0 && cb >= 0;
  if (!ok) fprintf(stderr, "strength_readings: %s: records lack a column\n", path);
  /* the broken fraction is of the grains at the start of loading: the
   * first record's particle count */
  double n0 = ok ? d[cp] : NAN;
  for (int k = 0; ok && k < ns; k++) {
    pc_curve_value v;
    pc_curve_state s =
        pc_curve_at(nr, d + cs, (size_t)nc, d + ck, (size_t)nc, stress[k], PC_CURVE_MAX_GAP, &v);
    r->q[k][0] = s == PC_CURVE_NOT_REACHED ? NAN : v.value;
    r->q[k][1] = pc_curve_apply(&v, d + cp, (size_t)nc);
    r->q[k][2] = pc_curve_apply(&v, d + cb, (size_t)nc);
    r->q[k][3] = r->q[k][2] / n0;
  }
  /* the original grains broken at least once by then: generation-0 events
   * up to the strain of the stress's equilibrated record position (the
   * events' time counts from the start of the preparation, the records'
   * from the start of loading: strain is their common clock) */
  size_t ne = 0;
  int nce = 0;
  double *ev = NULL;
  char **ecols = NULL, **eunits = NULL;
  if (ok && pc_store_read_table(st, "/run/breakage/events", &ne, &nce, &ev, &ecols, &eunits) == PC_OK) {
    int ct = col_of(ecols, nce, "strain"), cg = col_of(ecols, nce, "generation"),
        rt = col_of(cols, nc, "strain");
    for (int k = 0; k < ns; k++) {
      pc_curve_value v;
      pc_curve_at(nr, d + cs, (size_t)nc, NULL, 1, stress[k], PC_CURVE_MAX_GAP, &v);
      double t = ct >= 0 && cg >= 0 && rt >= 0 ? pc_curve_apply(&v, d + rt, (size_t)nc) : NAN;
      long g0 = 0;
      for (size_t e = 0; e < ne && isfinite(t); e++)
        if (ev[e * (size_t)nce + (size_t)ct] <= t && ev[e * (size_t)nce + (size_t)cg] == 0) g0++;
      r->q[k][4] = isfinite(t) ? (double)g0 / n0 : NAN;
    }
    pc_free(&ctx, ev, ne * (size_t)nce * sizeof(double));
    pc_store_free_names(st, ecols, nce);
    if (eunits) pc_store_free_names(st, eunits, nce);
  } else {
    pc_ctx_clear(&ctx);
    for (int k = 0; k < ns; k++)
      r->q[k][4] = NAN;
  }
  r->first_strain = r->first_stress = NAN;
  if (pc_store_get_attr_double(st, "/run/breakage", "first_break_strain", &r->first_strain) != PC_OK ||
      pc_store_get_attr_double(st, "/run/breakage", "first_break_stress_Pa", &r->first_stress) != PC_OK)
    pc_ctx_clear(&ctx);
  pc_free(&ctx, d, nr * (size_t)nc * sizeof(double));
  pc_store_free_names(st, cols, nc);
  if (units) pc_store_free_names(st, units, nc);
  pc_store_close(&st);
  return ok ? 0 : -1;
}

static void mean_sd(const double *x, int n, double *m, double *sd)
{
  double s = 0, s2 = 0;
  int k = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(x[i])) {
      s += x[i];
      k++;
    }
  *m = k ? s / k : NAN;
  for (int i = 0; i < n; i++)
    if (isfinite(x[i])) s2 += (x[i] - *m) * (x[i] - *m);
  *sd = k > 1 ? sqrt(s2 / (k - 1)) : NAN;
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: strength_readings \"STRESS_MPA[,...]\" LABEL=RUN.h5 [LABEL=RUN.h5 ...]\n");
    return 2;
  }
  double stress[MAXS];
  int ns = 0;
  for (char *p = argv[1]; *p && ns < MAXS;) {
    char *e;
    stress[ns++] = strtod(p, &e) * 1e6;
    if (e == p) return 2;
    p = *e == ',' ? e + 1 : e;
  }
  static run runs[MAXR];
  int nrun = 0;
  for (int a = 2; a < argc && nrun < MAXR; a++) {
    const char *eq = strchr(argv[a], '=');
    if (!eq) return 2;
    run *r = &runs[nrun];
    snprintf(r->label, sizeof r->label, "%.*s", (int)(eq - argv[a]), argv[a]);
    if (read_run(eq + 1, ns, stress, r) != 0) return 1;
    printf("%s %s: first break at strain %.5f, %.3f MPa\n", r->label, eq + 1, r->first_strain,
           r->first_stress / 1e6);
    for (int k = 0; k < ns; k++)
      printf("  %5.1f MPa  K/K0 %.4f  particles %.0f  broken %.0f (%.3f)  grains broken %.3f\n",
             stress[k] / 1e6, r->q[k][0], r->q[k][1], r->q[k][2], r->q[k][3], r->q[k][4]);
    nrun++;
  }
  /* mean +- sample sd per label, a Markdown table */
  printf("\n| reading | runs | stress MPa | K/K0 | particles | broken | broken / grains | grains broken "
         "| first-break strain | first-break stress MPa |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < nrun; i++) {
    int seen = 0;
    for (int j = 0; j < i; j++)
      if (strcmp(runs[j].label, runs[i].label) == 0) seen = 1;
    if (seen) continue;
    double x[MAXR], fs[MAXR], fp[MAXR];
    int n = 0;
    for (int j = i; j < nrun; j++)
      if (strcmp(runs[j].label, runs[i].label) == 0) {
        fs[n] = runs[j].first_strain;
        fp[n++] = runs[j].first_stress / 1e6;
      }
    double fm, fsd, pm, psd;
    mean_sd(fs, n, &fm, &fsd);
    mean_sd(fp, n, &pm, &psd);
    for (int k = 0; k < ns; k++) {
      double m[NQ], sd[NQ];
      for (int q = 0; q < NQ; q++) {
        n = 0;
        for (int j = i; j < nrun; j++)
          if (strcmp(runs[j].label, runs[i].label) == 0) x[n++] = runs[j].q[k][q];
        mean_sd(x, n, &m[q], &sd[q]);
      }
      printf("| %s | %d | %g | %.3f ± %.3f | %.0f ± %.0f | %.0f ± %.0f | %.3f ± %.3f | %.3f ± %.3f | ",
             runs[i].label, n, stress[k] / 1e6, m[0], sd[0], m[1], sd[1], m[2], sd[2], m[3], sd[3], m[4],
             sd[4]);
      if (k == 0)
        printf("%.5f ± %.5f | %.2f ± %.2f |\n", fm, fsd, pm, psd);
      else
        printf(" | |\n");
    }
  }
  return 0;
}
