/* cpl_rank.c - FORGE candidate proppants, the surrogate pack response,
 * ranking with error bounds, conductivity tables, and their text / CSV /
 * Markdown / HDF5 writers (cpl_rank.h). */
#include "cpl_rank.h"
#include "cpl_mech.h"
#include "pc_schema.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "pc_units.h"

/* ---- candidate defaults ---- */

static const char *const meshes[4] = {"20/40", "30/50", "40/70", "100"};

typedef struct {
  const char *type, *label;
  double density;     /* kg/m^3 */
  double sigma0;      /* Pa at d_ref = 0.5 mm */
  double m;           /* Weibull modulus */
  double E, nu;       /* grain elasticity */
  double sc_n, sc_Ea; /* stress corrosion */
  double ps;          /* pressure-solution rate / quartz */
  double d50[4];      /* m: 20/40, 30/50, 40/70, 100 mesh */
} ptype;

/* Sources (FORGE.md unless noted):
 *  densities: apparent SG column; sigma0: sand 20-50 MPa at 0.5 mm (40 used), ceramics 2-4x
 *  sand (LWC 2x, intermediate 3x, bauxite 4x = 160 MPa ~ the reference ceramic's 170 MPa at
 *  0.6 mm); m: sand 3-4, sintered ceramics 5-10; resin-coated sand +25 % strength, m 4
 *  (assumed: the coating spreads contact load); d50: measured sand medians 0.51/0.39/0.31/0.18 mm,
 *  measured ceramic medians 0.73/0.52/0.33 mm (100-mesh ceramic: 0.15 mm mesh-bound value, no
 *  measured median); stress-corrosion n: glasses ~11 to polycrystalline ceramics > 100 (quartz
 *  30, LWC 40, intermediate 50, bauxite 60 assumed within that range), Ea tens of kJ/mol (50);
 *  grain E (assumed typical): quartz 80, resin-coated 80 (quartz core), LWC 100, intermediate 150, bauxite
 *  250 GPa; pressure solution relative to quartz: coating 0.5, ceramics 0.05 (assumed). */
static const ptype ptypes[] = {
    {"white_sand",
     "white sand",
     2650,
     40e6,
     3.5,
     80e9,
     0.2,
     30,
     50e3,
     1.0,
     {0.51e-3, 0.39e-3, 0.31e-3, 0.18e-3}},
    {"resin_coated_sand",
     "resin-coated sand",
     2550,
     50e6,
     4.0,
     80e9,
     0.2,
     30,
     50e3,
     0.5,
     {0.51e-3, 0.39e-3, 0.31e-3, 0.18e-3}},
    {"lwc", "LWC", 2710, 80e6, 5.0, 100e9, 0.2, 40, 50e3, 0.05, {0.73e-3, 0.52e-3, 0.33e-3, 0.15e-3}},
    {"intermediate_ceramic",
     "intermediate ceramic",
     3250,
     120e6,
     6.5,
     150e9,
     0.2,
     50,
     50e3,
     0.05,
     {0.73e-3, 0.52e-3, 0.33e-3, 0.15e-3}},
    {"bauxite",
     "bauxite",
     3600,
     160e6,
     8.0,
     250e9,
     0.2,
     60,
     50e3,
     0.05,
     {0.73e-3, 0.52e-3, 0.33e-3, 0.15e-3}},
};
#define NTYPES ((int)(sizeof ptypes / sizeof ptypes[0]))

int cpl_candidate_ntypes(void)
{
  return NTYPES;
}
const char *cpl_candidate_type(int i)
{
  return i >= 0 && i < NTYPES ? ptypes[i].type : NULL;
}
int cpl_candidate_nmeshes(void)
{
  return 4;
}
const char *cpl_candidate_mesh(int i)
{
  return i >= 0 && i < 4 ? meshes[i] : NULL;
}

const char *cpl_candidate_sources(void)
{
  return "FORGE.md: apparent SG; sigma0 sand 40 MPa at 0.5 mm (20-50), ceramics 2x/3x/4x sand; m sand 3.5, "
         "ceramics 5-8; measured d50 (sand 0.51/0.39/0.31/0.18 mm, ceramic 0.73/0.52/0.33 mm, 100-mesh "
         "ceramic 0.15 mm mesh bound); stress-corrosion n 30-60 and Ea 50 kJ/mol within FORGE.md's ranges "
         "(assumed); grain E, resin-coated +25 % strength, pressure-solution factors: assumed";
}

pc_status cpl_candidate_default(pc_ctx *ctx, const char *type, const char *mesh, cpl_proppant *pp)
{
  int it = -1, im = -1;
  for (int i = 0; i < NTYPES; i++)
    if (strcmp(ptypes[i].type, type) == 0) it = i;
  for (int i = 0; i < 4; i++)
    if (strcmp(meshes[i], mesh) == 0) im = i;
  if (it < 0)
    return pc_raise(
        ctx, PC_ERR_NOT_FOUND,
        "unknown proppant type '%s' (allowed: white_sand, resin_coated_sand, lwc, intermediate_ceramic, "
        "bauxite)",
        type);
  if (im < 0)
    return pc_raise(ctx, PC_ERR_NOT_FOUND, "unknown mesh '%s' (allowed: 20/40, 30/50, 40/70, 100)", mesh);
  const ptype *t = &ptypes[it];
  memset(pp, 0, sizeof *pp);
  snprintf(pp->name, sizeof pp->name, "%s %s", t->label, mesh);
  snprintf(pp->type, sizeof pp->type, "%s", t->type);
  snprintf(pp->mesh, sizeof pp->mesh, "%s", mesh);
  pp->diameter = t->d50[im];
  pp->sigma0 = t->sigma0;
  pp->d_ref = 0.5e-3;
  pp->weibull_m = t->m;
  pp->density = t->density;
  pp->e0 = 0.85; /* calibrated with the analytic response (cpl_model.c) */
  pp->grain_E = t->E;
  pp->grain_nu = t->nu;
  pp->sc_n = t->sc_n;
  pp->sc_Ea = t->sc_Ea;
  pp->ps_factor = t->ps;
  return PC_OK;
}

/* ---- surrogate response ---- */

int cpl_response_surrogate(void *ud, const cpl_proppant *pp, double stress, double sigma0,
                           cpl_pack_state *out)
{
  const sur_model *m = ud;
  sur_point pt = {pp->diameter, sigma0, pp->weibull_m};
  sur_answer a;
  pc_status s = sur_query(m, &pt, stress, &a);
  if (s == PC_ERR_OUT_OF_DOMAIN) return 1;
  if (s != PC_OK) return -1;
  /* A fitted strain a little below 0 near zero stress is fit noise within the
   * surrogate's stated error (read as 0); below that it is no answer at all:
   * outside the domain, not silently 0. */
  if (a.strain < -fmax(a.strain_err, 1e-4)) return 1;
  out->strain = fmax(0.0, a.strain);
  out->void_ratio = a.void_ratio;
  out->permeability = a.permeability;
  out->k_rel_err = a.k_ratio > 0 ? a.k_ratio_err / a.k_ratio : 1.0;
  out->strain_err = a.strain_err;
  return isfinite(a.permeability) && isfinite(a.strain) ? 0 : -1;
}

/* ---- ranking ---- */

const char *const cpl_metric_names[CPL_NMETRIC] = {"mean", "end", "threshold", "1d",
                                                   "30d",  "1y",  "5y",        "20y"};

static double metric_of(const cpl_result *r, cpl_metric m, double life)
{
  switch (m) {
  case CPL_METRIC_MEAN:
    return r->cond_mean;
  case CPL_METRIC_END:
    return r->cond_end;
  case CPL_METRIC_THRESHOLD:
    return isfinite(r->t_threshold) ? r->t_threshold : 10 * life;
  default: {
    double v = r->cond[m - CPL_METRIC_1D];
    return isfinite(v) ? v : r->cond_end;
  }
  }
}

const char *const cpl_run_names[CPL_NRUN] = {"nominal", "-1 sigma", "+1 sigma", "rtol/10"};

int cpl_rank_nondarcy(const cpl_model_params *p, const cpl_rank_opts *o)
{
  return p->rate > 0 && o->fluid_density > 0 && o->metric != CPL_METRIC_THRESHOLD;
}

/* The state whose flow the metric stands for: the report time of a
 * report-time metric, else (mean, end) the last report time within the
 * life -- the degraded pack the circulation meets at the end (docs/coupling.md,
 * "Non-Darcy flow"). -1 when the life ends before the first report time. */
static int flow_report_index(const cpl_result *r, cpl_metric m)
{
  if (m >= CPL_METRIC_1D) {
    int j = m - CPL_METRIC_1D;
    if (isfinite(r->width[j]) && isfinite(r->perm[j])) return j;
  }
  for (int j = CPL_NREPORT - 1; j >= 0; j--)
    if (isfinite(r->width[j]) && isfinite(r->perm[j])) return j;
  return -1;
}

/* Forchheimer flow at the circulation rate in the metric's state; 0 or -1
 * with a message in why (no state, or a pack denser than its grains). */
