/* run.c - one whole oedometer run as an object the caller drives (dem_run.h):
 * preparation, loading by the platen to the target stress or strain limit,
 * the record rows (void ratio, Kozeny-Carman permeability, coordination,
 * forces, energies, inertial number), particle snapshots and size
 * distributions at chosen stresses, checkpoints and resume, and the store
 * layout of docs/dem.md; dem_run_to_store* and dem_run_records are loops over
 * the object. The breakage hook is called from the loading loop
 * (dem_run_advance) only. */
#define _POSIX_C_SOURCE 200809L /* open_memstream (the preparation's log kept with its pack) */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dem_internal.h"
#include "dem_run.h"
#include "frm.h"
#include "params_table.h"
#include "pc_schema.h"
#include "servo.h"

const char *const dem_record_columns[DEM_NCOLS] = {PC_REC_STRAIN,
                                                   PC_REC_STRESS_PLATEN,
                                                   PC_REC_STRESS_BASE,
                                                   PC_REC_VOID_RATIO,
                                                   PC_REC_PERMEABILITY,
                                                   PC_REC_K_OVER_K0,
                                                   PC_REC_SPECIFIC_SURFACE,
                                                   PC_REC_PARTICLES,
                                                   PC_REC_BROKEN,
                                                   PC_REC_COORDINATION,
                                                   PC_REC_COORDINATION_MECH,
                                                   PC_REC_MEAN_CONTACT_FORCE,
                                                   PC_REC_MAX_CONTACT_FORCE,
                                                   PC_REC_KINETIC_ENERGY,
                                                   PC_REC_UNBALANCED,
                                                   PC_REC_INERTIAL_NUMBER,
                                                   PC_REC_TIME,
                                                   PC_REC_STEP,
                                                   PC_REC_HEIGHT,
                                                   PC_REC_ELASTIC_ENERGY};
/* SI; the display units (MPa for the stresses) are pc_schema_dem_records' */
const char *const dem_record_units[DEM_NCOLS] = {"", "Pa", "Pa", "",  "m^2", "", "1/m", "", "",  "",
                                                 "", "N",  "N",  "J", "",    "", "s",   "", "m", "J"};
_Static_assert(DEM_NCOLS == PC_REC_NCOLS, "the records are the schema's");

#define KC_C 5.0 /* Kozeny-Carman constant */

typedef struct {
  double *rows; /* nrec x DEM_NCOLS */
  long nrec, cap;
  double k0;  /* permeability of the first row, m^2 */
  long step0; /* scene step count when loading began */
  double h0;  /* height at the start of loading, m */
  double t0;  /* simulated time at the start of loading, s */
} records;

/* Room for `need` rows (a servo's stress-step rows come on top of the strain
 * rows the capacity was sized for); between steps, never inside one. */
static pc_status records_reserve(pc_ctx *ctx, records *rec, long need)
{
  if (need <= rec->cap) return PC_OK;
  size_t row = DEM_NCOLS * sizeof(double);
  double *t = pc_realloc(ctx, rec->rows, (size_t)rec->cap * row, (size_t)need * row);
  if (!t) return pc_raise(ctx, PC_ERR_NOMEM, "out of memory growing the records to %ld rows", need);
  rec->rows = t, rec->cap = need;
  return PC_OK;
}

/* One record row from the current state. */
static void record_row(dem_scene *s, records *rec)
{
  if (rec->nrec >= rec->cap) return; /* sized for max_strain; cannot overflow in practice */
  double A = s->area;
  double vs = dem_solid_volume(s);
  double e = A * s->zp / vs - 1.0;
  double s2 = 0, s3 = 0;
  for (long i = 0; i < s->n; i++) {
    double d = 2.0 * s->r[i];
    s2 += d * d, s3 += d * d * d;
  }
  double S0 = 6.0 * s2 / s3;
  double K = e * e * e / ((1.0 + e) * KC_C * S0 * S0);
  if (rec->nrec == 0) rec->k0 = K;
  /* Coordination: particle-particle contacts only. Mechanical coordination
   * (Thornton 2000) drops rattlers, particles with fewer than 2 contacts:
   * Z_m = (2C - N1) / (N - N0 - N1). */
  long n0 = 0, n1 = 0;
  for (long i = 0; i < s->n; i++) {
    if (s->ncontact[i] == 0)
      n0++;
    else if (s->ncontact[i] == 1)
      n1++;
  }
  double C = (double)s->ncontacts;
  double Z = s->n ? 2.0 * C / (double)s->n : 0;
  long nm = s->n - n0 - n1;
  double Zm = nm > 0 ? (2.0 * C - (double)n1) / (double)nm : 0;
  double sp = s->wall_f[DEM_WALL_PLATEN] / A, sb = s->wall_f[DEM_WALL_BOTTOM] / A;
  double rate = fabs(s->vp) / s->zp;
  double I = sp > 0 ? rate * s->p.particle_diameter * sqrt(s->rho / sp) : NAN;
  double *r = rec->rows + rec->nrec * DEM_NCOLS;
  r[0] = (rec->h0 - s->zp) / rec->h0;
  r[1] = sp; /* Pa: shown in MPa as sp * 1e-6, the value stores before version 2 held */
  r[2] = sb;
  r[3] = e;
  r[4] = K;
  r[5] = K / rec->k0;
  r[6] = S0;
  r[7] = (double)s->n;
  r[8] = (double)s->broken;
  r[9] = Z;
  r[10] = Zm;
  r[11] = s->ncontacts ? s->sum_fc / (double)s->ncontacts : 0;
  r[12] = s->max_fc;
  r[13] = dem_kinetic_energy(s);
  r[14] = dem_unbalanced_ratio(s);
  r[15] = I;
  r[16] = s->time - rec->t0;
  r[17] = (double)(s->cnt.steps - rec->step0);
  r[18] = s->zp;
  r[19] = s->e_elastic;
  rec->nrec++;
}

static pc_status write_records(dem_scene *s, pc_store *st, const char *group, const records *rec)
{
  char path[512];
  snprintf(path, sizeof path, "%s/" PC_DEM_RECORDS, group);
  (void)s;
  return pc_schema_write_table(st, path, pc_schema_dem_records, DEM_NCOLS, (size_t)rec->nrec, rec->rows);
}

/* Particle snapshot and size distribution under group/snapshots/sKK and
 * group/psd/sKK. Allocation here is outside the time step (between steps,
 * at a handful of chosen stresses). */
static pc_status write_snapshot(dem_scene *s, pc_store *st, const char *group, int k, double strain)
{
  pc_ctx *ctx = s->ctx;
  long n = s->n, m = 0;
  for (long i = 0; i < n; i++)
    for (long q = s->nbr_start[i]; q < s->nbr_start[i + 1]; q++)
      if (s->fn[q] > 0) m++;
  size_t bytes =
      (size_t)(n * 6 + n * 2 + m + 4) * sizeof(double) + (size_t)(2 * m + 2 * n + 2) * sizeof(long);
  double *buf = pc_malloc(ctx, bytes);
  if (!buf) return PC_ERR_NOMEM;
  double *pos = buf, *vel = pos + 3 * n, *rad = vel + 3 * n, *fmx = rad + n, *cf = fmx + n;
  long *pairs = (long *)(cf + m + 1), *ids = pairs + 2 * m + 1, *verts = ids + n;
  double A = s->area;
  for (long i = 0; i < n; i++) {
    pos[3 * i] = s->x[i], pos[3 * i + 1] = s->y[i], pos[3 * i + 2] = s->z[i];
    vel[3 * i] = s->vx[i], vel[3 * i + 1] = s->vy[i], vel[3 * i + 2] = s->vz[i];
    rad[i] = s->r[i];
    ids[i] = s->id[i];
    verts[i] = i; /* XDMF Polyvertex connectivity: ParaView makes no vertex cells without it */
    /* largest normal contact force, walls included (recomputed from overlaps) */
    double f = 0, d;
    if ((d = s->r[i] - s->z[i]) > 0 && s->kw_per_r * s->r[i] * d > f) f = s->kw_per_r * s->r[i] * d;
    if ((d = s->z[i] + s->r[i] - s->zp) > 0 && s->kw_per_r * s->r[i] * d > f) f = s->kw_per_r * s->r[i] * d;
    double rho = sqrt(s->x[i] * s->x[i] + s->y[i] * s->y[i]);
    if (!s->periodic && (d = rho + s->r[i] - s->Rc) > 0 && s->kw_per_r * s->r[i] * d > f)
      f = s->kw_per_r * s->r[i] * d;
    fmx[i] = f;
  }
  long c = 0;
  for (long i = 0; i < n; i++)
    for (long q = s->nbr_start[i]; q < s->nbr_start[i + 1]; q++)
      if (s->fn[q] > 0) {
        long j = s->nbr_j[q];
        pairs[2 * c] = i, pairs[2 * c + 1] = j;
        cf[c] = s->fn[q];
        if (s->fn[q] > fmx[i]) fmx[i] = s->fn[q];
        if (s->fn[q] > fmx[j]) fmx[j] = s->fn[q];
        c++;
      }
  char g[512], p[600];
  snprintf(g, sizeof g, "%s/snapshots/s%02d", group, k);
  pc_status r = pc_store_group(st, g);
  static const char *const xyz[] = {"x", "y", "z"}, *const vxyz[] = {"vx", "vy", "vz"};
  static const char *const mu[] = {"m", "m", "m"}, *const vu[] = {"m/s", "m/s", "m/s"};
  if (r == PC_OK)
    snprintf(p, sizeof p, "%s/positions", g), r = pc_store_write_table(st, p, 3, xyz, mu, (size_t)n, pos);
  if (r == PC_OK)
    snprintf(p, sizeof p, "%s/velocities", g), r = pc_store_write_table(st, p, 3, vxyz, vu, (size_t)n, vel);
  if (r == PC_OK)
    snprintf(p, sizeof p, "%s/radius", g), r = pc_store_write_doubles(st, p, "m", (size_t)n, rad);
  if (r == PC_OK)
    snprintf(p, sizeof p, "%s/max_contact_force", g), r = pc_store_write_doubles(st, p, "N", (size_t)n, fmx);
  if (r == PC_OK) snprintf(p, sizeof p, "%s/id", g), r = pc_store_write_longs(st, p, (size_t)n, ids);
  if (r == PC_OK) snprintf(p, sizeof p, "%s/vertices", g), r = pc_store_write_longs(st, p, (size_t)n, verts);
  if (r == PC_OK)
    snprintf(p, sizeof p, "%s/contacts", g), r = pc_store_write_longs(st, p, (size_t)(2 * m), pairs);
  if (r == PC_OK)
    snprintf(p, sizeof p, "%s/contact_force", g), r = pc_store_write_doubles(st, p, "N", (size_t)m, cf);
  if (r == PC_OK) r = pc_store_attr_double(st, g, "stress_platen_Pa", s->wall_f[DEM_WALL_PLATEN] / A);
  if (r == PC_OK) r = pc_store_attr_double(st, g, "strain", strain);
  if (r == PC_OK) r = pc_store_attr_long(st, g, "particles", n);
  if (r == PC_OK) r = pc_store_attr_long(st, g, "contacts", m);
  if (r == PC_OK) r = pc_store_attr_double(st, g, "platen_z_m", s->zp);
  if (r == PC_OK && !s->periodic) r = pc_store_attr_double(st, g, "cell_radius_m", s->Rc);
  /* periodic: positions are in [-L/2, L/2) up to half a skin (wrapped at each neighbour build) */
  if (r == PC_OK && s->periodic) r = pc_store_attr_double(st, g, "cell_width_m", s->box);
  /* PSD: diameters ascending with the mass fraction passing (finer or equal) */
  if (r == PC_OK) {
    double *d = pos; /* reuse: n diameters + n x 2 table fits in pos/vel */
    for (long i = 0; i < n; i++)
      d[i] = 2.0 * s->r[i];
    for (long i = 1; i < n; i++) { /* insertion sort: n is small at snapshot time relative to a run */
      double v = d[i];
      long q = i - 1;
      while (q >= 0 && d[q] > v)
        d[q + 1] = d[q], q--;
      d[q + 1] = v;
    }
    double tot = 0;
    for (long i = 0; i < n; i++)
      tot += d[i] * d[i] * d[i];
    double *t = vel, acc = 0;
    for (long i = 0; i < n; i++) {
      acc += d[i] * d[i] * d[i];
      t[2 * i] = d[i], t[2 * i + 1] = acc / tot;
    }
    static const char *const pc[] = {"diameter_m", "passing_mass_fraction"}, *const pu[] = {"m", ""};
    snprintf(p, sizeof p, "%s/psd/s%02d", group, k);
    r = pc_store_write_table(st, p, 2, pc, pu, (size_t)n, t);
    if (r == PC_OK) r = pc_store_attr_double(st, p, "stress_platen_Pa", s->wall_f[DEM_WALL_PLATEN] / A);
  }
  pc_free(ctx, buf, bytes);
  return r;
}

