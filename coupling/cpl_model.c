/* cpl_model.c - the closure-stress / conductivity ODE model of one proppant
 * pack in one fracture (cpl_model.h): the mechanism table, the analytic
 * (no-DEM) pack response, the right-hand side and the phase-by-phase driver
 * with root finding for "conductivity below the threshold". */
#include "cpl_model.h"

#include "cpl_mech.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pc_units.h"

#define R_GAS   8.314462618 /* J/(mol K) */
#define U_FLOOR 1e-6        /* corrosion: u = s^(n-2) below this decays exponentially instead of reaching 0 */

const double cpl_report_times[CPL_NREPORT] = {PC_DAY, 30 * PC_DAY, PC_YEAR, 5 * PC_YEAR, 20 * PC_YEAR};

const char *const cpl_traj_cols[CPL_TRAJ_NCOL] = {
    "t",      "phase",     "p_fluid", "p_res",        "T_face",       "shmin",   "stress", "strength_ratio",
    "strain", "embedment", "width",   "permeability", "conductivity", "integral"};
const char *const cpl_traj_units[CPL_TRAJ_NCOL] = {"s", "-", "Pa", "Pa", "K",   "Pa",  "Pa",
                                                   "-", "-", "m",  "m",  "m^2", "m^3", "m^3 s"};

/* ---- the mechanism table ---- */
static const cpl_mech mechs[CPL_NMECH] = {
    {"poroelastic",
     CPL_MECH_PORO,
     1,
     {"p_res", NULL},
     {"MPa", NULL},
     {1, 0},
     {10, 0},
     {1, 0},
     "near-fracture pore pressure relaxes to the fluid pressure; dShmin = A dp"},
    {"thermal",
     CPL_MECH_THERMAL,
     1,
     {"dT_face", NULL},
     {"K", NULL},
     {0, 0},
     {10, 0},
     {0, 0},
     "fracture faces cool toward the fluid; dShmin = E a_T dT/(1-nu) f"},
    {"creep",
     CPL_MECH_CREEP,
     2,
     {"strain_pack", "strain_creep"},
     {"-", "-"},
     /* strain_creep is >= 0 by its equation (its rate C/tau_c exp(-y/C) is
      * never negative and it starts at 0), so CVODE is not asked to enforce
      * it: where the optimistic bound of a surrogate's error puts the
      * response's strain in its smooth floor near 0, that constraint made 101
      * of the default study's 8320 sampled runs fail (flag -15, "unable to
      * satisfy inequality constraints"); without it 8 fail (docs/coupling.md).
      * The nominal runs of the analytic ranking are the same step for step. */
     {0, 0},
     {1e-2, 1e-3},
     {1, 0},
     "pack strain relaxes to the response's equilibrium, plus log-time creep"},
    {"corrosion",
     CPL_MECH_CORROSION,
     1,
     {"q_strength", NULL},
     {"-", NULL},
     {1, 0},
     {1, 0},
     {1, 0},
     "stress corrosion of the grains (Charles' law, Arrhenius) lowers sigma0"},
    {"embedment",
     CPL_MECH_EMBED,
     1,
     {"embedment", NULL},
     {"um", NULL},
     {1, 0},
     {1, 0},
     {1, 0},
     "grains embed into both faces (Hertz, growing with time)"},
    {"dissolution",
     CPL_MECH_DISSOLVE,
     1,
     {"strain_ps", NULL},
     {"-", NULL},
     {1, 0},
     {1e-3, 0},
     {1, 0},
     "pressure solution at grain contacts (Arrhenius, ~ s'/d^3)"},
    {"fines",
     CPL_MECH_FINES,
     1,
     {"fines_strained", NULL},
     {"-", NULL},
     {1, 0},
     {1e-2, 0},
     {1, 0},
     "crushed fines mobilised by the flow above a critical velocity plug the pack: K/(1 + beta sigma)"},
};

const cpl_mech *cpl_mech_find(const char *name)
{
  return pc_table_find(mechs, CPL_NMECH, sizeof mechs[0], name);
}
const cpl_mech *cpl_mech_at(int i)
{
  return pc_table_at(mechs, CPL_NMECH, sizeof mechs[0], i);
}

/* ---- closed forms shared with the tests ---- */

double cpl_stress_path(const cpl_model_params *p)
{
  return p->biot * (1 - 2 * p->rock_nu) / (1 - p->rock_nu);
}

double cpl_initial_width(const cpl_model_params *p, const cpl_proppant *pp)
{
  return p->concentration * (1 + pp->e0) / pp->density;
}

double cpl_size_strength(const cpl_proppant *pp, double sigma0)
{
  return sigma0 * pow(pp->diameter / pp->d_ref, -3.0 / pp->weibull_m);
}

double cpl_hertz_embedment(const cpl_model_params *p, const cpl_proppant *pp, double stress)
{
  if (!(stress > 0)) return 0;
  double cr = (1 - p->rock_nu * p->rock_nu) / p->rock_E;       /* rock compliance */
  double cg = (1 - pp->grain_nu * pp->grain_nu) / pp->grain_E; /* grain compliance */
  double estar = 1 / (cr + cg);
  double F = stress * pp->diameter * pp->diameter; /* one grain per d^2 of face */
  double R = 0.5 * pp->diameter;
  double approach = cbrt(9 * F * F / (16 * R * estar * estar));
  return approach * cr / (cr + cg); /* the rock's share of the approach */
}

/* ---- the analytic pack response ---- */

int cpl_response_analytic(void *ud, const cpl_proppant *pp, double stress, double sigma0, cpl_pack_state *out)
{
  const cpl_analytic_params *a = ud;
  if (!(stress >= 0) || !(sigma0 > 0)) return stress < 0 || sigma0 <= 0 ? 1 : -1;
  double ss = cpl_size_strength(pp, sigma0);
  double x = a->beta * stress / ss;
  double chi = -expm1(-pow(x, pp->weibull_m));
  double es = pp->grain_E / (2 * (1 - pp->grain_nu * pp->grain_nu));
  double eh = a->hertz_c * pow(stress / es, 2.0 / 3.0);
  /* void-ratio loss, saturating at e_lim (a crushed pack keeps its porosity) */
  double span = pp->e0 - a->e_lim;
  double loss = a->de_crush * chi + (1 + pp->e0) * eh;
  double e = span > 0 ? a->e_lim + span * exp(-loss / span) : pp->e0;
  double s0 = 6 / pp->diameter * (1 + a->fines_g * chi);
  out->void_ratio = e;
  out->permeability = e * e * e / ((1 + e) * 5 * s0 * s0);
  out->strain = fmax(0.0, (pp->e0 - e) / (1 + pp->e0));
  out->k_rel_err = a->k_rel_err;
  out->strain_err = a->strain_rel_err * out->strain;
  return isfinite(out->permeability) && isfinite(out->strain) ? 0 : -1;
}