static int flow_of(const cpl_result *r, const cpl_model_params *p, const cpl_rank_opts *o,
                   const cpl_proppant *pp, double conc, cpl_flow *f, char *why, size_t nwhy)
{
  int j = flow_report_index(r, o->metric);
  *f = (cpl_flow){NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  if (j < 0) {
    snprintf(why, nwhy,
             "non-Darcy flow needs the pack's state at a report time (life >= 1 d; or set "
             "fracture.density: 0 kg/m^3 for Darcy flow)");
    return -1;
  }
  double phi = cpl_flow_porosity(conc, pp->density, r->width[j]);
  double beta = o->beta_corr == CPL_BETA_GEERTSMA ? cpl_flow_beta_geertsma(r->perm[j], phi)
                                                  : cpl_flow_beta_ergun(pp->diameter, phi);
  if (!isfinite(beta) || cpl_flow_eval(p->rate, p->flow_height, p->flow_length, p->mu, o->fluid_density,
                                       r->perm[j], r->width[j], beta, f) != 0) {
    double solid = conc / pp->density; /* m: the grains' own thickness */
    if (r->width[j] <= solid)
      snprintf(why, nwhy,
               "non-Darcy flow: the pack is thinner (%.4g m) than its solid grains (%.4g kg/m^2 of %.4g "
               "kg/m^3: %.4g m), porosity %.3g < 0; the pack's strain %.4g is beyond the "
               "e0/(1+e0) = %.4g any pack of these grains can reach (a soft-grain DEM whose overlaps count "
               "as compaction?)",
               r->width[j], conc, pp->density, solid, 1.0 - solid / r->width[j],
               1.0 - r->width[j] / (solid * (1.0 + pp->e0)), pp->e0 / (1.0 + pp->e0));
    else
      snprintf(why, nwhy,
               "non-Darcy flow: no inertial coefficient for width %.4g m of %.4g kg/m^2 of %.4g kg/m^3 "
               "grains (porosity %.4g, k %.4g m^2)",
               r->width[j], conc, pp->density, phi, r->perm[j]);
    return -1;
  }
  return 0;
}

/* One run of one candidate; its status, message, statistics and wall time go
 * into *info whether it succeeded or not. With non-Darcy flow the run's
 * metric is the effective conductivity: the metric / (1 + Fo) with Fo of the
 * metric's state (*flow, may be NULL; *darcy the metric before). */
static pc_status run_one(pc_ctx *ctx, const cpl_model_params *p, const cpl_proppant *pp,
                         const cpl_response *resp, double z, int ntraj, double rtol, const cpl_rank_opts *o,
                         double conc, cpl_result *res, cpl_run_info *info, cpl_flow *flow, double *darcy)
{
  cpl_model_params q = *p;
  q.response_z = z;
  q.ntraj = ntraj;
  q.rtol = rtol;
  if (conc > 0) q.concentration = conc;
  memset(res, 0, sizeof *res);
  memset(info, 0, sizeof *info);
  info->done = 1;
  info->metric = NAN;
  cpl_model *m = NULL;
  pc_status s = cpl_model_create(ctx, &q, pp, resp, &m);
  if (s == PC_OK) s = cpl_model_run(m, res);
  cpl_model_destroy(&m);
  if (s == PC_OK) {
    info->metric = metric_of(res, o->metric, p->life);
    if (darcy) *darcy = info->metric;
    cpl_flow f;
    char why[400];
    if (cpl_rank_nondarcy(p, o)) {
      if (flow_of(res, &q, o, pp, q.concentration, &f, why, sizeof why) == 0) {
        info->metric /= 1 + f.fo;
        if (flow) *flow = f;
      } else {
        s = pc_raise(ctx, PC_ERR_INVALID, "%s", why);
        info->metric = NAN;
      }
    } else if (flow && p->rate > 0 && o->fluid_density > 0 &&
               flow_of(res, &q, o, pp, q.concentration, &f, why, sizeof why) == 0) {
      *flow = f; /* reported beside a threshold ranking, not ranked on */
    }
  }
  info->status = s;
  info->ok = s == PC_OK;
  info->stats = res->stats;
  info->wall = res->wall;
  if (s != PC_OK) snprintf(info->msg, sizeof info->msg, "%.500s", ctx->msg);
  return s;
}

static int cmp_entries(const cpl_rank_entry *a, const cpl_rank_entry *b)
{
  if (a->ok != b->ok) return a->ok ? -1 : 1;
  if (a->ok && a->metric != b->metric) return a->metric > b->metric ? -1 : 1;
  return strcmp(a->pp.name, b->pp.name);
}

void cpl_rank_order(const cpl_rank_entry *e, int n, int *order)
{
  for (int i = 0; i < n; i++)
    order[i] = i;
  /* insertion sort: n <= 64, deterministic, stable on the comparison */
  for (int i = 1; i < n; i++) {
    int v = order[i], j = i - 1;
    while (j >= 0 && cmp_entries(&e[order[j]], &e[v]) > 0) {
      order[j + 1] = order[j];
      j--;
    }
    order[j + 1] = v;
  }
}

/* Bounds for the ties and common-mode ranks: a failed bound is unknown, so
 * it counts as unbounded on its side (it overlaps everything there). */
static double lo_of(const cpl_rank_entry *x)
{
  return isfinite(x->metric_lo) ? x->metric_lo : -INFINITY;
}
static double hi_of(const cpl_rank_entry *x)
{
  return isfinite(x->metric_hi) ? x->metric_hi : INFINITY;
}

pc_status cpl_rank_run(pc_ctx *ctx, const cpl_model_params *p, const cpl_response *resp,
                       const cpl_rank_opts *o, cpl_rank_entry *e, int n, int quiet, cpl_rank_summary *sum)
{
  cpl_rank_summary dummy;
  if (!sum) sum = &dummy;
  memset(sum, 0, sizeof *sum);
  sum->err_max = NAN;
  double t0 = pc_now();
  pc_progress prog;
  pc_progress_init(&prog, quiet);
  pc_status stop = PC_OK;
  for (int i = 0; i < n; i++) {
    cpl_rank_entry *x = &e[i];
    x->ok = 0;
    x->msg[0] = '\0';
    x->rank = x->tie_first = x->tie_last = x->rank_minus = x->rank_plus = 0;
    x->metric = x->metric_lo = x->metric_hi = x->int_err = NAN;
    x->metric_darcy = x->cost_per_area = x->cond_per_cost = NAN;
    x->flow = (cpl_flow){NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    memset(x->run, 0, sizeof x->run);
    memset(&x->res, 0, sizeof x->res);
    for (int k = 0; k < CPL_NREPORT; k++)
      x->cond_lo[k] = x->cond_hi[k] = NAN;
  }
  int i;
  for (i = 0; i < n && stop == PC_OK; i++) {
    cpl_rank_entry *x = &e[i];
    pc_progress_update(&prog, "rank: %d/%d %s", i + 1, n, x->pp.name);
    if (pc_ctx_interrupted(ctx)) {
      stop = pc_raise(ctx, PC_ERR_INTERRUPTED, "ranking interrupted after %d of %d candidates", i, n);
      break;
    }
    double conc = x->concentration > 0 ? x->concentration : p->concentration;
    pc_status s = run_one(ctx, p, &x->pp, resp, 0, p->ntraj, p->rtol, o, conc, &x->res,
                          &x->run[CPL_RUN_NOMINAL], &x->flow, &x->metric_darcy);
    if (s == PC_ERR_NOMEM || s == PC_ERR_INTERRUPTED) {
      stop = s;
      memset(&x->run[CPL_RUN_NOMINAL], 0, sizeof x->run[0]);
      break;
    }
    pc_ctx_clear(ctx);
    if (s != PC_OK) {
      snprintf(x->msg, sizeof x->msg, "%s", x->run[CPL_RUN_NOMINAL].msg);
      continue;
    }
    x->ok = 1;
    x->metric = x->run[CPL_RUN_NOMINAL].metric;
    /* equal cost: the metric per USD of proppant on a ft^2 of fracture face */
    if (x->price > 0 && o->metric != CPL_METRIC_THRESHOLD) {
      x->cost_per_area = conc / PC_LBFT2 * x->price;
      x->cond_per_cost = x->cost_per_area > 0 ? x->metric / PC_MDFT / x->cost_per_area : NAN;
    }
    /* the extra runs: bounds (z = -1, +1) and the error estimate (rtol/10) */
    for (int k = CPL_RUN_LO; k < CPL_NRUN && stop == PC_OK; k++) {
      if ((k == CPL_RUN_LO || k == CPL_RUN_HI) && !o->bounds) continue;
      if (k == CPL_RUN_FINE && !o->error_estimate) continue;
      double z = k == CPL_RUN_LO ? -1.0 : k == CPL_RUN_HI ? 1.0 : 0.0;
      double rtol = k == CPL_RUN_FINE ? p->rtol / 10 : p->rtol;
      cpl_result r;
      s = run_one(ctx, p, &x->pp, resp, z, 0, rtol, o, conc, &r, &x->run[k], NULL, NULL);
      if (s == PC_ERR_NOMEM || s == PC_ERR_INTERRUPTED) {
        cpl_result_free(ctx, &r);
        memset(&x->run[k], 0, sizeof x->run[k]);
        stop = s;
        break;
      }
      pc_ctx_clear(ctx);
      if (s == PC_OK) {
        if (k == CPL_RUN_HI) {
          x->metric_hi = x->run[k].metric;
          for (int j = 0; j < CPL_NREPORT; j++)
            x->cond_hi[j] = r.cond[j];
        } else if (k == CPL_RUN_LO) {
          x->metric_lo = x->run[k].metric;
          for (int j = 0; j < CPL_NREPORT; j++)
            x->cond_lo[j] = r.cond[j];
        } else {
          double ref = x->run[k].metric;
          x->int_err = ref != 0 ? fabs(x->metric - ref) / fabs(ref) : fabs(x->metric - ref);
        }
      }
      cpl_result_free(ctx, &r);
    }
    if (stop != PC_OK) { /* an interrupted candidate is not kept half-done */
      cpl_result_free(ctx, &x->res);
      x->ok = 0;
      x->metric = x->metric_lo = x->metric_hi = x->int_err = NAN;
      memset(x->run, 0, sizeof x->run);
      break;
    }
    if (!o->bounds) { /* no bounds asked: the interval is the point */
      x->metric_lo = x->metric_hi = x->metric;
      for (int j = 0; j < CPL_NREPORT; j++)
        x->cond_lo[j] = x->cond_hi[j] = x->res.cond[j];
    }
  }
  sum->ndone = i;
  for (int j = 0; j < n; j++)
    for (int k = 0; k < CPL_NRUN; k++) {
      const cpl_run_info *ri = &e[j].run[k];
      if (!ri->done) continue;
      sum->nruns++;
      if (!ri->ok) {
        sum->nfailed++;
        sum->failed[k]++;
      }
      if (k == CPL_RUN_FINE) sum->wall_fine += ri->wall;
    }
  for (int j = 0; j < n; j++)
    if (isfinite(e[j].int_err) && !(e[j].int_err <= sum->err_max)) sum->err_max = e[j].int_err;
  if (stop != PC_OK) {
    /* keep the message of the stop over the rank computation below */
    pc_progress_done(&prog, "rank: interrupted after %d of %d candidates", sum->ndone, n);
  } else {
    pc_progress_done(&prog, "rank: %d candidates integrated", n);
  }
  int order[CPL_MAX_CAND];
  int nn = n < CPL_MAX_CAND ? n : CPL_MAX_CAND;
  cpl_rank_order(e, nn, order);
  int nok = 0;
  for (int k = 0; k < nn && e[order[k]].ok; k++)
    e[order[k]].rank = ++nok;
  for (int k = 0; k < nok; k++) {
    cpl_rank_entry *x = &e[order[k]];
    x->tie_first = x->tie_last = x->rank;
    x->rank_minus = x->rank_plus = 1;
    for (int j = 0; j < nok; j++) {
      const cpl_rank_entry *y = &e[order[j]];
      if (j == k) continue;
      if (lo_of(y) <= hi_of(x) && lo_of(x) <= hi_of(y)) {
        if (y->rank < x->tie_first) x->tie_first = y->rank;
        if (y->rank > x->tie_last) x->tie_last = y->rank;
      }
      /* common-mode: every candidate at the same side of its error */
      if (lo_of(y) > lo_of(x) || (lo_of(y) == lo_of(x) && strcmp(y->pp.name, x->pp.name) < 0))
        x->rank_minus++;
      if (hi_of(y) > hi_of(x) || (hi_of(y) == hi_of(x) && strcmp(y->pp.name, x->pp.name) < 0)) x->rank_plus++;
    }
  }
  sum->wall = pc_now() - t0;
  return stop;
}

void cpl_rank_free(pc_ctx *ctx, cpl_rank_entry *e, int n)
{
  for (int i = 0; i < n; i++)
    cpl_result_free(ctx, &e[i].res);
}

static const char *const report_labels[CPL_NREPORT] = {"1 d", "30 d", "1 y", "5 y", "20 y"};

static void fmt_time(char *buf, size_t n, double t)
{
  if (!isfinite(t))
    snprintf(buf, n, "never");
  else if (t < 3 * PC_DAY)
    snprintf(buf, n, "%.3g h", t / 3600);
  else if (t < PC_YEAR)
    snprintf(buf, n, "%.3g d", t / PC_DAY);
  else
    snprintf(buf, n, "%.3g y", t / PC_YEAR);
}

static double metric_display(double v, cpl_metric m)
{
  return m == CPL_METRIC_THRESHOLD ? v / PC_YEAR : v / PC_MDFT;
}

/* A CSV field: quoted, with inner quotes doubled (names and messages may hold commas). */
static void csv_str(FILE *out, const char *v)
{
  fputc('"', out);
  for (const char *c = v; *c; c++) {
    if (*c == '"') fputc('"', out);
    fputc(*c == '\n' ? ' ' : *c, out);
  }
  fputc('"', out);
}

static const char *run_status(const cpl_run_info *r)
{
  return !r->done ? "-" : r->ok ? "ok" : "FAILED";
}

/* "ok/ok/FAILED/ok": nominal, -1 sigma, +1 sigma, rtol/10 ("-": not run). */
static void runs_text(char *buf, size_t n, const cpl_rank_entry *x)
{
  snprintf(buf, n, "%s/%s/%s/%s", run_status(&x->run[0]), run_status(&x->run[1]), run_status(&x->run[2]),
           run_status(&x->run[3]));
}

static void num_or(char *buf, size_t n, double v, const char *fmtv, const char *none)
{
  if (isfinite(v))
    snprintf(buf, n, fmtv, v);
  else
    snprintf(buf, n, "%s", none);
}

void cpl_rank_print(FILE *out, cpl_format fmt, const cpl_rank_entry *e, int n, const cpl_model_params *p,
                    const cpl_rank_opts *o, const char *response_name)
{
  int order[CPL_MAX_CAND];
  if (n > CPL_MAX_CAND) n = CPL_MAX_CAND;
  cpl_rank_order(e, n, order);
  const char *munit = o->metric == CPL_METRIC_THRESHOLD ? "y" : "md ft";
  const char *sep = fmt == CPL_FMT_CSV ? "," : fmt == CPL_FMT_MARKDOWN ? " | " : "  ";
  const char *cm = fmt == CPL_FMT_MARKDOWN ? "" : "# ";
  if (fmt != CPL_FMT_CSV) {
    fprintf(out, "%sRanking by %s%s conductivity%s over a %.4g y life; pack response: %s\n", cm,
            cpl_metric_names[o->metric], cpl_rank_nondarcy(p, o) ? " effective (non-Darcy)" : "",
            o->metric == CPL_METRIC_MEAN ? " (life average)" : "", p->life / PC_YEAR, response_name);
    if (cpl_rank_nondarcy(p, o))
      fprintf(
          out,
          "%smetric = Darcy metric / (1 + Fo): Forchheimer flow of %.4g L/s of fluid of density %.4g kg/m^3 "
          "through h = %g m, L = %g m, beta %s, in the state of the last "
          "report time (or the metric's); C_Darcy = the metric with Darcy flow; dpD / dpF = Darcy / "
          "Forchheimer pressure drop there; ZF = dpF / Q\n",
          cm, p->rate * 1e3, o->fluid_density, p->flow_height, p->flow_length,
          o->beta_corr == CPL_BETA_GEERTSMA ? "= 0.005/(k^0.5 phi^5.5) (Geertsma)"
                                            : "= 1.75 (1-phi)/(d phi^3) (Ergun)");
    else
      fprintf(out, "%sDarcy flow (%s); Fo, dpD, dpF, ZF: the Forchheimer flow there, not ranked on\n", cm,
              o->metric == CPL_METRIC_THRESHOLD ? "a threshold time is ranked with Darcy flow"
                                                : "fracture.rate or fracture.density is 0");
    fprintf(out, "%sconc = areal concentration, lb/ft^2 (%.4g kg/m^2 = 1 lb/ft^2)%s\n", cm, PC_LBFT2,
            "; USD/ft2 = concentration x price (candidates.prices), mdft/USD = metric / USD/ft2 (\"-\": no "
            "price)");
    fprintf(out,
            "%sconductivity in md ft; threshold %.4g md ft; impedance mu L/(C h) with L = %g m, h = %g m, "
            "mu = %g Pa s; dp at %.4g L/s%s\n",
            cm, p->threshold / PC_MDFT, p->flow_length, p->flow_height, p->mu, p->rate * 1e3,
            o->bounds
                ? ";\n# [lo, hi] = metric at -1/+1 sigma of the pack response (\"failed\": that run failed, "
                  "the side counts as unbounded); ties = ranks whose intervals overlap (errors independent); "
                  "rk-/+ = rank when all candidates sit at -1/+1 sigma (common-mode error)"
                : "");
    fprintf(out,
            "%sruns = status of the nominal / -1 sigma / +1 sigma / rtol/10 runs (-: not run); steps = CVODE "
            "steps of the nominal run; int_err = |metric - metric at rtol/10| / metric (rtol %.3g), the "
            "integration error of the answer\n",
            cm, p->rtol);
    if (fmt == CPL_FMT_MARKDOWN) fputc('\n', out);
  }
  if (fmt == CPL_FMT_CSV) {
    fputs("rank,candidate,d50_mm,sigma0_MPa", out);
    for (int k = 0; k < CPL_NREPORT; k++)
      fprintf(out, ",C_%s_mdft", report_labels[k]);
    fprintf(
        out,
        ",C_mean_mdft,metric_%s,metric_lo,metric_hi,t_threshold_y,impedance_MPa_per_L_s,tie_first,tie_last,"
        "rank_minus,rank_plus,int_err",
        munit[0] == 'y' ? "y" : "mdft");
    static const char *const tag[CPL_NRUN] = {"nominal", "lo", "hi", "fine"};
    for (int k = 0; k < CPL_NRUN; k++)
      fprintf(out,
              ",status_%s,steps_%s,rhs_evals_%s,jac_evals_%s,err_test_fails_%s,conv_fails_%s,wall_s_%s,"
              "message_%s",
              tag[k], tag[k], tag[k], tag[k], tag[k], tag[k], tag[k], tag[k]);
    fputs(",concentration_lb_ft2,metric_darcy,nondarcy_ranked,forchheimer_number,beta_per_m,velocity_m_s,"
          "dp_darcy_MPa,dp_forchheimer_MPa,impedance_forchheimer_MPa_per_L_s,C_eff_mdft,price_usd_per_lb,"
          "cost_usd_per_ft2,metric_per_cost_mdft_per_usd_ft2",
          out);
    int has_uq = n > 0 && e[0].uq;
    if (has_uq) /* the ranking under uncertainty (cpl_uq_rank_run), the metric in the unit above */
      fputs(",uq_median,uq_p05,uq_p95,uq_darcy_median,uq_darcy_p05,uq_darcy_p95,uq_p_best,uq_rank_p05,"
            "uq_rank_median,uq_rank_p95,uq_runs_failed,uq_driver1,uq_driver1_ST,uq_driver2,uq_driver2_ST,uq_"
            "driver3,"
            "uq_driver3_ST",
            out);
    fputc('\n', out);
    for (int k = 0; k < n; k++) {
      const cpl_rank_entry *x = &e[order[k]];
      if (x->ok)
        fprintf(out, "%d,", x->rank);
      else
        fputc(',', out);
      csv_str(out, x->pp.name);
      fprintf(out, ",%.6g,%.6g", x->pp.diameter * 1e3, x->pp.sigma0 / PC_MPA);
      char b[64];
      for (int j = 0; j < CPL_NREPORT; j++) {
        num_or(b, sizeof b, x->ok ? x->res.cond[j] / PC_MDFT : NAN, "%.6g", "");
        fprintf(out, ",%s", b);
      }
      double Z = x->res.impedance_end * 1e-6 * 1e-3; /* Pa s/m^3 -> MPa/(L/s) */
      double vals[6] = {x->res.cond_mean / PC_MDFT,
                        metric_display(x->metric, o->metric),
                        metric_display(x->metric_lo, o->metric),
                        metric_display(x->metric_hi, o->metric),
                        isfinite(x->res.t_threshold) ? x->res.t_threshold / PC_YEAR : -1,
                        Z};
      for (int j = 0; j < 6; j++) {
        num_or(b, sizeof b, x->ok ? vals[j] : NAN, "%.6g", "");
        fprintf(out, ",%s", b);
      }
      if (x->ok)
        fprintf(out, ",%d,%d,%d,%d", x->tie_first, x->tie_last, x->rank_minus, x->rank_plus);
      else
        fputs(",,,,", out);
      num_or(b, sizeof b, x->int_err, "%.3g", "");
      fprintf(out, ",%s", b);
      for (int r = 0; r < CPL_NRUN; r++) {
        const cpl_run_info *ri = &x->run[r];
        if (!ri->done) {
          fputs(",not run,,,,,,,", out);
          continue;
        }
        fprintf(out, ",%s,%ld,%ld,%ld,%ld,%ld,%.4g,", ri->ok ? "ok" : "failed", ri->stats.steps,
                ri->stats.rhs_evals, ri->stats.jac_evals, ri->stats.err_test_fails, ri->stats.conv_fails,
                ri->wall);
        csv_str(out, ri->msg);
      }
      {
        double conc = x->concentration > 0 ? x->concentration : p->concentration;
        double v[13] = {conc / PC_LBFT2,
                        metric_display(x->metric_darcy, o->metric),
                        cpl_rank_nondarcy(p, o),
                        x->flow.fo,
                        x->flow.beta,
                        x->flow.v,
                        x->flow.dp_darcy / PC_MPA,
                        x->flow.dp_forch / PC_MPA,
                        x->flow.z_forch * 1e-9,
                        x->flow.cond_eff / PC_MDFT,
                        x->price,
                        x->cost_per_area,
                        x->cond_per_cost};
        for (int j = 0; j < 13; j++) {
          num_or(b, sizeof b, j == 0 || j == 2 || j == 10 || x->ok ? v[j] : NAN, "%.6g", "");
          fprintf(out, ",%s", b);
        }
      }
      if (has_uq) {
        double v[11] = {metric_display(x->uq_med, o->metric),
                        metric_display(x->uq_p05, o->metric),
                        metric_display(x->uq_p95, o->metric),
                        metric_display(x->uq_d_med, o->metric),
                        metric_display(x->uq_d_p05, o->metric),
                        metric_display(x->uq_d_p95, o->metric),
                        x->uq_pbest,
                        x->uq_rank_p05,
                        x->uq_rank_med,
                        x->uq_rank_p95,
                        x->uq_nfailed};
        for (int j = 0; j < 11; j++) {
          num_or(b, sizeof b, v[j], "%.6g", "");
          fprintf(out, ",%s", b);
        }
        for (int t = 0; t < 3; t++) {
          fputc(',', out);
          csv_str(out, x->uq_top_key[t]);
          num_or(b, sizeof b, x->uq_top[t] >= 0 ? x->uq_top_st[t] : NAN, "%.4g", "");
          fprintf(out, ",%s", b);
        }
      }
      fputc('\n', out);
    }
    return;
  }
  if (fmt == CPL_FMT_MARKDOWN) fputs("| ", out);
  /* the name column as wide as the longest name (names carry the concentration) */
  int wn = 26;
  for (int k = 0; k < n; k++)
    if ((int)strlen(e[k].pp.name) > wn) wn = (int)strlen(e[k].pp.name);
  if (fmt != CPL_FMT_TEXT) wn = 0;
  fprintf(out, fmt == CPL_FMT_TEXT ? "%-4s%s%-*s%s%6s%s%6s" : "%s%s%-*s%s%s%s%s", "rank", sep, wn,
          "candidate", sep, "d50_mm", sep, "s0_MPa");
  for (int k = 0; k < CPL_NREPORT; k++)
    fprintf(out, fmt == CPL_FMT_TEXT ? "%s%8s" : "%s%s", sep, report_labels[k]);
  fprintf(out,
          fmt == CPL_FMT_TEXT ? "%s%8s%s%24s%s%9s%s%10s%s%8s%s%7s%s%7s%s%-22s%s%6s%s%8s"
                              : "%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s",
          sep, "mean", sep, o->bounds ? "metric [lo, hi]" : "metric", sep, "t_thresh", sep, "Z_MPa/L/s", sep,
          "dp_MPa", sep, "ties", sep, "rk-/+", sep, "runs", sep, "steps", sep, "int_err");
  fprintf(out,
          fmt == CPL_FMT_TEXT ? "%s%6s%s%8s%s%7s%s%8s%s%8s%s%9s%s%8s%s%9s"
                              : "%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s",
          sep, "conc", sep, "C_Darcy", sep, "Fo", sep, "dpD_MPa", sep, "dpF_MPa", sep, "ZF_MPa/L/s", sep,
          "USD/ft2", sep, "mdft/USD");
  if (fmt == CPL_FMT_MARKDOWN) {
    fputs(" |\n|", out);
    for (int c = 0; c < 4 + CPL_NREPORT + 10 + 8; c++)
      fputs("---|", out);
  }
  fputc('\n', out);
  int nfoot = 0;
  for (int k = 0; k < n; k++) {
    const cpl_rank_entry *x = &e[order[k]];
    if (fmt == CPL_FMT_MARKDOWN) fputs("| ", out);
    char rks[16], runs[64];
    snprintf(rks, sizeof rks, "%d", x->rank);
    runs_text(runs, sizeof runs, x);
    fprintf(out, fmt == CPL_FMT_TEXT ? "%-4s%s%-*s%s%6.3f%s%6.1f" : "%s%s%-*s%s%.3f%s%.1f", x->ok ? rks : "-",
            sep, wn, x->pp.name, sep, x->pp.diameter * 1e3, sep, x->pp.sigma0 / PC_MPA);
    for (int r = 0; r < CPL_NRUN; r++)
      nfoot += x->run[r].done && !x->run[r].ok;
    if (!x->ok) {
      /* the empty cells as wide as the header's, so the columns stay aligned */
      static const int w[CPL_NREPORT + 7] = {8, 8, 8, 8, 8, 8, 24, 9, 10, 8, 7, 7};
      for (int c = 0; c < CPL_NREPORT + 7; c++)
        fprintf(out, "%s%*s", sep, fmt == CPL_FMT_TEXT ? w[c] : 0, "-");
      fprintf(out, fmt == CPL_FMT_TEXT ? "%s%-22s%s%6ld%s%8s%s%s%s\n" : "%s%s%s%ld%s%s%s%s%s\n", sep, runs,
              sep, x->run[0].stats.steps, sep, "-", sep, x->msg, fmt == CPL_FMT_MARKDOWN ? " |" : "");
      continue;
    }
    for (int j = 0; j < CPL_NREPORT; j++) {
      double v = x->res.cond[j];
      if (isfinite(v))
        fprintf(out, fmt == CPL_FMT_TEXT ? "%s%8.4g" : "%s%.5g", sep, v / PC_MDFT);
      else
        fprintf(out, fmt == CPL_FMT_TEXT ? "%s%8s" : "%s%s", sep, "-");
    }
    char mb[80], tt[32], lo[24], hi[24], ie[24];
    num_or(lo, sizeof lo, metric_display(x->metric_lo, o->metric), "%.4g", "failed");
    num_or(hi, sizeof hi, metric_display(x->metric_hi, o->metric), "%.4g", "failed");
    if (o->bounds)
      snprintf(mb, sizeof mb, "%.4g [%s, %s]", metric_display(x->metric, o->metric), lo, hi);
    else
      snprintf(mb, sizeof mb, "%.4g", metric_display(x->metric, o->metric));
    fmt_time(tt, sizeof tt, x->res.t_threshold);
    num_or(ie, sizeof ie, x->int_err, "%.2g", x->run[CPL_RUN_FINE].done ? "failed" : "-");
    double Z = x->res.impedance_end * 1e-6 * 1e-3; /* Pa s/m^3 -> MPa/(L/s) */
    char ties[32], rk[32];
    if (x->tie_first == x->tie_last)
      snprintf(ties, sizeof ties, "-");
    else
      snprintf(ties, sizeof ties, "%d-%d", x->tie_first, x->tie_last);
    /* without the -1/+1 sigma runs (rank.bounds off, or sampled under
     * `uncertainty:`) the common-mode ranks are the rank itself: not shown */
    if (o->bounds)
      snprintf(rk, sizeof rk, "%d/%d", x->rank_minus, x->rank_plus);
    else
      snprintf(rk, sizeof rk, "-");
    fprintf(out,
            fmt == CPL_FMT_TEXT ? "%s%8.4g%s%24s%s%9s%s%10.4g%s%8.4g%s%7s%s%7s%s%-22s%s%6ld%s%8s"
                                : "%s%.4g%s%s%s%s%s%.4g%s%.4g%s%s%s%s%s%s%s%ld%s%s",
            sep, x->res.cond_mean / PC_MDFT, sep, mb, sep, tt, sep, Z, sep, Z * p->rate * 1e3, sep, ties, sep,
            rk, sep, runs, sep, x->run[0].stats.steps, sep, ie);
    {
      double conc = x->concentration > 0 ? x->concentration : p->concentration;
      char fo[24], dd[24], df[24], zf[24], cpa[24], cpc[24];
      num_or(fo, sizeof fo, x->flow.fo, "%.3g", "-");
      num_or(dd, sizeof dd, x->flow.dp_darcy / PC_MPA, "%.4g", "-");
      num_or(df, sizeof df, x->flow.dp_forch / PC_MPA, "%.4g", "-");
      num_or(zf, sizeof zf, x->flow.z_forch * 1e-9, "%.4g", "-");
      num_or(cpa, sizeof cpa, x->cost_per_area, "%.3g", "-");
      num_or(cpc, sizeof cpc, x->cond_per_cost, "%.4g", "-");
      fprintf(out,
              fmt == CPL_FMT_TEXT ? "%s%6.3g%s%8.4g%s%7s%s%8s%s%8s%s%9s%s%8s%s%9s"
                                  : "%s%.3g%s%.4g%s%s%s%s%s%s%s%s%s%s%s%s",
              sep, conc / PC_LBFT2, sep, metric_display(x->metric_darcy, o->metric), sep, fo, sep, dd, sep,
              df, sep, zf, sep, cpa, sep, cpc);
    }
    if (fmt == CPL_FMT_MARKDOWN) fputs(" |", out);
    fputc('\n', out);
  }
  /* candidates outside the data of a mechanism that is not modelled (cpl_mech.h) */
  for (int k = 0; fmt != CPL_FMT_CSV && k < n; k++) {
    char why[200];
    if (cpl_resin_flag(p, &e[order[k]].pp, why, sizeof why))
      fprintf(out, "%sflag: %s: %s\n", fmt == CPL_FMT_MARKDOWN ? "- " : cm, e[order[k]].pp.name, why);
  }
  /* every failed run, with its message, under the table */
  if (nfoot) {
    fprintf(out, "%s%sfailed runs:\n", fmt == CPL_FMT_MARKDOWN ? "\n" : "", cm);
    for (int k = 0; k < n; k++) {
      const cpl_rank_entry *x = &e[order[k]];
      for (int r = 0; r < CPL_NRUN; r++)
        if (x->run[r].done && !x->run[r].ok)
          fprintf(out, "%s%s %s (%s, %ld steps, %ld error-test fails, %ld convergence fails): %s\n",
                  fmt == CPL_FMT_MARKDOWN ? "- " : "#   ", x->pp.name, cpl_run_names[r],
                  pc_status_name(x->run[r].status), x->run[r].stats.steps, x->run[r].stats.err_test_fails,
                  x->run[r].stats.conv_fails, x->run[r].msg);
    }
  }
}

pc_status cpl_rank_write(pc_store *st, const char *group, const cpl_rank_entry *e, int n,
                         const cpl_model_params *p, const cpl_rank_opts *o, const char *response_name)
{
  pc_ctx *ctx = pc_store_ctx(st);
  /* Columns 0-26 as before; then the integration-error estimate and, for
   * each run (nominal, lo, hi, fine), ok (1/0; NAN: not run) and its steps. */
  enum { NX = 11, NC = 27 + 1 + 2 * CPL_NRUN + NX };
  static const char *const cols[NC] = {
      "rank", "tie_first", "diameter", "sigma0", "weibull_m", "density", "cond_1d", "cond_30d", "cond_1y",
      "cond_5y", "cond_20y", "cond_mean", "metric", "metric_lo", "metric_hi", "t_threshold", "impedance_end",
      "cond0", "min_width", "steps", "rhs_evals", "jac_evals", "err_test_fails", "conv_fails", "tie_last",
      "rank_minus", "rank_plus", "int_err", "ok_nominal", "steps_nominal", "ok_lo", "steps_lo", "ok_hi",
      "steps_hi", "ok_fine", "steps_fine",
      /* then concentration, non-Darcy flow and cost (docs/coupling.md) */
      "concentration", "metric_darcy", "forchheimer_number", "beta", "dp_darcy", "dp_forchheimer",
      "impedance_forchheimer", "cond_eff", "price_usd_per_lb", "cost_usd_per_ft2", "metric_per_cost"};
  static const char *const units[NC] = {"-",
                                        "-",
                                        "m",
                                        "Pa",
                                        "-",
                                        "kg/m^3",
                                        "m^3",
                                        "m^3",
                                        "m^3",
                                        "m^3",
                                        "m^3",
                                        "m^3",
                                        "m^3 (s for threshold)",
                                        "",
                                        "",
                                        "s",
                                        "Pa s/m^3",
                                        "m^3",
                                        "m",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "-",
                                        "kg/m^2",
                                        "m^3 (s for threshold)",
                                        "-",
                                        "1/m",
                                        "Pa",
                                        "Pa",
                                        "Pa s/m^3",
                                        "m^3",
                                        "USD/lb",
                                        "USD/ft^2",
                                        "md ft per USD/ft^2"};
  PC_TRY(pc_store_group(st, group));
  double *t = pc_calloc(ctx, (size_t)n * NC, sizeof(double));
  if (!t) return PC_ERR_NOMEM;
  char names[8192] = "";
  size_t used = 0;
  for (int i = 0; i < n; i++) {
    const cpl_rank_entry *x = &e[i];
    const cpl_result *r = &x->res;
    double row[NC] = {x->rank,
                      x->tie_first,
                      x->pp.diameter,
                      x->pp.sigma0,
                      x->pp.weibull_m,
                      x->pp.density,
                      r->cond[0],
                      r->cond[1],
                      r->cond[2],
                      r->cond[3],
                      r->cond[4],
                      r->cond_mean,
                      x->metric,
                      x->metric_lo,
                      x->metric_hi,
                      r->t_threshold,
                      r->impedance_end,
                      r->cond0,
                      r->min_width,
                      (double)r->stats.steps,
                      (double)r->stats.rhs_evals,
                      (double)r->stats.jac_evals,
                      (double)r->stats.err_test_fails,
                      (double)r->stats.conv_fails,
                      x->tie_last,
                      x->rank_minus,
                      x->rank_plus,
                      x->int_err};
    if (!x->ok)
      for (int c = 6; c < 28; c++)
        row[c] = NAN;
    /* the nominal run's statistics are kept when it failed too */
    row[19] = (double)x->run[0].stats.steps;
    row[20] = (double)x->run[0].stats.rhs_evals;
    row[21] = (double)x->run[0].stats.jac_evals;
    row[22] = (double)x->run[0].stats.err_test_fails;
    row[23] = (double)x->run[0].stats.conv_fails;
    for (int k = 0; k < CPL_NRUN; k++) {
      row[28 + 2 * k] = x->run[k].done ? x->run[k].ok : NAN;
      row[29 + 2 * k] = x->run[k].done ? (double)x->run[k].stats.steps : NAN;
    }
    {
      int c0 = 28 + 2 * CPL_NRUN;
      double xr[NX] = {x->concentration > 0 ? x->concentration : p->concentration,
                       x->metric_darcy,
                       x->flow.fo,
                       x->flow.beta,
                       x->flow.dp_darcy,
                       x->flow.dp_forch,
                       x->flow.z_forch,
                       x->flow.cond_eff,
                       x->price,
                       x->cost_per_area,
                       x->cond_per_cost};
      for (int c = 0; c < NX; c++)
        row[c0 + c] = c == 0 || c == 8 || x->ok ? xr[c] : NAN;
    }
    memcpy(t + (size_t)i * NC, row, sizeof row);
    int w = snprintf(names + used, sizeof names - used, "%s%s", i ? "; " : "", x->pp.name);
    if (w > 0 && (size_t)w < sizeof names - used) used += (size_t)w;
  }
  char path[512];
  snprintf(path, sizeof path, "%s/ranking", group);
  pc_status s = pc_store_write_table(st, path, NC, cols, units, (size_t)n, t);
  pc_free(ctx, t, (size_t)n * NC * sizeof(double));
  PC_TRY(s);
  PC_TRY(pc_store_attr_str(st, path, "candidates", names));
  {
    /* one name per row, for `propcond export` (the table itself holds numbers only) */
    const char *rn[CPL_MAX_CAND];
    int nr = n < CPL_MAX_CAND ? n : CPL_MAX_CAND;
    for (int i = 0; i < nr; i++)
      rn[i] = e[i].pp.name;
    PC_TRY(pc_store_attr_strs(st, path, PC_ATTR_ROW_NAMES, nr, rn));
  }
  PC_TRY(pc_store_attr_str(st, group, "response", response_name));
  PC_TRY(pc_store_attr_str(st, group, "metric", cpl_metric_names[o->metric]));
  PC_TRY(pc_store_attr_long(st, group, "bounds", o->bounds));
  PC_TRY(pc_store_attr_double(st, group, "life_s", p->life));
  PC_TRY(pc_store_attr_double(st, group, "threshold_m3", p->threshold));
  PC_TRY(pc_store_attr_double(st, group, "rtol", p->rtol));
  PC_TRY(pc_store_attr_long(st, group, "nondarcy_ranked", cpl_rank_nondarcy(p, o)));
  PC_TRY(pc_store_attr_double(st, group, "fluid_density_kg_per_m3", o->fluid_density));
  PC_TRY(pc_store_attr_double(st, group, "rate_m3_per_s", p->rate));
  PC_TRY(pc_store_attr_str(
      st, group, "beta_correlation",
      o->beta_corr == CPL_BETA_GEERTSMA
          ? "Geertsma (1974): beta = 0.005 / (k^0.5 phi^5.5), SI (Tiab & Donaldson, Petrophysics, "
            "eq. 7.116b: 4.85e4 / (phi^5.5 k_mD^0.5) 1/ft)"
          : "Ergun (1952): beta = 1.75 (1 - phi) / (d phi^3), d = the candidate's median diameter"));
  PC_TRY(pc_store_attr_str(st, group, "candidate_sources", cpl_candidate_sources()));
  for (int i = 0; i < n; i++) {
    const cpl_rank_entry *x = &e[i];
    snprintf(path, sizeof path, "%s/candidates/c%02d", group, i);
    PC_TRY(pc_store_group(st, path));
    PC_TRY(pc_store_attr_str(st, path, "name", x->pp.name));
    PC_TRY(pc_store_attr_str(st, path, "type", x->pp.type));
    PC_TRY(pc_store_attr_str(st, path, "mesh", x->pp.mesh));
    PC_TRY(pc_store_attr_double(st, path, "concentration_kg_per_m2",
                                x->concentration > 0 ? x->concentration : p->concentration));
    {
      /* "ok" only when every run that was attempted succeeded */
      char stt[700] = "ok";
      for (int k = CPL_NRUN - 1; k >= 0; k--)
        if (x->run[k].done && !x->run[k].ok)
          snprintf(stt, sizeof stt, "%s run failed: %.600s", cpl_run_names[k], x->run[k].msg);
      PC_TRY(pc_store_attr_str(st, path, PC_ATTR_STATUS, stt));
    }
    PC_TRY(pc_store_attr_double(st, path, "diameter_m", x->pp.diameter));
    PC_TRY(pc_store_attr_double(st, path, "sigma0_Pa", x->pp.sigma0));
    PC_TRY(pc_store_attr_double(st, path, "weibull_m", x->pp.weibull_m));
    PC_TRY(pc_store_attr_double(st, path, "sc_n", x->pp.sc_n));
    PC_TRY(pc_store_attr_double(st, path, "sc_Ea_J_per_mol", x->pp.sc_Ea));
    /* every run, failed or not: status, message, statistics */
    {
      enum { NR = 11 };
      static const char *const rc[NR] = {"ok",         "status_code", "steps",          "rhs_evals",
                                         "jac_evals",  "lin_setups",  "err_test_fails", "conv_fails",
                                         "root_evals", "wall",        "metric"};
      static const char *const ru[NR] = {
          "-", "-", "-", "-", "-", "-", "-", "-", "-", "s", "m^3 (s for threshold)"};
      double rt[CPL_NRUN * NR];
      for (int k = 0; k < CPL_NRUN; k++) {
        const cpl_run_info *ri = &x->run[k];
        double v[NR] = {ri->done ? ri->ok : NAN,
                        (double)ri->status,
                        (double)ri->stats.steps,
                        (double)ri->stats.rhs_evals,
                        (double)ri->stats.jac_evals,
                        (double)ri->stats.lin_setups,
                        (double)ri->stats.err_test_fails,
                        (double)ri->stats.conv_fails,
                        (double)ri->stats.root_evals,
                        ri->wall,
                        ri->metric};
        if (!ri->done)
          for (int c = 1; c < NR; c++)
            v[c] = NAN;
        memcpy(rt + k * NR, v, sizeof v);
        char an[64];
        snprintf(an, sizeof an, "status_%s", k == 0 ? "nominal" : k == 1 ? "lo" : k == 2 ? "hi" : "fine");
        PC_TRY(pc_store_attr_str(st, path, an, !ri->done ? "not run" : ri->ok ? "ok" : ri->msg));
      }
      char tp[600];
      snprintf(tp, sizeof tp, "%s/runs", path);
      PC_TRY(pc_store_write_table(st, tp, NR, rc, ru, CPL_NRUN, rt));
      PC_TRY(pc_store_attr_str(st, tp, "rows", "nominal; -1 sigma; +1 sigma; rtol/10 (NAN: not run)"));
    }
    if (isfinite(x->int_err)) PC_TRY(pc_store_attr_double(st, path, "integration_error", x->int_err));
    if (!x->ok) continue;
    const cpl_ode_stats *sst = &x->res.stats;
    PC_TRY(pc_store_attr_long(st, path, "cvode_steps", sst->steps));
    PC_TRY(pc_store_attr_long(st, path, "cvode_rhs_evals", sst->rhs_evals));
    PC_TRY(pc_store_attr_long(st, path, "cvode_jac_evals", sst->jac_evals));
    PC_TRY(pc_store_attr_long(st, path, "cvode_lin_setups", sst->lin_setups));
    PC_TRY(pc_store_attr_long(st, path, "cvode_err_test_fails", sst->err_test_fails));
    PC_TRY(pc_store_attr_long(st, path, "cvode_conv_fails", sst->conv_fails));
    PC_TRY(pc_store_attr_long(st, path, "cvode_root_evals", sst->root_evals));
    PC_TRY(pc_store_attr_long(st, path, "rhs_out_of_domain", sst->rhs_recoverable));
    PC_TRY(pc_store_attr_long(st, path, "nstate", x->res.nstate));
    PC_TRY(pc_store_attr_double(st, path, "wall_s", x->res.wall));
    PC_TRY(pc_store_attr_double(st, path, "initial_width_m", x->res.w0));
    if (x->res.ntraj > 0) {
      char tp[600];
      snprintf(tp, sizeof tp, "%s/trajectory", path);
      PC_TRY(pc_store_write_table(st, tp, CPL_TRAJ_NCOL, cpl_traj_cols, cpl_traj_units, x->res.ntraj,
                                  x->res.traj));
    }
  }
  return PC_OK;
}

/* ---- conductivity tables ---- */

pc_status cpl_table_run(pc_ctx *ctx, const cpl_model_params *p, const cpl_response *resp,
                        const cpl_table_opts *t, const cpl_proppant *c, int n, double *cond, double *perm)
{
  int ns = t->stresses.n, nt = t->times.n;
  pc_status first = PC_OK;
  char firstmsg[PC_MSG_MAX] = "";
  for (int it = 0; it < nt; it++)
    for (int is = 0; is < ns; is++)
      for (int ic = 0; ic < n; ic++) {
        size_t k = ((size_t)it * ns + is) * n + ic;
        cond[k] = perm[k] = NAN;
        if (pc_ctx_interrupted(ctx)) return pc_raise(ctx, PC_ERR_INTERRUPTED, "table interrupted");
        /* Lab conditions: constant closure stress and temperature for the whole time. */
        cpl_model_params q = *p;
        q.on[CPL_MECH_PORO] = q.on[CPL_MECH_THERMAL] = 0;
        q.shmin0 = t->stresses.v[is];
        q.p0 = 0;
        q.T_res = t->temperature;
        q.concentration = t->concentration;
        q.nphases = 1;
        q.phases[0] = (cpl_phase){"lab", t->times.v[it], 0, t->temperature};
        q.life = t->times.v[it];
        q.threshold = 0;
        q.ntraj = 0;
        cpl_model *m = NULL;
        cpl_result r;
        memset(&r, 0, sizeof r);
        pc_status s = cpl_model_create(ctx, &q, &c[ic], resp, &m);
        if (s == PC_OK) s = cpl_model_run(m, &r);
        cpl_model_destroy(&m);
        if (s == PC_ERR_NOMEM || s == PC_ERR_INTERRUPTED) return s;
        if (s != PC_OK) {
          if (first == PC_OK) {
            first = s;
            snprintf(firstmsg, sizeof firstmsg, "%s", ctx->msg);
          }
          pc_ctx_clear(ctx);
        } else {
          cond[k] = r.cond_end;
          if (r.ntraj > 0) { /* the last trajectory row is the end state */
            const double *row = r.traj + (r.ntraj - 1) * CPL_TRAJ_NCOL;
            perm[k] = row[11];
          }
        }
        cpl_result_free(ctx, &r);
      }
  if (first != PC_OK) pc_raise(ctx, first, "%s", firstmsg);
  return PC_OK;
}

static void table_block(FILE *out, cpl_format fmt, const cpl_table_opts *t, const cpl_proppant *c, int n,
                        const double *v, int it, double scale, const char *what, const char *response_name)
{
  const char *sep = fmt == CPL_FMT_CSV ? "," : fmt == CPL_FMT_MARKDOWN ? " | " : "  ";
  double th = t->times.v[it];
  char tt[32];
  fmt_time(tt, sizeof tt, th);
  if (fmt != CPL_FMT_CSV)
    fprintf(out, "%s%s after %s at %.4g degC, %.3g lb/ft^2%s\n%s(pack response: %s)\n%s",
            fmt == CPL_FMT_MARKDOWN ? "\n**" : "\n# ", what, tt, t->temperature - 273.15,
            t->concentration / 4.882428, fmt == CPL_FMT_MARKDOWN ? "**" : "",
            fmt == CPL_FMT_MARKDOWN ? "\n" : "# ", response_name, fmt == CPL_FMT_MARKDOWN ? "\n| " : "");
  else
    fprintf(out, "# %s after %s\n", what, tt);
  fprintf(out, fmt == CPL_FMT_TEXT ? "%9s%s%7s" : "%s%s%s", "psi", sep, "MPa");
  /* each column as wide as its full name: cutting names at 12 characters made
   * "intermediate ceramic 20/40" and "... 40/70" look alike */
  int wcol[CPL_MAX_CAND];
  for (int ic = 0; ic < n && ic < CPL_MAX_CAND; ic++) {
    int w = (int)strlen(c[ic].name);
    wcol[ic] = w > 12 ? w : 12;
  }
  for (int ic = 0; ic < n; ic++) {
    if (fmt == CPL_FMT_TEXT)
      fprintf(out, "%s%*s", sep, wcol[ic], c[ic].name);
    else
      fprintf(out, "%s%s", sep, c[ic].name);
  }
  if (fmt == CPL_FMT_MARKDOWN) {
    fputs(" |\n|", out);
    for (int ic = 0; ic < n + 2; ic++)
      fputs("---:|", out);
  }
  fputc('\n', out);
  for (int is = 0; is < t->stresses.n; is++) {
    double s = t->stresses.v[is];
    if (fmt == CPL_FMT_MARKDOWN) fputs("| ", out);
    fprintf(out, fmt == CPL_FMT_TEXT ? "%9.0f%s%7.1f" : "%.0f%s%.1f", s / PC_PSI, sep, s / PC_MPA);
    for (int ic = 0; ic < n; ic++) {
      double x = v[((size_t)it * t->stresses.n + is) * n + ic];
      if (fmt != CPL_FMT_TEXT)
        fprintf(out, isfinite(x) ? "%s%.5g" : "%s", sep, x / scale);
      else if (isfinite(x))
        fprintf(out, "%s%*.4g", sep, wcol[ic], x / scale);
      else
        fprintf(out, "%s%*s", sep, wcol[ic], "-");
    }
    if (fmt == CPL_FMT_MARKDOWN) fputs(" |", out);
    fputc('\n', out);
  }
}

void cpl_table_print(FILE *out, cpl_format fmt, const cpl_table_opts *t, const cpl_proppant *c, int n,
                     const double *cond, const double *perm, const char *response_name)
{
  for (int it = 0; it < t->times.n; it++) {
    table_block(out, fmt, t, c, n, cond, it, PC_MDFT, "Conductivity, md ft,", response_name);
    table_block(out, fmt, t, c, n, perm, it, PC_DARCY, "Pack permeability, darcy,", response_name);
  }
}

pc_status cpl_table_write(pc_store *st, const char *group, const cpl_table_opts *t, const cpl_proppant *c,
                          int n, const double *cond, const double *perm)
{
  pc_ctx *ctx = pc_store_ctx(st);
  PC_TRY(pc_store_group(st, group));
  int nc = 2 + n;
  const char **cols = pc_calloc(ctx, (size_t)nc, sizeof(char *));
  const char **units = pc_calloc(ctx, (size_t)nc, sizeof(char *));
  double *tab = pc_calloc(ctx, (size_t)t->stresses.n * nc, sizeof(double));
  pc_status s = PC_OK;
  if (!cols || !units || !tab) {
    s = PC_ERR_NOMEM;
    goto out;
  }
  cols[0] = "closure_stress";
  units[0] = "Pa";
  cols[1] = "closure_stress_psi";
  units[1] = "psi";
  for (int ic = 0; ic < n; ic++)
    cols[2 + ic] = c[ic].name;
  for (int pass = 0; pass < 2 && s == PC_OK; pass++)
    for (int it = 0; it < t->times.n && s == PC_OK; it++) {
      const double *v = pass ? perm : cond;
      for (int ic = 0; ic < n; ic++)
        units[2 + ic] = pass ? "m^2" : "m^3";
      for (int is = 0; is < t->stresses.n; is++) {
        tab[(size_t)is * nc] = t->stresses.v[is];
        tab[(size_t)is * nc + 1] = t->stresses.v[is] / PC_PSI;
        for (int ic = 0; ic < n; ic++)
          tab[(size_t)is * nc + 2 + ic] = v[((size_t)it * t->stresses.n + is) * n + ic];
      }
      char path[512];
      snprintf(path, sizeof path, "%s/%s_t%d", group, pass ? "permeability" : "conductivity", it);
      s = pc_store_write_table(st, path, nc, cols, units, (size_t)t->stresses.n, tab);
      if (s == PC_OK) s = pc_store_attr_double(st, path, "time_s", t->times.v[it]);
      if (s == PC_OK) s = pc_store_attr_double(st, path, "temperature_K", t->temperature);
      if (s == PC_OK) s = pc_store_attr_double(st, path, "concentration_kg_per_m2", t->concentration);
    }
out:
  pc_free(ctx, cols, (size_t)nc * sizeof(char *));
  pc_free(ctx, units, (size_t)nc * sizeof(char *));
  pc_free(ctx, tab, (size_t)t->stresses.n * nc * sizeof(double));
  return s;
}

/* ---- design: candidates x concentrations, prices ---- */

/* "0.5", "1", "2.25": a concentration in lb/ft^2 for a candidate's name. */
static void conc_label(char *buf, size_t n, double kg_m2)
{
  snprintf(buf, n, "%.3g lb/ft^2", kg_m2 / PC_LBFT2);
}

void cpl_study_design(pc_cfg *cfg, cpl_study *s)
{
  for (int i = 0; i < CPL_MAX_CAND; i++) {
    s->cand_conc[i] = s->model.concentration;
    s->cand_price[i] = NAN;
  }
  /* prices per type: {TYPE: {usd_per_lb: X, source: "..."}} */
  double price[NTYPES];
  for (int t = 0; t < NTYPES; t++)
    price[t] = NAN;
  const pc_node *pr = pc_cfg_get(cfg, NULL, "candidates.prices");
  if (pr && pc_node_kind(pr) != PC_NODE_MAP)
    pc_cfg_error(cfg, pr, "candidates.prices",
                 "expected a map of proppant type -> {usd_per_lb: NUMBER, source: TEXT}");
  else if (pr) {
    typedef struct {
      double usd_per_lb;
      char source[PC_STR_MAX];
    } price_cfg;
    static const pc_key keys[] = {
        {"usd_per_lb", PC_KEY_REAL, NULL, 1e-6, 1e4, NULL, offsetof(price_cfg, usd_per_lb), NULL,
         "price in US dollars per lb of proppant (currency is not a unit: the number is USD/lb)"},
        {"source", PC_KEY_STRING, NULL, 0, 0, NULL, offsetof(price_cfg, source), NULL,
         "where the price comes from, or 'assumed'"},
    };
    static const pc_schema ps = {"price", keys, sizeof keys / sizeof keys[0]};
    for (int i = 0; i < pc_node_len(pr); i++) {
      const char *ty = pc_node_key(pr, i);
      char label[128];
      snprintf(label, sizeof label, "candidates.prices.%.60s", ty ? ty : "?");
      int it = -1;
      for (int t = 0; t < NTYPES && ty; t++)
        if (strcmp(ptypes[t].type, ty) == 0) it = t;
      if (it < 0) {
        pc_cfg_error(
            cfg, pc_node_item(pr, i), label,
            "a price for an unknown proppant type '%s' (allowed: white_sand, resin_coated_sand, lwc, "
            "intermediate_ceramic, bauxite)",
            ty ? ty : "?");
        pc_node_mark_used(cfg, pc_node_item(pr, i));
        continue;
      }
      price_cfg c;
      memset(&c, 0, sizeof c);
      if (pc_cfg_resolve_node(cfg, &ps, pc_node_item(pr, i), label, &c) == PC_OK) price[it] = c.usd_per_lb;
    }
  }
  for (int i = 0; i < s->ncand && i < CPL_MAX_CAND; i++)
    for (int t = 0; t < NTYPES; t++)
      if (strcmp(ptypes[t].type, s->cand[i].type) == 0) s->cand_price[i] = price[t];
  /* concentrations: every candidate at each of them, product-major */
  int nc = s->concentrations.n;
  if (nc == 0) return;
  const pc_node *cn = pc_cfg_get(cfg, NULL, "candidates.concentrations");
  const pc_node *kn = pc_cfg_get(cfg, NULL, "kind");
  const char *kind = kn ? pc_node_scalar(kn) : NULL;
  if (kind && strcmp(kind, PC_KIND_TABLE) == 0) { /* a table has one concentration: table.concentration */
    pc_cfg_error(cfg, cn, "candidates.concentrations",
                 "is for kind: rank (a conductivity table is taken at table.concentration)");
    return;
  }
  if (nc > CPL_MAX_CONC) {
    pc_cfg_error(cfg, cn, "candidates.concentrations", "%d concentrations (allowed: 1 to %d)", nc,
                 CPL_MAX_CONC);
    return;
  }
  if (s->ncand * nc > CPL_MAX_CAND) {
    pc_cfg_error(cfg, cn, "candidates.concentrations",
                 "%d candidates x %d concentrations = %d candidates to rank (allowed: at most %d; give fewer "
                 "types, meshes "
                 "or concentrations)",
                 s->ncand, nc, s->ncand * nc, CPL_MAX_CAND);
    return;
  }
  /* in place, from the end: candidate i's rows i*nc.. lie at or after i, and
   * the candidates before i are not yet read */
  for (int i = s->ncand - 1; i >= 0; i--) {
    cpl_proppant src = s->cand[i];
    double pri = s->cand_price[i];
    for (int j = nc - 1; j >= 0; j--) {
      int d = i * nc + j;
      char lab[32];
      conc_label(lab, sizeof lab, s->concentrations.v[j]);
      s->cand[d] = src;
      snprintf(s->cand[d].name, sizeof s->cand[d].name, "%.*s @ %s", (int)(sizeof src.name - sizeof lab - 4),
               src.name, lab);
      s->cand_conc[d] = s->concentrations.v[j];
      s->cand_price[d] = pri;
    }
  }
  s->ncand *= nc;
}

/* ---- the ranking under uncertainty ---- */

/* The DEM seed-to-seed scatter as a response: the surrogate's answer with K
 * moved by z x (the seed scatter of K/K0 in the query's stress band) / (K/K0),
 * floored like the response error's z (cpl_model.c). The scatter is what
 * `fit` measured between seeds of the same grid point. */
typedef struct {
  const sur_model *m;
  double z;
} seed_resp;

static int response_seeded(void *ud, const cpl_proppant *pp, double stress, double sigma0,
                           cpl_pack_state *out)
{
  const seed_resp *w = ud;
  int rc = cpl_response_surrogate((void *)w->m, pp, stress, sigma0, out);
  if (rc != 0 || w->z == 0) return rc;
  sur_point pt = {pp->diameter, sigma0, pp->weibull_m};
  sur_answer a;
  if (sur_query(w->m, &pt, stress, &a) != PC_OK || !(a.k_ratio > 0)) return 1;
  int b = 0;
  while (b < SUR_NBANDS - 1 && stress >= sur_band_edges[b + 1])
    b++;
  const sur_err_cell *sc = sur_model_seed_scatter(w->m);
  double rel = sc && sc[b].n > 0 && isfinite(sc[b].rmse[SUR_Q_K]) ? sc[b].rmse[SUR_Q_K] / a.k_ratio : 0;
  /* multiplicative, as the response's own error (cpl_model.c): K exp(z ln(1 + rel)); until
   * 2026-12-17 K (1 + z rel) held at 1e-3 K, a floor that was no physics */
  out->permeability *= exp(w->z * log1p(rel));
  return 0;
}

void cpl_uq_result_free(pc_ctx *ctx, cpl_uq_result *r)
{
  size_t nr = (size_t)r->nrows, nc = (size_t)r->ncand, d = (size_t)r->d;
  pc_free(ctx, r->x, nr * (size_t)r->dx * sizeof *r->x);
  pc_free(ctx, r->f, nr * nc * sizeof *r->f);
  pc_free(ctx, r->fd, nr * nc * sizeof *r->fd);
  pc_free(ctx, r->row_failed, nr * sizeof *r->row_failed);
  pc_free(ctx, r->row_msg, nr * sizeof *r->row_msg);
  pc_free(ctx, r->pgt, nc * nc * sizeof *r->pgt);
  pc_free(ctx, r->order, nc * sizeof *r->order);
  pc_free(ctx, r->sobol, (nc + 1) * d * sizeof *r->sobol);
  pc_free(ctx, r->sobol_var, (nc + 1) * sizeof *r->sobol_var);
  memset(r, 0, sizeof *r);
}

/* a better than b in one sample: larger metric, ties by name (as the ranking) */
static int uq_better(double fa, double fb, const char *na, const char *nb)
{
  return fa > fb || (fa == fb && strcmp(na, nb) < 0);
}

static void uq_stats(pc_ctx *ctx, const cpl_study *s, cpl_rank_entry *e, cpl_uq_result *r, double *tmp,
                     double *tmp2)
{
  int nc = r->ncand, d = r->d;
  long n2 = 2 * r->n;
  /* complete rows of A and B: every candidate ran (ranks need them all) */
  r->ncomplete = 0;
  for (long j = 0; j < n2; j++)
    r->ncomplete += r->row_failed[j] == 0;
  for (int c = 0; c < nc; c++) {
    cpl_rank_entry *x = &e[c];
    x->uq = 1;
    for (long j = 0; j < n2; j++)
      tmp[j] = r->f[j * nc + c];
    x->uq_p05 = cpl_uq_percentile(tmp, n2, 0.05);
    x->uq_med = cpl_uq_percentile(tmp, n2, 0.5);
    x->uq_p95 = cpl_uq_percentile(tmp, n2, 0.95);
    for (long j = 0; j < n2; j++)
      tmp[j] = r->fd[j * nc + c];
    x->uq_d_p05 = cpl_uq_percentile(tmp, n2, 0.05);
    x->uq_d_med = cpl_uq_percentile(tmp, n2, 0.5);
    x->uq_d_p95 = cpl_uq_percentile(tmp, n2, 0.95);
    long k = 0, best = 0;
    for (long j = 0; j < n2; j++) {
      if (r->row_failed[j]) continue;
      const double *row = r->f + j * nc;
      int rk = 1;
      for (int c2 = 0; c2 < nc; c2++)
        if (c2 != c && uq_better(row[c2], row[c], s->cand[c2].name, s->cand[c].name)) rk++;
      best += rk == 1;
      tmp2[k++] = rk;
    }
    x->uq_pbest = k > 0 ? (double)best / k : NAN;
    x->uq_rank_p05 = cpl_uq_percentile(tmp2, k, 0.05);
    x->uq_rank_med = cpl_uq_percentile(tmp2, k, 0.5);
    x->uq_rank_p95 = cpl_uq_percentile(tmp2, k, 0.95);
    for (int c2 = 0; c2 < nc; c2++) {
      long gt = 0;
      for (long j = 0; j < n2; j++)
        if (!r->row_failed[j]) gt += r->f[j * nc + c] > r->f[j * nc + c2];
      r->pgt[(size_t)c * nc + c2] = r->ncomplete > 0 ? (double)gt / r->ncomplete : NAN;
    }
    for (int t = 0; t < 3; t++) {
      x->uq_top[t] = -1;
      x->uq_top_st[t] = NAN;
      x->uq_top_key[t][0] = '\0';
    }
  }
  /* order by median, best first (no median: last, by name) */
  r->norder = 0;
  for (int c = 0; c < nc; c++)
    r->order[c] = c;
  for (int i = 1; i < nc; i++) {
    int v = r->order[i], j = i - 1;
    while (j >= 0) {
      const cpl_rank_entry *a = &e[r->order[j]], *b = &e[v];
      int a_ok = !isnan(a->uq_med), b_ok = !isnan(b->uq_med);
      int b_first = b_ok && (!a_ok || uq_better(b->uq_med, a->uq_med, b->pp.name, a->pp.name));
      if (!b_ok && !a_ok) b_first = strcmp(b->pp.name, a->pp.name) < 0;
      if (!b_first) break;
      r->order[j + 1] = r->order[j];
      j--;
    }
    r->order[j + 1] = v;
  }
  for (int c = 0; c < nc; c++)
    r->norder += !isnan(e[c].uq_med);
  if (!r->sobol) return;
  /* Sobol' indices: each candidate, then the difference of the top two */
  long n = r->n;
  double *fA = tmp, *fB = tmp + n, *fAB = tmp2;
  for (int c = 0; c <= nc; c++) {
    if (c == nc && r->norder < 2) break;
    int c0 = c < nc ? c : r->order[0], c1 = r->order[1];
    for (long row = 0; row < r->nrows; row++) {
      double v = r->f[row * nc + c0];
      if (c == nc) v -= r->f[row * nc + c1];
      if (row < n)
        fA[row] = v;
      else if (row < 2 * n)
        fB[row - n] = v;
      else
        fAB[row - 2 * n] = v;
    }
    if (cpl_uq_sobol(ctx, d, n, fA, fB, fAB, s->uq.bootstrap, (unsigned long)s->uq.seed + 7919u * (unsigned)c,
                     r->sobol + (size_t)c * d, &r->sobol_var[c]) != PC_OK) {
      pc_ctx_clear(ctx); /* out of memory for the bootstrap: the indices are NAN, said in the table */
      for (int i = 0; i < d; i++)
        r->sobol[(size_t)c * d + i] = (cpl_sobol_index){NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, 0};
      continue;
    }
    if (c == nc) break;
    /* the three largest total indices */
    for (int t = 0; t < 3 && t < d; t++) {
      int bi = -1;
      for (int i = 0; i < d; i++) {
        double st = r->sobol[(size_t)c * d + i].ST;
        int taken = 0;
        for (int u = 0; u < t; u++)
          taken |= e[c].uq_top[u] == i;
        if (!taken && isfinite(st) && (bi < 0 || st > r->sobol[(size_t)c * d + bi].ST)) bi = i;
      }
      if (bi < 0) break;
      e[c].uq_top[t] = bi;
      e[c].uq_top_st[t] = r->sobol[(size_t)c * d + bi].ST;
      snprintf(e[c].uq_top_key[t], sizeof e[c].uq_top_key[t], "%.63s", s->uq.in[bi].key);
    }
  }
  r->have_sobol = 1;
}

pc_status cpl_uq_rank_run(pc_ctx *ctx, pc_cfg *cfg, const cpl_study *s, const cpl_response *resp,
                          const sur_model *sm, cpl_rank_entry *e, int quiet, cpl_uq_result *r)
{
  memset(r, 0, sizeof *r);
  const cpl_uq_spec *uq = &s->uq;
  int d = uq->n, nc = s->ncand;
  long n = uq->samples;
  int off[CPL_UQ_MAX_INPUTS];
  int dx = cpl_uq_columns(uq, nc, off);
  r->d = d;
  r->dx = dx;
  r->ncand = nc;
  r->n = n;
  r->nrows = n * (2 + (uq->sensitivity ? d : 0));
  size_t nr = (size_t)r->nrows;
  double t0 = pc_now();
  double *u = pc_malloc(ctx, (size_t)n * 2 * dx * sizeof *u);
  long ntmp = r->nrows > 2 * n ? r->nrows : 2 * n;
  double *tmp = pc_malloc(ctx, (size_t)ntmp * sizeof *tmp),
         *tmp2 = pc_malloc(ctx, (size_t)ntmp * sizeof *tmp2);
  cpl_study *q = pc_malloc(ctx, sizeof *q);
  r->x = pc_malloc(ctx, nr * dx * sizeof *r->x);
  r->f = pc_malloc(ctx, nr * nc * sizeof *r->f);
  r->fd = pc_malloc(ctx, nr * nc * sizeof *r->fd);
  r->row_failed = pc_calloc(ctx, nr, sizeof *r->row_failed);
  r->row_msg = pc_calloc(ctx, nr, sizeof *r->row_msg);
  r->pgt = pc_malloc(ctx, (size_t)nc * nc * sizeof *r->pgt);
  r->order = pc_malloc(ctx, (size_t)nc * sizeof *r->order);
  if (uq->sensitivity) {
    r->sobol = pc_calloc(ctx, (size_t)(nc + 1) * d, sizeof *r->sobol);
    r->sobol_var = pc_malloc(ctx, (size_t)(nc + 1) * sizeof *r->sobol_var);
  }
  pc_status st = PC_OK;
  if (!u || !tmp || !tmp2 || !q || !r->x || !r->f || !r->fd || !r->row_failed || !r->row_msg || !r->pgt ||
      !r->order || (uq->sensitivity && (!r->sobol || !r->sobol_var))) {
    st = pc_raise(ctx, PC_ERR_NOMEM, "uncertainty: %ld samples x %d candidates", r->nrows, nc);
    goto out;
  }
  /* A and B side by side: 2d columns of one design */
  st = cpl_uq_design(ctx, uq->method, 2 * dx, n, (unsigned long)uq->seed, u);
  if (st != PC_OK) goto out;
  for (size_t row = 0; row < nr; row++) {
    long j = (long)(row % (size_t)n), blk = (long)(row / (size_t)n); /* 0 A, 1 B, 2 + i AB_i */
    for (int i = 0; i < d; i++) {
      /* an input drawn per candidate is a group: its columns move together */
      int from_b = blk == 1 || (blk >= 2 && blk - 2 == i);
      int w = (i + 1 < d ? off[i + 1] : dx) - off[i];
      for (int k = off[i]; k < off[i] + w; k++)
        r->x[row * dx + k] = cpl_uq_quantile(&uq->in[i], u[(size_t)j * 2 * dx + (from_b ? dx : 0) + k]);
    }
  }
  for (size_t k = 0; k < nr * nc; k++)
    r->f[k] = r->fd[k] = NAN;
  if (sm) { /* is there a measured seed scatter for response.z_seed to act on? */
    const sur_err_cell *sc = sur_model_seed_scatter(sm);
    for (int b = 0; sc && b < SUR_NBANDS; b++)
      r->seed_scatter |= sc[b].n > 0 && sc[b].rmse[SUR_Q_K] > 0;
  }
  pc_progress prog;
  pc_progress_init(&prog, quiet);
  cpl_rank_opts o = s->rank;
  o.bounds = o.error_estimate = 0;
  for (size_t row = 0; row < nr; row++) {
    if (pc_ctx_interrupted(ctx)) {
      st = pc_raise(ctx, PC_ERR_INTERRUPTED, "sampling interrupted after %zu of %zu samples", row, nr);
      r->interrupted = 1;
      break;
    }
    pc_progress_update(&prog, "uncertainty: sample %zu/%zu", row + 1, nr);
    pc_status ss = cpl_study_sample(cfg, uq, r->x + row * dx, nc, q);
    if (ss == PC_ERR_NOMEM) {
      st = ss;
      break;
    }
    if (ss != PC_OK || q->ncand != nc) {
      /* every candidate of the row failed: the sampled config itself */
      r->row_failed[row] = nc;
      r->nruns += nc;
      r->nfailed += nc;
      for (int c = 0; c < nc; c++)
        e[c].uq_nfailed++;
      snprintf(r->row_msg[row], sizeof r->row_msg[row], "%.255s",
               ss != PC_OK ? ctx->msg : "the sampled config has another number of candidates");
      pc_ctx_clear(ctx);
      continue;
    }
    for (int c = 0; c < nc; c++) {
      cpl_response rr = *resp;
      seed_resp sr = {sm, q->cand_seed_z[c]};
      if (resp->fn == cpl_response_analytic)
        rr.ud = &q->analytic; /* the sample's response.* keys */
      else if (sm && sr.z != 0) {
        rr.fn = response_seeded;
        rr.ud = &sr;
      }
      cpl_result res;
      cpl_run_info info;
      double darcy = NAN;
      double conc = q->cand_conc[c] > 0 ? q->cand_conc[c] : q->model.concentration;
      pc_status rs = run_one(ctx, &q->model, &q->cand[c], &rr, q->cand_z[c], 0, q->model.rtol, &o, conc, &res,
                             &info, NULL, &darcy);
      cpl_result_free(ctx, &res);
      r->nruns++;
      if (rs == PC_ERR_NOMEM || rs == PC_ERR_INTERRUPTED) {
        st = rs;
        r->interrupted = rs == PC_ERR_INTERRUPTED;
        break;
      }
      if (rs != PC_OK) {
        r->nfailed++;
        e[c].uq_nfailed++;
        if (r->row_failed[row]++ == 0)
          snprintf(r->row_msg[row], sizeof r->row_msg[row], "%.60s: %.190s", q->cand[c].name, info.msg);
        pc_ctx_clear(ctx);
        continue;
      }
      r->f[row * nc + c] = info.metric;
      r->fd[row * nc + c] = darcy;
    }
    if (st != PC_OK) break;
  }
  for (size_t row = 0; row < nr; row++)
    r->rows_failed += r->row_failed[row] > 0;
  r->wall = pc_now() - t0;
  pc_progress_done(&prog, "uncertainty: %ld samples x %d candidates, %ld runs failed", r->nrows, nc,
                   r->nfailed);
  if (st == PC_OK) uq_stats(ctx, s, e, r, tmp, tmp2);
out:
  pc_free(ctx, u, (size_t)n * 2 * dx * sizeof *u);
  pc_free(ctx, tmp, (size_t)ntmp * sizeof *tmp);
  pc_free(ctx, tmp2, (size_t)ntmp * sizeof *tmp2);
  pc_free(ctx, q, sizeof *q);
  return st;
}

/* An input's distribution in its own unit, for the tables. */
static void uq_dist_text(char *buf, size_t n, const cpl_uq_input *in)
{
  const char *u = in->unit;
  double sc = 1;
  char du[32];
  snprintf(du, sizeof du, "%s", u);
  /* the units the configs are written in */
  if (strcmp(u, "Pa") == 0)
    sc = fabs(in->a) >= 1e9 ? 1e9 : 1e6, snprintf(du, sizeof du, sc == 1e9 ? "GPa" : "MPa");
  if (strcmp(u, "s") == 0 && in->a >= PC_DAY) sc = PC_DAY, snprintf(du, sizeof du, "d");
  if (strcmp(u, "s") == 0 && in->a < PC_DAY) sc = 3600, snprintf(du, sizeof du, "h");
  int is_T = strcmp(u, "K") == 0;
  double off = 0;
  if (is_T && in->dist != CPL_DIST_NORMAL) off = 273.15, snprintf(du, sizeof du, "degC");
  const char *tag =
      in->target == CPL_UQ_CANDIDATE
          ? (in->per_candidate ? " x each candidate's, drawn for each candidate" : " x each candidate's")
          : (in->per_candidate ? ", drawn for each candidate" : "");
  const char *sp = du[0] ? " " : ""; /* no space before an empty unit */
  switch (in->dist) {
  case CPL_DIST_UNIFORM:
    snprintf(buf, n, "uniform %.4g-%.4g%s%s%s", in->a / sc - off, in->b / sc - off, sp, du, tag);
    break;
  case CPL_DIST_NORMAL:
    snprintf(buf, n, "normal %.4g sd %.4g%s%s%s", in->a / sc, in->b / sc, sp, du, tag);
    break;
  case CPL_DIST_LOGNORMAL:
    snprintf(buf, n, "lognormal median %.4g%s%s, sd(ln) %.3g%s", in->a / sc, sp, du, in->b, tag);
    break;
  default:
    snprintf(buf, n, "triangular %.4g-%.4g-%.4g%s%s%s", in->a / sc - off, in->c / sc - off, in->b / sc - off,
             sp, du, tag);
  }
}

static void uq_sobol_block(FILE *out, cpl_format fmt, const cpl_uq_result *r, const cpl_study *s, int c,
                           const char *title)
{
  const char *sep = fmt == CPL_FMT_MARKDOWN ? " | " : "  ";
  const cpl_sobol_index *ix = r->sobol + (size_t)c * r->d;
  fprintf(out, "%s%s%s\n", fmt == CPL_FMT_MARKDOWN ? "\n**" : "\n# ", title,
          fmt == CPL_FMT_MARKDOWN ? "**\n" : "");
  if (fmt == CPL_FMT_MARKDOWN)
    fputs("\n| input | S1 | S1 5-95 % | ST | ST 5-95 % | rows |\n|---|---:|---:|---:|---:|---:|\n", out);
  else
    fprintf(out, "%-34s%s%7s%s%17s%s%7s%s%17s%s%5s\n", "input", sep, "S1", sep, "S1 5-95 %", sep, "ST", sep,
            "ST 5-95 %", sep, "rows");
  /* largest total index first: the tornado's order */
  int idx[CPL_UQ_MAX_INPUTS];
  for (int i = 0; i < r->d; i++)
    idx[i] = i;
  for (int i = 1; i < r->d; i++) {
    int v = idx[i], j = i - 1;
    /* NAN (no rows) sorts last */
    while (j >= 0 && isfinite(ix[v].ST) && (!isfinite(ix[idx[j]].ST) || ix[v].ST > ix[idx[j]].ST)) {
      idx[j + 1] = idx[j];
      j--;
    }
    idx[j + 1] = v;
  }
  for (int k = 0; k < r->d; k++) {
    const cpl_sobol_index *x = &ix[idx[k]];
    char b1[40], b2[40];
    if (isfinite(x->S1_lo))
      snprintf(b1, sizeof b1, "[%.3f, %.3f]", x->S1_lo, x->S1_hi);
    else
      snprintf(b1, sizeof b1, "-");
    if (isfinite(x->ST_lo))
      snprintf(b2, sizeof b2, "[%.3f, %.3f]", x->ST_lo, x->ST_hi);
    else
      snprintf(b2, sizeof b2, "-");
    if (fmt == CPL_FMT_MARKDOWN)
      fprintf(out, "| %s | %.3f | %s | %.3f | %s | %ld |\n", s->uq.in[idx[k]].key, x->S1, b1, x->ST, b2,
              x->nused);
    else
      fprintf(out, "%-34s%s%7.3f%s%17s%s%7.3f%s%17s%s%5ld\n", s->uq.in[idx[k]].key, sep, x->S1, sep, b1, sep,
              x->ST, sep, b2, sep, x->nused);
  }
}

void cpl_uq_print(FILE *out, cpl_format fmt, const cpl_uq_result *r, const cpl_study *s,
                  const cpl_rank_entry *e)
{
  if (fmt == CPL_FMT_CSV || r->interrupted || !r->order)
    return; /* CSV: the columns are in cpl_rank_print's rows */
  const cpl_uq_spec *uq = &s->uq;
  const cpl_rank_opts *o = &s->rank;
  const char *cm = fmt == CPL_FMT_MARKDOWN ? "" : "# ";
  const char *sep = fmt == CPL_FMT_MARKDOWN ? " | " : "  ";
  const char *munit = o->metric == CPL_METRIC_THRESHOLD ? "y" : "md ft";
  char how[64];
  if (uq->method == CPL_UQ_SOBOL)
    snprintf(how, sizeof how, "Sobol' sequence");
  else
    snprintf(how, sizeof how, "Latin hypercube, seed %ld", uq->seed);
  fprintf(out,
          "\n%sUnder uncertainty: %ld + %ld samples (A, B: %s) of %d inputs, the same samples for every "
          "candidate (common random numbers); metric: %s%s conductivity, %s\n",
          cm, uq->samples, uq->samples, how, uq->n, cpl_metric_names[o->metric],
          cpl_rank_nondarcy(&s->model, o) ? " effective (non-Darcy)" : "", munit);
  for (int i = 0; i < uq->n; i++) {
    char dt[160];
    uq_dist_text(dt, sizeof dt, &uq->in[i]);
    fprintf(out, "%s%sinput %2d  %-34s %s%s\n", fmt == CPL_FMT_MARKDOWN && i == 0 ? "\n" : "",
            fmt == CPL_FMT_MARKDOWN ? "- " : "#   ", i + 1, uq->in[i].key, dt,
            uq->in[i].target == CPL_UQ_Z_SEED && !r->seed_scatter
                ? " (no DEM seed scatter behind this response: "
                  "no effect)"
                : "");
  }
  fprintf(out,
          "%s%smedian, [5 %%, 95 %%] over the %ld samples of A and B; C_Darcy: the same with Darcy flow; "
          "P(best): "
          "share of the %ld samples where every candidate ran in which it ranks first; rank: median [5 %%, "
          "95 %%]; "
          "drivers: the inputs with the largest total Sobol' index of its metric\n",
          fmt == CPL_FMT_MARKDOWN ? "\n" : "", cm, 2 * uq->samples, r->ncomplete);
  if (fmt == CPL_FMT_MARKDOWN) fputs("\n", out);
  int wn = 26;
  for (int c = 0; c < r->ncand; c++)
    if ((int)strlen(e[c].pp.name) > wn) wn = (int)strlen(e[c].pp.name);
  if (fmt == CPL_FMT_MARKDOWN)
    fputs(
        "| order | candidate | median | 5-95 % | C_Darcy median | P(best) | rank | failed | drivers (ST) |\n"
        "|---:|---|---:|---:|---:|---:|---:|---:|---|\n",
        out);
  else
    fprintf(out, "%-5s%s%-*s%s%9s%s%21s%s%9s%s%7s%s%13s%s%6s%s%s\n", "order", sep, wn, "candidate", sep,
            "median", sep, "[5 %, 95 %]", sep, "C_Darcy", sep, "P(best)", sep, "rank", sep, "failed", sep,
            "drivers (ST)");
  for (int k = 0; k < r->ncand; k++) {
    const cpl_rank_entry *x = &e[r->order[k]];
    char band[64], rk[48], drv[256] = "", med[32], dm[32];
    num_or(med, sizeof med, metric_display(x->uq_med, o->metric), "%.4g", "-");
    num_or(dm, sizeof dm, metric_display(x->uq_d_med, o->metric), "%.4g", "-");
    if (isfinite(x->uq_p05))
      snprintf(band, sizeof band, "[%.4g, %.4g]", metric_display(x->uq_p05, o->metric),
               metric_display(x->uq_p95, o->metric));
    else
      snprintf(band, sizeof band, "-");
    if (isfinite(x->uq_rank_med))
      snprintf(rk, sizeof rk, "%.0f [%.0f, %.0f]", x->uq_rank_med, floor(x->uq_rank_p05),
               ceil(x->uq_rank_p95));
    else
      snprintf(rk, sizeof rk, "-");
    for (int t = 0; t < 3 && x->uq_top[t] >= 0; t++) {
      size_t l = strlen(drv);
      snprintf(drv + l, sizeof drv - l, "%s%s %.2f", t ? ", " : "", x->uq_top_key[t], x->uq_top_st[t]);
    }
    if (!drv[0]) snprintf(drv, sizeof drv, "%s", r->have_sobol ? "-" : "(sensitivity off)");
    char pb[16];
    num_or(pb, sizeof pb, x->uq_pbest, "%.3f", "-");
    if (fmt == CPL_FMT_MARKDOWN)
      fprintf(out, "| %d | %s | %s | %s | %s | %s | %s | %d | %s |\n", k + 1, x->pp.name, med, band, dm, pb,
              rk, x->uq_nfailed, drv);
    else
      fprintf(out, "%-5d%s%-*s%s%9s%s%21s%s%9s%s%7s%s%13s%s%6d%s%s\n", k + 1, sep, wn, x->pp.name, sep, med,
              sep, band, sep, dm, sep, pb, sep, rk, sep, x->uq_nfailed, sep, drv);
  }
  /* neighbours in the median order: decided or not */
  fprintf(out,
          "%s%sPairs in the median order: separated when P(upper > lower) over the %ld complete samples "
          "exceeds %.3g (uncertainty.level)%s\n",
          fmt == CPL_FMT_MARKDOWN ? "\n" : "\n", cm, r->ncomplete, uq->level,
          fmt == CPL_FMT_MARKDOWN ? "\n" : "");
  for (int k = 0; k + 1 < r->norder; k++) {
    int a = r->order[k], b = r->order[k + 1];
    double p = r->pgt[(size_t)a * r->ncand + b];
    fprintf(out, "%s%s > %s: P = %.3f, %s\n", fmt == CPL_FMT_MARKDOWN ? "- " : "  ", e[a].pp.name,
            e[b].pp.name, p, p > uq->level ? "separated" : "NOT separated");
  }
  if (r->have_sobol && r->norder >= 1) {
    char t[300];
    snprintf(t, sizeof t,
             "Sobol' indices of the leading candidate's metric (%s; first order S1: Saltelli 2010, total "
             "ST: Jansen; 5-95 %% of %ld bootstrap resamples)",
             e[r->order[0]].pp.name, uq->bootstrap);
    uq_sobol_block(out, fmt, r, s, r->order[0], t);
    if (r->norder >= 2) {
      snprintf(t, sizeof t, "Sobol' indices of the difference %s - %s (what decides the top two)",
               e[r->order[0]].pp.name, e[r->order[1]].pp.name);
      uq_sobol_block(out, fmt, r, s, r->ncand, t);
    }
  }
  fprintf(out,
          "%s%ssampling cost: %ld samples x %d candidates = %ld integrations in %.3g s (%.3g ms each); %ld "
          "failed, in %ld of the samples\n",
          fmt == CPL_FMT_MARKDOWN ? "\n" : "", cm, r->nrows, r->ncand, r->nruns, r->wall,
          r->nruns > 0 ? 1e3 * r->wall / r->nruns : 0.0, r->nfailed, r->rows_failed);
  for (long row = 0, shown = 0; row < r->nrows && shown < 3; row++)
    if (r->row_msg[row][0]) {
      fprintf(out, "%s  failed in sample %ld: %s\n", cm, row, r->row_msg[row]);
      shown++;
    }
}

pc_status cpl_uq_write(pc_store *st, const char *group, const cpl_uq_result *r, const cpl_study *s,
                       const cpl_rank_entry *e)
{
  pc_ctx *ctx = pc_store_ctx(st);
  const cpl_uq_spec *uq = &s->uq;
  int d = r->d, nc = r->ncand;
  char path[600];
  PC_TRY(pc_store_group(st, group));
  PC_TRY(pc_store_attr_long(st, group, "samples", uq->samples));
  PC_TRY(pc_store_attr_str(st, group, "method", uq->method == CPL_UQ_SOBOL ? "sobol" : "lhs"));
  PC_TRY(pc_store_attr_long(st, group, "seed", uq->seed));
  PC_TRY(pc_store_attr_double(st, group, "level", uq->level));
  PC_TRY(pc_store_attr_long(st, group, "rows", r->nrows));
  PC_TRY(pc_store_attr_long(st, group, "runs", r->nruns));
  PC_TRY(pc_store_attr_long(st, group, "runs_failed", r->nfailed));
  PC_TRY(pc_store_attr_long(st, group, "samples_failed", r->rows_failed));
  PC_TRY(pc_store_attr_long(st, group, "complete_samples", r->ncomplete));
  PC_TRY(pc_store_attr_double(st, group, "wall_s", r->wall));
  PC_TRY(pc_store_attr_str(st, group, "metric", cpl_metric_names[s->rank.metric]));
  PC_TRY(pc_store_attr_str(
      st, group, "rows_are",
      "A (samples rows), B (samples rows), then AB_i for each input i (A with column i from B)"));
  PC_TRY(pc_store_attr_str(st, group, "status",
                           r->interrupted ? "interrupted"
                           : r->nfailed   ? "runs failed"
                                          : "ok"));
  /* inputs: names as a string list, distributions as a table */
  {
    const char *keys[CPL_UQ_MAX_INPUTS], *dists[CPL_UQ_MAX_INPUTS], *units[CPL_UQ_MAX_INPUTS];
    double t[CPL_UQ_MAX_INPUTS * 6];
    for (int i = 0; i < d; i++) {
      keys[i] = uq->in[i].key;
      dists[i] = cpl_dist_names[uq->in[i].dist];
      units[i] = uq->in[i].unit[0] ? uq->in[i].unit : "-";
      double v[6] = {uq->in[i].dist, uq->in[i].a, uq->in[i].b, uq->in[i].c, uq->in[i].lo, uq->in[i].hi};
      memcpy(t + i * 6, v, sizeof v);
    }
    PC_TRY(pc_store_attr_strs(st, group, "input_keys", d, keys));
    PC_TRY(pc_store_attr_strs(st, group, "input_dists", d, dists));
    PC_TRY(pc_store_attr_strs(st, group, "input_units", d, units));
    static const char *const ic[6] = {"dist", "a", "b", "c", "lo", "hi"};
    static const char *const iu[6] = {"-", "SI", "SI", "SI", "SI", "SI"};
    snprintf(path, sizeof path, "%s/inputs", group);
    PC_TRY(pc_store_write_table(st, path, 6, ic, iu, (size_t)d, t));
    PC_TRY(pc_store_attr_str(st, path, "meaning",
                             "uniform: a low, b high; normal: a mean, b sd; lognormal: a median, b sd of ln; "
                             "triangular: a low, b high, c mode; lo, hi: the truncation (the key's range)"));
  }
  pc_status sst = PC_OK;
  /* the samples and every run's metric, so that any statistic can be redone */
  {
    int dx = r->dx, wc = dx > nc ? dx : nc;
    const char **cols = pc_calloc(ctx, (size_t)wc, sizeof *cols);
    const char **un = pc_calloc(ctx, (size_t)wc, sizeof *un);
    char(*names)[200] = pc_calloc(ctx, (size_t)dx, sizeof *names);
    if (!cols || !un || !names) sst = PC_ERR_NOMEM;
    /* one column per design column: "key", or "key[candidate]" for an input
     * drawn per candidate */
    for (int i = 0, k = 0; sst == PC_OK && i < d; i++)
      for (int j = 0; j < (uq->in[i].per_candidate ? nc : 1); j++, k++) {
        if (uq->in[i].per_candidate)
          snprintf(names[k], sizeof names[k], "%.127s[%.63s]", uq->in[i].key, e[j].pp.name);
        else
          snprintf(names[k], sizeof names[k], "%.127s", uq->in[i].key);
        cols[k] = names[k];
        un[k] = uq->in[i].unit[0] ? uq->in[i].unit : "-";
      }
    snprintf(path, sizeof path, "%s/design", group);
    if (sst == PC_OK) sst = pc_store_write_table(st, path, dx, cols, un, (size_t)r->nrows, r->x);
    for (int c = 0; sst == PC_OK && c < nc; c++) {
      cols[c] = e[c].pp.name;
      un[c] = s->rank.metric == CPL_METRIC_THRESHOLD ? "s" : "m^3";
    }
    snprintf(path, sizeof path, "%s/metric", group);
    if (sst == PC_OK) sst = pc_store_write_table(st, path, nc, cols, un, (size_t)r->nrows, r->f);
    snprintf(path, sizeof path, "%s/metric_darcy", group);
    if (sst == PC_OK) sst = pc_store_write_table(st, path, nc, cols, un, (size_t)r->nrows, r->fd);
    for (int c = 0; sst == PC_OK && c < nc; c++)
      un[c] = "-";
    snprintf(path, sizeof path, "%s/p_greater", group);
    if (sst == PC_OK && r->pgt && !r->interrupted)
      sst = pc_store_write_table(st, path, nc, cols, un, (size_t)nc, r->pgt);
    if (sst == PC_OK && !r->interrupted)
      sst = pc_store_attr_str(st, path, "meaning",
                              "row a, column b: P(metric of a > metric of b) over the complete samples");
    pc_free(ctx, cols, (size_t)wc * sizeof *cols);
    pc_free(ctx, un, (size_t)wc * sizeof *un);
    pc_free(ctx, names, (size_t)dx * sizeof *names);
    PC_TRY(sst);
  }
  if (r->interrupted) return PC_OK;
  /* per candidate, in the entries' order */
  {
    enum { NS = 13 };
    static const char *const sc[NS] = {"median",      "p05",    "p95",         "darcy_median", "darcy_p05",
                                       "darcy_p95",   "p_best", "rank_p05",    "rank_median",  "rank_p95",
                                       "runs_failed", "order",  "nominal_rank"};
    const char *su[NS] = {"m^3", "m^3", "m^3", "m^3", "m^3", "m^3", "-", "-", "-", "-", "-", "-", "-"};
    if (s->rank.metric == CPL_METRIC_THRESHOLD)
      for (int k = 0; k < 6; k++)
        su[k] = "s";
    double *t = pc_calloc(ctx, (size_t)nc * NS, sizeof *t);
    if (!t) return PC_ERR_NOMEM;
    for (int c = 0; c < nc; c++) {
      const cpl_rank_entry *x = &e[c];
      int ord = 0;
      for (int k = 0; k < nc; k++)
        if (r->order[k] == c) ord = k + 1;
      double v[NS] = {x->uq_med,
                      x->uq_p05,
                      x->uq_p95,
                      x->uq_d_med,
                      x->uq_d_p05,
                      x->uq_d_p95,
                      x->uq_pbest,
                      x->uq_rank_p05,
                      x->uq_rank_med,
                      x->uq_rank_p95,
                      x->uq_nfailed,
                      ord,
                      x->ok ? x->rank : NAN};
      memcpy(t + (size_t)c * NS, v, sizeof v);
    }
    snprintf(path, sizeof path, "%s/summary", group);
    sst = pc_store_write_table(st, path, NS, sc, su, (size_t)nc, t);
    pc_free(ctx, t, (size_t)nc * NS * sizeof *t);
    PC_TRY(sst);
    const char **names = pc_calloc(ctx, (size_t)nc, sizeof *names);
    if (!names) return PC_ERR_NOMEM;
    for (int c = 0; c < nc; c++)
      names[c] = e[c].pp.name;
    sst = pc_store_attr_strs(st, path, "candidates", nc, names);
    pc_free(ctx, names, (size_t)nc * sizeof *names);
    PC_TRY(sst);
  }
  if (!r->have_sobol) return PC_OK;
  /* Sobol': rows (candidate, input); candidate = nc is the difference of the top two */
  {
    enum { NI = 10 };
    static const char *const icn[NI] = {"candidate", "input",  "S1",     "ST",        "S1_p05",
                                        "S1_p95",    "ST_p05", "ST_p95", "rows_used", "variance"};
    static const char *const iun[NI] = {"-", "-", "-", "-", "-", "-", "-", "-", "-", "SI^2"};
    size_t nrow = (size_t)(nc + 1) * d;
    double *t = pc_calloc(ctx, nrow * NI, sizeof *t);
    if (!t) return PC_ERR_NOMEM;
    for (int c = 0; c <= nc; c++)
      for (int i = 0; i < d; i++) {
        const cpl_sobol_index *x = &r->sobol[(size_t)c * d + i];
        double v[NI] = {c,        i,        x->S1,    x->ST,    x->S1_lo,
                        x->S1_hi, x->ST_lo, x->ST_hi, x->nused, r->sobol_var[c]};
        memcpy(t + ((size_t)c * d + i) * NI, v, sizeof v);
      }
    snprintf(path, sizeof path, "%s/sobol", group);
    sst = pc_store_write_table(st, path, NI, icn, iun, nrow, t);
    pc_free(ctx, t, nrow * NI * sizeof *t);
    PC_TRY(sst);
    PC_TRY(pc_store_attr_str(
        st, path, "meaning",
        "candidate = index into summary's candidates; the last candidate index (= their count) is "
        "the difference order[0] - order[1] of the two with the largest medians"));
    PC_TRY(pc_store_attr_long(st, path, "lead", r->norder > 0 ? r->order[0] : -1));
    PC_TRY(pc_store_attr_long(st, path, "second", r->norder > 1 ? r->order[1] : -1));
    PC_TRY(pc_store_attr_str(st, path, "lead_name", r->norder > 0 ? e[r->order[0]].pp.name : ""));
    PC_TRY(pc_store_attr_str(st, path, "second_name", r->norder > 1 ? e[r->order[1]].pp.name : ""));
  }
  return PC_OK;
}
