/* test_model.c - the closure-stress / conductivity model against closed
 * forms: with the time-dependent mechanisms off C = K w exactly; creep
 * follows its log-time law; the poroelastic and thermal stress changes match
 * A dp and E a dT/(1-nu) f; Charles' static-fatigue law; a threshold root is
 * found at the analytic crossing time; the analytic pack response against
 * the published CARBOHSP 20/40 bauxite table (FORGE.md); the lab's 50 h
 * counted once (C(50 h) = the response's value with every time mechanism on,
 * creep continued from 50 h) and the unsourced mechanisms off by default. */
/* pc-test-cases: all_off_exact state_layout creep_log_law poroelastic_path thermal_stress corrosion_lifetime
 * root_crossing analytic_vs_carbo bad_inputs threshold_phase_jump state_checks embedment_no_recovery
 * lab_time_once lab_creep_closed_form unsourced_off creep_saturates */
#include <math.h>
#include <string.h>

#include "cpl_model.h"
#include "pc_test.h"

#define MPA  1e6
#define DAY  86400.0
#define YEAR (365.25 * DAY)

static const cpl_proppant test_pp = {"test sand", "white sand", "30/50", 0.413e-3, 38.7e6, 0.5e-3, 3.7,
                                     2650,        0.78,         82e9,    0.18,     23.5,   47.5e3, 1.0};

/* Everything off, one phase at constant fluid pressure, tight tolerance. */
static void base_params(cpl_model_params *p, double p_fluid, double duration)
{
  cpl_model_defaults(p);
  for (int i = 0; i < CPL_NMECH; i++)
    p->on[i] = 0;
  p->nphases = 1;
  p->phases[0] = (cpl_phase){"hold", duration, p_fluid, 213.7 + 273.15};
  p->life = duration;
  p->rtol = 1e-9;
  p->threshold = 0;
  p->ntraj = 40;
}

static int run(pc_ctx *ctx, const cpl_model_params *p, const cpl_proppant *pp, cpl_analytic_params *a,
               cpl_result *res)
{
  cpl_analytic_defaults(a);
  cpl_response r = {cpl_response_analytic, a, "analytic", 0};
  cpl_model *m = NULL;
  memset(res, 0, sizeof *res);
  if (cpl_model_create(ctx, p, pp, &r, &m) != PC_OK) {
    fprintf(stderr, "  create: %s\n", ctx->msg);
    return 1;
  }
  pc_status s = cpl_model_run(m, res);
  if (s != PC_OK) fprintf(stderr, "  run: %s\n", ctx->msg);
  cpl_model_destroy(&m);
  return s == PC_OK ? 0 : 1;
}

#define COL(res, i, c) ((res).traj[(size_t)(i)*CPL_TRAJ_NCOL + (c)])
enum {
  C_T = 0,
  C_PHASE,
  C_PF,
  C_PRES,
  C_TFACE,
  C_SHMIN,
  C_STRESS,
  C_SRATIO,
  C_STRAIN,
  C_EMBED,
  C_WIDTH,
  C_PERM,
  C_COND,
  C_INT
};

static int all_off_exact(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 16.25 * MPA, 3.3 * YEAR);
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run(&ctx, &p, &test_pp, &a, &res) == 0, "run");
  double stress = p.shmin0 - 16.25 * MPA;
  cpl_pack_state eq;
  CHECK(cpl_response_analytic(&a, &test_pp, stress, test_pp.sigma0, &eq) == 0, "response");
  double width = cpl_initial_width(&p, &test_pp) * (1 - eq.strain);
  double c = eq.permeability * width; /* C = K x width, exactly */
  CHECK(res.nstate == 1, "only the conductivity integral: %d states", res.nstate);
  CHECK(res.ntraj > 10, "trajectory rows %zu", res.ntraj);
  for (size_t i = 0; i < res.ntraj; i++) {
    CHECK(COL(res, i, C_COND) == c, "C = K w exactly at t = %g: %.17g vs %.17g", COL(res, i, C_T),
          COL(res, i, C_COND), c);
    CHECK(COL(res, i, C_STRESS) == stress, "constant stress");
  }
  CHECK(res.cond[0] == c && res.cond[2] == c, "report times");
  CHECK(isnan(res.cond[4]), "20 y lies past the 3.3 y life");
  CHECK_REL(res.cond_mean, c, 1e-8); /* the integral of a constant */
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* Mechanisms that are off have no state; each on adds its own. */
static int state_layout(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 20 * MPA, DAY);
  cpl_analytic_params a;
  cpl_analytic_defaults(&a);
  cpl_response r = {cpl_response_analytic, &a, "analytic", 0};
  int expect = 1;
  for (int i = 0; i < CPL_NMECH; i++) {
    const cpl_mech *mech = cpl_mech_at(i);
    CHECK(mech && cpl_mech_find(mech->name) == mech, "found by name");
    p.on[i] = 1;
    expect += mech->nstate;
    cpl_model *m = NULL;
    CHECK(cpl_model_create(&ctx, &p, &test_pp, &r, &m) == PC_OK, "%s", ctx.msg);
    CHECK(cpl_model_nstate(m) == expect, "%d states with %s on", cpl_model_nstate(m), mech->name);
    CHECK(cpl_model_state_index(m, (cpl_mech_id)i) == expect - mech->nstate, "index of %s", mech->name);
    cpl_model_destroy(&m);
    p.on[i] = 0;
    expect = 1;
  }
  CHECK(cpl_mech_find("magic") == NULL, "unknown mechanism");
  return PC_TEST_RESULT;
}