/* ---- defaults ----
 * cpl_model_defaults and cpl_analytic_defaults live in cpl_config.c: they
 * resolve an empty config against the schema, the only place a default is
 * written (test_rank defaults_round_trip). */

/* ---- the model ---- */

struct cpl_model {
  pc_ctx *ctx;
  cpl_model_params p;
  cpl_proppant pp;
  cpl_response resp;
  int idx[CPL_NMECH];
  int n;
  double A;                          /* stress path, - */
  double w0;                         /* m */
  double cref;                       /* conductivity scale of the integral, m^3 */
  double ss0;                        /* initial strength at size, Pa */
  double t_resp;                     /* the response's reference time (cpl_response.ref_time), s */
  int phase;                         /* current phase */
  double tphase[CPL_MAX_PHASES + 1]; /* phase start times, s */
  int nph;                           /* phases used */
  cpl_cycle_state cyc; /* cyclic loading: the stress history sampled at the phase boundaries (cpl_mech.h) */
  double cyc_fc;       /* cyclic: fines per cycle of this candidate's type, - */
  char viol[400]; /* the last state check a trial step failed (time, phase, what), for the error message */
};

/* Remember why a trial state was refused: if the integrator then gives up,
 * its message says which check kept failing, where. */
static void note_violation(cpl_model *m, double t, const cpl_eval *ev)
{
  snprintf(m->viol, sizeof m->viol, "t = %.6g s (%.4g d), phase %d '%s': %s", t, t / PC_DAY, m->phase,
           m->p.phases[m->phase].name, ev->violation);
}

int cpl_model_state_index(const cpl_model *m, cpl_mech_id id)
{
  return m->idx[id];
}
int cpl_model_nstate(const cpl_model *m)
{
  return m->n;
}

static double arrhenius(double Ea, double T, double Tref)
{
  return exp(-Ea / R_GAS * (1 / T - 1 / Tref));
}

/* Charles' law: 1/t_f at the pack stress and temperature, 1/s (capped). */
static double corrosion_rate(const cpl_model *m, double stress, double T)
{
  const cpl_model_params *p = &m->p;
  double rr = p->sc_beta * stress / m->ss0;
  if (!(rr > 0)) return 0;
  double lf = m->pp.sc_n * log(rr) - m->pp.sc_Ea / R_GAS * (1 / T - 1 / p->sc_T_ref);
  return exp(fmin(lf, log(p->sc_rate_cap))) / p->sc_t_ref;
}

/* Pressure-solution strain rate at e_s = 0, 1/s. */
static double dissolution_rate(const cpl_model *m, double stress, double T)
{
  const cpl_model_params *p = &m->p;
  double dr = p->ps_d_ref / m->pp.diameter;
  return p->ps_rate * m->pp.ps_factor * (stress / p->ps_sigma_ref) * dr * dr * dr *
         arrhenius(p->ps_Ea, T, p->ps_T_ref);
}

/* The lab's t_resp is not counted twice. The response stands for the pack
 * after t_resp at constant stress (API RP 19D: 50 h per step), so whatever a
 * time mechanism does in its first t_resp at that stress is already in it.
 * Each mechanism's state is integrated from t = 0 as before, and what its
 * closed form gives at t_resp at the current stress and temperature is
 * subtracted: at constant stress the model then equals the response up to
 * t_resp and adds, beyond it, exactly the mechanism's growth from t_resp on
 * (log-time creep continues at the rate C/(t + tau_c) it has after t_resp,
 * not at the fresh rate C/tau_c). Under a varying stress the subtracted
 * amount follows the current stress: the response at each stress stands for
 * t_resp at that stress (docs/coupling.md). */
static double lab_creep(const cpl_model *m, double C)
{
  return C * log1p(m->t_resp / m->p.creep_tau_c);
}
static double lab_corrosion(const cpl_model *m, double rate)
{
  double x = rate * m->t_resp; /* u = 1 - t/t_f */
  double qmax = (m->pp.sc_n - 2) * log(1e6);
  return x < 1 - 1e-12 ? fmin(-log1p(-x), qmax) : qmax;
}
static double lab_dissolution(const cpl_model *m, double rate)
{
  return m->p.ps_max * -expm1(-rate * m->t_resp / m->p.ps_max);
}
static double lab_embedment(const cpl_model *m, double hertz_um)
{
  double f = m->p.emb_factor;
  return f > 1 ? (f - 1) * hertz_um * -expm1(-m->t_resp / m->p.emb_tau) : 0;
}

/* The strain at a bound of the response, strain - dz (dz = z err). Where the
 * error exceeds the strain the optimistic bound would be negative; 6a88bb3
 * clamped it at 0 (fmax): crossing that kink, BDF extrapolated the creep
 * strain (which tracks this target) below zero and, once it was projected to
 * exactly 0, could not recover: CVODE flag -15 for three +1 sigma runs of the
 * default study (docs/coupling.md). Here the floor is smooth: a softplus of
 * width 5 % of the strain, so the bound stays positive, tends to 0 with the
 * strain, and equals strain - dz wherever that is well above the floor. */
static double bound_strain(double strain, double dz)
{
  double x = strain - dz;
  double d = 0.05 * strain;
  if (!(d > 0)) return x > 0 ? x : 0;
  double u = x / d;
  return u > 0 ? x + d * log1p(exp(-u)) : d * log1p(exp(u));
}

