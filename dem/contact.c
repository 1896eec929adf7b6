/* contact.c - contact detection (cell grid + Verlet skin half list, linear in
 * N) and the contact force kernels: Hertz-Mindlin between particles with a
 * tangential force history rotated into the current contact plane and capped
 * by Coulomb, linear springs with friction against the three walls. The force
 * loop has two variants (breakage tracking on/off) chosen once per call, so an
 * unbreakable scene pays nothing for breakage. */
#include <math.h>
#include <string.h>

#include "dem_internal.h"
#include "frm.h" /* PC_WITH_FRM */
#ifdef _OPENMP
#include <omp.h>
#endif

static long cell_of(const dem_scene *s, double x, double y, double z)
{
  int cx = (int)floor((x - s->gx0) / s->cell_size);
  int cy = (int)floor((y - s->gy0) / s->cell_size);
  int cz = (int)floor(z / s->cell_size);
  cx = cx < 0 ? 0 : (cx >= s->gx ? s->gx - 1 : cx);
  cy = cy < 0 ? 0 : (cy >= s->gy ? s->gy - 1 : cy);
  cz = cz < 0 ? 0 : (cz >= s->gz ? s->gz - 1 : cz);
  return ((long)cz * s->gy + cy) * s->gx + cx;
}

pc_status dem_neighbors_build(dem_scene *s)
{
  long n = s->n, ncell = (long)s->gx * s->gy * s->gz;
  /* The grid must hold the largest pair cut-off; particles never grow past
   * the size the grid was made for (fragments are smaller). */
  long *cs = s->cell_start;
  memset(cs, 0, (size_t)(ncell + 1) * sizeof(long));
  for (long i = 0; i < n; i++) {
    long c = cell_of(s, s->x[i], s->y[i], s->z[i]);
    s->pcell[i] = c;
    cs[c + 1]++;
  }
  for (long c = 0; c < ncell; c++) cs[c + 1] += cs[c];
  /* Counting sort filled from the back: afterwards cs[c + 1] is the start of
   * cell c, and each cell lists its particles in ascending index. */
  for (long i = n - 1; i >= 0; i--) s->cell_items[--cs[s->pcell[i] + 1]] = i;
  for (long c = 0; c < ncell; c++) cs[c] = cs[c + 1];
  cs[ncell] = n;

  long cap = s->pcap, np = 0;
  long *js = s->nbr_j2;
  for (long i = 0; i < n; i++) {
    s->nbr_start2[i] = np;
    long c = s->pcell[i];
    int cx = (int)(c % s->gx), cy = (int)((c / s->gx) % s->gy), cz = (int)(c / ((long)s->gx * s->gy));
    double xi = s->x[i], yi = s->y[i], zi = s->z[i], ri = s->r[i];
    for (int dz = -1; dz <= 1; dz++) {
      int z2 = cz + dz;
      if (z2 < 0 || z2 >= s->gz) continue;
      for (int dy = -1; dy <= 1; dy++) {
        int y2 = cy + dy;
        if (y2 < 0 || y2 >= s->gy) continue;
        for (int dx = -1; dx <= 1; dx++) {
          int x2 = cx + dx;
          if (x2 < 0 || x2 >= s->gx) continue;
          long c2 = ((long)z2 * s->gy + y2) * s->gx + x2;
          for (long q = cs[c2]; q < cs[c2 + 1]; q++) {
            long j = s->cell_items[q];
            if (j <= i) continue;
            double ddx = s->x[j] - xi, ddy = s->y[j] - yi, ddz = s->z[j] - zi;
            double cut = ri + s->r[j] + s->skin;
            if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) {
              if (np >= cap) {
                /* Safety net: more pairs than sized for (extreme overlaps or
                 * fragment clouds). Grow both buffers and go on; counted. */
                long old = s->pcap;
                long need = old + old / 2 + 64;
                /* grow only the spare buffers' partner array now and the rest
                 * after the pass: simplest is to grow everything */
                pc_status st;
                {
                  long *a = pc_realloc(s->ctx, s->nbr_j2, (size_t)old * sizeof(long), (size_t)need * sizeof(long));
                  if (!a) return PC_ERR_NOMEM;
                  s->nbr_j2 = a;
                  long *b = pc_realloc(s->ctx, s->nbr_j, (size_t)old * sizeof(long), (size_t)need * sizeof(long));
                  if (!b) return PC_ERR_NOMEM;
                  s->nbr_j = b;
                  st = PC_OK;
                  for (int k = 0; k < 3 && st == PC_OK; k++) {
                    double *f = pc_realloc(s->ctx, s->ft[k], (size_t)old * sizeof(double), (size_t)need * sizeof(double));
                    if (!f) return PC_ERR_NOMEM;
                    s->ft[k] = f;
                    f = pc_realloc(s->ctx, s->ft2[k], (size_t)old * sizeof(double), (size_t)need * sizeof(double));
                    if (!f) return PC_ERR_NOMEM;
                    s->ft2[k] = f;
                  }
                  double **arr[] = {&s->dn, &s->dn2, &s->fn, &s->fn2};
                  for (int k = 0; k < 4; k++) {
                    double *f = pc_realloc(s->ctx, *arr[k], (size_t)old * sizeof(double), (size_t)need * sizeof(double));
                    if (!f) return PC_ERR_NOMEM;
                    *arr[k] = f;
                  }
                }
                s->pcap = cap = need;
                js = s->nbr_j2;
                s->cnt.nbr_regrow++;
                pc_log(s->ctx, PC_LOG_DEBUG, "neighbour list grown to %ld pairs", need);
              }
              js[np++] = j;
            }
          }
        }
      }
    }
    /* ascending partners (insertion sort, rows are short) */
    long a = s->nbr_start2[i];
    for (long k = a + 1; k < np; k++) {
      long v = js[k], q = k - 1;
      while (q >= a && js[q] > v) {
        js[q + 1] = js[q];
        q--;
      }
      js[q + 1] = v;
    }
    /* carry history from the old row i (both ascending: merge) */
    long ko = (i < s->n && s->nbr_start) ? s->nbr_start[i] : 0;
    long ke = (i < s->n && s->nbr_start) ? s->nbr_start[i + 1] : 0;
    for (long k = a; k < np; k++) {
      while (ko < ke && s->nbr_j[ko] < js[k]) ko++;
      if (ko < ke && s->nbr_j[ko] == js[k]) {
        s->ft2[0][k] = s->ft[0][ko], s->ft2[1][k] = s->ft[1][ko], s->ft2[2][k] = s->ft[2][ko];
        s->dn2[k] = s->dn[ko];
        s->fn2[k] = s->fn[ko];
      } else {
        s->ft2[0][k] = s->ft2[1][k] = s->ft2[2][k] = 0;
        s->dn2[k] = 0;
        s->fn2[k] = 0;
      }
    }
  }
  s->nbr_start2[n] = np;
  long *tl;
  double *td;
  tl = s->nbr_start, s->nbr_start = s->nbr_start2, s->nbr_start2 = tl;
  tl = s->nbr_j, s->nbr_j = s->nbr_j2, s->nbr_j2 = tl;
  for (int c = 0; c < 3; c++) td = s->ft[c], s->ft[c] = s->ft2[c], s->ft2[c] = td;
  td = s->dn, s->dn = s->dn2, s->dn2 = td;
  td = s->fn, s->fn = s->fn2, s->fn2 = td;
  s->npairs = np;
  for (long i = 0; i < n; i++) s->xb[i] = s->x[i], s->yb[i] = s->y[i], s->zb[i] = s->z[i], s->rb[i] = s->r[i];
  s->nbr_dirty = 0;
  s->cnt.nbr_builds++;
  s->nbr_version++;
  return PC_OK;
}

