/* step.c - time integration: velocity Verlet (kick-drift-kick) of translation
 * and rotation with PFC local damping applied in each kick, plus the scene
 * measures the stages and records need (energies, unbalanced-force ratio,
 * solid volume, pack top). No allocation here. */
#include <math.h>

#include "dem_internal.h"

/* PFC local damping: each component of the force is reduced by alpha |F|
 * against the velocity, F - alpha |F| sign(v). Inner kernel, branch-free:
 * the sign of a velocity component is unpredictable, so a branch on it
 * mispredicts about half the time; selects of 1.0/0.0 compile to compares,
 * vectorise, and give the same result bit for bit (sign 0 keeps F). */
static inline double damp(double f, double v, double alpha)
{
  double sv = (v > 0 ? 1.0 : 0.0) - (v < 0 ? 1.0 : 0.0);
  return f - alpha * fabs(f) * sv;
}

/* One velocity component: v += damp(f, v) * inv_mass * h. A function with
 * restrict parameters (GCC honours restrict on parameters, not on local
 * copies), so each call is one vectorised stream over three arrays. */
static void kick_component(long n, double h, double a, double *restrict v, const double *restrict f,
                           const double *restrict inv)
{
  if (a > 0)
    for (long i = 0; i < n; i++) v[i] += damp(f[i], v[i], a) * (inv[i] * h);
  else
    for (long i = 0; i < n; i++) v[i] += f[i] * (inv[i] * h);
}

static void kick(dem_scene *s, double h)
{
  const double a = s->alpha;
  const long n = s->n;
  kick_component(n, h, a, s->vx, s->fx, s->im);
  kick_component(n, h, a, s->vy, s->fy, s->im);
  kick_component(n, h, a, s->vz, s->fz, s->im);
  kick_component(n, h, a, s->wx, s->tx, s->iI);
  kick_component(n, h, a, s->wy, s->ty, s->iI);
  kick_component(n, h, a, s->wz, s->tz, s->iI);
}

pc_status dem_step(dem_scene *s)
{
  if (!s->f_valid) {
    pc_timer_start(&s->cnt.detect);
    PC_TRY(dem_neighbors_update(s));
    pc_timer_stop(&s->cnt.detect);
    dem_forces(s);
  }
  const double dt = s->dt;
  pc_timer_start(&s->cnt.integrate);
  kick(s, 0.5 * dt);
  for (long i = 0; i < s->n; i++) {
    s->x[i] += s->vx[i] * dt;
    s->y[i] += s->vy[i] * dt;
    s->z[i] += s->vz[i] * dt;
  }
  s->zp += s->vp * dt;
  pc_timer_stop(&s->cnt.integrate);

  pc_timer_start(&s->cnt.detect);
  PC_TRY(dem_neighbors_update(s));
  pc_timer_stop(&s->cnt.detect);

  pc_timer_start(&s->cnt.force);
  dem_forces(s);
  pc_timer_stop(&s->cnt.force);

  pc_timer_start(&s->cnt.integrate);
  kick(s, 0.5 * dt);
  pc_timer_stop(&s->cnt.integrate);
  s->time += dt;
  s->cnt.steps++;
  /* A cheap instability check: the platen force is the sum of many contacts
   * and becomes non-finite as soon as any overlap does. */
  if (!isfinite(s->wall_f[DEM_WALL_PLATEN]) || !isfinite(s->e_elastic))
    return pc_raise(s->ctx, PC_ERR_UNSTABLE, "the DEM state became non-finite at step %ld (dt %.3g s, critical %.3g s)",
                    s->cnt.steps, s->dt, s->dt_crit);
  return PC_OK;
}

pc_status dem_steps(dem_scene *s, long n)
{
  for (long k = 0; k < n; k++) PC_TRY(dem_step(s));
  return PC_OK;
}

double dem_kinetic_energy(const dem_scene *s)
{
  double e = 0;
  for (long i = 0; i < s->n; i++) {
    double v2 = s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i];
    double w2 = s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i];
    e += 0.5 * s->m[i] * v2 + 0.5 * w2 / s->iI[i];
  }
  return e;
}

double dem_unbalanced_ratio(const dem_scene *s)
{
  long nc = s->ncontacts + s->nwcontacts;
  if (s->n == 0 || nc == 0) return 1.0;
  double fu = 0;
  for (long i = 0; i < s->n; i++)
    fu += sqrt(s->fx[i] * s->fx[i] + s->fy[i] * s->fy[i] + s->fz[i] * s->fz[i]);
  double mean_u = fu / (double)s->n;
  double mean_c = (s->sum_fc + s->sum_fw) / (double)nc;
  return mean_c > 0 ? mean_u / mean_c : 1.0;
}

double dem_solid_volume(const dem_scene *s)
{
  double v = 0;
  for (long i = 0; i < s->n; i++) v += s->r[i] * s->r[i] * s->r[i];
  return 4.0 / 3.0 * DEM_PI * v;
}

double dem_pack_top(const dem_scene *s)
{
  double t = 0;
  for (long i = 0; i < s->n; i++)
    if (s->z[i] + s->r[i] > t) t = s->z[i] + s->r[i];
  return t;
}