int cpl_model_eval(const cpl_model *m, int phase, double t, const double *y, cpl_eval *ev)
{
  const cpl_model_params *p = &m->p;
  const cpl_phase *ph = &p->phases[phase];
  memset(ev, 0, sizeof *ev);
  ev->t = t;
  ev->p_fluid = ph->p_fluid;
  ev->p_res = m->idx[CPL_MECH_PORO] >= 0 ? y[m->idx[CPL_MECH_PORO]] * PC_MPA : p->p0;
  ev->dT = m->idx[CPL_MECH_THERMAL] >= 0 ? y[m->idx[CPL_MECH_THERMAL]] : 0;
  ev->T = p->T_res + ev->dT;
  if (!(ev->T > 0)) return 1; /* a trial state below 0 K: outside the physical domain */
  ev->shmin = p->shmin0 + m->A * (ev->p_res - p->p0) +
              p->rock_E * p->alpha_T * ev->dT / (1 - p->rock_nu) * p->thermal_factor;
  ev->stress = fmax(0.0, ev->shmin - ph->p_fluid);
  ev->s_ratio = 1;
  if (m->idx[CPL_MECH_CORROSION] >= 0) {
    double q = fmax(0.0, y[m->idx[CPL_MECH_CORROSION]]);
    if (m->t_resp > 0) q = fmax(0.0, q - lab_corrosion(m, corrosion_rate(m, ev->stress, ev->T)));
    double s = exp(-q / (m->pp.sc_n - 2)); /* s = u^(1/(n-2)), u = e^-q */
    ev->s_ratio = p->sc_floor + (1 - p->sc_floor) * fmin(s, 1.0);
  }
  ev->sigma0_eff = m->pp.sigma0 * ev->s_ratio;
  int r = m->resp.fn(m->resp.ud, &m->pp, ev->stress, ev->sigma0_eff, &ev->eq);
  if (r != 0) return r;
  /* the response's own answer, before any bound or floor */
  if (!(ev->eq.permeability > 0) || !(ev->eq.strain >= 0 && ev->eq.strain < 1)) {
    snprintf(
        ev->violation, sizeof ev->violation,
        "pack response gave K = %.4g m^2, strain = %.4g at %.4g MPa (need K > 0, strain in [0, 1)); likely "
        "cause: the response is used outside its valid range",
        ev->eq.permeability, ev->eq.strain, ev->stress / PC_MPA);
    return CPL_EVAL_VIOLATION;
  }
  if (p->response_z != 0) {
    /* The response's error is taken multiplicative on the two quantities that
     * must stay positive: K (lognormal, ln-sigma ln(1 + k_rel_err), so the +1
     * sigma bound is K (1 + err) as before, the -1 sigma bound K / (1 + err))
     * and the pack's void ratio e = e0 - strain (1 + e0) (lognormal with the
     * strain's error carried over to first order, sigma_ln e = strain_err (1 +
     * e0) / e). Until 2026-12-17 K was K (1 + z err) held at 1e-3 of K (a kink
     * and a floor that was no physics) and the strain strain - z err, which at
     * z = -2 put a surrogate-backed pack past e0/(1 + e0): negative porosity,
     * and a sampled run that failed (199 of 8320 in the default study). */
    double e0 = m->pp.e0, e_eq = e0 - ev->eq.strain * (1 + e0);
    ev->eq.permeability *= exp(p->response_z * log1p(ev->eq.k_rel_err));
    if (e_eq > 0) {
      double e_b = e_eq * exp(p->response_z * ev->eq.strain_err * (1 + e0) / e_eq);
      /* (the same smooth floor at 0 as below, its width set by the strain) */
      ev->eq.strain = bound_strain(ev->eq.strain, ev->eq.strain - (e0 - e_b) / (1 + e0));
    } else
      ev->eq.strain = bound_strain(ev->eq.strain, p->response_z * ev->eq.strain_err);
    if (!(ev->eq.strain < 1)) {
      snprintf(
          ev->violation, sizeof ev->violation,
          "strain at the %+g sigma bound of the response = %.4g (need < 1) at %.4g MPa; likely cause: the "
          "response's stated strain error is larger than the pack can compact",
          p->response_z, ev->eq.strain, ev->stress / PC_MPA);
      return CPL_EVAL_VIOLATION;
    }
  }
  double strain = ev->eq.strain, extra = 0;
  if (m->idx[CPL_MECH_CREEP] >= 0) {
    double ec = y[m->idx[CPL_MECH_CREEP] + 1];
    if (m->t_resp > 0) ec = fmax(0.0, ec - lab_creep(m, p->creep_c * ev->eq.strain));
    strain = y[m->idx[CPL_MECH_CREEP]] + ec;
    extra = strain - ev->eq.strain;
  }
  if (m->idx[CPL_MECH_DISSOLVE] >= 0) {
    double es = y[m->idx[CPL_MECH_DISSOLVE]];
    if (m->t_resp > 0) es = fmax(0.0, es - lab_dissolution(m, dissolution_rate(m, ev->stress, ev->T)));
    strain += es;
    extra += es;
  }
  /* The pack cannot compact past a floor: the extra compaction beyond the
   * response's equilibrium (creep, pressure solution) saturates in the width
   * as the Kozeny-Carman correction of K below does, at a cemented-pack void
   * ratio e = 0.1. The mechanisms' states keep their closed forms (log-time
   * creep grows without bound); the pack's void ratio is
   *   e = e_fl + (e_w - e_fl) exp(-(1 + e0) extra / (e_w - e_fl))
   * for extra > 0 (e_w the void ratio at the response's strain; slope 1 in
   * the strain at extra = 0, so exact to first order) and e_w - (1 + e0)
   * extra below (a pack not yet at its equilibrium: no floor to reach).
   * Until 2026-12-17 the width took the raw sum and 7 of 8,320 sampled runs
   * of the default study compacted a pack past its solids (negative
   * porosity; docs/coupling.md). */
  if (extra > 0) {
    double e0 = m->pp.e0, e_w = (1 + e0) * (1 - ev->eq.strain) - 1;
    if (e_w > 0) {
      const double efl = fmin(0.1, 0.5 * e_w);
      double e = efl + (e_w - efl) * exp(-(1 + e0) * extra / (e_w - efl));
      strain = 1 - (1 + e) / (1 + e0);
    }
  }
  ev->strain = strain;
  ev->embed = 0;
  if (m->idx[CPL_MECH_EMBED] >= 0) {
    double d = y[m->idx[CPL_MECH_EMBED]]; /* um */
    if (m->t_resp > 0) {
      /* the growth beyond the elastic value that the lab's t_resp contains */
      double h = cpl_hertz_embedment(p, &m->pp, ev->stress) * 1e6;
      d -= fmin(fmax(0.0, d - h), lab_embedment(m, h));
    }
    ev->embed = d * 1e-6;
  }
  if (!(strain < 1)) {
    snprintf(
        ev->violation, sizeof ev->violation,
        "strain = %.6g (need < 1: the pack cannot compact past its solids); likely cause: creep or pressure "
        "solution beyond the pack, or an integration error (numerics.rtol)",
        strain);
    return CPL_EVAL_VIOLATION;
  }
  ev->width = m->w0 * (1 - strain) - 2 * ev->embed;
  if (!(ev->width > 0)) {
    int by_embed = 2 * ev->embed > 0.5 * m->w0; /* which of the two used the pack up */
    snprintf(
        ev->violation, sizeof ev->violation,
        "width = %.4g m (need > 0: pack %.4g m at strain %.4g less 2 x embedment %.4g m); likely cause: %s",
        ev->width, m->w0 * (1 - strain), strain, ev->embed,
        by_embed ? "embedment larger than the pack (mechanisms.embedment.factor, fracture.concentration)"
                 : "compaction of the whole pack (mechanisms.creep, mechanisms.dissolution)");
    return CPL_EVAL_VIOLATION;
  }
  ev->perm = ev->eq.permeability;
  if (extra != 0) {
    /* Kozeny-Carman correction for compaction beyond the response's equilibrium:
     * de = (1 + e_eq)/(1 - strain_eq) * extra (exact for small de), saturating. */
    double e_eq = ev->eq.void_ratio;
    double de = (1 + e_eq) / fmax(1 - ev->eq.strain, 1e-3) * extra;
    /* the extra compaction saturates at a cemented-pack floor e = 0.1 */
    const double efl = fmin(0.1, 0.5 * e_eq);
    double e = efl + (e_eq - efl) * exp(-de / (e_eq - efl));
    ev->perm *= (e * e * e / (1 + e)) / (e_eq * e_eq * e_eq / (1 + e_eq));
  }
  /* Cyclic fines and migrated fines (cpl_mech.h): factors on K, never above 1. */
  ev->k_mech = 1;
  ev->velocity = p->rate / (p->flow_height * ev->width);
  if (p->cyc_on) ev->k_mech *= cpl_cycle_k_factor(m->cyc.fines, p->cyc_g);
  if (m->idx[CPL_MECH_FINES] >= 0) {
    ev->fines =
        fmin(1.0, cpl_fines_available(&m->pp, p->fm_ratio, ev->stress) + (p->cyc_on ? m->cyc.fines : 0));
    ev->k_mech *= cpl_fines_k_factor(y[m->idx[CPL_MECH_FINES]], p->fm_beta);
  }
  ev->perm *= ev->k_mech;
  ev->cond = ev->perm * ev->width;
  if (isfinite(ev->cond) && ev->perm > 0) return 0;
  if (isfinite(ev->cond)) {
    snprintf(
        ev->violation, sizeof ev->violation,
        "K = %.4g m^2 after the compaction correction (need > 0); likely cause: extra compaction %.4g beyond "
        "the cemented floor",
        ev->perm, extra);
    return CPL_EVAL_VIOLATION;
  }
  /* a trial state with an impossible strain (explicit methods, huge steps):
   * recoverable; otherwise a genuine numerical failure */
  return (strain < -0.5 || extra < -0.5) ? 1 : -1;
}