/* Largest squared displacement since the last build, and whether any radius
 * changed (restrict parameters: a vectorised pass without sqrt). */
static double max_disp2_serial(long n, const double *restrict x, const double *restrict y,
                               const double *restrict z, const double *restrict xb, const double *restrict yb,
                               const double *restrict zb, const double *restrict r, const double *restrict rb,
                               int *grew)
{
  double m = 0;
  int g = 0;
  for (long i = 0; i < n; i++) {
    double dx = x[i] - xb[i], dy = y[i] - yb[i], dz = z[i] - zb[i];
    double d2 = dx * dx + dy * dy + dz * dz;
    m = d2 > m ? d2 : m;
    g |= r[i] != rb[i];
  }
  *grew = g;
  return m;
}

static double max_disp2(int nth, long n, const double *x, const double *y, const double *z, const double *xb,
                        const double *yb, const double *zb, const double *r, const double *rb, int *grew)
{
  if (nth <= 1 || n < DEM_THREAD_MIN_N) return max_disp2_serial(n, x, y, z, xb, yb, zb, r, rb, grew);
  double m = 0;
  int g = 0;
  /* each thread its slice; max and or are exact in any order */
#pragma omp parallel num_threads(nth) reduction(max : m) reduction(| : g)
  {
#ifdef _OPENMP
    long t = omp_get_thread_num(), nt = omp_get_num_threads();
#else
    long t = 0, nt = 1;
#endif
    long lo = n * t / nt, hi = n * (t + 1) / nt;
    int gg = 0;
    double mm = max_disp2_serial(hi - lo, x + lo, y + lo, z + lo, xb + lo, yb + lo, zb + lo, r + lo, rb + lo, &gg);
    m = mm > m ? mm : m;
    g |= gg;
  }
  *grew = g;
  return m;
}