static pc_status write_params(pc_store *st, const char *group, const dem_params *p, const char *cfg_text)
{
  char g[512];
  snprintf(g, sizeof g, "%s/params", group);
  /* every parameter the table (params_table.c) marks for the store */
  PC_TRY(dem_params_store(st, g, p));
  if (cfg_text) {
    char tp[600];
    snprintf(tp, sizeof tp, "%s/params_text", group);
    PC_TRY(pc_store_write_text(st, tp, cfg_text));
  }
  return PC_OK;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* ---- Blow-up detection (docs/reliability.md) ----
 * A numerical instability shows as a non-finite state, a particle whose centre
 * has passed a wall (it left the cell), a pair overlapping by more than a
 * quarter of its radius sum (a Hertz contact is far outside its validity at a
 * few percent), or kinetic energy beyond what the platen's work and the
 * starting energy can supply (damping only removes energy; breakage releases
 * stored elastic energy, which the same budget covers). The scan is O(N) and
 * runs every BLOWUP_EVERY steps and at each record, so a run stops within a
 * record interval of going wrong, with what, where and the likely cause. */
enum { BLOWUP_EVERY = 64 };
#define BLOWUP_OVERLAP 0.25 /* overlap / (r_i + r_j) no contact law here is meant for */
#define BLOWUP_ENERGY  10.0 /* margin on the energy budget (fragment insertion, round-off) */

typedef struct {
  double budget; /* J: energy at the start of loading + platen work since */
} blowup_guard;

/* What is wrong with the state, or 0 when nothing is. */
static int blowup_find(const dem_scene *s, const blowup_guard *g, char *what, size_t n)
{
  for (long i = 0; i < s->n; i++) {
    double v[9] = {s->x[i], s->y[i], s->z[i], s->vx[i], s->vy[i], s->vz[i], s->wx[i], s->wy[i], s->wz[i]};
    for (int c = 0; c < 9; c++)
      if (!isfinite(v[c]))
        return snprintf(what, n, "particle id %ld has a non-finite %s", s->id[i],
                        c < 3 ? "position" : (c < 6 ? "velocity" : "angular velocity")),
               1;
  }
  for (long i = 0; i < s->n; i++) {
    double rad = sqrt(s->x[i] * s->x[i] + s->y[i] * s->y[i]);
    const char *wall =
        s->z[i] < 0 ? "base"
                    : (s->z[i] > s->zp ? "platen" : (!s->periodic && rad > s->Rc ? "side wall" : NULL));
    if (wall)
      return snprintf(what, n,
                      "particle id %ld (radius %.3g m) left the cell through the %s (centre at r = %.4g m, z "
                      "= %.4g m; "
                      "cell radius %.4g m, platen at %.4g m; speed %.3g m/s)",
                      s->id[i], s->r[i], wall, rad, s->z[i], s->Rc, s->zp,
                      sqrt(s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i])),
             1;
  }
  if (s->max_overlap > BLOWUP_OVERLAP) {
    long bi = -1, bj = -1;
    double worst = 0;
    for (long i = 0; i < s->n; i++)
      for (long k = s->nbr_start[i]; k < s->nbr_start[i + 1]; k++) {
        long j = s->nbr_j[k];
        double o = s->dn[k] / (s->r[i] + s->r[j]);
        if (o > worst) worst = o, bi = i, bj = j;
      }
    if (bi >= 0)
      return snprintf(what, n, "particles id %ld and id %ld overlap by %.3g of their radius sum (bound %.2g)",
                      s->id[bi], s->id[bj], worst, BLOWUP_OVERLAP),
             1;
    return snprintf(what, n, "a particle pair overlaps by %.3g of its radius sum (bound %.2g)",
                    s->max_overlap, BLOWUP_OVERLAP),
           1;
  }
  if (g) {
    double ke = dem_kinetic_energy(s);
    if (ke > BLOWUP_ENERGY * g->budget) {
      long fi = 0;
      double fe = -1;
      for (long i = 0; i < s->n; i++) {
        double e = s->m[i] * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
        if (e > fe) fe = e, fi = i;
      }
      return snprintf(what, n,
                      "kinetic energy %.3g J exceeds %.0fx the energy the run was given (%.3g J: start plus "
                      "platen "
                      "work); fastest particle id %ld at %.3g m/s",
                      ke, BLOWUP_ENERGY, g->budget, s->n ? s->id[fi] : -1L,
                      s->n ? sqrt(s->vx[fi] * s->vx[fi] + s->vy[fi] * s->vy[fi] + s->vz[fi] * s->vz[fi])
                           : 0.0),
             1;
    }
  }
  return 0;
}

/* The likely cause, for the message. */
static void blowup_cause(const dem_scene *s, char *why, size_t n)
{
  const dem_params *p = &s->p;
  double rmin = s->r_min > 0 ? s->r_min : 0.5 * p->particle_diameter;
  if (p->time_step > 0 && s->dt > s->dt_crit)
    snprintf(why, n,
             "the fixed time.step %.3g s is above the critical step %.3g s of the smallest particle now "
             "(radius %.3g m%s); "
             "leave time.step at 0 s (automatic)",
             s->dt, s->dt_crit, rmin, s->broken > 0 ? ", a fragment" : "");
  else if (s->dt > 0.5 * s->dt_crit)
    snprintf(
        why, n,
        "the time step %.3g s is %.2g of the critical step %.3g s; lower time.safety_factor or time.step",
        s->dt, s->dt / s->dt_crit, s->dt_crit);
  else if (fabs(s->vp) * s->dt > 0.01 * rmin)
    snprintf(why, n,
             "loading.velocity %.3g m/s moves the platen %.2g of the smallest radius per step; lower it (or "
             "the time "
             "step)",
             fabs(s->vp), fabs(s->vp) * s->dt / rmin);
  else
    snprintf(
        why, n,
        "contact stiffness: E %.3g Pa and wall stiffness %.3g Pa with time step %.3g s (critical %.3g s); "
        "try a smaller time.safety_factor",
        p->youngs_modulus, p->wall_stiffness, s->dt, s->dt_crit);
}

/* Raise PC_ERR_UNSTABLE with what, where and the likely cause; `what` may be
 * NULL (then the state is scanned, and the engine's own message kept if the
 * scan finds nothing more precise). */
static pc_status blowup_raise(dem_scene *s, const char *stage, double strain, const char *what)
{
  char found[600], why[400];
  if (!what) what = blowup_find(s, NULL, found, sizeof found) ? found : s->ctx->msg;
  char w[PC_MSG_MAX];
  snprintf(w, sizeof w, "%s", what); /* what may be ctx->msg itself */
  blowup_cause(s, why, sizeof why);
  return pc_raise(s->ctx, PC_ERR_UNSTABLE,
                  "numerical blow-up during %s at step %ld (strain %.5f): %s; likely cause: %s", stage,
                  s->cnt.steps, strain, w, why);
}

/* The loading loop's own state: what a checkpoint carries beside the scene,
 * the records and the summary. */
typedef struct {
  long k;          /* loading steps taken */
  double next_rec; /* strain of the next record row */
  int next_snap;   /* next snapshot stress (index into the sorted list) */
  double budget;   /* blow-up guard: energy the run was given, J */
  double servo_sp; /* servo: platen stress at its last update, Pa */
} load_state;

/* What a checkpoint keeps of the loops besides the scene (names as in the
 * checkpoint's /checkpoint attributes, docs/reliability.md). */
static const dem_field load_fields[] = {{"k", offsetof(load_state, k), DEM_F_LONG},
                                        {"next_rec", offsetof(load_state, next_rec), DEM_F_DOUBLE},
                                        {"next_snap", offsetof(load_state, next_snap), DEM_F_INT},
                                        {"budget", offsetof(load_state, budget), DEM_F_DOUBLE},
                                        {"servo_sp", offsetof(load_state, servo_sp), DEM_F_DOUBLE}};
static const dem_field rec_fields[] = {{"records", offsetof(records, nrec), DEM_F_LONG},
                                       {"rec_k0", offsetof(records, k0), DEM_F_DOUBLE},
                                       {"rec_step0", offsetof(records, step0), DEM_F_LONG},
                                       {"rec_h0", offsetof(records, h0), DEM_F_DOUBLE},
                                       {"rec_t0", offsetof(records, t0), DEM_F_DOUBLE}};
static const dem_field sum_fields[] = {{"e0", offsetof(dem_summary, e0), DEM_F_DOUBLE},
                                       {"h0", offsetof(dem_summary, h0), DEM_F_DOUBLE},
                                       {"max_inertial", offsetof(dem_summary, max_inertial), DEM_F_DOUBLE},
                                       {"steps_prep", offsetof(dem_summary, steps_prep), DEM_F_LONG}};
static const dem_field pack_fields[] = {
    {"pack_sigma0", offsetof(dem_pack_info, sigma_platen0), DEM_F_DOUBLE},
    {"pack_growth_friction", offsetof(dem_pack_info, growth_friction), DEM_F_DOUBLE},
    {"pack_attempts", offsetof(dem_pack_info, attempts), DEM_F_INT}};
static const dem_field prep_fields[] = {{"prep_mu", offsetof(dem_prep_state, mu), DEM_F_DOUBLE},
                                        {"prep_tries", offsetof(dem_prep_state, tries), DEM_F_INT},
                                        {"prep_stage", offsetof(dem_prep_state, stage), DEM_F_INT},
                                        {"prep_f", offsetof(dem_prep_state, f), DEM_F_DOUBLE},
                                        {"prep_k", offsetof(dem_prep_state, k), DEM_F_LONG},
                                        {"prep_settle_k", offsetof(dem_prep_state, settle_k), DEM_F_LONG},
                                        {"prep_steps", offsetof(dem_prep_state, steps), DEM_F_LONG}};
