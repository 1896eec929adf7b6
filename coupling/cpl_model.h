/* cpl_model.h - time-dependent closure stress and conductivity of one
 * proppant pack in one fracture, integrated with CVODE (cpl_ode.h).
 *
 * Effective closure stress on the pack: s' = max(0, Shmin(t) - p_f(t)),
 *   Shmin = Shmin0 + A (p_r - p0) + E a_T (T_face - T_res)/(1 - nu) * f_geom,
 *   A = a_B (1 - 2 nu)/(1 - nu);
 * p_f and the fluid temperature are set per phase of the operations
 * schedule; the mechanisms (a const table, cpl_mech_find) add states:
 *   poroelastic  p_r   near-fracture pore pressure relaxing to p_f (tau_p)
 *   thermal      dT    fracture-face temperature change relaxing to T_fluid - T_res (tau_T)
 *   creep        e_p, e_c  pack strain relaxing to the response's equilibrium (tau_r) plus a
 *                          log-time creep strain e_c = C ln(1 + t/tau_c), C = c_a * e_eq
 *   corrosion    q     q = -ln u, u = s^(n-2), s = grain strength / initial strength; Charles'
 *                      law of static fatigue: du/dt = -(1/t_ref) (s'_g/s_s)^n exp(-Ea/R (1/T - 1/T_ref)),
 *                      so u = 1 - t/t_f at constant load: t_f = t_ref (s_s/s'_g)^n Arrhenius^-1
 *   embedment    d_e   embedment per face relaxing to the Hertz value (tau_e)
 *   dissolution  e_s   pressure-solution compaction strain (Arrhenius, ~ s'/d^3)
 *   fines        sigma fraction of the pack's fines mobilised by the flow and strained
 *                      (K / (1 + beta sigma)); no recovery (cpl_mech.h)
 * and, without a state, cyclic loading: fines added at each reload of the
 * pack below its peak stress at a phase boundary (K / (1 + g f)^2; cpl_mech.h).
 * Width w = w0 (1 - e_p - e_c - e_s) - 2 d_e, conductivity C = K w, where K
 * is the pack response's permeability at s' and the degraded strength
 * (Kozeny-Carman-corrected for the extra compaction of creep and dissolution).
 * A mechanism that is off has no state and costs nothing. */
#ifndef CPL_MODEL_H
#define CPL_MODEL_H
#include "cpl_ode.h"
#include "pc_core.h"

#define CPL_NAME_MAX   64
#define CPL_MAX_PHASES 16
/* Loosest relative tolerance accepted (config and model): at 1e-4 the model's
 * integration error is ~5e-4 relative (docs/performance.md); looser ones give
 * answers off by more than they claim. */
#define CPL_RTOL_MAX 1e-4

/* One candidate proppant. */
typedef struct {
  char name[CPL_NAME_MAX]; /* "bauxite 20/40" */
  char type[CPL_NAME_MAX]; /* "bauxite" */
  char mesh[16];           /* "20/40" */
  double diameter;         /* median grain diameter, m */
  double sigma0;           /* characteristic grain strength F/d^2 at d_ref, Pa */
  double d_ref;            /* reference size of sigma0, m */
  double weibull_m;        /* Weibull modulus, - */
  double density;          /* apparent grain density, kg/m^3 */
  double e0;               /* void ratio of the unloaded pack, - */
  double grain_E;          /* grain Young's modulus, Pa */
  double grain_nu;         /* grain Poisson ratio, - */
  double sc_n;             /* stress-corrosion exponent n, - */
  double sc_Ea;            /* stress-corrosion activation energy, J/mol */
  double ps_factor;        /* pressure-solution rate relative to quartz, - */
} cpl_proppant;

/* The pack's equilibrium response at a stress. */
typedef struct {
  double strain;       /* oedometric strain from the unloaded pack, - */
  double void_ratio;   /* e at the stress, - */
  double permeability; /* K, m^2 */
  double k_rel_err;    /* 1-sigma relative error of K, - */
  double strain_err;   /* 1-sigma absolute error of the strain, - */
} cpl_pack_state;

/* Returns 0 ok, > 0 outside the response's domain (recoverable: CVODE
 * retries smaller), < 0 failure. sigma0 is the current (degraded)
 * characteristic strength at the proppant's d_ref, Pa; stress in Pa. */
typedef int (*cpl_response_fn)(void *ud, const cpl_proppant *pp, double stress, double sigma0,
                               cpl_pack_state *out);