/* f(d) = d for d >= 0 (loading: exact, so closed forms hold), f(d) = r d for
 * d <= -dl (unloading: the recoverable fraction r), a cubic Hermite blend in
 * between (value and slope match at both ends): C1. A plain kink at d = 0
 * makes BDF chatter while a state tracks a slowly moving target (measured:
 * 60,000 steps instead of 600 at rtol 1e-5).
 * 6a88bb3 blended into the line r (d + dl) - dl (1 + r)/2 instead, which for
 * r = 0 (embedment: no recovery) is the constant -dl/2: the "plastic"
 * embedment shrank by dl/(2 tau) = 0.9 um a year whenever the stress eased,
 * and where the target was 0 (an open fracture) pushed against its positivity
 * constraint until CVODE gave up (flag -15, "unable to satisfy inequality
 * constraints"). Now, for r = 0, a state above its target by more than dl does not
 * move, and by less it moves at most dl back (0.01 um for the embedment). */
static double ramp(double d, double r, double dl)
{
  if (d >= 0) return d;
  if (d <= -dl) return r * d;
  double s = (d + dl) / dl; /* 0 at -dl, 1 at 0 */
  return dl * (r * (-s * s * s + s * s + s - 1) + s * s * s - s * s);
}

static int model_rhs(double t, const double *y, double *f, void *ud)
{
  cpl_model *m = ud;
  const cpl_model_params *p = &m->p;
  const cpl_phase *ph = &p->phases[m->phase];
  /* A non-finite trial state comes from a step that was too large (explicit
   * methods): recoverable. A non-finite rate from a finite state is a failure. */
  for (int i = 0; i < m->n; i++)
    if (!isfinite(y[i])) return 1;
  cpl_eval ev;
  int r = cpl_model_eval(m, m->phase, t, y, &ev);
  if (r == CPL_EVAL_VIOLATION) {
    note_violation(m, t, &ev);
    return 1; /* a trial state: CVODE retries a smaller step */
  }
  if (r != 0) return r;
  f[0] = ev.cond / m->cref;
  int k;
  if ((k = m->idx[CPL_MECH_PORO]) >= 0) f[k] = (ph->p_fluid / PC_MPA - y[k]) / p->tau_p;
  if ((k = m->idx[CPL_MECH_THERMAL]) >= 0) f[k] = (ph->T_fluid - p->T_res - y[k]) / p->tau_T;
  if ((k = m->idx[CPL_MECH_CREEP]) >= 0) {
    /* loading: relax fully; unloading: only the recoverable fraction r (the
     * switch is C1 over 1e-4 of strain, see ramp) */
    f[k] = ramp(ev.eq.strain - y[k], p->creep_recover, 1e-4) / p->creep_tau_r;
    double C = p->creep_c * ev.eq.strain;
    f[k + 1] = C > 1e-14 ? C / p->creep_tau_c * exp(-fmax(y[k + 1], 0.0) / C) : 0;
  }
  if ((k = m->idx[CPL_MECH_CORROSION]) >= 0) {
    double rate = corrosion_rate(m, ev.stress, ev.T);
    /* q = -ln u: dq/dt = (du/dt)/(-u) with du/dt = -rate u/(u + U_FLOOR), braked
     * smoothly where s = e^(-q/(n-2)) reaches 1e-6 (the strength is at its floor). */
    double q = fmax(y[k], 0.0);
    double qmax = (m->pp.sc_n - 2) * log(1e6);
    double b = q / qmax;
    f[k] = rate / (exp(-q) + U_FLOOR) * fmax(0.0, 1 - b * b * b * b);
  }
  if ((k = m->idx[CPL_MECH_EMBED]) >= 0) {
    double target = p->emb_factor * cpl_hertz_embedment(p, &m->pp, ev.stress) * 1e6;
    f[k] = ramp(target - y[k], 0.0, 1e-2) / p->emb_tau; /* plastic: no recovery on unloading */
  }
  if ((k = m->idx[CPL_MECH_DISSOLVE]) >= 0)
    f[k] = dissolution_rate(m, ev.stress, ev.T) * (1 - y[k] / p->ps_max);
  if ((k = m->idx[CPL_MECH_FINES]) >= 0) {
    /* strained fines relax to the mobilised share of the fines; they stay
     * strained when the flow or the crushing eases (no recovery, as embedment) */
    double target = ev.fines * cpl_fines_mobilised(ev.velocity, p->fm_u_cr);
    f[k] = ramp(target - y[k], 0.0, 1e-4) / p->fm_tau;
  }
  for (int i = 0; i < m->n; i++)
    if (!isfinite(f[i])) return -1;
  return 0;
}