#define NF(t) (sizeof t / sizeof t[0])

/* What a checkpoint needs from run_core besides the scene and the loop. */
typedef struct {
  const dem_run_opts *o; /* NULL: no checkpoints (see ckpt_on) */
  const char *cfg_text;  /* resolved parameters, compared on resume */
  const dem_pack_info *pk;
  long step_in; /* scene step count when this process began loading */
} ckpt_info;

#define CKPT_GROUP "/checkpoint"

/* A checkpoint file is named: checkpoints every o->checkpoint_every steps
 * when that is > 0, and one whenever the run is interrupted. */
static int ckpt_on(const dem_run_opts *o, const pc_store *st)
{
  return o && st && o->checkpoint_path;
}

/* Write a checkpoint (dem.h): a new store PATH.partial renamed onto PATH. */
static pc_status write_checkpoint(dem_scene *s, const records *rec, const load_state *L, pc_store *st,
                                  const char *group, const ckpt_info *ci, dem_summary *sum,
                                  const dem_prep_state *ps)
{
  pc_ctx *ctx = s->ctx;
  const dem_run_opts *o = ci->o;
  const dem_pack_info *pk = ci->pk;
  pc_store *ck = NULL;
  /* the run's own .partial too: after a kill it reads as of the last checkpoint */
  pc_status r = pc_store_flush(st);
  if (r == PC_OK) r = pc_store_create(ctx, o->checkpoint_path, &ck);
  if (r == PC_OK) r = pc_store_attr_str(ck, "/", PC_ATTR_KIND, DEM_CHECKPOINT_KIND);
  if (r == PC_OK) r = pc_store_attr_str(ck, "/", "model_version", DEM_MODEL_VERSION);
  if (r == PC_OK) r = pc_store_copy(ck, PC_PATH_RUN, st, group);
  for (int i = 0; r == PC_OK && o->carry && o->carry[i]; i++)
    if (pc_store_exists(st, o->carry[i])) r = pc_store_copy(ck, o->carry[i], st, o->carry[i]);
  if (r == PC_OK) r = pc_store_group(ck, CKPT_GROUP);
  if (r == PC_OK && ci->cfg_text) r = pc_store_write_text(ck, CKPT_GROUP "/params_text", ci->cfg_text);
  if (r == PC_OK) r = pc_store_attr_str(ck, CKPT_GROUP, "phase", ps ? "preparation" : "loading");
  /* for readers (info): where it stands */
  if (r == PC_OK) r = pc_store_attr_long(ck, CKPT_GROUP, "checkpoint_every", o->checkpoint_every);
  if (r == PC_OK) r = pc_store_attr_long(ck, CKPT_GROUP, "step", s->cnt.steps);
  if (r == PC_OK) r = dem_scene_save(s, ck, CKPT_GROUP "/scene");
  if (ps) { /* inside the preparation: its loop state, no records yet */
    if (r == PC_OK) r = dem_fields_save(ck, CKPT_GROUP, ps, prep_fields, NF(prep_fields));
  } else {
    if (r == PC_OK) r = pc_store_attr_double(ck, CKPT_GROUP, "strain", (rec->h0 - s->zp) / rec->h0);
    if (r == PC_OK) r = dem_fields_save(ck, CKPT_GROUP, L, load_fields, NF(load_fields));
    if (r == PC_OK) r = dem_fields_save(ck, CKPT_GROUP, rec, rec_fields, NF(rec_fields));
    if (r == PC_OK) r = dem_fields_save(ck, CKPT_GROUP, sum, sum_fields, NF(sum_fields));
    if (r == PC_OK) r = dem_fields_save(ck, CKPT_GROUP, pk, pack_fields, NF(pack_fields));
    if (r == PC_OK)
      r = pc_store_write_doubles(ck, CKPT_GROUP "/records", "", (size_t)rec->nrec * DEM_NCOLS, rec->rows);
    if (r == PC_OK && s->frm) r = dem_frm_save(s, ck, CKPT_GROUP "/frm");
  }
  if (r == PC_OK) r = pc_store_commit(&ck);
  pc_store_close(&ck); /* after a failure: the previous checkpoint stays as it was */
  if (r != PC_OK) {
    char m[PC_MSG_MAX];
    snprintf(m, sizeof m, "%s", ctx->msg);
    return pc_raise(ctx, r, "writing the checkpoint %s (the previous one is intact): %s", o->checkpoint_path,
                    m);
  }
  sum->checkpoints++;
  if (o->on_checkpoint) {
    if (ps)
      o->on_checkpoint(o->ud, "preparation", ps->steps, 0.0);
    else
      o->on_checkpoint(o->ud, "loading", L->k, (rec->h0 - s->zp) / rec->h0);
  }
  return PC_OK;
}

static pc_status ckpt_attr_str_is(pc_ctx *ctx, pc_store *ck, const char *obj, const char *name,
                                  const char *want, int *same)
{
  char *v = NULL;
  *same = 0;
  if (!pc_store_exists(ck, obj)) return PC_OK;
  PC_TRY(pc_store_get_attr_str(ck, obj, name, &v));
  *same = strcmp(v, want) == 0;
  pc_free(ctx, v, strlen(v) + 1);
  return PC_OK;
}

/* ---- The run object (dem_run.h) ----
 * Its life: created (nothing run yet), then dem_run_advance does the setup
 * (the store's run group and params, or the restore from a checkpoint), the
 * preparation with the start of loading, and the loading record interval by
 * record interval, until the run ends. */
enum { RUN_SETUP = 0, RUN_PREP = 1, RUN_LOAD = 2, RUN_ENDED = 3 };

struct dem_run {
  pc_ctx *ctx;
  dem_params p;           /* the scene's parameters (a copy) */
  pc_store *st;           /* borrowed; NULL: records in memory only */
  char group[PC_STR_MAX]; /* the run group in st */
  char *cfg_text;         /* resolved parameters (a copy), or NULL */
  dem_run_opts o;         /* checkpoints (a copy; its pointers borrowed) */
  pc_store *resume;       /* checkpoint restored by the setup, or NULL: a fresh run */
  int phase;              /* RUN_*: what the next dem_run_advance does */
  pc_status status;       /* PC_OK, or what the run ended with */
  char msg[PC_MSG_MAX];   /* the run's own message when it failed (store writes may replace ctx's) */
  const char *msg_file;
  int msg_line;
  int new_record; /* the last advance ended on a loading record row */
  int written;    /* dem_run_write has run */
  long ck_step;   /* scene step of the last checkpoint, -1: none (no second one on an interrupt there) */
  double wall0, wall_end;    /* pc_now() at creation and when the run ended (0: not yet) */
  double t_load;             /* wall time inside the loading's advance calls, s */
  double snaps[PC_LIST_MAX]; /* snapshot stresses ascending, Pa */
  int nsnap;
  /* the state a checkpoint carries */
  dem_scene *s;
  records rec;
  load_state L;
  dem_pack_info pk;
  dem_prep_state ps;
  dem_summary sum;
  ckpt_info ci;                 /* .o is &o when checkpoints can be written, else NULL */
  char *pack_dir;               /* the prepared-pack cache (a copy), or NULL: none */
  int pack_source;              /* DEM_PACK_*: how the preparation got its pack */
  unsigned long long pack_hash; /* its key's hash (0 without a cache) */
};

/* The run ends with status r (PC_OK: complete); a failure's message is kept. */
static int run_end(dem_run *run, pc_status r)
{
  run->status = r;
  if (r != PC_OK) {
    snprintf(run->msg, sizeof run->msg, "%s", run->ctx->msg);
    run->msg_file = run->ctx->file, run->msg_line = run->ctx->line;
  }
  run->phase = RUN_ENDED;
  run->wall_end = pc_now();
  return DEM_RUN_ENDED;
}

/* A checkpoint of the run as it stands (ps: inside the preparation). */
static pc_status run_ckpt(dem_run *run, const dem_prep_state *ps)
{
  PC_TRY(write_checkpoint(run->s, &run->rec, &run->L, run->st, run->group, &run->ci, &run->sum, ps));
  run->ck_step = run->s->cnt.steps;
  return PC_OK;
}

/* Checkpoints from inside the preparation (dem_pack_prepare_ex's hook). */
static pc_status prep_hook(void *ud, const dem_prep_state *ps)
{
  return run_ckpt(ud, ps);
}

/* Restore the run from its checkpoint into a new scene, and copy the run
 * group and carry paths of the checkpoint into the store. */