pc_status dem_neighbors_update(dem_scene *s)
{
  if (!s->nbr_dirty) {
    double lim = 0.5 * s->skin;
    int grew = 0, need = 0;
    double m2 = max_disp2(s->p.threads > 1 ? s->p.threads : 1, s->n, s->x, s->y, s->z, s->xb, s->yb, s->zb, s->r, s->rb, &grew);
    if (!grew) {
      need = m2 > lim * lim;
    } else {
      /* growing radii (preparation, FRM): the exact test |dx| + dr */
      for (long i = 0; i < s->n && !need; i++) {
        double dx = s->x[i] - s->xb[i], dy = s->y[i] - s->yb[i], dz = s->z[i] - s->zb[i];
        need = sqrt(dx * dx + dy * dy + dz * dz) + (s->r[i] - s->rb[i]) > lim;
      }
    }
    if (!need) return PC_OK;
  }
  /* a periodic spatial sort keeps neighbours near in memory (the cloud's
   * insertion order is random in space; particles wander) */
  if (s->n >= DEM_SORT_MIN_N && (s->cnt.nbr_builds == 0 || s->cnt.nbr_builds - s->sorted_at_build >= DEM_SORT_EVERY)) {
    dem_particles_sort(s);
    s->sorted_at_build = s->cnt.nbr_builds;
  }
  return dem_neighbors_build(s);
}

/* Rotate a stored tangential force into the plane normal to n, keeping its magnitude. */
static inline void rotate_into_plane(double *f0, double *f1, double *f2, double nx, double ny, double nz)
{
  double a = *f0, b = *f1, c = *f2;
  double mag2 = a * a + b * b + c * c;
  if (mag2 == 0) return;
  double dot = a * nx + b * ny + c * nz;
  a -= dot * nx, b -= dot * ny, c -= dot * nz;
  double m2 = a * a + b * b + c * c;
  double sc = m2 > 0 ? sqrt(mag2 / m2) : 0;
  *f0 = a * sc, *f1 = b * sc, *f2 = c * sc;
}

/* Wall contact of particle i: normal n from the particle to the wall, overlap
 * d > 0. Linear normal and shear springs with Coulomb. Inner kernel. */