static int model_root(double t, const double *y, double *g, void *ud)
{
  cpl_model *m = ud;
  cpl_eval ev;
  int r = cpl_model_eval(m, m->phase, t, y, &ev);
  if (r == CPL_EVAL_VIOLATION) {
    note_violation(m, t, &ev);
    return 1;
  }
  if (r != 0) return r;
  g[0] = ev.cond / m->p.threshold - 1;
  return 0;
}

#define REQ(cond, ...)                                                                                       \
  do {                                                                                                       \
    if (!(cond)) return pc_raise(ctx, PC_ERR_INVALID, __VA_ARGS__);                                          \
  } while (0)

static pc_status validate(pc_ctx *ctx, const cpl_model_params *p, const cpl_proppant *pp)
{
  const char *nm = pp->name;
  REQ(pp->diameter > 0 && pp->diameter < 0.1, "proppant '%s': diameter = %g m (allowed: 0 < d < 0.1 m)", nm,
      pp->diameter);
  REQ(pp->sigma0 > 0, "proppant '%s': strength sigma0 = %g Pa (must be > 0)", nm, pp->sigma0);
  REQ(pp->d_ref > 0, "proppant '%s': d_ref = %g m (must be > 0)", nm, pp->d_ref);
  REQ(pp->weibull_m >= 0.5 && pp->weibull_m <= 100, "proppant '%s': weibull_m = %g (allowed: 0.5-100)", nm,
      pp->weibull_m);
  REQ(pp->density > 0, "proppant '%s': density = %g kg/m^3 (must be > 0)", nm, pp->density);
  REQ(pp->e0 > 0.05 && pp->e0 < 3, "proppant '%s': e0 = %g (allowed: 0.05-3)", nm, pp->e0);
  REQ(pp->grain_E > 0 && pp->grain_nu > -1 && pp->grain_nu < 0.5,
      "proppant '%s': grain E = %g Pa, nu = %g (need E > 0, -1 < nu < 0.5)", nm, pp->grain_E, pp->grain_nu);
  if (p->on[CPL_MECH_CORROSION]) {
    REQ(pp->sc_n > 2 && pp->sc_n <= 500, "proppant '%s': stress-corrosion n = %g (allowed: 2 < n <= 500)", nm,
        pp->sc_n);
    REQ(pp->sc_Ea >= 0, "proppant '%s': stress-corrosion Ea = %g J/mol (must be >= 0)", nm, pp->sc_Ea);
  }
  REQ(pp->ps_factor >= 0, "proppant '%s': ps_factor = %g (must be >= 0)", nm, pp->ps_factor);
  /* Every range here is the config schema's (cpl_config.c) or wider, so that
   * whatever `check` accepts the model accepts too (test_rank ranges_agree). */
  REQ(p->shmin0 >= 0 && p->shmin0 <= 1e9, "site.shmin = %g Pa (allowed: 0-1 GPa)", p->shmin0);
  REQ(p->p0 >= 0, "site.pore_pressure = %g Pa (must be >= 0)", p->p0);
  REQ(p->T_res > 0 && p->T_res <= 1000, "site.temperature = %g K (allowed: 0-1000 K)", p->T_res);
  REQ(p->rock_E > 0, "rock.E = %g Pa (must be > 0)", p->rock_E);
  REQ(p->rock_nu > -1 && p->rock_nu < 0.5, "rock.nu = %g (allowed: -1 < nu < 0.5)", p->rock_nu);
  REQ(p->biot >= 0 && p->biot <= 1, "rock.biot = %g (allowed: 0-1)", p->biot);
  REQ(p->thermal_factor >= 0 && p->thermal_factor <= 1, "mechanisms.thermal.factor = %g (allowed: 0-1)",
      p->thermal_factor);
  REQ(p->concentration > 0, "fracture.concentration = %g kg/m^2 (must be > 0)", p->concentration);
  REQ(p->life > 0, "life = %g s (must be > 0)", p->life);
  REQ(p->nphases >= 1 && p->nphases <= CPL_MAX_PHASES, "schedule: %d phases (allowed: 1-%d)", p->nphases,
      CPL_MAX_PHASES);
  for (int i = 0; i < p->nphases; i++) {
    const cpl_phase *ph = &p->phases[i];
    REQ(ph->duration > 0, "schedule[%d] '%s': duration = %g s (must be > 0)", i, ph->name, ph->duration);
    REQ(ph->p_fluid >= 0, "schedule[%d] '%s': pressure = %g Pa (must be >= 0)", i, ph->name, ph->p_fluid);
    REQ(ph->T_fluid > 0 && ph->T_fluid <= 1000, "schedule[%d] '%s': temperature = %g K (allowed: 0-1000 K)",
        i, ph->name, ph->T_fluid);
  }
  /* Above 1e-4 the answer is not what it claims (rtol 1e-3: a 20-year value
   * 10 % off; 0.1: strains past 1): refused, not integrated (docs/coupling.md). */
  double rtol_max = p->bench_loose_rtol ? 0.1 : CPL_RTOL_MAX;
  REQ(p->rtol >= 1e-13 && p->rtol <= rtol_max, "numerics.rtol = %g (allowed: 1e-13 - %g)", p->rtol, rtol_max);
  if (p->on[CPL_MECH_PORO]) REQ(p->tau_p > 0, "mechanisms.poroelastic.tau = %g s (must be > 0)", p->tau_p);
  if (p->on[CPL_MECH_THERMAL]) REQ(p->tau_T > 0, "mechanisms.thermal.tau = %g s (must be > 0)", p->tau_T);
  if (p->on[CPL_MECH_CREEP])
    REQ(p->creep_tau_r > 0 && p->creep_tau_c > 0 && p->creep_c >= 0 && p->creep_recover >= 0 &&
            p->creep_recover <= 1,
        "mechanisms.creep: tau_r = %g s, tau_c = %g s, c = %g, recover = %g (need tau > 0, c >= 0, 0 <= "
        "recover <= 1)",
        p->creep_tau_r, p->creep_tau_c, p->creep_c, p->creep_recover);
  if (p->on[CPL_MECH_CORROSION])
    REQ(p->sc_t_ref > 0 && p->sc_T_ref > 0 && p->sc_beta > 0 && p->sc_floor > 0 && p->sc_floor <= 1 &&
            p->sc_rate_cap >= 1,
        "mechanisms.corrosion: t_ref = %g s, T_ref = %g K, beta = %g, floor = %g, rate_cap = %g (need > 0, 0 "
        "< floor <= 1, cap >= 1)",
        p->sc_t_ref, p->sc_T_ref, p->sc_beta, p->sc_floor, p->sc_rate_cap);
  if (p->on[CPL_MECH_EMBED])
    REQ(p->emb_tau > 0 && p->emb_factor >= 0,
        "mechanisms.embedment: tau = %g s, factor = %g (need tau > 0, factor >= 0)", p->emb_tau,
        p->emb_factor);
  if (p->on[CPL_MECH_DISSOLVE])
    REQ(p->ps_rate >= 0 && p->ps_T_ref > 0 && p->ps_sigma_ref > 0 && p->ps_d_ref > 0 && p->ps_max > 0 &&
            p->ps_max < 1,
        "mechanisms.dissolution: rate = %g 1/s, T_ref = %g K, sigma_ref = %g Pa, d_ref = %g m, max = %g "
        "(need > 0, max < 1)",
        p->ps_rate, p->ps_T_ref, p->ps_sigma_ref, p->ps_d_ref, p->ps_max);
  if (p->on[CPL_MECH_FINES])
    REQ(p->fm_beta >= 0 && p->fm_beta <= 1e4 && p->fm_u_cr > 0 && p->fm_tau > 0 && p->fm_ratio > 0,
        "mechanisms.fines: beta = %g, critical_velocity = %g m/s, tau = %g s, grain_stress_ratio = %g (need "
        "0 <= beta "
        "<= 1e4, velocity > 0, tau > 0, ratio > 0)",
        p->fm_beta, p->fm_u_cr, p->fm_tau, p->fm_ratio);
  if (p->cyc_on) {
    int it = cpl_cyc_type_index(pp->type);
    REQ(it >= 0,
        "proppant '%s': type '%s' has no mechanisms.cyclic.fines_per_cycle value (allowed: white_sand, "
        "resin_coated_sand, lwc, intermediate_ceramic, bauxite)",
        nm, pp->type);
    REQ(p->cyc_fines[it] >= 0 && p->cyc_fines[it] <= 1 && p->cyc_amp_ref > 0 && p->cyc_amp_ref <= 1 &&
            p->cyc_g >= 0,
        "mechanisms.cyclic: fines_per_cycle.%s = %g, reference_amplitude = %g, fines_g = %g (need 0-1, 0 < "
        "amplitude "
        "<= 1, g >= 0)",
        pp->type, p->cyc_fines[it], p->cyc_amp_ref, p->cyc_g);
  }
  return PC_OK;
}