static pc_status resume_state(dem_run *run)
{
  pc_ctx *ctx = run->ctx;
  const dem_params *p = &run->p;
  pc_store *ck = run->resume, *st = run->st;
  records *rec = &run->rec;
  load_state *L = &run->L;
  dem_summary *sum = &run->sum;
  dem_pack_info *pk = &run->pk;
  dem_prep_state *ps = &run->ps;
  const char *path = pc_store_path(ck);
  int same = 0;
  if (ckpt_attr_str_is(ctx, ck, "/", PC_ATTR_KIND, DEM_CHECKPOINT_KIND, &same) != PC_OK || !same)
    return pc_raise(ctx, PC_ERR_FORMAT, "%s is not a DEM checkpoint (no pc_kind '%s')", path,
                    DEM_CHECKPOINT_KIND);
  if (ckpt_attr_str_is(ctx, ck, "/", "model_version", DEM_MODEL_VERSION, &same) != PC_OK || !same)
    return pc_raise(
        ctx, PC_ERR_FORMAT,
        "%s was written by another version of the DEM model (this propcond runs %s): it cannot be "
        "continued exactly; start the run again",
        path, DEM_MODEL_VERSION);
  if (run->cfg_text && pc_store_exists(ck, CKPT_GROUP "/params_text")) {
    char *t = NULL;
    PC_TRY(pc_store_read_text(ck, CKPT_GROUP "/params_text", &t));
    same = strcmp(t, run->cfg_text) == 0;
    pc_free(ctx, t, strlen(t) + 1);
    if (!same)
      return pc_raise(
          ctx, PC_ERR_INVALID,
          "%s was written for other parameters than this run's (the resolved configuration differs: "
          "defaults changed between versions?); start the run again",
          path);
  }
  PC_TRY(pc_store_copy(st, run->group, ck, PC_PATH_RUN));
  for (int i = 0; run->o.carry && run->o.carry[i]; i++)
    if (pc_store_exists(ck, run->o.carry[i])) PC_TRY(pc_store_copy(st, run->o.carry[i], ck, run->o.carry[i]));
  PC_TRY(dem_scene_create(ctx, p, &run->s));
  dem_scene *s = run->s;
  PC_TRY(dem_scene_load(s, ck, CKPT_GROUP "/scene"));
  int in_prep = 0;
  PC_TRY(ckpt_attr_str_is(ctx, ck, CKPT_GROUP, "phase", "preparation", &in_prep));
  if (in_prep) { /* inside the preparation: its loop state; the loading starts afresh after it */
    PC_TRY(dem_fields_load(ck, CKPT_GROUP, ps, prep_fields, NF(prep_fields)));
    if (ps->stage <= DEM_PREP_START || ps->stage >= DEM_PREP_DONE || ps->tries < 0 || ps->steps < 0 ||
        s->n < 1 || !(s->dt > 0))
      return pc_raise(ctx, PC_ERR_FORMAT, "%s: the saved preparation state is not consistent (stage %d)",
                      path, ps->stage);
    sum->resumed_step = ps->steps;
    sum->resumed_in_preparation = 1;
    run->phase = RUN_PREP;
    return PC_OK;
  }
  int servo = p->loading_control == DEM_CONTROL_SERVO; /* a servo's speed is anywhere in its range */
  if ((servo ? !(-s->vp >= p->min_velocity && -s->vp <= p->max_velocity) : s->vp != -p->loading_velocity) ||
      !(s->dt > 0) || s->n < 1) /* between loading steps the platen moves */
    return pc_raise(ctx, PC_ERR_FORMAT,
                    "%s: the saved scene is not between two loading steps (platen speed %.4g m/s, "
                    "step %.4g s, %ld particles)",
                    path, s->vp, s->dt, s->n);
  /* breakage bookkeeping starts with the loading, so a loading checkpoint of a breakable run has it */
  int has_frm = pc_store_exists(ck, CKPT_GROUP "/frm");
  if (has_frm != (p->breakage.enabled != 0))
    return pc_raise(ctx, PC_ERR_FORMAT, "%s: breakage state %s but the run has breakage %s", path,
                    has_frm ? "present" : "missing", p->breakage.enabled ? "on" : "off");
  if (has_frm) PC_TRY(dem_frm_load(s, ck, CKPT_GROUP "/frm"));
  PC_TRY(dem_fields_load(ck, CKPT_GROUP, L, load_fields, NF(load_fields)));
  PC_TRY(dem_fields_load(ck, CKPT_GROUP, sum, sum_fields, NF(sum_fields)));
  PC_TRY(dem_fields_load(ck, CKPT_GROUP, pk, pack_fields, NF(pack_fields)));
  PC_TRY(dem_fields_load(ck, CKPT_GROUP, rec, rec_fields, NF(rec_fields)));
  long nrec = rec->nrec; /* the rows' count, set once they are read and checked */
  rec->nrec = 0;
  pk->e0 = sum->e0, pk->h0 = sum->h0;
  size_t m = 0;
  double *v = NULL;
  PC_TRY(pc_store_read_doubles(ck, CKPT_GROUP "/records", &m, &v));
  pc_status r = PC_OK;
  if (nrec > rec->cap && m == (size_t)nrec * DEM_NCOLS)
    r = records_reserve(ctx, rec, nrec); /* servo stress rows */
  if (r != PC_OK)
    ;
  else if (nrec < 1 || nrec > rec->cap || m != (size_t)nrec * DEM_NCOLS || L->next_snap < 0 ||
           L->next_snap > p->snapshot_stresses.n)
    r = pc_raise(ctx, PC_ERR_FORMAT, "%s: the loading state is not consistent (%ld records)", path, nrec);
  else
    memcpy(rec->rows, v, m * sizeof(double)), rec->nrec = nrec;
  pc_free(ctx, v, (m ? m : 1) * sizeof(double));
  if (r != PC_OK) return r;
  sum->resumed_step = L->k;
  run->ci.step_in = s->cnt.steps;
  run->phase = RUN_LOAD;
  return PC_OK;
}

/* ---- The prepared-pack cache (dem_run.h, docs/grid.md "Prepared packs") ----
 * The preparation reads only some of the parameters; every run whose
 * parameters agree on those starts loading from the same state, bit for bit.
 * A prepared pack is that state (the scene as dem_scene_save writes it, the
 * pack counters, the preparation's log) in a file of its own, named by the
 * hash of the key text below, found again by any run with the same key. */
/* 2: the key's lines are generated from the parameter table (params_table.c):
 * the store's names, the classes as three lines, the resolved particle count. */
#define PACK_FORMAT 2

unsigned long long dem_pack_key(const dem_params *p, char *text, size_t cap)
{
  /* The DEM_PAR_PACK rows of the parameter table (params_table.c, which says
   * what the preparation reads and why), every double at 17 digits (the
   * value, not its config spelling: 0.42 mm and 0.420 mm share a pack). */
  size_t len = 0;
  int k = snprintf(text, cap, "dem_pack %d\nmodel_version %s\n", PACK_FORMAT, DEM_MODEL_VERSION);
  if (k > 0) len = (size_t)k;
  dem_params_key_text(p, text, cap, &len);
  if (cap > 0 && len >= cap) text[cap - 1] = '\0';
  return pc_hash64(PC_HASH_INIT, text, strlen(text));
}

/* The error a context holds, kept across work whose own failure is only
 * reported (the allocation counters are left as they are). */
typedef struct {
  pc_status status;
  char msg[PC_MSG_MAX];
  const char *file;
  int line;
} err_keep;
static void err_save(const pc_ctx *ctx, err_keep *k)
{
  k->status = ctx->status, k->file = ctx->file, k->line = ctx->line;
  snprintf(k->msg, sizeof k->msg, "%s", ctx->msg);
}
static void err_restore(pc_ctx *ctx, const err_keep *k)
{
  ctx->status = k->status, ctx->file = k->file, ctx->line = k->line;
  snprintf(ctx->msg, sizeof ctx->msg, "%s", k->msg);
}

/* What the pack holds besides the scene (attributes of /pack). */
static const dem_field pack_file_fields[] = {
    {"e0", offsetof(dem_pack_info, e0), DEM_F_DOUBLE},
    {"h0", offsetof(dem_pack_info, h0), DEM_F_DOUBLE},
    {"e_deposit", offsetof(dem_pack_info, e_deposit), DEM_F_DOUBLE},
    {"steps", offsetof(dem_pack_info, steps), DEM_F_LONG},
    {"sigma_platen0", offsetof(dem_pack_info, sigma_platen0), DEM_F_DOUBLE},
    {"growth_friction", offsetof(dem_pack_info, growth_friction), DEM_F_DOUBLE},
    {"attempts", offsetof(dem_pack_info, attempts), DEM_F_INT}};

/* The lines of a preparation's log that ctx shows (its verbosity), to its
 * log: a run that reuses a pack says what preparing it said. */
static void log_replay(const pc_ctx *ctx, const char *text)
{
  static const char *const tag[] = {
      "propcond: error: ", "propcond: warning: ", "propcond: info: ", "propcond: debug: "};
  FILE *out = ctx->log ? ctx->log : stderr;
  int level = PC_LOG_INFO;
  for (const char *line = text; line && *line;) {
    const char *nl = strchr(line, '\n');
    size_t n = nl ? (size_t)(nl - line + 1) : strlen(line);
    for (int k = 0; k < 4; k++)
      if (strncmp(line, tag[k], strlen(tag[k])) == 0) level = k;
    if (level <= (int)ctx->verbosity) fwrite(line, 1, n, out);
    line += n;
  }
}

/* Load the pack at path into a new scene (*out) and run->pk, or say why not
 * (why: "" when there is no file). Leaves run->s and ctx's error as they were. */
static int pack_load(dem_run *run, const char *path, const char *key, dem_scene **out, char **log, char *why,
                     size_t nwhy)
{
  pc_ctx *ctx = run->ctx;
  *out = NULL, *log = NULL, why[0] = '\0';
  struct stat sb;
  if (stat(path, &sb) != 0) return 0;
  err_keep keep;
  err_save(ctx, &keep);
  pc_ctx_clear(ctx);
  pc_store *st = NULL;
  dem_scene *s = NULL;
  char *t = NULL;
  int same = 0;
  long fmt = 0;
  dem_pack_info pk;
  memset(&pk, 0, sizeof pk);
  char dig[32];
  pc_status r = pc_store_open(ctx, path, PC_STORE_READ, &st);
  if (r != PC_OK) goto bad;
  if ((r = ckpt_attr_str_is(ctx, st, "/", PC_ATTR_KIND, DEM_PACK_KIND, &same)) != PC_OK || !same) {
    if (r == PC_OK) r = pc_raise(ctx, PC_ERR_FORMAT, "not a prepared pack (no pc_kind '%s')", DEM_PACK_KIND);
    goto bad;
  }
  if ((r = pc_store_get_attr_long(st, "/", "pack_format", &fmt)) != PC_OK) goto bad;
  if ((r = ckpt_attr_str_is(ctx, st, "/", "model_version", DEM_MODEL_VERSION, &same)) != PC_OK || !same ||
      fmt != PACK_FORMAT) {
    if (r == PC_OK)
      r = pc_raise(ctx, PC_ERR_FORMAT, "written by another version (pack format %ld, this propcond %d/%s)",
                   fmt, PACK_FORMAT, DEM_MODEL_VERSION);
    goto bad;
  }
  if ((r = pc_store_read_text(st, "/pack/key", &t)) != PC_OK) goto bad;
  same = strcmp(t, key) == 0;
  pc_free(ctx, t, strlen(t) + 1);
  if (!same) {
    r = pc_raise(ctx, PC_ERR_FORMAT, "prepared from other inputs (its key text differs from this run's)");
    goto bad;
  }
  if ((r = dem_fields_load(st, "/pack", &pk, pack_file_fields, NF(pack_file_fields))) != PC_OK) goto bad;
  if ((r = pc_store_get_attr_str(st, "/pack", "digest", &t)) != PC_OK) goto bad;
  snprintf(dig, sizeof dig, "%s", t);
  pc_free(ctx, t, strlen(t) + 1);
  if ((r = pc_store_read_text(st, "/pack/log", log)) != PC_OK) goto bad;
  if ((r = dem_scene_create(ctx, &run->p, &s)) != PC_OK) goto bad;
  if ((r = dem_scene_load(s, st, "/pack/scene")) != PC_OK) goto bad;
  char now[32];
  snprintf(now, sizeof now, "%016llx", dem_scene_digest(s));
  if (strcmp(now, dig) != 0 || s->n < 1 || !(s->dt > 0)) {
    r = pc_raise(ctx, PC_ERR_FORMAT, "its scene does not match its digest (%s read, %s stored)", now, dig);
    goto bad;
  }
  pc_store_close(&st);
  err_restore(ctx, &keep);
  run->pk = pk;
  *out = s;
  return 1;
bad:
  snprintf(why, nwhy, "%s", ctx->msg[0] ? ctx->msg : pc_status_str(r));
  err_restore(ctx, &keep);
  pc_store_close(&st);
  dem_scene_destroy(&s);
  if (*log) pc_free(ctx, *log, strlen(*log) + 1);
  *log = NULL;
  if (!why[0]) snprintf(why, nwhy, "unreadable");
  return 0;
}

/* The prepared scene into path (path.partial renamed onto it: a reader sees
 * the old file, none, or the whole new one). */