static inline void wall_contact(dem_scene *s, long i, int w, double nx, double ny, double nz, double d,
                                double vwz, const int track, double *e_el, double *fsum)
{
  double r = s->r[i];
  double kn = s->kw_per_r * r;
  double Fn = kn * d;
  double a = r - 0.5 * d;
  double fx = -Fn * nx, fy = -Fn * ny, fz = -Fn * nz;
  double e = 0.5 * kn * d * d;
  double *h0 = &s->wft[w][0][i], *h1 = &s->wft[w][1][i], *h2 = &s->wft[w][2][i];
  double muw = s->p.wall_friction;
  if (muw > 0) {
    double ks = s->ksw_per_r * r;
    /* contact point velocity relative to the wall (only the platen moves, along z) */
    double vcx = s->vx[i] + a * (s->wy[i] * nz - s->wz[i] * ny);
    double vcy = s->vy[i] + a * (s->wz[i] * nx - s->wx[i] * nz);
    double vcz = s->vz[i] + a * (s->wx[i] * ny - s->wy[i] * nx) - vwz;
    double vn = vcx * nx + vcy * ny + vcz * nz;
    double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
    rotate_into_plane(h0, h1, h2, nx, ny, nz);
    double dt = s->dt;
    double t0 = *h0 - ks * vtx * dt, t1 = *h1 - ks * vty * dt, t2 = *h2 - ks * vtz * dt;
    double ft = sqrt(t0 * t0 + t1 * t1 + t2 * t2), fmx = muw * Fn;
    if (ft > fmx) {
      double sc = fmx / ft;
      t0 *= sc, t1 *= sc, t2 *= sc;
    }
    *h0 = t0, *h1 = t1, *h2 = t2;
    fx += t0, fy += t1, fz += t2;
    /* moment of the tangential force about the centre: (a n) x t */
    s->tx[i] += a * (ny * t2 - nz * t1);
    s->ty[i] += a * (nz * t0 - nx * t2);
    s->tz[i] += a * (nx * t1 - ny * t0);
    if (ks > 0) e += (t0 * t0 + t1 * t1 + t2 * t2) / (2.0 * ks);
  }
  s->fx[i] += fx, s->fy[i] += fy, s->fz[i] += fz;
  s->wall_f[w] += Fn;
  *e_el += e;
  *fsum += Fn;
  if (track && Fn > s->fmax[i]) {
    s->fmax[i] = Fn;
    s->fmax_nx[i] = nx, s->fmax_ny[i] = ny, s->fmax_nz[i] = nz;
    s->fmax_partner[i] = DEM_PARTNER_WALL(w);
  }
}

/* Per-row sums of the pair loop, merged in row order by both the serial and
 * the threaded loop, so that the scene's scalars do not depend on the thread
 * count. */
typedef struct {
  double e, fc, mfc, mov, sov;
  long nc;
} row_sums;

/* One listed pair k = (i, j): Hertz normal force, Mindlin history update and
 * Coulomb cap. Returns 0 when apart (history cleared); else the force on i
 * (F), the moment direction n x t (M, the levers are r - dn/2), and adds to
 * the row sums. Inner kernel. */
static inline __attribute__((always_inline)) int pair_force(dem_scene *s, long i, long k, const double Es,
                                                             const double Gs, const double mu, const double dt,
                                                             double *F, double *M, double *nrm, double *Fn_out,
                                                             row_sums *rw)
{
  /* material scalars come as arguments: loaded from s here they would be
   * reloaded after every store into a double array (same type, may alias) */
  double *f0 = s->ft[0], *f1 = s->ft[1], *f2 = s->ft[2];
  const double xi = s->x[i], yi = s->y[i], zi = s->z[i], ri = s->r[i];
  long j = s->nbr_j[k];
  double dx = s->x[j] - xi, dy = s->y[j] - yi, dz = s->z[j] - zi;
  double rs = ri + s->r[j];
  double d2 = dx * dx + dy * dy + dz * dz;
  if (d2 >= rs * rs) {
    /* most listed pairs are apart (the skin): clear their history only
     * when they touched at the last evaluation (dn > 0 exactly then) */
    if (s->dn[k] != 0) {
      f0[k] = f1[k] = f2[k] = 0;
      s->dn[k] = 0;
      s->fn[k] = 0;
    }
    return 0;
  }
  double dist = sqrt(d2);
  double nx = dx / dist, ny = dy / dist, nz = dz / dist; /* from i to j */
  double del = rs - dist;
  if (del / rs > rw->mov) rw->mov = del / rs;
  rw->sov += del / rs;
  double Rs = ri * s->r[j] / rs;
  double a = sqrt(Rs * del);
  double Fn = 4.0 / 3.0 * Es * a * del;
  double e = 8.0 / 15.0 * Es * a * del * del;
  double tfx = 0, tfy = 0, tfz = 0;
  M[0] = M[1] = M[2] = 0;
  if (mu > 0) {
    double ai = ri - 0.5 * del, aj = s->r[j] - 0.5 * del;
    double kt = 8.0 * Gs * a;
    /* contact point velocity of i relative to j */
    double vcx = s->vx[i] - s->vx[j] + ai * (s->wy[i] * nz - s->wz[i] * ny) + aj * (s->wy[j] * nz - s->wz[j] * ny);
    double vcy = s->vy[i] - s->vy[j] + ai * (s->wz[i] * nx - s->wx[i] * nz) + aj * (s->wz[j] * nx - s->wx[j] * nz);
    double vcz = s->vz[i] - s->vz[j] + ai * (s->wx[i] * ny - s->wy[i] * nx) + aj * (s->wx[j] * ny - s->wy[j] * nx);
    double vn = vcx * nx + vcy * ny + vcz * nz;
    double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
    double h0 = f0[k], h1 = f1[k], h2 = f2[k];
    rotate_into_plane(&h0, &h1, &h2, nx, ny, nz);
    /* Mindlin stiffness follows sqrt(delta); on unloading scale the stored
     * force down with it, so a shrinking contact cannot create energy. */
    double dprev = s->dn[k];
    if (dprev > del && dprev > 0) {
      double sc = sqrt(del / dprev);
      h0 *= sc, h1 *= sc, h2 *= sc;
    }
    h0 -= kt * vtx * dt, h1 -= kt * vty * dt, h2 -= kt * vtz * dt;
    double ft = sqrt(h0 * h0 + h1 * h1 + h2 * h2), fmx = mu * Fn;
    if (ft > fmx) {
      double sc = fmx / ft;
      h0 *= sc, h1 *= sc, h2 *= sc;
    }
    f0[k] = h0, f1[k] = h1, f2[k] = h2;
    tfx = h0, tfy = h1, tfz = h2;
    if (kt > 0) e += (h0 * h0 + h1 * h1 + h2 * h2) / (2.0 * kt);
    /* moments: i about its centre (ai n) x t; j gets (aj n) x t as well
     * (its lever -aj n times its force -t) */
    M[0] = ny * tfz - nz * tfy, M[1] = nz * tfx - nx * tfz, M[2] = nx * tfy - ny * tfx;
  } else {
    f0[k] = f1[k] = f2[k] = 0;
  }
  s->dn[k] = del;
  s->fn[k] = Fn;
  F[0] = -Fn * nx + tfx, F[1] = -Fn * ny + tfy, F[2] = -Fn * nz + tfz; /* on i */
  nrm[0] = nx, nrm[1] = ny, nrm[2] = nz;
  *Fn_out = Fn;
  rw->e += e;
  rw->fc += Fn;
  if (Fn > rw->mfc) rw->mfc = Fn;
  rw->nc++;
  return 1;
}