pc_status cpl_model_create(pc_ctx *ctx, const cpl_model_params *p, const cpl_proppant *pp,
                           const cpl_response *resp, cpl_model **out)
{
  *out = NULL;
  if (!resp || !resp->fn) return pc_raise(ctx, PC_ERR_INVALID, "model: no pack response");
  if (!(resp->ref_time >= 0 && resp->ref_time <= 3.2e10))
    return pc_raise(ctx, PC_ERR_INVALID, "response.reference_time = %g s (allowed: 0 - 1000 yr)",
                    resp->ref_time);
  PC_TRY(validate(ctx, p, pp));
  cpl_model *m = pc_calloc(ctx, 1, sizeof *m);
  if (!m) return PC_ERR_NOMEM;
  m->ctx = ctx;
  m->p = *p;
  m->pp = *pp;
  m->resp = *resp;
  m->n = 1; /* the conductivity integral */
  for (int i = 0; i < CPL_NMECH; i++) {
    m->idx[i] = -1;
    if (p->on[i]) {
      m->idx[i] = m->n;
      m->n += mechs[i].nstate;
    }
  }
  m->A = cpl_stress_path(p);
  m->w0 = cpl_initial_width(p, pp);
  m->ss0 = cpl_size_strength(pp, pp->sigma0);
  m->t_resp = resp->ref_time;
  m->cyc_fc = p->cyc_on ? p->cyc_fines[cpl_cyc_type_index(pp->type)] : 0;
  /* Phases: cut at the life, last one extended to it. */
  double t = 0;
  m->nph = 0;
  for (int i = 0; i < p->nphases && t < p->life; i++) {
    m->tphase[m->nph++] = t;
    t += p->phases[i].duration;
  }
  m->tphase[m->nph] = p->life;
  *out = m;
  return PC_OK;
}

void cpl_model_destroy(cpl_model **mp)
{
  if (!mp || !*mp) return;
  pc_free((*mp)->ctx, *mp, sizeof **mp);
  *mp = NULL;
}

void cpl_result_free(pc_ctx *ctx, cpl_result *r)
{
  if (!r) return;
  pc_free(ctx, r->traj, r->ntraj * CPL_TRAJ_NCOL * sizeof(double));
  r->traj = NULL;
  r->ntraj = 0;
}

static void record(const cpl_model *m, const cpl_eval *ev, double integral, double *row)
{
  double v[CPL_TRAJ_NCOL] = {ev->t,     (double)m->phase, ev->p_fluid, ev->p_res,         ev->T,
                             ev->shmin, ev->stress,       ev->s_ratio, ev->strain,        ev->embed,
                             ev->width, ev->perm,         ev->cond,    integral * m->cref};
  memcpy(row, v, sizeof v);
}

/* The check of an accepted state (not a trial one): every constrained state
 * non-negative to within its absolute tolerance (CVODE accepts violations
 * below the error weight), strain in [0, 1), width > 0, K > 0 (the eval).
 * Returns PC_OK or raises PC_ERR_NUMERIC naming what, where and why. */