typedef struct {
  cpl_response_fn fn;
  void *ud;         /* borrowed */
  const char *name; /* shown in reports: "analytic (no DEM)", "surrogate FILE" */
  double ref_time;  /* time at constant stress the response's answer stands for, s: the analytic response
                       is calibrated on API RP 19D tables, i.e. the pack after 50 h at each stress, so the
                       time mechanisms (creep, corrosion, embedment growth, dissolution) add only what
                       happens beyond it (docs/coupling.md "The lab's 50 h"). 0 (a DEM surrogate: a
                       quasi-static pack with no time in it): they act from t = 0. */
} cpl_response;

/* Analytic, no-DEM response (lower fidelity; docs/coupling.md): Weibull
 * crushed fraction chi = 1 - exp(-(beta s'/s_s(d))^m), s_s(d) = sigma0
 * (d/d_ref)^(-3/m); void-ratio loss L = de_crush chi + (1+e0) c_H (s'/E*)^(2/3)
 * (Hertz-type compaction), saturating: e = e_lim + (e0 - e_lim) exp(-L/(e0 - e_lim));
 * specific surface S0 = 6/d (1 + g chi) for fines;
 * K = e^3/((1+e) 5 S0^2) (Kozeny-Carman, C = 5). */
typedef struct {
  double beta;           /* grain stress / pack stress (force-chain amplification), - */
  double de_crush;       /* void-ratio loss when every grain has crushed, - */
  double fines_g;        /* specific-surface gain of a fully crushed pack, - */
  double hertz_c;        /* coefficient of the Hertzian strain (s'/E*)^(2/3), - */
  double e_lim;          /* void ratio a fully compacted, crushed pack tends to, - */
  double k_rel_err;      /* stated 1-sigma relative error of K, - */
  double strain_rel_err; /* stated 1-sigma relative error of the strain, - */
  double ref_time;       /* time at stress its calibration data stand for (API RP 19D: 50 h), s; copied into
                            cpl_response.ref_time by whoever builds the response */
} cpl_analytic_params;
/* The defaults of the `response.*` keys of the config schema (cpl_config.c;
 * calibration in docs/coupling.md). Resolves an empty config: about 15 ms. */
void cpl_analytic_defaults(cpl_analytic_params *a);
int cpl_response_analytic(void *ud, const cpl_proppant *pp, double stress, double sigma0,
                          cpl_pack_state *out);

/* One phase of the operations schedule. */
typedef struct {
  char name[CPL_NAME_MAX];
  double duration; /* s */
  double p_fluid;  /* fluid pressure in the fracture, Pa */
  double T_fluid;  /* fluid temperature at the fracture faces, K */
} cpl_phase;

/* Mechanisms: a const table, found by name. */
typedef enum {
  CPL_MECH_PORO,
  CPL_MECH_THERMAL,
  CPL_MECH_CREEP,
  CPL_MECH_CORROSION,
  CPL_MECH_EMBED,
  CPL_MECH_DISSOLVE,
  CPL_MECH_FINES,
  CPL_NMECH
} cpl_mech_id;
typedef struct {
  const char *name; /* "poroelastic", ... */
  cpl_mech_id id;
  int nstate;
  const char *state[2]; /* state names */
  const char *state_unit[2];
  double constraint[2]; /* CVODE constraint codes (1: CVODE keeps the state >= 0) */
  double typical[2];    /* typical magnitude (absolute-tolerance scale), state units */
  int nonneg[2]; /* >= 0 by its physics: checked on every accepted state (to 10 atol), enforced or not */
  const char *help;
} cpl_mech;
const cpl_mech *cpl_mech_find(const char *name);
const cpl_mech *cpl_mech_at(int i); /* i < CPL_NMECH */