/* The pack's strain for a raw strain x (response + mechanisms), by hand
 * from docs/coupling.md: the part beyond the response's equilibrium s_eq
 * saturates at a void ratio e_fl = min(0.1, e_w/2),
 *   e = e_fl + (e_w - e_fl) exp(-(1 + e0)(x - s_eq)/(e_w - e_fl)),
 * e_w = (1 + e0)(1 - s_eq) - 1; below s_eq the strain is x. */
static double pack_strain(double x, double s_eq, double e0)
{
  if (x <= s_eq) return x;
  double e_w = (1 + e0) * (1 - s_eq) - 1, efl = fmin(0.1, 0.5 * e_w);
  double e = efl + (e_w - efl) * exp(-(1 + e0) * (x - s_eq) / (e_w - efl));
  return 1 - (1 + e) / (1 + e0);
}

/* Creep only: a first phase with the fracture held open (s' = 0), then a
 * constant stress from t1. Closed form for t > t1:
 *   e_p = e_eq (1 - exp(-(t - t1)/tau_r)),  e_c = c e_eq ln(1 + (t - t1)/tau_c). */
static int creep_log_law(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 17.3 * MPA, 2.7 * YEAR);
  p.nphases = 2;
  p.phases[0] = (cpl_phase){"open", 3600, 45 * MPA, 300 + 273.15};
  p.phases[1] = (cpl_phase){"hold", 10 * YEAR, 17.3 * MPA, 300 + 273.15};
  p.on[CPL_MECH_CREEP] = 1;
  p.creep_tau_r = 745;
  p.creep_tau_c = 5120;
  p.creep_c = 0.037;
  p.rtol = 1e-9;
  p.ntraj = 80;
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run(&ctx, &p, &test_pp, &a, &res) == 0, "run");
  cpl_pack_state eq;
  cpl_response_analytic(&a, &test_pp, p.shmin0 - 17.3 * MPA, test_pp.sigma0, &eq);
  int checked = 0, saturated = 0;
  for (size_t i = 0; i < res.ntraj; i++) {
    double t = COL(res, i, C_T);
    if (t <= 3600) {
      CHECK_ABS(COL(res, i, C_STRAIN), 0.0, 1e-12);
      continue;
    }
    double dt = t - 3600;
    double ep = eq.strain * (1 - exp(-dt / p.creep_tau_r));
    double ec = p.creep_c * eq.strain * log1p(dt / p.creep_tau_c);
    double s = pack_strain(ep + ec, eq.strain, test_pp.e0);
    CHECK(fabs(COL(res, i, C_STRAIN) - s) <= 1e-6 * s + 1e-9, "t = %g: strain %.10g, closed form %.10g", t,
          COL(res, i, C_STRAIN), s);
    if (ep + ec > eq.strain * 1.2) saturated++;
    checked++;
  }
  CHECK(checked > 40, "%d points", checked);
  CHECK(saturated > 10, "%d points well beyond the equilibrium (where the floor acts)", saturated);
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* Poroelastic only: p_r = p_f + (p0 - p_f) e^(-t/tau_p), Shmin = Shmin0 + A (p_r - p0),
 * A = a_B (1-2nu)/(1-nu). */
static int poroelastic_path(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 14.9 * MPA, 400 * DAY);
  p.on[CPL_MECH_PORO] = 1;
  p.biot = 0.47;
  p.rock_nu = 0.27;
  p.tau_p = 13.3 * DAY;
  CHECK_REL(cpl_stress_path(&p), 0.47 * (1 - 0.54) / (1 - 0.27), 1e-15);
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run(&ctx, &p, &test_pp, &a, &res) == 0, "run");
  double A = 0.47 * 0.46 / 0.73;
  for (size_t i = 0; i < res.ntraj; i++) {
    double t = COL(res, i, C_T);
    double pr = 14.9 * MPA + (p.p0 - 14.9 * MPA) * exp(-t / p.tau_p);
    double sh = p.shmin0 + A * (pr - p.p0);
    CHECK_ABS(COL(res, i, C_PRES), pr, 1e-6 * MPA);
    CHECK_ABS(COL(res, i, C_SHMIN), sh, 1e-6 * MPA);
    CHECK_ABS(COL(res, i, C_STRESS), sh - 14.9 * MPA, 1e-6 * MPA);
  }
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* Thermal only: dT = (T_f - T_res)(1 - e^(-t/tau_T)), dShmin = E a_T dT/(1-nu) f
 * (negative on cooling). With a 180 K cooling and lab expansion the faces unload. */