static pc_status check_accepted(cpl_model *m, int ph, double t, const double *y, cpl_eval *ev)
{
  pc_ctx *ctx = m->ctx;
  int r = cpl_model_eval(m, ph, t, y, ev);
  const char *pname = m->p.phases[ph].name;
  if (r == CPL_EVAL_VIOLATION)
    return pc_raise(ctx, PC_ERR_NUMERIC,
                    "candidate '%s': state check failed at t = %.6g s (%.4g d), phase %d '%s': %s",
                    m->pp.name, t, t / PC_DAY, ph, pname, ev->violation);
  if (r != 0)
    return pc_raise(
        ctx, r > 0 ? PC_ERR_OUT_OF_DOMAIN : PC_ERR_NUMERIC,
        "candidate '%s': the pack response (%s) %s at t = %.6g s, phase %d '%s' (stress %.4g MPa)",
        m->pp.name, m->resp.name ? m->resp.name : "?", r > 0 ? "is outside its domain" : "failed", t, ph,
        pname, ev->stress / PC_MPA);
  for (int i = 0; i < CPL_NMECH; i++) {
    int k = m->idx[i];
    if (k < 0) continue;
    for (int j = 0; j < mechs[i].nstate; j++) {
      double tol = 10 * m->p.rtol * mechs[i].typical[j];
      if (mechs[i].nonneg[j] && !(y[k + j] >= -tol))
        return pc_raise(
            ctx, PC_ERR_NUMERIC,
            "candidate '%s': state check failed at t = %.6g s (%.4g d), phase %d '%s': %s = %.6g %s "
            "(need >= 0, tolerance %.3g); likely cause: the integrator's positivity constraint was not "
            "met (numerics.rtol)",
            m->pp.name, t, t / PC_DAY, ph, pname, mechs[i].state[j], y[k + j], mechs[i].state_unit[j], tol);
    }
  }
  return PC_OK;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

pc_status cpl_model_run(cpl_model *m, cpl_result *res)
{
  pc_ctx *ctx = m->ctx;
  const cpl_model_params *p = &m->p;
  memset(res, 0, sizeof *res);
  double t0wall = pc_now();
  res->t_threshold = INFINITY;
  m->viol[0] = '\0';
  res->w0 = m->w0;
  res->nstate = m->n;
  for (int k = 0; k < CPL_NREPORT; k++)
    res->cond[k] = res->perm[k] = res->width[k] = res->stress[k] = NAN;
  int n = m->n;
  double y[1 + 8], atol[1 + 8], cons[1 + 8];
  /* initial state */
  m->phase = 0;
  y[0] = 0;
  cpl_cycle_init(&m->cyc, 0);
  {
    double tmp[1 + 8] = {0};
    if (m->idx[CPL_MECH_PORO] >= 0) tmp[m->idx[CPL_MECH_PORO]] = p->p0 / PC_MPA;
    cpl_eval ev;
    int r = cpl_model_eval(m, 0, 0, tmp, &ev);
    if (r != 0)
      return pc_raise(
          ctx, r > 0 ? PC_ERR_OUT_OF_DOMAIN : PC_ERR_NUMERIC,
          "candidate '%s': the pack response (%s) %s at the initial stress %.4g MPa, sigma0 %.4g MPa",
          m->pp.name, m->resp.name ? m->resp.name : "?", r > 0 ? "is outside its domain" : "failed",
          ev.stress / PC_MPA, ev.sigma0_eff / PC_MPA);
    if (m->idx[CPL_MECH_CREEP] >= 0) tmp[m->idx[CPL_MECH_CREEP]] = ev.eq.strain;
    if (m->idx[CPL_MECH_EMBED] >= 0)
      tmp[m->idx[CPL_MECH_EMBED]] = cpl_hertz_embedment(p, &m->pp, ev.stress) * 1e6;
    memcpy(y, tmp, sizeof tmp);
    PC_TRY(check_accepted(m, 0, 0, y, &ev));
    res->cond0 = ev.cond;
    cpl_cycle_init(&m->cyc, ev.stress);
    /* Scale of the integral: the larger of C(0) and the threshold keeps it O(t). */
    m->cref = fmax(fmax(ev.cond, p->threshold), 1e-30);
  }
  atol[0] = p->rtol * 3600;
  cons[0] = 1;
  for (int i = 0; i < CPL_NMECH; i++) {
    int k = m->idx[i];
    if (k < 0) continue;
    for (int j = 0; j < mechs[i].nstate; j++) {
      atol[k + j] = p->rtol * mechs[i].typical[j];
      cons[k + j] = mechs[i].constraint[j];
    }
  }
  /* output times: report times, log-spaced trajectory, phase ends */
  int nout_max = CPL_NREPORT + (p->ntraj > 0 ? p->ntraj : 0) + m->nph + 2;
  double *tout = pc_malloc(ctx, (size_t)nout_max * sizeof(double));
  if (!tout) return PC_ERR_NOMEM;
  int nout = 0;
  for (int k = 0; k < CPL_NREPORT; k++)
    if (cpl_report_times[k] <= p->life * (1 + 1e-12)) tout[nout++] = fmin(cpl_report_times[k], p->life);
  double tfirst = fmin(60.0, p->life / 100);
  for (int k = 0; k < p->ntraj; k++)
    tout[nout++] = p->ntraj > 1 ? tfirst * pow(p->life / tfirst, (double)k / (p->ntraj - 1)) : p->life;
  for (int k = 1; k <= m->nph; k++)
    tout[nout++] = m->tphase[k];
  qsort(tout, (size_t)nout, sizeof(double), cmp_double);
  int nu = 0;
  for (int k = 0; k < nout; k++)
    if (tout[k] > 0 && (nu == 0 || tout[k] > tout[nu - 1] * (1 + 1e-12))) tout[nu++] = tout[k];
  nout = nu;
  size_t nrow = (size_t)nout + 1;
  res->traj = pc_calloc(ctx, nrow * CPL_TRAJ_NCOL, sizeof(double));
  if (!res->traj) {
    pc_free(ctx, tout, (size_t)nout_max * sizeof(double));
    return PC_ERR_NOMEM;
  }
  res->ntraj = 0;
  {
    cpl_eval ev;
    cpl_model_eval(m, 0, 0, y, &ev);
    record(m, &ev, 0, res->traj);
    res->ntraj = 1;
    res->min_width = ev.width;
  }
  cpl_ode_params op = {.type = cpl_ode_type_find(p->method ? p->method : "cvode-bdf"),
                       .n = n,
                       .rhs = model_rhs,
                       .ud = m,
                       .rtol = p->rtol,
                       .atolv = atol,
                       .lband = -1,
                       .uband = -1,
                       .constraints = cons,
                       .nroots = p->threshold > 0 ? 1 : 0,
                       .root = model_root,
                       .root_direction = (const int[]){-1},
                       .max_steps = 50000,
                       .tstop = m->tphase[1],
                       .tstop_set = 1};
  pc_status s = PC_OK;
  if (!op.type) {
    s = pc_raise(ctx, PC_ERR_INVALID, "numerics.method = '%s' (allowed: cvode-bdf, cvode-adams)", p->method);
    goto out;
  }
  int is_cvode = strncmp(cpl_ode_type_name(op.type), "cvode", 5) == 0;
  if (!is_cvode) {
    op.nroots = 0; /* GSL methods (bench only): no roots; threshold from the trajectory */
    op.tstop_set = 0;
  }
  cpl_ode *ode = NULL;
  s = cpl_ode_create(ctx, &op, 0, y, &ode);
  if (s != PC_OK) goto out;
  int ko = 0;
  int rep = 0;
  double tcur = 0;
  for (int ph = 0; ph < m->nph && s == PC_OK; ph++) {
    m->phase = ph;
    double tend = m->tphase[ph + 1];
    if (ph > 0) {
      if (p->cyc_on) {
        /* cyclic loading: the stress at the end of the old phase and at the
         * start of the new one are two samples of the history; a reload below
         * the peak adds fines, which hold (no state) until the next boundary */
        cpl_eval e_end, e_start;
        int r1 = cpl_model_eval(m, ph - 1, tcur, y, &e_end), r2 = cpl_model_eval(m, ph, tcur, y, &e_start);
        if (r1 == 0 && r2 == 0)
          cpl_cycle_boundary(&m->cyc, e_end.stress, e_start.stress, m->cyc_fc, p->cyc_amp_ref);
      }
      if (is_cvode) cpl_ode_set_tstop(ode, tend);
      s = cpl_ode_reinit(ode, tcur, y);
      if (s != PC_OK) break;
      /* C jumps where p_f and T_fluid do: a root of a continuous g cannot see
       * a jump, so C at the start of every phase is compared with the
       * threshold here (bauxite 20/40 at 2,300 md ft: 2,320 at the end of
       * shut-in, 1,890 when production starts: 0.575 y, test_model). */
      cpl_eval ev;
      s = check_accepted(m, ph, tcur, y, &ev);
      if (s != PC_OK) break;
      if (p->threshold > 0 && !isfinite(res->t_threshold) && ev.cond < p->threshold) {
        res->t_threshold = tcur;
        if (is_cvode) cpl_ode_roots_off(ode);
      }
    }
    while (ko < nout && tout[ko] <= tend * (1 + 1e-12) && s == PC_OK) {
      double target = fmin(tout[ko], tend);
      int root = 0;
      s = cpl_ode_advance(ode, target, &tcur, y, &root);
      if (s != PC_OK) break;
      cpl_eval ev;
      s = check_accepted(m, ph, tcur, y, &ev);
      if (s != PC_OK) break;
      if (root) {
        int info[1];
        cpl_ode_root_info(ode, info);
        if (info[0] < 0 && !isfinite(res->t_threshold)) res->t_threshold = tcur;
        cpl_ode_roots_off(ode); /* only the first crossing is wanted */
        continue;
      }
      if (!is_cvode && p->threshold > 0 && !isfinite(res->t_threshold) && ev.cond < p->threshold)
        res->t_threshold = tcur; /* resolution of the output grid only */
      res->min_width = fmin(res->min_width, ev.width);
      record(m, &ev, y[0], res->traj + res->ntraj * CPL_TRAJ_NCOL);
      res->ntraj++;
      while (rep < CPL_NREPORT && cpl_report_times[rep] <= tcur * (1 + 1e-9)) {
        if (fabs(cpl_report_times[rep] - tcur) <= 1e-9 * tcur) {
          res->cond[rep] = ev.cond;
          res->perm[rep] = ev.perm;
          res->width[rep] = ev.width;
          res->stress[rep] = ev.stress;
        }
        rep++;
      }
      ko++;
    }
  }
  if (s == PC_OK) {
    cpl_eval ev;
    cpl_model_eval(m, m->nph - 1, tcur, y, &ev);
    res->cond_end = ev.cond;
    res->cond_mean = y[0] * m->cref / p->life;
    res->cyc_cycles = m->cyc.cycles;
    res->cyc_fines = m->cyc.fines;
    res->fines_mobile_end = m->idx[CPL_MECH_FINES] >= 0 ? y[m->idx[CPL_MECH_FINES]] : 0;
    res->impedance_end = ev.cond > 0 ? p->mu * p->flow_length / (ev.cond * p->flow_height) : INFINITY;
    /* the threshold at t = 0 itself */
    if (p->threshold > 0 && res->cond0 < p->threshold) res->t_threshold = 0;
  } else if (strncmp(ctx->msg, "candidate '", 11) != 0) {
    char msg[PC_MSG_MAX];
    snprintf(msg, sizeof msg, "%s", ctx->msg);
    if (m->viol[0])
      pc_raise(ctx, s, "candidate '%s': %s; last refused trial state: %s", m->pp.name, msg, m->viol);
    else
      pc_raise(ctx, s, "candidate '%s': %s", m->pp.name, msg);
  }
  cpl_ode_get_stats(ode, &res->stats);
  cpl_ode_destroy(&ode);
out:
  pc_free(ctx, tout, (size_t)nout_max * sizeof(double));
  res->wall = pc_now() - t0wall;
  return s;
}

/* The pack's time mechanisms, on or off, and for those whose parameters
 * have no published source (docs/coupling.md, "Time mechanisms: values and
 * sources") that they are off for that reason, or, switched on, that they
 * run on unsourced values. The stress-path mechanisms (poroelastic,
 * thermal) are not listed: the tables and the validation switch them off. */
const char *cpl_mech_summary(const cpl_model_params *p, double ref_time, char *buf, size_t n)
{
  char creep[80];
  if (!p->on[CPL_MECH_CREEP])
    snprintf(creep, sizeof creep, "off");
  else if (ref_time > 0)
    snprintf(creep, sizeof creep, "on beyond the response's %.4g h", ref_time / 3600);
  else
    snprintf(creep, sizeof creep, "on from t = 0");
  char emb[80];
  if (!p->on[CPL_MECH_EMBED])
    snprintf(emb, sizeof emb, "off");
  else if (p->emb_factor == 1)
    snprintf(emb, sizeof emb, "elastic only (growth: no source)");
  else
    snprintf(emb, sizeof emb, "growing to %.3g x elastic (no source)", p->emb_factor);
  snprintf(
      buf, n,
      "creep %s; corrosion %s; embedment %s; dissolution %s; cyclic %s; fines %s; resin coat not modelled",
      creep, p->on[CPL_MECH_CORROSION] ? "on (no source)" : "off (no source)", emb,
      p->on[CPL_MECH_DISSOLVE] ? "on (no source)" : "off (no source)",
      p->cyc_on ? "on (weak source)" : "off (weak source)",
      p->on[CPL_MECH_FINES] ? "on (no source)" : "off (no source)");
  return buf;
}