typedef struct {
  /* site (SI) */
  double shmin0;         /* minimum horizontal stress at rest, Pa */
  double p0;             /* initial pore pressure, Pa */
  double T_res;          /* reservoir temperature, K */
  double rock_E;         /* rock Young's modulus, Pa */
  double rock_nu;        /* rock Poisson ratio, - */
  double biot;           /* Biot coefficient, - */
  double alpha_T;        /* rock linear thermal expansion, 1/K */
  double thermal_factor; /* geometry factor of thermal destressing, [0, 1] */
  double concentration;  /* proppant areal concentration, kg/m^2 */
  /* hydraulics of the impedance (per fracture) */
  double mu;          /* fluid viscosity, Pa s */
  double flow_length; /* injector-producer distance along the fracture, m */
  double flow_height; /* fracture extent normal to the flow, m */
  double rate;        /* circulation rate, m^3/s */
  double threshold;   /* conductivity threshold for the root, m^3 */
  /* schedule: the last phase is extended (or the schedule cut) to `life` */
  int nphases;
  cpl_phase phases[CPL_MAX_PHASES];
  double life; /* s */
  /* mechanisms */
  int on[CPL_NMECH];    /* 1 = on */
  double tau_p;         /* poroelastic: pore-pressure relaxation time, s */
  double tau_T;         /* thermal: face-temperature relaxation time, s */
  double creep_tau_r;   /* creep: relaxation time to the equilibrium strain, s */
  double creep_tau_c;   /* creep: onset time of log-time creep, s */
  double creep_c;       /* creep: C / e_eq (C_alpha/C_c), - */
  double creep_recover; /* creep: recoverable fraction of strain on unloading, - */
  double sc_t_ref;      /* corrosion: lifetime at s'_g = s_s and T_ref, s */
  double sc_T_ref;      /* corrosion: reference temperature, K */
  double sc_beta;       /* corrosion: grain stress / pack stress, - */
  double sc_floor;      /* corrosion: lowest strength fraction (fragments are stronger), - */
  double sc_rate_cap;   /* corrosion: largest acceleration factor (r/r_ref)^n Arrhenius, - */
  double emb_tau;       /* embedment: relaxation time, s */
  double emb_factor;    /* embedment: multiplier on the Hertz value (softened rock), - */
  double ps_rate;       /* dissolution: strain rate at the reference state, 1/s */
  double ps_Ea;         /* dissolution: activation energy, J/mol */
  double ps_T_ref;      /* dissolution: reference temperature, K */
  double ps_sigma_ref;  /* dissolution: reference stress, Pa */
  double ps_d_ref;      /* dissolution: reference grain size, m */
  double ps_max;        /* dissolution: largest compaction strain, - */
  /* fines migration (on[CPL_MECH_FINES]) and cyclic loading (cyc_on); docs/coupling.md */
  double fm_beta;      /* fines: formation-damage coefficient, K/K0 = 1/(1 + beta sigma), - */
  double fm_u_cr;      /* fines: critical superficial velocity of mobilisation, m/s */
  double fm_tau;       /* fines: time to strain the mobilised fines, s */
  double fm_ratio;     /* fines: grain / pack stress of the Weibull crushed fraction (fines available), - */
  int cyc_on;          /* cyclic loading: 1 = on (no state: applied at the phase boundaries) */
  double cyc_fines[5]; /* cyclic: fines per cycle at the reference amplitude, per type (cpl_cyc_types), - */
  double cyc_amp_ref;  /* cyclic: reference amplitude / peak stress of those tests, - */
  double cyc_g;        /* cyclic: specific-surface gain per unit fines fraction, - */
  /* numerics */
  const char *method;   /* cpl_ode type name; NULL: cvode-bdf */
  double rtol;          /* relative tolerance, - */
  int bench_loose_rtol; /* bench only (bench/work_precision.c): accept rtol up to 0.1, to measure the error
                           of tolerances the tool refuses; no config key sets it */
  double response_z;    /* evaluate the response at K (1 + z err), strain - z err (z = +-1: bounds) */
  int ntraj;            /* trajectory samples (log-spaced) besides phase ends; 0: none */
} cpl_model_params;

/* FORGE defaults: the config schema's (cpl_config.c, the one place a default
 * is written; docs/coupling.md gives the sources), read by resolving an empty
 * config (about 15 ms: units are loaded). Should that fail (UDUNITS-2's
 * database missing) every field is 0 and rtol NAN, which cpl_model_create
 * refuses naming numerics.rtol. method is NULL (= cvode-bdf). */
void cpl_model_defaults(cpl_model_params *p);

/* One line naming the pack's time mechanisms as on or off, and which run
 * (or would run) on values with no published source (docs/coupling.md, "Time
 * mechanisms: values and sources"); ref_time is the response's
 * (cpl_response.ref_time). Writes into buf (n bytes) and returns it. */
const char *cpl_mech_summary(const cpl_model_params *p, double ref_time, char *buf, size_t n);

#define CPL_NREPORT 5
extern const double cpl_report_times[CPL_NREPORT]; /* 1 d, 30 d, 1 y, 5 y, 20 y (s) */

#define CPL_TRAJ_NCOL 14
extern const char *const cpl_traj_cols[CPL_TRAJ_NCOL];
extern const char *const cpl_traj_units[CPL_TRAJ_NCOL];