static int thermal_stress(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 21.1 * MPA, 2 * YEAR);
  p.on[CPL_MECH_THERMAL] = 1;
  p.T_res = 226.4 + 273.15;
  p.phases[0].T_fluid = 46.4 + 273.15;
  p.alpha_T = 7.3e-6;
  p.rock_E = 57.2e9;
  p.rock_nu = 0.285;
  p.thermal_factor = 0.37;
  p.tau_T = 41 * DAY;
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run(&ctx, &p, &test_pp, &a, &res) == 0, "run");
  int zero = 0;
  for (size_t i = 0; i < res.ntraj; i++) {
    double t = COL(res, i, C_T);
    double dT = -180.0 * (-expm1(-t / p.tau_T));
    double dS = 57.2e9 * 7.3e-6 * dT / (1 - 0.285) * 0.37;
    CHECK_ABS(COL(res, i, C_TFACE), p.T_res + dT, 1e-6);
    CHECK_ABS(COL(res, i, C_SHMIN), p.shmin0 + dS, 1e-3 * MPA * 1e-3);
    double s = fmax(0.0, p.shmin0 + dS - 21.1 * MPA);
    CHECK_ABS(COL(res, i, C_STRESS), s, 1e-6 * MPA);
    if (s == 0) zero++;
  }
  /* the full cooling unloads the pack: E a dT f/(1-nu) = 97 MPa * 0.37 > s'(0) = 21.4 MPa */
  CHECK(zero > 0, "the faces cool enough to take the load off the pack");
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* Corrosion only, constant stress and temperature: u = s^(n-2) = 1 - t/t_f,
 * t_f = t_ref (s_s/(beta s'))^n exp(Ea/R (1/T - 1/T_ref)). */
static int corrosion_lifetime(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  for (int k = 0; k < 2; k++) {
    cpl_model_params p;
    double pf = k == 0 ? 19.5 * MPA : 21.5 * MPA;
    base_params(&p, pf, 30 * YEAR);
    p.on[CPL_MECH_CORROSION] = 1;
    p.T_res = 213.7 + 273.15;
    p.sc_floor = 0.35;
    p.rtol = 1e-9;
    p.ntraj = 300;
    cpl_analytic_params a;
    cpl_result res;
    CHECK(run(&ctx, &p, &test_pp, &a, &res) == 0, "run");
    double stress = p.shmin0 - pf;
    double ss = cpl_size_strength(&test_pp, test_pp.sigma0);
    double tf = p.sc_t_ref * pow(ss / (p.sc_beta * stress), test_pp.sc_n) *
                exp(test_pp.sc_Ea / 8.314462618 * (1 / p.T_res - 1 / p.sc_T_ref));
    fprintf(stderr, "  stress %.4g MPa: lifetime %.4g d\n", stress / MPA, tf / DAY);
    CHECK(tf > 1 * DAY && tf < 30 * YEAR, "test set-up: lifetime %g s inside the run", tf);
    int checked = 0;
    for (size_t i = 0; i < res.ntraj; i++) {
      double t = COL(res, i, C_T);
      double u = 1 - t / tf;
      if (u < 0.01) {
        if (t > 1.01 * tf) CHECK_ABS(COL(res, i, C_SRATIO), p.sc_floor, 1e-3);
        continue;
      }
      double s = p.sc_floor + (1 - p.sc_floor) * pow(u, 1 / (test_pp.sc_n - 2));
      CHECK(fabs(COL(res, i, C_SRATIO) - s) <= 1e-5, "t = %g: strength ratio %.8g, Charles %.8g", t,
            COL(res, i, C_SRATIO), s);
      checked++;
    }
    CHECK(checked > 50, "%d points", checked);
    cpl_result_free(&ctx, &res);
  }
  return PC_TEST_RESULT;
}

/* Embedment only at constant stress: d(t) = d_inf - (d_inf - d_0) e^(-t/tau), with
 * d_0 the Hertz value and d_inf = factor d_0; C = K (w0 (1-e) - 2 d) crosses a
 * threshold Cth at ts = -tau ln((d_inf - ds)/(d_inf - d_0)), ds = (w0 (1-e) - Cth / K)/2. */
static int root_crossing(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 12.5 * MPA, 50 * DAY);
  p.on[CPL_MECH_EMBED] = 1;
  p.emb_factor = 7.5;
  p.emb_tau = 3.7 * DAY;
  p.rtol = 1e-8;
  cpl_proppant pp = test_pp;
  double stress = p.shmin0 - 12.5 * MPA;
  cpl_analytic_params a;
  cpl_analytic_defaults(&a);
  cpl_pack_state eq;
  cpl_response_analytic(&a, &pp, stress, pp.sigma0, &eq);
  double d0 = cpl_hertz_embedment(&p, &pp, stress), dinf = 7.5 * d0;
  double wp = cpl_initial_width(&p, &pp) * (1 - eq.strain);
  double dstar = d0 + 0.613 * (dinf - d0);
  p.threshold = eq.permeability * (wp - 2 * dstar);
  double tstar = -p.emb_tau * log((dinf - dstar) / (dinf - d0));
  cpl_result res;
  CHECK(run(&ctx, &p, &pp, &a, &res) == 0, "run");
  CHECK(isfinite(res.t_threshold), "root found");
  CHECK_REL(res.t_threshold, tstar, 1e-5);
  CHECK(res.stats.root_evals > 0, "root functions evaluated");
  /* and the embedment itself: a few um into granite (FORGE.md) */
  CHECK(d0 > 0.3e-6 && d0 < 10e-6, "Hertz embedment %g m", d0);
  cpl_result_free(&ctx, &res);
  /* never crossing: threshold below the asymptote */
  p.threshold = eq.permeability * (wp - 2 * dinf) * 0.9;
  CHECK(run(&ctx, &p, &pp, &a, &res) == 0, "run");
  CHECK(isinf(res.t_threshold), "no crossing: %g", res.t_threshold);
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* CARBOHSP 20/40 sintered bauxite (FORGE.md, 2 lb/ft^2, 250 F): pack
 * permeability 540 ... 150 D from 2,000 to 14,000 psi. The analytic response
 * is a calibrated low-fidelity estimate: each point within its stated error
 * (30 %), and the drop over the range within 20 %. */
static int analytic_vs_carbo(void)
{
  static const double psi[7] = {2000, 4000, 6000, 8000, 10000, 12000, 14000};
  static const double darcy[7] = {540, 440, 370, 300, 245, 200, 150};
  cpl_proppant bx = {"bauxite 20/40", "bauxite", "20/40", 0.73e-3, 160e6, 0.5e-3, 8, 3600, 0.85,
                     250e9,           0.2,       60,      50e3,    0.05};
  cpl_analytic_params a;
  cpl_analytic_defaults(&a);
  double k[7];
  for (int i = 0; i < 7; i++) {
    cpl_pack_state eq;
    CHECK(cpl_response_analytic(&a, &bx, psi[i] * 6894.757, bx.sigma0, &eq) == 0, "response");
    k[i] = eq.permeability / 9.869233e-13;
    CHECK_REL(k[i], darcy[i], a.k_rel_err);
    if (i > 0) CHECK(k[i] < k[i - 1], "monotone");
  }
  CHECK_REL(k[6] / k[0], 150.0 / 540.0, 0.2);
  return PC_TEST_RESULT;
}

static int bad_inputs(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 20 * MPA, DAY);
  cpl_analytic_params a;
  cpl_analytic_defaults(&a);
  cpl_response r = {cpl_response_analytic, &a, "analytic", 0};
  cpl_model *m = NULL;
  cpl_proppant pp = test_pp;
  pp.diameter = -1e-3;
  CHECK(cpl_model_create(&ctx, &p, &pp, &r, &m) == PC_ERR_INVALID && !m, "negative diameter");
  CHECK(strstr(ctx.msg, "diameter") && strstr(ctx.msg, "test sand"), "names the input: %s", ctx.msg);
  pp = test_pp;
  pp.sc_n = 1.5;
  p.on[CPL_MECH_CORROSION] = 1;
  CHECK(cpl_model_create(&ctx, &p, &pp, &r, &m) == PC_ERR_INVALID, "n <= 2");
  CHECK(strstr(ctx.msg, "stress-corrosion n") != NULL, "%s", ctx.msg);
  p.on[CPL_MECH_CORROSION] = 0;
  p.life = 0;
  CHECK(cpl_model_create(&ctx, &p, &test_pp, &r, &m) == PC_ERR_INVALID, "life 0");
  CHECK(strstr(ctx.msg, "life") != NULL, "%s", ctx.msg);
  p.life = DAY;
  p.phases[0].duration = -1;
  CHECK(cpl_model_create(&ctx, &p, &test_pp, &r, &m) == PC_ERR_INVALID, "phase duration");
  CHECK(strstr(ctx.msg, "schedule[0]") != NULL, "%s", ctx.msg);
  p.phases[0].duration = DAY;
  p.rtol = 0.5;
  CHECK(cpl_model_create(&ctx, &p, &test_pp, &r, &m) == PC_ERR_INVALID, "rtol");
  p.rtol = 1e-6;
  CHECK(cpl_model_create(&ctx, &p, &test_pp, NULL, &m) == PC_ERR_INVALID, "no response");
  cpl_model_destroy(&m);
  cpl_model_destroy(NULL);
  return PC_TEST_RESULT;
}

/* The FORGE schedule with the analytic response, bauxite 20/40 (cpl_rank.c's
 * defaults): C is above the threshold at the end of the second shut-in and
 * jumps below it when production starts (the drawdown raises s'). A root of
 * the continuous g cannot see the jump: 6a88bb3 said "never". */
static const cpl_proppant bx2040 = {
    "bauxite 20/40", "bauxite", "20/40", 0.73e-3, 160e6, 0.5e-3, 8, 3600, 0.85, 250e9, 0.2, 60, 50e3, 0.05};
static int threshold_phase_jump(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  const double mdft = 3.008142e-16;
  const double t_prod = 3 * 3600 + 120 * DAY + 30 * DAY + 60 * DAY; /* start of production */
  struct {
    double thr;  /* md ft */
    int pack_on; /* creep, corrosion, embedment, dissolution */
  } cases[3] = {{2300, 1}, {3700, 0}, {3790, 0}};
  for (int c = 0; c < 3; c++) {
    cpl_model_params p;
    cpl_model_defaults(&p);
    p.threshold = cases[c].thr * mdft;
    p.ntraj = 0;
    /* the pack mechanisms as they were when the 2,300 md ft case was measured
     * (all on, embedment growing to 2 x Hertz): the test is of the root at a
     * jump, not of the defaults, which now keep corrosion and dissolution off */
    p.on[CPL_MECH_CREEP] = p.on[CPL_MECH_CORROSION] = p.on[CPL_MECH_EMBED] = p.on[CPL_MECH_DISSOLVE] =
        cases[c].pack_on;
    p.emb_factor = 2;
    cpl_analytic_params a;
    cpl_result res;
    CHECK(run(&ctx, &p, &bx2040, &a, &res) == 0, "%s", ctx.msg);
    /* the jump is real: C at the end of the shut-in is above the threshold */
    int found = 0;
    for (size_t i = 0; i < res.ntraj; i++)
      if (fabs(COL(res, i, C_T) - t_prod) < 1e-6 * t_prod && COL(res, i, C_PHASE) == 3) {
        CHECK(COL(res, i, C_COND) > p.threshold, "C at the end of shut-in %.4g md ft, threshold %.4g",
              COL(res, i, C_COND) / mdft, cases[c].thr);
        found = 1;
      }
    CHECK(found, "trajectory row at the end of the shut-in");
    CHECK(res.cond_end < p.threshold, "C(end) %.4g md ft below %.4g", res.cond_end / mdft, cases[c].thr);
    CHECK(isfinite(res.t_threshold), "threshold %.4g md ft found (was: never)", cases[c].thr);
    CHECK_REL(res.t_threshold, t_prod, 1e-9);
    if (c == 0) CHECK_ABS(res.t_threshold / YEAR, 0.575, 0.0005);
    cpl_result_free(&ctx, &res);
  }
  return PC_TEST_RESULT;
}

/* States are checked, not clamped: a pack embedded through (width <= 0) or
 * compacted past its solids (strain >= 1) stops the run with what, where and
 * the likely cause. 6a88bb3 clamped the width at 0 and returned success with
 * C = 0. */
static int state_checks(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  struct {
    const char *what, *names, *cause;
  } cases[1] = {{"embedment factor 1e4", "width", "embedment"}};
  for (int c = 0; c < 1; c++) {
    cpl_model_params p;
    cpl_model_defaults(&p);
    p.ntraj = 0;
    if (c == 0) p.emb_factor = 1e4;
    cpl_analytic_params a;
    cpl_analytic_defaults(&a);
    cpl_response r = {cpl_response_analytic, &a, "analytic", 0};
    cpl_model *m = NULL;
    cpl_result res;
    memset(&res, 0, sizeof res);
    CHECK(cpl_model_create(&ctx, &p, &bx2040, &r, &m) == PC_OK, "%s", ctx.msg);
    if (!m) return 1;
    pc_status s = cpl_model_run(m, &res);
    fprintf(stderr, "  %s: %s\n", cases[c].what, ctx.msg);
    CHECK(s != PC_OK, "%s: refused (got %s)", cases[c].what, pc_status_name(s));
    CHECK(strstr(ctx.msg, cases[c].names) != NULL, "names the state '%s': %s", cases[c].names, ctx.msg);
    CHECK(strstr(ctx.msg, cases[c].cause) != NULL, "names the likely cause '%s': %s", cases[c].cause,
          ctx.msg);
    CHECK(strstr(ctx.msg, "phase") != NULL && strstr(ctx.msg, "t = ") != NULL, "says where: %s", ctx.msg);
    CHECK(strstr(ctx.msg, "bauxite 20/40") != NULL, "names the candidate: %s", ctx.msg);
    cpl_result_free(&ctx, &res);
    cpl_model_destroy(&m);
  }
  return PC_TEST_RESULT;
}

/* Creep cannot compact a pack past its solids: with c = 1 (33 times the
 * default) the log-time creep state grows far beyond the pack's void space,
 * and the pack's void ratio tends to the floor e_fl = min(0.1, e_w/2) (no
 * lower, never negative). Until 2026-12-17 such a run stopped with "strain
 * >= 1" or, at a pessimistic bound, gave a negative porosity in the
 * non-Darcy flow (docs/coupling.md). */
static int creep_saturates(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  cpl_model_defaults(&p);
  for (int i = 0; i < CPL_NMECH; i++)
    p.on[i] = 0;
  p.on[CPL_MECH_CREEP] = 1;
  p.creep_c = 1;
  p.ntraj = 60;
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run(&ctx, &p, &bx2040, &a, &res) == 0, "%s", ctx.msg);
  double w0 = cpl_initial_width(&p, &bx2040), e0 = bx2040.e0, emin = 1e9, raw = 0;
  for (size_t i = 0; i < res.ntraj; i++) {
    double e = (1 + e0) * COL(res, i, C_WIDTH) / w0 - 1; /* no embedment: w = w0 (1 + e)/(1 + e0) */
    emin = fmin(emin, e);
  }
  /* the floor at the end: the last stress's equilibrium void ratio */
  cpl_pack_state eq;
  double s_end = COL(res, res.ntraj - 1, C_STRESS);
  CHECK(cpl_response_analytic(&a, &bx2040, s_end, bx2040.sigma0, &eq) == 0, "response");
  double e_w = (1 + e0) * (1 - eq.strain) - 1, efl = fmin(0.1, 0.5 * e_w);
  raw = p.creep_c * eq.strain * log1p(COL(res, res.ntraj - 1, C_T) / p.creep_tau_c);
  fprintf(stderr, "  raw creep strain %.4g beyond e_w - e_fl = %.4g; pack e min %.4g, floor %.4g\n",
          raw * (1 + e0), e_w - efl, emin, efl);
  CHECK(raw * (1 + e0) > 3 * (e_w - efl), "the creep state goes well past the void space (%g)", raw);
  CHECK(emin > 0 && emin >= efl * (1 - 1e-6), "void ratio %g stays above the floor %g", emin, efl);
  CHECK(emin < efl + 0.1 * (e_w - efl), "and reaches it: %g against floor %g (e_w %g)", emin, efl, e_w);
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* Embedment is plastic: when the stress eases it stays (to within the 0.01 um
 * smoothing band of ramp). 6a88bb3's ramp let it shrink back to its target at
 * up to 0.9 um a year, and where the target was 0 (an open fracture) it ran
 * into its positivity constraint: CVODE flag -15 for 7 of the 20 FORGE
 * candidates at site.temperature = 999 K. */
static int embedment_no_recovery(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params p;
  base_params(&p, 10 * MPA, 20 * YEAR);
  p.on[CPL_MECH_EMBED] = 1;
  p.emb_factor = 2; /* growing past the elastic value, so that there is plastic embedment to keep */
  p.nphases = 2;
  p.phases[0] = (cpl_phase){"loaded", 30 * DAY, 10 * MPA, 213.7 + 273.15};
  p.phases[1] = (cpl_phase){"eased", 20 * YEAR, 25 * MPA, 213.7 + 273.15}; /* s' 32.5 -> 17.5 MPa */
  p.rtol = 1e-6;
  p.ntraj = 60;
  cpl_proppant fine = test_pp;
  fine.diameter = 0.15e-3; /* 100 mesh: a few um of embedment */
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run(&ctx, &p, &fine, &a, &res) == 0, "%s", ctx.msg);
  double de_loaded = 0, de_min = INFINITY, de_end = 0;
  for (size_t i = 0; i < res.ntraj; i++) {
    double t = COL(res, i, C_T), de = COL(res, i, C_EMBED);
    if (t <= 30 * DAY * (1 + 1e-12))
      de_loaded = de;
    else
      de_min = fmin(de_min, de);
    de_end = de;
  }
  fprintf(stderr, "  embedment %.4g um loaded, %.4g um lowest after, %.4g um at 20 y\n", de_loaded * 1e6,
          de_min * 1e6, de_end * 1e6);
  CHECK(de_loaded > 1e-6, "a few um embedded under load (%g um)", de_loaded * 1e6);
  CHECK(de_min >= de_loaded - 0.011e-6, "kept when the stress eased: %.6g um -> %.6g um", de_loaded * 1e6,
        de_min * 1e6);
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* ---- the lab's 50 h is not counted twice (issue 14, item 5) ---- */

/* A run at one of the lab's steps: constant stress (poroelastic and thermal
 * off), 250 degF, 2 lb/ft^2, the response standing for 50 h at stress. */
static const double LAB_T = (250 - 32) / 1.8 + 273.15; /* 250 degF, K */
static void lab_params(cpl_model_params *p, double stress, double life)
{
  base_params(p, 10 * MPA, life);
  p->shmin0 = stress + 10 * MPA; /* s' = stress whatever the stress */
  p->phases[0].T_fluid = p->T_res = LAB_T;
  p->concentration = 2 * 4.882428; /* 2 lb/ft^2 */
  p->rtol = 1e-8;
}
static int run_ref(pc_ctx *ctx, const cpl_model_params *p, const cpl_proppant *pp, double ref_time,
                   cpl_analytic_params *a, cpl_result *res)
{
  cpl_analytic_defaults(a);
  cpl_response r = {cpl_response_analytic, a, "analytic", ref_time};
  cpl_model *m = NULL;
  memset(res, 0, sizeof *res);
  if (cpl_model_create(ctx, p, pp, &r, &m) != PC_OK) {
    fprintf(stderr, "  create: %s\n", ctx->msg);
    return 1;
  }
  pc_status st = cpl_model_run(m, res);
  if (st != PC_OK) fprintf(stderr, "  run: %s\n", ctx->msg);
  cpl_model_destroy(&m);
  return st == PC_OK ? 0 : 1;
}

static const cpl_proppant sand2040 = {"white sand 20/40",
                                      "white_sand",
                                      "20/40",
                                      0.51e-3,
                                      40e6,
                                      0.5e-3,
                                      3.5,
                                      2650,
                                      0.85,
                                      82e9,
                                      0.18,
                                      30,
                                      50e3,
                                      1.0};

/* With every time mechanism on (creep, corrosion, embedment growing to 2 x
 * Hertz, dissolution), C at 50 h equals the response's own value: K of the
 * response times the width at its strain, less the elastic Hertz embedment
 * (the state at t = 0+), within 1e-4 (the mechanisms' states are integrated
 * at rtol 1e-8 and their closed forms at 50 h subtracted; measured: < 1e-6).
 * The same runs with reference time 0 (the old model) are more than 1 % lower
 * at 50 h: what was counted twice. Beyond 50 h the mechanisms act: C(1 y) is
 * lower than at 50 h. */
static int lab_time_once(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  const double psi = 6894.757, t_lab = 50 * 3600.0;
  struct {
    const cpl_proppant *pp;
    double stress_psi;
  } cases[2] = {{&bx2040, 6000}, {&sand2040, 3000}};
  for (int c = 0; c < 2; c++) {
    const cpl_proppant *pp = cases[c].pp;
    double stress = cases[c].stress_psi * psi;
    cpl_model_params p;
    lab_params(&p, stress, t_lab);
    p.on[CPL_MECH_CREEP] = p.on[CPL_MECH_CORROSION] = p.on[CPL_MECH_EMBED] = p.on[CPL_MECH_DISSOLVE] = 1;
    p.emb_factor = 2;
    cpl_analytic_params a;
    cpl_analytic_defaults(&a);
    CHECK(a.ref_time == t_lab, "the analytic response stands for 50 h (%g s)", a.ref_time);
    cpl_pack_state eq;
    CHECK(cpl_response_analytic(&a, pp, stress, pp->sigma0, &eq) == 0, "response");
    double w = cpl_initial_width(&p, pp) * (1 - eq.strain) - 2 * cpl_hertz_embedment(&p, pp, stress);
    double c_ref = eq.permeability * w;
    cpl_result r50, r0, r1y;
    CHECK(run_ref(&ctx, &p, pp, t_lab, &a, &r50) == 0, "%s", ctx.msg);
    CHECK(run_ref(&ctx, &p, pp, 0, &a, &r0) == 0, "%s", ctx.msg);
    p.life = p.phases[0].duration = YEAR;
    CHECK(run_ref(&ctx, &p, pp, t_lab, &a, &r1y) == 0, "%s", ctx.msg);
    fprintf(
        stderr,
        "  %s at %g psi: C(50 h) %.6g md ft, response %.6g (rel %.2g); reference time 0: %.6g; 1 y: %.6g\n",
        pp->name, cases[c].stress_psi, r50.cond_end / 3.008142e-16, c_ref / 3.008142e-16,
        r50.cond_end / c_ref - 1, r0.cond_end / 3.008142e-16, r1y.cond_end / 3.008142e-16);
    CHECK_REL(r50.cond_end, c_ref, 1e-4);
    CHECK(r0.cond_end < 0.99 * c_ref, "reference time 0 counts the 50 h again: %.6g < 0.99 x %.6g",
          r0.cond_end, c_ref);
    CHECK(r1y.cond_end < 0.99 * r50.cond_end, "the mechanisms act beyond 50 h: C(1 y) %.6g < C(50 h) %.6g",
          r1y.cond_end, r50.cond_end);
    cpl_result_free(&ctx, &r50);
    cpl_result_free(&ctx, &r0);
    cpl_result_free(&ctx, &r1y);
  }
  return PC_TEST_RESULT;
}

/* Creep alone at constant stress: up to 50 h the strain is the response's;
 * beyond, e_eq + C ln((1 + t/tau_c)/(1 + 50 h/tau_c)), C = c e_eq: the
 * log-time law continued from the lab's 50 h, not restarted at them. */
static int lab_creep_closed_form(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  const double t_lab = 50 * 3600.0, stress = 8000 * 6894.757;
  cpl_model_params p;
  lab_params(&p, stress, 5 * YEAR);
  p.on[CPL_MECH_CREEP] = 1;
  p.rtol = 1e-9;
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run_ref(&ctx, &p, &bx2040, t_lab, &a, &res) == 0, "%s", ctx.msg);
  cpl_pack_state eq;
  cpl_response_analytic(&a, &bx2040, stress, bx2040.sigma0, &eq);
  double w0 = cpl_initial_width(&p, &bx2040), C = p.creep_c * eq.strain;
  CHECK_REL(res.width[0], w0 * (1 - eq.strain), 1e-9); /* 1 d < 50 h */
  for (int k = 1; k < 4; k++) {                        /* 30 d, 1 y, 5 y */
    double t = cpl_report_times[k];
    double strain = eq.strain + C * log((1 + t / p.creep_tau_c) / (1 + t_lab / p.creep_tau_c));
    CHECK_REL(res.width[k], w0 * (1 - pack_strain(strain, eq.strain, bx2040.e0)), 1e-6);
  }
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

/* The mechanisms without a source are off by default and really off: no
 * state, and with creep off too (the one time mechanism left on) C is
 * constant over a year at constant stress; the summary line says why. */
static int unsourced_off(void)
{
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  cpl_model_params d;
  cpl_model_defaults(&d);
  CHECK(!d.on[CPL_MECH_CORROSION], "corrosion off by default");
  CHECK(!d.on[CPL_MECH_DISSOLVE], "dissolution off by default");
  CHECK(d.on[CPL_MECH_EMBED] && d.emb_factor == 1, "embedment elastic only (factor %g)", d.emb_factor);
  CHECK(d.on[CPL_MECH_CREEP], "creep on");
  char line[600];
  cpl_mech_summary(&d, 50 * 3600.0, line, sizeof line);
  fprintf(stderr, "  %s\n", line);
  CHECK(strstr(line, "corrosion off (no source)") && strstr(line, "dissolution off (no source)") &&
            strstr(line, "embedment elastic only (growth: no source)") &&
            strstr(line, "creep on beyond the response's 50 h"),
        "summary: %s", line);
  /* the defaults at the lab's conditions: only creep and embedment have states */
  cpl_model_params p = d;
  lab_params(&p, 6000 * 6894.757, YEAR);
  for (int i = 0; i < CPL_NMECH; i++)
    p.on[i] = d.on[i];
  p.on[CPL_MECH_PORO] = p.on[CPL_MECH_THERMAL] = 0;
  cpl_analytic_params a;
  cpl_result res;
  CHECK(run_ref(&ctx, &p, &sand2040, 50 * 3600.0, &a, &res) == 0, "%s", ctx.msg);
  CHECK(res.nstate == 1 + 2 + 1, "states: integral, creep (2), embedment: %d", res.nstate);
  cpl_result_free(&ctx, &res);
  p.on[CPL_MECH_CREEP] = 0;
  CHECK(run_ref(&ctx, &p, &sand2040, 50 * 3600.0, &a, &res) == 0, "%s", ctx.msg);
  CHECK_REL(res.cond_end, res.cond0, 1e-9);
  cpl_result_free(&ctx, &res);
  return PC_TEST_RESULT;
}

int main(int argc, char **argv)
{
  static const pc_test_case cases[] = {
      {"all_off_exact", all_off_exact},   {"state_layout", state_layout},
      {"creep_log_law", creep_log_law},   {"poroelastic_path", poroelastic_path},
      {"thermal_stress", thermal_stress}, {"corrosion_lifetime", corrosion_lifetime},
      {"root_crossing", root_crossing},   {"analytic_vs_carbo", analytic_vs_carbo},
      {"bad_inputs", bad_inputs},         {"threshold_phase_jump", threshold_phase_jump},
      {"state_checks", state_checks},     {"embedment_no_recovery", embedment_no_recovery},
      {"lab_time_once", lab_time_once},   {"lab_creep_closed_form", lab_creep_closed_form},
      {"unsourced_off", unsourced_off},   {"creep_saturates", creep_saturates},
  };
  return pc_test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