static pc_status pack_save(dem_run *run, const char *path, const char *key, const char *log)
{
  pc_ctx *ctx = run->ctx;
  pc_store *st = NULL;
  char h[32], dig[32];
  snprintf(h, sizeof h, "%016llx", run->pack_hash);
  snprintf(dig, sizeof dig, "%016llx", dem_scene_digest(run->s));
  pc_status r = pc_store_create(ctx, path, &st);
  if (r == PC_OK) r = pc_store_attr_str(st, "/", PC_ATTR_KIND, DEM_PACK_KIND);
  if (r == PC_OK) r = pc_store_attr_long(st, "/", "pack_format", PACK_FORMAT);
  if (r == PC_OK) r = pc_store_attr_str(st, "/", "model_version", DEM_MODEL_VERSION);
  if (r == PC_OK) r = pc_store_attr_str(st, "/", "key_hash", h);
  if (r == PC_OK) r = pc_store_group(st, "/pack");
  if (r == PC_OK) r = pc_store_write_text(st, "/pack/key", key);
  if (r == PC_OK) r = pc_store_write_text(st, "/pack/log", log ? log : "");
  if (r == PC_OK) r = pc_store_attr_str(st, "/pack", "digest", dig);
  if (r == PC_OK) r = dem_fields_save(st, "/pack", &run->pk, pack_file_fields, NF(pack_file_fields));
  if (r == PC_OK) r = dem_scene_save(run->s, st, "/pack/scene");
  if (r == PC_OK) r = pc_store_commit(&st);
  pc_store_close(&st);
  return r;
}

/* The preparation itself (from its start or a checkpoint inside it). */
static pc_status prepare_here(dem_run *run)
{
  int ck_on = ckpt_on(run->ci.o, run->st);
  pc_status r = dem_pack_prepare_ex(run->s, &run->pk, &run->ps, ck_on ? run->o.checkpoint_every : 0,
                                    ck_on ? prep_hook : NULL, run);
  if (r == PC_ERR_UNSTABLE) r = blowup_raise(run->s, "pack preparation", 0.0, NULL);
  return r;
}

/* The preparation through the cache: the pack from its file when one with
 * this run's key is there and intact; else prepared here (one run at a time
 * per key: an flock on <hash>.lock, which a killed holder drops; a run that
 * waited finds the pack the holder wrote) and stored for the next run. A
 * cache that cannot be used (no directory, a lock that fails) leaves the run
 * to prepare its pack itself, with a warning; its results are the same. */
static pc_status prepare_cached(dem_run *run)
{
  pc_ctx *ctx = run->ctx;
  char key[DEM_PACK_KEY_MAX], path[PC_STR_MAX + 64], lock[PC_STR_MAX + 64], why[PC_MSG_MAX];
  run->pack_hash = dem_pack_key(&run->p, key, sizeof key);
  snprintf(path, sizeof path, "%s/%016llx.h5", run->pack_dir, run->pack_hash);
  snprintf(lock, sizeof lock, "%s/%016llx.lock", run->pack_dir, run->pack_hash);
  dem_scene *got = NULL;
  char *log = NULL;
  int ok = pack_load(run, path, key, &got, &log, why, sizeof why);
  int fd = -1;
  if (!ok) {
    if (mkdir(run->pack_dir, 0777) != 0 && errno != EEXIST)
      pc_log(ctx, PC_LOG_WARN, "pack cache: cannot create %s (%s): preparing the pack without the cache",
             run->pack_dir, strerror(errno));
    else if ((fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666)) < 0)
      pc_log(ctx, PC_LOG_WARN, "pack cache: cannot open %s (%s): preparing the pack without the cache", lock,
             strerror(errno));
    else {
      int lr;
      while ((lr = flock(fd, LOCK_EX)) != 0 && errno == EINTR)
        ;
      if (lr != 0) {
        pc_log(ctx, PC_LOG_WARN, "pack cache: cannot lock %s (%s): preparing the pack without the cache",
               lock, strerror(errno));
        close(fd), fd = -1;
      } else /* another run may have written it while this one waited */
        ok = pack_load(run, path, key, &got, &log, why, sizeof why);
    }
  }
  if (ok) {
    if (fd >= 0) close(fd); /* drops the lock */
    dem_scene_destroy(&run->s);
    run->s = got;
    run->pack_source = DEM_PACK_REUSED;
    log_replay(ctx, log);
    pc_free(ctx, log, strlen(log) + 1);
    return PC_OK;
  }
  if (why[0])
    pc_log(ctx, PC_LOG_WARN, "pack cache: %s is not a usable pack (%s): preparing it again", path, why);
  /* prepare here, keeping what the preparation logs (every level: a later
   * run with another verbosity shows its own share of it) */
  char *buf = NULL;
  size_t blen = 0;
  FILE *mem = fd >= 0 ? open_memstream(&buf, &blen) : NULL;
  FILE *log0 = ctx->log;
  pc_log_level v0 = ctx->verbosity;
  if (mem) ctx->log = mem, ctx->verbosity = PC_LOG_DEBUG;
  pc_status r = prepare_here(run);
  if (mem) {
    ctx->log = log0, ctx->verbosity = v0;
    int bad = fclose(mem) != 0 || !buf;
    if (buf) log_replay(ctx, buf);
    if (r == PC_OK && !bad) {
      err_keep keep;
      err_save(ctx, &keep);
      if (pack_save(run, path, key, buf) == PC_OK)
        run->pack_source = DEM_PACK_PREPARED;
      else {
        char m[PC_MSG_MAX];
        snprintf(m, sizeof m, "%s", ctx->msg);
        err_restore(ctx, &keep);
        pc_log(ctx, PC_LOG_WARN, "pack cache: could not store the prepared pack (%s); the run goes on", m);
      }
    }
    free(buf);
  }
  if (fd >= 0) close(fd);
  return r;
}

pc_status dem_run_set_pack_cache(dem_run *run, const char *dir)
{
  if (run->phase != RUN_SETUP)
    return pc_raise(run->ctx, PC_ERR_INVALID, "dem_run_set_pack_cache: the run has started");
  if (run->pack_dir) pc_free(run->ctx, run->pack_dir, strlen(run->pack_dir) + 1);
  run->pack_dir = NULL;
  if (!dir || !dir[0]) return PC_OK;
  if (strlen(dir) >= PC_STR_MAX)
    return pc_raise(run->ctx, PC_ERR_INVALID, "pack cache directory of %zu characters (allowed: up to %d)",
                    strlen(dir), PC_STR_MAX - 1);
  run->pack_dir = pc_strdup(run->ctx, dir);
  return run->pack_dir ? PC_OK : PC_ERR_NOMEM;
}

int dem_run_pack_source(const dem_run *run)
{
  return run->pack_source;
}

/* The setup (the first advance): the store's run group and params, the
 * records table, and the scene, new or restored from the checkpoint. */
static pc_status run_setup(dem_run *run)
{
  const dem_params *p = &run->p;
  if (run->st && !run->resume) {
    PC_TRY(pc_store_group(run->st, run->group));
    PC_TRY(write_params(run->st, run->group, p, run->cfg_text));
  }
  run->rec.cap = (long)ceil(p->max_strain / p->strain_increment) + 16;
  run->rec.rows = pc_calloc(run->ctx, (size_t)run->rec.cap * DEM_NCOLS, sizeof(double));
  if (!run->rec.rows) return PC_ERR_NOMEM;
  dem_prep_state_init(p, &run->ps);
  if (run->resume) return resume_state(run);
  PC_TRY(dem_scene_create(run->ctx, p, &run->s));
  run->phase = RUN_PREP;
  return PC_OK;
}

/* The preparation (from its start or from a checkpoint inside it), then the
 * start of loading: the loading material, the record at rest, the energy
 * budget of the blow-up guard and the checkpoint that keeps the preparation. */
static pc_status run_prepare(dem_run *run)
{
  const dem_params *p = &run->p;
  records *rec = &run->rec;
  load_state *L = &run->L;
  int ck_on = ckpt_on(run->ci.o, run->st);
  /* a run resumed inside its preparation finishes it itself (its log so far is not at hand) */
  pc_status r = run->pack_dir && !run->resume ? prepare_cached(run) : prepare_here(run);
  dem_scene *s = run->s; /* (the cache may have given the run the scene of the pack) */
  run->sum.steps_prep = s->cnt.steps;
  run->sum.e0 = run->pk.e0;
  run->sum.h0 = run->pk.h0;
  if (r != PC_OK) return r;
  /* Loading material state; density scaling, when asked, only from here. */
  s->mu = p->friction;
  s->g = p->gravity;
  s->alpha = p->damping_local;
  if (p->density_scaling != 1.0) {
    s->rho = p->particle_density * p->density_scaling;
    for (long i = 0; i < s->n; i++)
      dem_particle_set_radius(s, i, s->r_final[i]);
    s->f_valid = 0;
  }
  dem_scene_refresh_sizes(s);
  if (p->time_step > 0 && p->time_step > s->dt_crit)
    return pc_raise(run->ctx, PC_ERR_INVALID, "time.step %.4g s is above the critical step %.4g s",
                    p->time_step, s->dt_crit);
  rec->h0 = s->zp;
  rec->t0 = s->time;
  rec->step0 = s->cnt.steps;
  if (p->breakage.enabled) PC_TRY(dem_frm_begin(s)); /* FRM bookkeeping from the start of loading (frm.h) */
  run->ci.step_in = s->cnt.steps;
  run->phase = RUN_LOAD;
  /* the loading loop's start */
  L->k = 0;
  L->next_snap = 0;
  while (L->next_snap < run->nsnap && run->snaps[L->next_snap] <= 0)
    L->next_snap++; /* 0: no snapshot at rest here */
  s->vp = p->loading_control == DEM_CONTROL_SERVO ? -dem_servo_start_speed(p) : -p->loading_velocity;
  L->servo_sp = s->wall_f[DEM_WALL_PLATEN] / s->area;
  L->next_rec = p->strain_increment;
  record_row(s, rec);
  L->budget = dem_kinetic_energy(s) + s->e_elastic;
  double mg = 0; /* potential energy the pack could release falling to the base */
  for (long i = 0; i < s->n; i++)
    mg += s->m[i] * s->g * s->zp;
  L->budget += mg;
  if (ck_on && run->o.checkpoint_every > 0) PC_TRY(run_ckpt(run, NULL)); /* keeps the preparation */
  return PC_OK;
}

/* ---- Resolution of the loading (DEM_RESOLVE_* in dem.h, docs/dem.md) ----
 * A loading that reached its target is a measurement only if it drew a
 * quasi-static curve from rest: a pack that starts already loaded (stress
 * locked in by the preparation), a target reached in one or two strain steps,
 * a jump or an overshoot of the platen stress, or an inertial number beyond
 * the quasi-static regime give records that no curve fit should take as the
 * pack's response. The values are kept in the summary (and the store) either
 * way; the reasons, with the likely cause, go into the message. */
static void add_reason(char *buf, size_t cap, size_t *len, const char *fmt, ...)
{
  if (*len >= cap) return;
  if (*len > 0) *len += (size_t)snprintf(buf + *len, cap - *len, "; ");
  if (*len >= cap) return;
  va_list ap;
  va_start(ap, fmt);
  int k = vsnprintf(buf + *len, cap - *len, fmt, ap);
  va_end(ap);
  if (k > 0) *len += (size_t)k;
}