typedef struct {
  double cond[CPL_NREPORT];   /* conductivity at the report times (NAN past the life), m^3 */
  double perm[CPL_NREPORT];   /* permeability there, m^2 */
  double width[CPL_NREPORT];  /* width there, m */
  double stress[CPL_NREPORT]; /* effective closure stress there, Pa */
  double cond0;               /* conductivity at t = 0+, m^3 */
  double cond_end;            /* at the end of life, m^3 */
  double cond_mean;           /* life-averaged conductivity (integral / life), m^3 */
  double t_threshold;         /* first time C < threshold, s; INFINITY if never */
  double impedance_end;       /* mu L / (C h) at the end of life, Pa s/m^3 */
  double min_width;           /* m */
  double w0;                  /* initial pack width, m */
  double cyc_cycles;          /* cyclic: equivalent cycles at the reference amplitude over the life, - */
  double cyc_fines;           /* cyclic: fines fraction the cycles added, - */
  double fines_mobile_end;    /* fines: strained fines fraction at the end of life, - */
  int nstate;                 /* ODE size */
  cpl_ode_stats stats;
  double wall;  /* s */
  size_t ntraj; /* trajectory rows */
  double *traj; /* ntraj x CPL_TRAJ_NCOL, row-major, owned (cpl_result_free) */
} cpl_result;
void cpl_result_free(pc_ctx *ctx, cpl_result *r);

/* Quantities at one state (also used by tests). */
typedef struct {
  double t;            /* s */
  double p_fluid;      /* Pa */
  double p_res;        /* Pa */
  double dT;           /* face temperature - T_res, K */
  double T;            /* K */
  double shmin;        /* Pa */
  double stress;       /* effective closure stress on the pack, Pa */
  double sigma0_eff;   /* degraded strength, Pa */
  double s_ratio;      /* sigma0_eff / sigma0, - */
  cpl_pack_state eq;   /* the response at (stress, sigma0_eff) */
  double strain;       /* the pack's compaction strain: e_p + e_c + e_s, its part beyond the response's
                        * equilibrium saturating at a void ratio of 0.1 (cpl_model_eval), - */
  double embed;        /* embedment per face, m */
  double width;        /* m */
  double perm;         /* m^2 */
  double cond;         /* m^3 */
  double fines;        /* fines available to migrate (crushed fraction + cyclic fines), - */
  double velocity;     /* superficial velocity rate/(flow_height width), m/s */
  double k_mech;       /* permeability factor of the cyclic fines and migrated fines, - */
  char violation[256]; /* set when the eval returns CPL_EVAL_VIOLATION: what broke, its value and the likely
                          cause */
} cpl_eval;

/* cpl_model_eval's return for a state the model cannot mean (strain outside
 * [0, 1), width <= 0, K <= 0): recoverable for the integrator (a trial step
 * is retried smaller); at an accepted state it stops the candidate, with
 * ev->violation in the message (docs/coupling.md "What is checked"). */
#define CPL_EVAL_VIOLATION 2

typedef struct cpl_model cpl_model;

/* Validates params and proppant: PC_ERR_INVALID naming the offending input
 * (e.g. "proppant 'x': diameter = -1 m"). params, proppant and response are
 * copied (response->ud stays borrowed). */
pc_status cpl_model_create(pc_ctx *ctx, const cpl_model_params *p, const cpl_proppant *pp,
                           const cpl_response *resp, cpl_model **out);
/* Integrate over the life. Statuses: PC_OK, PC_ERR_SOLVER/NUMERIC (from the
 * integrator, with the candidate's name), PC_ERR_OUT_OF_DOMAIN (the
 * response refused the initial state), PC_ERR_NOMEM. */
pc_status cpl_model_run(cpl_model *m, cpl_result *res);
/* State layout: index of a mechanism's first state, or -1 when off. */
int cpl_model_state_index(const cpl_model *m, cpl_mech_id id);
int cpl_model_nstate(const cpl_model *m);
/* Evaluate the algebraic quantities at (t, y) within phase `phase`. Returns as
 * the response, or CPL_EVAL_VIOLATION (ev->violation says what). Nothing is
 * clamped: strain, width and K are checked before they are used. */
int cpl_model_eval(const cpl_model *m, int phase, double t, const double *y, cpl_eval *ev);
void cpl_model_destroy(cpl_model **m);

/* Poroelastic stress-path coefficient A = a_B (1 - 2 nu)/(1 - nu). */
double cpl_stress_path(const cpl_model_params *p);
/* Initial pack width w0 = concentration (1 + e0) / density, m. */
double cpl_initial_width(const cpl_model_params *p, const cpl_proppant *pp);
/* Hertz embedment per face of a grain pressed by F = s' d^2 into the rock, m. */
double cpl_hertz_embedment(const cpl_model_params *p, const cpl_proppant *pp, double stress);
/* Weibull strength at the proppant's size, s_s(d) = sigma0 (d/d_ref)^(-3/m). */
double cpl_size_strength(const cpl_proppant *pp, double sigma0);

#endif