static inline void merge_row(const row_sums *rw, double *e_el, double *sum_fc, double *max_fc, double *max_ov,
                             double *sum_ov, long *nc)
{
  *e_el += rw->e;
  *sum_fc += rw->fc;
  if (rw->mfc > *max_fc) *max_fc = rw->mfc;
  if (rw->mov > *max_ov) *max_ov = rw->mov;
  *sum_ov += rw->sov;
  *nc += rw->nc;
}

/* The particles' incoming pairs (k where the particle is the partner j), in
 * ascending k, i.e. ascending row: the order in which the serial loop adds
 * them. Rebuilt when the list changed. */
static void build_incoming(dem_scene *s)
{
  long n = s->n, np = s->nbr_start[n];
  long *st = s->in_start, *cur = s->sort_l;
  for (long i = 0; i <= n; i++) st[i] = 0;
  for (long k = 0; k < np; k++) st[s->nbr_j[k] + 1]++;
  for (long i = 0; i < n; i++) st[i + 1] += st[i];
  for (long i = 0; i < n; i++) cur[i] = st[i];
  for (long a = 0; a < n; a++)
    for (long k = s->nbr_start[a]; k < s->nbr_start[a + 1]; k++) {
      long q = cur[s->nbr_j[k]]++;
      s->in_k[q] = k;
    }
  s->in_version = s->nbr_version;
}

/* The pair loop on threads, giving the serial loop's forces bit for bit:
 * pass 1 evaluates every pair (rows split among threads; each pair's history
 * is its own) into per-pair force/moment buffers and per-row sums; pass 2
 * gathers each particle's forces in the serial loop's order (incoming pairs
 * by ascending row, then its own row). */