static pc_status check_resolved(dem_scene *s, const dem_params *p, const records *rec, dem_summary *sum)
{
  const double tgt = p->target_stress;
  const double *R = rec->rows;
  long n = rec->nrec;
  if (n < 1 || !(tgt > 0)) return PC_OK;
  double start = R[1], final = R[(n - 1) * DEM_NCOLS + 1], jump = 0, imax = 0; /* Pa */
  long kj = 0; /* record the largest rise ends at */
  for (long k = 1; k < n; k++) {
    double d = R[k * DEM_NCOLS + 1] - R[(k - 1) * DEM_NCOLS + 1];
    if (d > jump) jump = d, kj = k;
  }
  for (long k = 0; k < n; k++) {
    double sp = R[k * DEM_NCOLS + 1], I = R[k * DEM_NCOLS + 15];
    if (sp >= DEM_RESOLVE_INERTIAL_FROM * tgt && isfinite(I) && I > imax) imax = I;
  }
  sum->start_stress = start;
  sum->max_jump = jump;
  sum->inertial_resolved = imax;
  char why[PC_MSG_MAX - 200];
  size_t len = 0;
  why[0] = '\0';
  int pre = start > DEM_RESOLVE_PRESTRESS * tgt;
  int fast = imax > DEM_RESOLVE_INERTIAL;
  if (pre)
    add_reason(
        why, sizeof why, &len,
        "the pack carries %.3g MPa before the platen moves (%.0f %% of the target %.3g MPa; bound %.0f %%)",
        start * 1e-6, 100 * start / tgt, tgt * 1e-6, 100 * DEM_RESOLVE_PRESTRESS);
  if (n < DEM_RESOLVE_MIN_RECORDS)
    add_reason(why, sizeof why, &len, "%ld records from rest to the end (bound: at least %d)", n,
               DEM_RESOLVE_MIN_RECORDS);
  if (final > (1 + DEM_RESOLVE_OVERSHOOT) * tgt)
    add_reason(why, sizeof why, &len,
               "the final stress %.3g MPa overshoots the target by %.0f %% (bound %.0f %%)", final * 1e-6,
               100 * (final / tgt - 1), 100 * DEM_RESOLVE_OVERSHOOT);
  if (jump > DEM_RESOLVE_JUMP * tgt)
    add_reason(why, sizeof why, &len,
               "the stress rose %.3g MPa from one record to the next (%.0f %% of the target; bound %.0f %%)",
               jump * 1e-6, 100 * jump / tgt, 100 * DEM_RESOLVE_JUMP);
  if (fast)
    add_reason(why, sizeof why, &len,
               "inertial number %.3g above %.0f %% of the target (quasi-static bound %.0e)", imax,
               100 * DEM_RESOLVE_INERTIAL_FROM, DEM_RESOLVE_INERTIAL);
  if (len == 0) return PC_OK;
  sum->unresolved = 1;
  /* the likely cause, from the parameters and the preparation's counters */
  double dt_auto = p->safety_factor * s->dt_crit;
  if (pre && p->time_step > 0 && p->time_step < 0.5 * dt_auto)
    add_reason(
        why, sizeof why, &len,
        "likely cause: the fixed time.step %.3g s is %.2g of the automatic step %.3g s, and the preparation "
        "counts steps (pack.growth_steps %ld, pack.max_steps %ld): the radii grew in %.3g s of simulated "
        "time, "
        "too short for the particles to rearrange, so the cloud jammed and was grown by force (stress locked "
        "in); leave time.step at 0 s (automatic) or raise pack.growth_steps and pack.max_steps %.0fx",
        p->time_step, p->time_step / dt_auto, dt_auto, p->pack_growth_steps, p->pack_max_steps,
        (double)p->pack_growth_steps * p->time_step, ceil(dt_auto / p->time_step));
  else if (pre && p->wall_friction > 0)
    add_reason(
        why, sizeof why, &len,
        "likely cause: wall.friction %g lets the side wall hold the grown pack (base stress %.3g MPa against "
        "platen %.3g MPa when loading starts); lower wall.friction",
        p->wall_friction, R[2] * 1e-6, R[1] * 1e-6);
  else if (pre && s->pack_forced_growth > 0)
    add_reason(
        why, sizeof why, &len,
        "likely cause: the cloud jammed during the radius growth and was grown by force (stress locked in); "
        "a looser particles.void_ratio, a wider cell or more pack.growth_steps");
  else if (fast)
    add_reason(why, sizeof why, &len,
               "likely cause: loading.velocity %.3g m/s is too fast for this pack (the platen moves %.2g of "
               "records.strain_increment per step); lower it",
               p->loading_velocity, p->loading_velocity * s->dt / rec->h0 / p->strain_increment);
  else if (kj > 0 &&
           R[kj * DEM_NCOLS + 8] - R[(kj - 1) * DEM_NCOLS + 8] >= 0.05 * R[(kj - 1) * DEM_NCOLS + 7])
    /* the rise came with a crushing cascade: fragments placed overlapping
     * their neighbours pressurise the pack at a fixed platen (docs/breakage.md) */
    add_reason(
        why, sizeof why, &len,
        "likely cause: a breakage cascade between strain %.4g and %.4g (%.0f particles replaced, %.0f -> "
        "%.0f "
        "particles): the fragments' overlaps drove the stress from %.3g to %.3g MPa at an almost fixed "
        "platen: the grains crush faster than this cell and breakage scheme follow (try %sa larger cell, a "
        "smaller records.strain_increment or breakage.check_every, or another breakage.scheme)",
        R[(kj - 1) * DEM_NCOLS], R[kj * DEM_NCOLS], R[kj * DEM_NCOLS + 8] - R[(kj - 1) * DEM_NCOLS + 8],
        R[(kj - 1) * DEM_NCOLS + 7], R[kj * DEM_NCOLS + 7], R[(kj - 1) * DEM_NCOLS + 1] * 1e-6,
        R[kj * DEM_NCOLS + 1] * 1e-6,
        p->loading_control == DEM_CONTROL_SERVO ? ""
                                                : "loading.control: servo (stress-held breakage holds), ");
  else if (!pre && jump > DEM_RESOLVE_JUMP * tgt)
    add_reason(
        why, sizeof why, &len,
        "likely cause: the pack stiffens faster than records.strain_increment %g resolves; lower it, or "
        "loading.velocity %.3g m/s",
        p->strain_increment, p->loading_velocity);
  else if (n < DEM_RESOLVE_MIN_RECORDS)
    add_reason(why, sizeof why, &len,
               "likely cause: records.strain_increment %g is too coarse for this target; "
               "lower it",
               p->strain_increment);
  return pc_raise(s->ctx, PC_ERR_UNRESOLVED, "the loading did not resolve its curve: %s", why);
}

int dem_run_advance(dem_run *run, long max_steps)
{
  run->new_record = 0;
  if (run->phase == RUN_ENDED) return DEM_RUN_ENDED;
  pc_status r = PC_OK;
  if (run->phase == RUN_SETUP) {
    r = run_setup(run);
    return r == PC_OK ? DEM_RUN_MORE : run_end(run, r);
  }
  if (run->phase == RUN_PREP) {
    r = run_prepare(run);
    return r == PC_OK ? DEM_RUN_MORE : run_end(run, r);
  }
  /* Loading: the platen moves down until the target stress or strain; this
   * call until the next record row or max_steps steps. */
  const dem_params *p = &run->p;
  dem_scene *s = run->s;
  records *rec = &run->rec;
  load_state *L = &run->L;
  pc_store *st = run->st;
  double A = s->area;
  int brk = p->breakage.enabled;
  int servo = p->loading_control == DEM_CONTROL_SERVO;
  long check_every = p->breakage.check_every > 0 ? p->breakage.check_every : 1;
  long ck_every = ckpt_on(run->ci.o, st) ? run->o.checkpoint_every : 0;
  double t0 = pc_now();
  int done = 0;
  for (long n = 0; !done && !run->new_record && (max_steps <= 0 || n < max_steps); n++) {
    /* ---- one loading step ---- */
    r = dem_step(s);
    if (r == PC_ERR_UNSTABLE) r = blowup_raise(s, "loading", (rec->h0 - s->zp) / rec->h0, NULL);
    if (r != PC_OK) goto fail;
    L->budget += fabs(s->wall_f[DEM_WALL_PLATEN] * s->vp) * s->dt;
    L->k++;
    if (L->k % BLOWUP_EVERY == 0) {
      char what[600];
      if (blowup_find(s, &(blowup_guard){L->budget}, what, sizeof what)) {
        r = blowup_raise(s, "loading", (rec->h0 - s->zp) / rec->h0, what);
        goto fail;
      }
    }
    if (brk && L->k % check_every == 0) {
      int nb = 0;
      if ((r = dem_frm_check(s, &nb)) != PC_OK) goto fail;
    }
    if (servo && L->k % DEM_SERVO_EVERY == 0) dem_servo_load(s, &L->servo_sp, DEM_SERVO_EVERY);
    double strain = (rec->h0 - s->zp) / rec->h0;
    double sp = s->wall_f[DEM_WALL_PLATEN] / A;
    if (sp > 1e3 && fabs(s->vp) > 0) {
      double I = fabs(s->vp) / s->zp * p->particle_diameter * sqrt(s->rho / sp);
      if (I > run->sum.max_inertial) run->sum.max_inertial = I;
    }
    done = sp >= p->target_stress || strain >= p->max_strain;
    while (L->next_snap < run->nsnap && sp >= run->snaps[L->next_snap]) {
      if (st && (r = write_snapshot(s, st, run->group, L->next_snap, strain)) != PC_OK) goto fail;
      L->next_snap++;
    }
    /* the records are SI: the last row's platen stress is in Pa */
    int by_stress =
        servo && dem_servo_record_due(p->stress_step, sp, rec->rows[(rec->nrec - 1) * DEM_NCOLS + 1]);
    if (strain >= L->next_rec || done || by_stress) {
      if (rec->nrec >= rec->cap && (r = records_reserve(s->ctx, rec, 2 * rec->cap)) != PC_OK) goto fail;
      char what[600];
      if (blowup_find(s, &(blowup_guard){L->budget}, what, sizeof what)) {
        r = blowup_raise(s, "loading", strain, what);
        goto fail;
      }
      record_row(s, rec);
      while (L->next_rec <= strain)
        L->next_rec += p->strain_increment;
      run->new_record = 1; /* the caller's turn: progress, interrupts (dem_run_interrupt) */
    }
    if (!done && ck_every > 0 && L->k % ck_every == 0 && (r = run_ckpt(run, NULL)) != PC_OK) goto fail;
  }
  run->t_load += pc_now() - t0;
  if (!done) return DEM_RUN_MORE;
  r = check_resolved(s, p, rec, &run->sum);
  return run_end(run, r);
fail:
  run->t_load += pc_now() - t0;
  return run_end(run, r);
}

pc_status dem_run_status(const dem_run *run)
{
  return run->status;
}

void dem_run_get_progress(const dem_run *run, dem_run_progress *out)
{
  static const char *const stage[] = {"starting", "preparing", "loading", "ended"};
  memset(out, 0, sizeof *out);
  out->stage = stage[run->phase];
  out->target_stress = run->p.target_stress;
  out->elapsed_s = (run->wall_end > 0 ? run->wall_end : pc_now()) - run->wall0;
  out->records = run->rec.nrec;
  out->new_record = run->new_record;
  const dem_scene *s = run->s;
  if (s) out->stress = s->wall_f[DEM_WALL_PLATEN] / s->area;
  if (s && run->rec.h0 > 0) { /* the loading has started */
    out->strain = (run->rec.h0 - s->zp) / run->rec.h0;
    out->step = run->L.k;
  }
}

static pc_status run_create(pc_ctx *ctx, const dem_params *p, const dem_run_dest *dest, pc_store *ck,
                            const dem_run_opts *o, dem_run **out)
{
  *out = NULL;
  pc_store *st = dest ? dest->st : NULL;
  const char *group = dest && dest->group ? dest->group : "";
  if (o && o->checkpoint_every < 0)
    return pc_raise(ctx, PC_ERR_INVALID, "checkpoint interval %ld steps (allowed: 0 for none, or >= 1)",
                    o->checkpoint_every);
  if (o && o->checkpoint_every > 0 && !o->checkpoint_path)
    return pc_raise(ctx, PC_ERR_INVALID, "checkpoints asked for without a checkpoint file");
  if (st && strlen(group) >= PC_STR_MAX)
    return pc_raise(ctx, PC_ERR_INVALID, "run group name of %zu characters (allowed: up to %d)",
                    strlen(group), PC_STR_MAX - 1);
  if (st && !group[0])
    return pc_raise(ctx, PC_ERR_INVALID, "a run into a store needs a group (dem_run_dest.group)");
  if (ck && !st)
    return pc_raise(ctx, PC_ERR_INVALID, "a resumed run needs a store to copy the checkpoint's run into");
  dem_run *run = pc_calloc(ctx, 1, sizeof *run);
  if (!run) return PC_ERR_NOMEM;
  run->ctx = ctx;
  run->p = *p;
  run->st = st;
  if (st) snprintf(run->group, sizeof run->group, "%s", group);
  if (dest && dest->cfg_text && !(run->cfg_text = pc_strdup(ctx, dest->cfg_text))) {
    pc_free(ctx, run, sizeof *run);
    return PC_ERR_NOMEM;
  }
  if (o) run->o = *o;
  run->o.resume = ck;
  run->resume = ck;
  run->ck_step = -1;
  run->wall0 = pc_now();
  run->sum.resumed_step = -1;
  run->sum.start_stress = run->sum.max_jump = run->sum.inertial_resolved =
      NAN; /* until a loading has records */
  run->ci = (ckpt_info){ckpt_on(o, st) ? &run->o : NULL, run->cfg_text, &run->pk, 0};
  run->nsnap = p->snapshot_stresses.n;
  memcpy(run->snaps, p->snapshot_stresses.v, sizeof(double) * (size_t)run->nsnap);
  qsort(run->snaps, (size_t)run->nsnap, sizeof(double), cmp_double);
  *out = run;
  return PC_OK;
}

pc_status dem_run_create(pc_ctx *ctx, const dem_params *p, const dem_run_dest *dest, const dem_run_opts *o,
                         dem_run **out)
{
  return run_create(ctx, p, dest, o ? o->resume : NULL, o, out);
}

pc_status dem_run_resume(pc_ctx *ctx, const dem_params *p, const dem_run_dest *dest, pc_store *ck,
                         const dem_run_opts *o, dem_run **out)
{
  if (!ck) {
    *out = NULL;
    return pc_raise(ctx, PC_ERR_INVALID, "dem_run_resume: no checkpoint");
  }
  return run_create(ctx, p, dest, ck, o, out);
}

pc_status dem_run_interrupt(dem_run *run)
{
  if (run->phase == RUN_ENDED) return PC_OK;
  pc_status r = PC_OK;
  dem_run_progress pr;
  dem_run_get_progress(run, &pr);
  /* a checkpoint here lets a resume go on from this very step (also without
   * periodic checkpoints: SIGTERM from a batch queue's limit); before the
   * loading the checkpoint resumed from, if any, is that state already */
  if (run->phase == RUN_LOAD && ckpt_on(run->ci.o, run->st) && run->ck_step != run->s->cnt.steps)
    r = run_ckpt(run, NULL);
  if (r == PC_OK && run->phase == RUN_LOAD)
    r = pc_raise(run->ctx, PC_ERR_INTERRUPTED, "interrupted at strain %.4f, stress %.4g MPa", pr.strain,
                 pr.stress * 1e-6);
  else if (r == PC_OK)
    r = pc_raise(run->ctx, PC_ERR_INTERRUPTED, "interrupted before preparation");
  run_end(run, r);
  return r;
}

pc_status dem_run_checkpoint(dem_run *run)
{
  if (!ckpt_on(run->ci.o, run->st))
    return pc_raise(run->ctx, PC_ERR_INVALID,
                    "dem_run_checkpoint: the run has no checkpoint file or no store");
  if (run->phase == RUN_LOAD) return run_ckpt(run, NULL);
  if (run->phase == RUN_PREP && run->ps.stage > DEM_PREP_START) return run_ckpt(run, &run->ps);
  return pc_raise(run->ctx, PC_ERR_INVALID, "dem_run_checkpoint: the run %s",
                  run->phase == RUN_ENDED ? "has ended"
                                          : "has not started its preparation (nothing to keep)");
}

void dem_run_summary(const dem_run *run, dem_summary *out)
{
  *out = run->sum;
  out->wall_s = (run->wall_end > 0 ? run->wall_end : pc_now()) - run->wall0;
  out->failed = run->status != PC_OK;
  out->records = run->rec.nrec;
  const dem_scene *s = run->s;
  if (!s) return;
  double A = s->area;
  out->particles = s->n;
  out->broken = s->broken;
  out->nbr_builds = s->cnt.nbr_builds;
  out->dt = s->dt;
  out->dt_critical = s->dt_crit;
  out->final_stress = s->wall_f[DEM_WALL_PLATEN] / A;
  out->final_strain = run->rec.h0 > 0 ? (run->rec.h0 - s->zp) / run->rec.h0 : 0;
  out->t_detect = s->cnt.detect.total;
  out->t_force = s->cnt.force.total;
  out->t_integrate = s->cnt.integrate.total;
  if (run->rec.h0 > 0) { /* the loading has started */
    out->steps_load = s->cnt.steps - run->rec.step0;
    if (run->t_load > 0)
      out->particle_steps_per_s = (double)s->n * (double)(s->cnt.steps - run->ci.step_in) / run->t_load;
  }
}

const double *dem_run_rows(const dem_run *run, long *nrows)
{
  *nrows = run->rec.nrec;
  return run->rec.rows;
}

pc_status dem_run_write(dem_run *run)
{
  pc_ctx *ctx = run->ctx;
  if (!run->st) return pc_raise(ctx, PC_ERR_INVALID, "dem_run_write: the run has no store (dem_run_dest.st)");
  if (run->phase != RUN_ENDED)
    return pc_raise(ctx, PC_ERR_INVALID,
                    "dem_run_write: the run has not ended (advance it to its end or "
                    "dem_run_interrupt it first)");
  if (run->written) return pc_raise(ctx, PC_ERR_INVALID, "dem_run_write: the run is written already");
  run->written = 1;
  pc_store *st = run->st;
  const char *group = run->group;
  const dem_params *p = &run->p;
  dem_scene *s = run->s;
  const dem_pack_info *pk = &run->pk;
  pc_status r0 = run->status;
  const char *msg = run->msg;
  dem_summary sum0, *sum = &sum0;
  dem_run_summary(run, sum);
  /* Write whatever was recorded, even after a failure. */
  pc_status w = PC_OK;
  if (run->rec.nrec > 0) w = write_records(s, st, group, &run->rec);
  if (w == PC_OK && s) w = dem_frm_write(s, st, group); /* group/breakage (frm.h); no-op when unbreakable */
  struct {
    const char *k;
    double v;
  } a[] = {{"e0", sum->e0},
           {"h0_m", sum->h0},
           {"steps_prep", (double)sum->steps_prep},
           {"steps_load", (double)sum->steps_load},
           {"steps", (double)(sum->steps_prep + sum->steps_load)},
           {"particles", (double)sum->particles},
           {"broken", (double)sum->broken},
           {"dt", sum->dt},
           {"dt_critical", sum->dt_critical},
           {"safety_factor", p->safety_factor},
           {"density_scaling", p->density_scaling},
           {"final_stress_Pa", sum->final_stress},
           {"final_strain", sum->final_strain},
           {"max_inertial_number", sum->max_inertial},
           {"nbr_builds", (double)sum->nbr_builds},
           {"nbr_regrow", s ? (double)s->cnt.nbr_regrow : 0},
           {"pack_unsettled_stages", s ? (double)s->pack_unsettled : 0},
           {"pack_sigma0_Pa", pk->sigma_platen0},
           {"pack_growth_friction", pk->growth_friction},
           {"pack_attempts", (double)pk->attempts},
           {"pack_forced_growth", s ? (double)s->pack_forced_growth : 0},
           {"time_detect_s", sum->t_detect},
           {"time_force_s", sum->t_force},
           {"time_integrate_s", sum->t_integrate},
           {"particle_steps_per_s", sum->particle_steps_per_s},
           {"wall_time_s", sum->wall_s},
           {"checkpoints", (double)sum->checkpoints},
           {"resumed_at_step", (double)sum->resumed_step},
           {"start_stress_Pa", sum->start_stress},
           {"max_record_jump_Pa", sum->max_jump},
           {"inertial_number_resolved", sum->inertial_resolved}};
  for (size_t i = 0; i < sizeof a / sizeof a[0] && w == PC_OK; i++)
    w = pc_store_attr_double(st, group, a[i].k, a[i].v);
  if (w == PC_OK) {
    char status[PC_MSG_MAX + 16];
    if (r0 == PC_OK)
      snprintf(status, sizeof status, "%s", PC_STATUS_COMPLETE);
    else if (r0 == PC_ERR_INTERRUPTED)
      snprintf(status, sizeof status, "%s", PC_STATUS_INTERRUPTED);
    else if (r0 == PC_ERR_UNRESOLVED)
      snprintf(status, sizeof status, "%s: %s", PC_STATUS_UNRESOLVED, msg);
    else
      snprintf(status, sizeof status, "%s: %s", PC_STATUS_FAILED, msg);
    w = pc_store_attr_str(st, group, PC_ATTR_STATUS, status);
    if (w == PC_OK && r0 != PC_OK) w = pc_store_attr_str(st, group, "status_code", pc_status_name(r0));
  }
  if (r0 != PC_OK) {
    /* keep the run's own message in ctx (a store write may have replaced it) */
    pc_raise_at(ctx, r0, run->msg_file, run->msg_line, "%s", msg);
    return r0;
  }
  return w;
}

void dem_run_destroy(dem_run **runp)
{
  if (!runp || !*runp) return;
  dem_run *run = *runp;
  pc_ctx *ctx = run->ctx;
  pc_free(ctx, run->rec.rows, (size_t)run->rec.cap * DEM_NCOLS * sizeof(double));
  dem_scene_destroy(&run->s);
  if (run->cfg_text) pc_free(ctx, run->cfg_text, strlen(run->cfg_text) + 1);
  if (run->pack_dir) pc_free(ctx, run->pack_dir, strlen(run->pack_dir) + 1);
  pc_free(ctx, run, sizeof *run);
  *runp = NULL;
}