static void pairs_threaded(dem_scene *s, int nth)
{
  const long n = s->n;
  if (s->in_version != s->nbr_version) build_incoming(s);
  double *PF0 = s->pf[0], *PF1 = s->pf[1], *PF2 = s->pf[2];
  double *PM0 = s->pm[0], *PM1 = s->pm[1], *PM2 = s->pm[2];
  unsigned char *touch = s->ptouch;
  row_sums *RS = (row_sums *)s->row_sums;
  const int fric = s->mu > 0;
  const double Es = s->Estar, Gs = s->Gstar, mu = s->mu, dt = s->dt;
#pragma omp parallel num_threads(nth)
  {
#pragma omp for schedule(static)
    for (long i = 0; i < n; i++) {
      row_sums rw = {0, 0, 0, 0, 0, 0};
      for (long k = s->nbr_start[i]; k < s->nbr_start[i + 1]; k++) {
        double F[3], M[3], nrm[3], Fn;
        touch[k] = (unsigned char)pair_force(s, i, k, Es, Gs, mu, dt, F, M, nrm, &Fn, &rw);
        if (touch[k]) {
          PF0[k] = F[0], PF1[k] = F[1], PF2[k] = F[2];
          PM0[k] = M[0], PM1[k] = M[1], PM2[k] = M[2];
        }
      }
      RS[i] = rw;
    }
#pragma omp for schedule(static)
    for (long i = 0; i < n; i++) {
      double fx = 0, fy = 0, fz = -s->m[i] * s->g, tx = 0, ty = 0, tz = 0;
      int nci = 0;
      const double ri = s->r[i];
      for (long q = s->in_start[i]; q < s->in_start[i + 1]; q++) {
        long k = s->in_k[q];
        if (!touch[k]) continue;
        fx -= PF0[k], fy -= PF1[k], fz -= PF2[k];
        if (fric) {
          double aj = ri - 0.5 * s->dn[k];
          tx += aj * PM0[k], ty += aj * PM1[k], tz += aj * PM2[k];
        }
        nci++;
      }
      for (long k = s->nbr_start[i]; k < s->nbr_start[i + 1]; k++) {
        if (!touch[k]) continue;
        fx += PF0[k], fy += PF1[k], fz += PF2[k];
        if (fric) {
          double ai = ri - 0.5 * s->dn[k];
          tx += ai * PM0[k], ty += ai * PM1[k], tz += ai * PM2[k];
        }
        nci++;
      }
      s->fx[i] = fx, s->fy[i] = fy, s->fz[i] = fz;
      s->tx[i] = tx, s->ty[i] = ty, s->tz[i] = tz;
      s->ncontact[i] = nci;
    }
  }
}

static inline __attribute__((always_inline)) void force_loop(dem_scene *s, const int track)
{
  const long n = s->n;
  double e_el = 0, sum_fc = 0, max_fc = 0, sum_w = 0, max_ov = 0, sum_ov = 0;
  long nc = 0, nwc = 0;
  for (int w = 0; w < DEM_NWALLS; w++) s->wall_f[w] = 0;
  int nth = s->p.threads > 1 ? s->p.threads : 1;
  if (!track && nth > 1 && n >= DEM_THREAD_MIN_N) {
    pairs_threaded(s, nth);
    const row_sums *RS = (const row_sums *)s->row_sums;
    for (long i = 0; i < n; i++) merge_row(&RS[i], &e_el, &sum_fc, &max_fc, &max_ov, &sum_ov, &nc);
  } else {
    for (long i = 0; i < n; i++) {
      s->fx[i] = 0, s->fy[i] = 0, s->fz[i] = -s->m[i] * s->g;
      s->tx[i] = s->ty[i] = s->tz[i] = 0;
      s->ncontact[i] = 0;
      if (track) {
        s->fmax[i] = 0;
        s->fmax_partner[i] = -1000;
      }
    }
    const int fric = s->mu > 0;
    const double Es = s->Estar, Gs = s->Gstar, mu = s->mu, dt = s->dt;
    for (long i = 0; i < n; i++) {
      row_sums rw = {0, 0, 0, 0, 0, 0};
      const double ri = s->r[i];
      for (long k = s->nbr_start[i]; k < s->nbr_start[i + 1]; k++) {
        double F[3], M[3], nrm[3], Fn;
        if (!pair_force(s, i, k, Es, Gs, mu, dt, F, M, nrm, &Fn, &rw)) continue;
        long j = s->nbr_j[k];
        if (fric) {
          double ai = ri - 0.5 * s->dn[k], aj = s->r[j] - 0.5 * s->dn[k];
          s->tx[i] += ai * M[0], s->ty[i] += ai * M[1], s->tz[i] += ai * M[2];
          s->tx[j] += aj * M[0], s->ty[j] += aj * M[1], s->tz[j] += aj * M[2];
        }
        s->fx[i] += F[0], s->fy[i] += F[1], s->fz[i] += F[2];
        s->fx[j] -= F[0], s->fy[j] -= F[1], s->fz[j] -= F[2];
        s->ncontact[i]++, s->ncontact[j]++;
        if (track) {
          if (Fn > s->fmax[i]) {
            s->fmax[i] = Fn;
            s->fmax_nx[i] = nrm[0], s->fmax_ny[i] = nrm[1], s->fmax_nz[i] = nrm[2];
            s->fmax_partner[i] = j;
          }
          if (Fn > s->fmax[j]) {
            s->fmax[j] = Fn;
            s->fmax_nx[j] = -nrm[0], s->fmax_ny[j] = -nrm[1], s->fmax_nz[j] = -nrm[2];
            s->fmax_partner[j] = i;
          }
        }
      }
      merge_row(&rw, &e_el, &sum_fc, &max_fc, &max_ov, &sum_ov, &nc);
    }
  }
  /* walls: O(N), no list needed */
  const double Rc = s->Rc, zp = s->zp, vp = s->vp;
  /* frictionless walls (the reference scene) never read their history: no
   * need to clear it for every particle off a wall, nine stores each step */
  const int wfric = s->p.wall_friction > 0;
  for (long i = 0; i < n; i++) {
    double r = s->r[i], z = s->z[i];
    double d = r - z;
    if (d > 0) wall_contact(s, i, DEM_WALL_BOTTOM, 0, 0, -1, d, 0, track, &e_el, &sum_w), nwc++;
    d = z + r - zp;
    if (d > 0) wall_contact(s, i, DEM_WALL_PLATEN, 0, 0, 1, d, vp, track, &e_el, &sum_w), nwc++;
    else if (wfric) s->wft[DEM_WALL_PLATEN][0][i] = s->wft[DEM_WALL_PLATEN][1][i] = s->wft[DEM_WALL_PLATEN][2][i] = 0;
    if (wfric && r - z <= 0) s->wft[DEM_WALL_BOTTOM][0][i] = s->wft[DEM_WALL_BOTTOM][1][i] = s->wft[DEM_WALL_BOTTOM][2][i] = 0;
    double rho2 = s->x[i] * s->x[i] + s->y[i] * s->y[i];
    double lim = Rc - r;
    if (rho2 > lim * lim) {
      double rho = sqrt(rho2);
      d = rho + r - Rc;
      double nx = rho > 0 ? s->x[i] / rho : 1, ny = rho > 0 ? s->y[i] / rho : 0;
      wall_contact(s, i, DEM_WALL_SIDE, nx, ny, 0, d, 0, track, &e_el, &sum_w), nwc++;
    } else if (wfric) {
      s->wft[DEM_WALL_SIDE][0][i] = s->wft[DEM_WALL_SIDE][1][i] = s->wft[DEM_WALL_SIDE][2][i] = 0;
    }
  }
  s->e_elastic = e_el;
  s->sum_fc = sum_fc;
  s->max_fc = max_fc;
  s->max_overlap = max_ov;
  s->mean_overlap = nc ? sum_ov / (double)nc : 0;
  s->ncontacts = nc;
  s->sum_fw = sum_w;
  s->nwcontacts = nwc;
  s->f_valid = 1;
}

void dem_forces(dem_scene *s)
{
#if PC_WITH_FRM
  if (s->p.breakage.enabled && s->fmax)
    force_loop(s, 1);
  else
#endif
    force_loop(s, 0); /* without the FRM module (-DPC_FRM=OFF) the tracking variant is not even compiled */
}

long dem_contacts_brute(const dem_scene *s, long *pi, long *pj, long max)
{
  long k = 0;
  for (long i = 0; i < s->n; i++)
    for (long j = i + 1; j < s->n; j++) {
      double dx = s->x[j] - s->x[i], dy = s->y[j] - s->y[i], dz = s->z[j] - s->z[i];
      double rs = s->r[i] + s->r[j];
      if (dx * dx + dy * dy + dz * dz < rs * rs) {
        if (k < max) pi[k] = i, pj[k] = j;
        k++;
      }
    }
  return k;
}