/* ---- The run without control: the object's loop ---- */

/* Advance run to its end, calling cb (may be NULL) before the preparation
 * and after each loading record row; cb's non-zero answer, or the context's
 * interrupt flag at a record row, stops the run (dem_run_interrupt). */
static void run_loop(dem_run *run, dem_progress_fn cb, void *ud)
{
  dem_run_progress pr;
  int more = DEM_RUN_MORE, asked = 0;
  while (more == DEM_RUN_MORE) {
    dem_run_get_progress(run, &pr);
    if (cb && !asked && strcmp(pr.stage, "preparing") == 0) {
      asked = 1;
      if (cb(ud, "preparing", 0, 0, pr.target_stress, 0)) {
        dem_run_interrupt(run);
        return;
      }
    }
    more = dem_run_advance(run, 0);
    dem_run_get_progress(run, &pr);
    if (!pr.new_record) continue;
    int stop = cb && cb(ud, "loading", pr.strain, pr.stress, pr.target_stress, pr.elapsed_s);
    if (more == DEM_RUN_MORE && (stop || pc_ctx_interrupted(run->ctx))) {
      dem_run_interrupt(run);
      return;
    }
  }
}

/* The whole run into the store: create, loop, write. */
static pc_status run_to_store(pc_ctx *ctx, const dem_params *p, const dem_run_dest *dest, dem_progress_fn cb,
                              void *cb_ud, const dem_run_opts *o, dem_summary *sum)
{
  dem_run *run = NULL;
  pc_status r = dem_run_create(ctx, p, dest, o, &run);
  if (r != PC_OK) {
    memset(sum, 0, sizeof *sum);
    sum->resumed_step = -1, sum->failed = 1;
    return r;
  }
  run_loop(run, cb, cb_ud);
  r = dem_run_write(run);
  dem_run_summary(run, sum);
  dem_run_destroy(&run);
  return r;
}

pc_status dem_run_to_store(pc_ctx *ctx, const dem_params *p, pc_store *st, const char *group,
                           const char *cfg_text, dem_progress_fn cb, void *cb_ud, dem_summary *sum)
{
  if (!st) return pc_raise(ctx, PC_ERR_INVALID, "dem_run_to_store: no store");
  return run_to_store(ctx, p, &(dem_run_dest){st, group, cfg_text}, cb, cb_ud, NULL, sum);
}

pc_status dem_run_to_store_opts(pc_ctx *ctx, const dem_params *p, const dem_run_dest *dest,
                                dem_progress_fn cb, void *cb_ud, const dem_run_opts *o, dem_summary *sum)
{
  if (!dest || !dest->st) return pc_raise(ctx, PC_ERR_INVALID, "dem_run_to_store_opts: no store");
  return run_to_store(ctx, p, dest, cb, cb_ud, o, sum);
}

pc_status dem_run_to_store_packs(pc_ctx *ctx, const dem_params *p, const dem_run_dest *dest,
                                 dem_progress_fn cb, void *cb_ud, const dem_run_opts *o, const char *pack_dir,
                                 dem_summary *sum, int *pack_source)
{
  if (pack_source) *pack_source = DEM_PACK_NONE;
  if (!dest || !dest->st) return pc_raise(ctx, PC_ERR_INVALID, "dem_run_to_store_packs: no store");
  dem_run *run = NULL;
  pc_status r = dem_run_create(ctx, p, dest, o, &run);
  if (r == PC_OK && (r = dem_run_set_pack_cache(run, pack_dir)) != PC_OK) dem_run_destroy(&run);
  if (r != PC_OK) {
    memset(sum, 0, sizeof *sum);
    sum->resumed_step = -1, sum->failed = 1;
    return r;
  }
  run_loop(run, cb, cb_ud);
  r = dem_run_write(run);
  dem_run_summary(run, sum);
  if (pack_source) *pack_source = run->pack_source;
  dem_run_destroy(&run);
  return r;
}

pc_status dem_run_records(pc_ctx *ctx, const dem_params *p, double **rows, long *nrows, dem_summary *sum)
{
  *rows = NULL, *nrows = 0;
  dem_run *run = NULL;
  pc_status r = dem_run_create(ctx, p, NULL, NULL, &run);
  if (r != PC_OK) return r;
  run_loop(run, NULL, NULL);
  r = dem_run_status(run);
  dem_run_summary(run, sum);
  records *rec = &run->rec;
  if (rec->rows && rec->nrec > 0) {
    /* shrink to what was recorded so the caller frees exactly nrows rows */
    double *t = pc_realloc(ctx, rec->rows, (size_t)rec->cap * DEM_NCOLS * sizeof(double),
                           (size_t)rec->nrec * DEM_NCOLS * sizeof(double));
    if (t) *rows = t, *nrows = rec->nrec, rec->rows = NULL;
  }
  if (r != PC_OK) pc_raise_at(ctx, r, run->msg_file, run->msg_line, "%s", run->msg);
  dem_run_destroy(&run);
  return r;
}

/* A file or group name as XML text, into out (n bytes; cut at a whole
 * character): a name like "a&b<c>.h5" would otherwise leave RUN.xmf
 * unreadable (or inject markup) for ParaView. */
static const char *xml_text(char *out, size_t n, const char *s)
{
  size_t at = 0;
  out[0] = '\0';
  for (; *s; s++) {
    const char *e = *s == '&'    ? "&amp;"
                    : *s == '<'  ? "&lt;"
                    : *s == '>'  ? "&gt;"
                    : *s == '"'  ? "&quot;"
                    : *s == '\'' ? "&apos;"
                                 : NULL;
    char one[2] = {(unsigned char)*s < 0x20 ? ' ' : *s, '\0'};
    size_t len = strlen(e ? e : one);
    if (at + len >= n) break;
    memcpy(out + at, e ? e : one, len + 1);
    at += len;
  }
  return out;
}

pc_status dem_write_xdmf(pc_ctx *ctx, const char *h5_path, const char *group, const char *xmf_path)
{
  pc_store *st = NULL;
  PC_TRY(pc_store_open(ctx, h5_path, PC_STORE_READ, &st));
  char g[512];
  snprintf(g, sizeof g, "%s/snapshots", group);
  char **names = NULL;
  int nn = 0;
  if (!pc_store_exists(st, g)) {
    pc_store_close(&st);
    return PC_OK; /* no snapshots, no sidecar */
  }
  pc_status r = pc_store_list(st, g, &names, &nn);
  if (r != PC_OK) {
    pc_store_close(&st);
    return r;
  }
  FILE *f = fopen(xmf_path, "w");
  if (!f) {
    pc_store_free_names(st, names, nn);
    pc_store_close(&st);
    return pc_raise(ctx, PC_ERR_IO, "cannot write %s", xmf_path);
  }
  const char *base0 = strrchr(h5_path, '/');
  base0 = base0 ? base0 + 1 : h5_path;
  char base[1600]; /* escaped once for the DataItems: 6 bytes at most per character, a file name has at most
                      255 */
  xml_text(base, sizeof base, base0);
  fprintf(f, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n "
             "<Domain>\n");
  fprintf(f, "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (int k = 0; k < nn && r == PC_OK; k++) {
    char sg[700];
    snprintf(sg, sizeof sg, "%s/%s", g, names[k]);
    long np = 0, nc = 0;
    double stress = 0;
    r = pc_store_get_attr_long(st, sg, "particles", &np);
    if (r == PC_OK) r = pc_store_get_attr_long(st, sg, "contacts", &nc);
    if (r == PC_OK) r = pc_store_get_attr_double(st, sg, "stress_platen_Pa", &stress);
    if (r != PC_OK) break;
    char qname[1600];
    fprintf(f, "   <Grid Name=\"%s\" GridType=\"Collection\" CollectionType=\"Spatial\">\n",
            xml_text(qname, sizeof qname, names[k]));
    fprintf(f, "    <Time Value=\"%.6g\"/>\n", stress * 1e-6);
    /* particles: one vertex each */
    fprintf(f, "    <Grid Name=\"particles\" GridType=\"Uniform\">\n");
    fprintf(f,
            "     <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%ld\" NodesPerElement=\"1\">\n"
            "      <DataItem Dimensions=\"%ld\" NumberType=\"Int\" Precision=\"8\" "
            "Format=\"HDF\">%s:%s/vertices</DataItem>\n"
            "     </Topology>\n",
            np, np, base, sg);
    fprintf(f,
            "     <Geometry GeometryType=\"XYZ\">\n      <DataItem Dimensions=\"%ld 3\" NumberType=\"Float\" "
            "Precision=\"8\" Format=\"HDF\">%s:%s/positions</DataItem>\n     </Geometry>\n",
            np, base, sg);
    const char *sc[][2] = {{"radius", "radius"}, {"max_contact_force", "max_contact_force"}};
    for (int q = 0; q < 2; q++)
      fprintf(f,
              "     <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n      <DataItem "
              "Dimensions=\"%ld\" "
              "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:%s/%s</DataItem>\n     </Attribute>\n",
              sc[q][0], np, base, sg, sc[q][1]);
    fprintf(f,
            "     <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n      <DataItem "
            "Dimensions=\"%ld 3\" NumberType=\"Float\" Precision=\"8\" "
            "Format=\"HDF\">%s:%s/velocities</DataItem>\n"
            "     </Attribute>\n",
            np, base, sg);
    fprintf(f, "    </Grid>\n");
    /* contact network: one 2-node polyline per contact, on the same points */
    if (nc > 0) {
      fprintf(f, "    <Grid Name=\"contacts\" GridType=\"Uniform\">\n");
      fprintf(f,
              "     <Topology TopologyType=\"Polyline\" NumberOfElements=\"%ld\" NodesPerElement=\"2\">\n"
              "      <DataItem Dimensions=\"%ld\" NumberType=\"Int\" Precision=\"8\" "
              "Format=\"HDF\">%s:%s/contacts</DataItem>\n"
              "     </Topology>\n",
              nc, 2 * nc, base, sg);
      fprintf(
          f,
          "     <Geometry GeometryType=\"XYZ\">\n      <DataItem Dimensions=\"%ld 3\" NumberType=\"Float\" "
          "Precision=\"8\" Format=\"HDF\">%s:%s/positions</DataItem>\n     </Geometry>\n",
          np, base, sg);
      fprintf(
          f,
          "     <Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">\n      <DataItem "
          "Dimensions=\"%ld\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"HDF\">%s:%s/contact_force</DataItem>\n"
          "     </Attribute>\n",
          nc, base, sg);
      fprintf(f, "    </Grid>\n");
    }
    fprintf(f, "   </Grid>\n");
  }
  fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
  int bad = ferror(f);
  bad |= fclose(f) != 0;
  pc_store_free_names(st, names, nn);
  pc_store_close(&st);
  if (r != PC_OK) return r;
  if (bad) return pc_raise(ctx, PC_ERR_IO, "error writing %s", xmf_path);
  return PC_OK;
}

dem_scene *dem_run_scene(dem_run *run)
{
  return run->s;
}
