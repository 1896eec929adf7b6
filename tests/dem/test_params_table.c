/* test_params_table.c - the parameter table (dem/params_table.c) is the one
 * source of the store's group/params and of the prepared-pack key, so it must
 * have a row for every dem_params field and the key must follow its flags.
 *
 * C cannot list a struct's members, so coverage is checked two ways that
 * together fail for any field added without a row:
 * - rows_tile_the_struct: the rows, sorted by offset, tile sizeof(dem_params)
 *   with no gap but the padding the alignment of the next member requires
 *   (and the nested dem_frm_params likewise). A new member outside padding
 *   (any double, long, array or list; an int where no hole is) leaves a gap
 *   no alignment explains. It cannot see an int put into an existing hole
 *   (the layout is then the same), hence:
 * - rows_match_the_header: the member names parsed from dem.h's and
 *   frm_params.h's struct definitions (PC_SOURCE_DIR) are exactly the rows'
 *   members, each once.
 * Then that the key changes with each preparation row and with no other row
 * (and that a real preparation ignores all the other rows together), that
 * the key fits DEM_PACK_KEY_MAX, and that the store gets the stored rows. */
/* pc-test-cases: rows_tile_the_struct rows_match_the_header pack_key_follows_the_table pack_key_fits
 * store_round_trip preparation_reads_only_the_key */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "dem_run.h"
#include "params_table.h"
#include "pc_test.h"
#include "util_scenes.h"

static const dem_param_row *row_of(const char *member)
{
  for (size_t i = 0; i < dem_param_nrows; i++)
    if (strcmp(dem_param_rows[i].member, member) == 0) return &dem_param_rows[i];
  return NULL;
}

static size_t align_of(dem_par_type t)
{
  switch (t) {
  case DEM_PAR_DOUBLE:
  case DEM_PAR_CLASSES:
    return _Alignof(double);
  case DEM_PAR_LONG:
    return _Alignof(long);
  case DEM_PAR_INT:
    return _Alignof(int);
  case DEM_PAR_TEXT:
    return 1;
  case DEM_PAR_LIST:
    return _Alignof(pc_list);
  }
  return 1;
}
static size_t round_up(size_t x, size_t a)
{
  return (x + a - 1) / a * a;
}

/* A block of the layout: a row, or the nested breakage struct as one. */
typedef struct {
  size_t off, size, align;
  const char *what;
} block;
static int cmp_block(const void *a, const void *b)
{
  const block *x = a, *y = b;
  return (x->off > y->off) - (x->off < y->off);
}
/* The blocks tile [0, size) of a struct aligned to `align`: each starts
 * where the previous ended, rounded up to its own alignment. */
static void check_tiling(const char *type, block *b, size_t n, size_t size, size_t align)
{
  qsort(b, n, sizeof *b, cmp_block);
  size_t pos = 0;
  for (size_t i = 0; i < n; i++) {
    CHECK(b[i].off == round_up(pos, b[i].align),
          "%s: %s at offset %zu, but the previous member ends at %zu (padding to %zu at most): a member "
          "between them has no row in dem/params_table.c, or two rows overlap",
          type, b[i].what, b[i].off, pos, round_up(pos, b[i].align));
    pos = b[i].off + b[i].size;
  }
  CHECK(round_up(pos, align) == size,
        "%s: the last row ends at %zu, the struct is %zu bytes: a member after it has no row", type, pos,
        size);
}

static int rows_tile_the_struct(void)
{
  PC_TEST_BEGIN();
  block top[128], sub[64];
  size_t nt = 0, ns = 0;
  const size_t boff = offsetof(dem_params, breakage);
  for (size_t i = 0; i < dem_param_nrows && nt < 127 && ns < 64; i++) {
    const dem_param_row *r = &dem_param_rows[i];
    block b = {r->off, r->size, align_of(r->type), r->member};
    if (strncmp(r->member, "breakage.", 9) == 0)
      b.off -= boff, sub[ns++] = b;
    else
      top[nt++] = b;
    if (r->type == DEM_PAR_DOUBLE) CHECK(r->size == sizeof(double), "%s", r->member);
    if (r->type == DEM_PAR_CLASSES) CHECK(r->size == DEM_PSD_MAX * sizeof(double), "%s", r->member);
  }
  top[nt++] = (block){boff, sizeof(dem_frm_params), _Alignof(dem_frm_params), "breakage"};
  check_tiling("dem_params", top, nt, sizeof(dem_params), _Alignof(dem_params));
  check_tiling("dem_frm_params", sub, ns, sizeof(dem_frm_params), _Alignof(dem_frm_params));
  return PC_TEST_RESULT;
}

/* ---- member names from the header ---- */
static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *t = malloc((size_t)n + 1);
  if (t && fread(t, 1, (size_t)n, f) != (size_t)n) free(t), t = NULL;
  if (t) t[n] = '\0';
  fclose(f);
  return t;
}
/* Comments become spaces. */
static void uncomment(char *t)
{
  for (char *c = t; *c; c++)
    if (c[0] == '/' && c[1] == '*') {
      char *e = strstr(c + 2, "*/");
      char *end = e ? e + 2 : c + strlen(c);
      memset(c, ' ', (size_t)(end - c));
      c = end - 1;
    } else if (c[0] == '/' && c[1] == '/') {
      while (*c && *c != '\n')
        *c++ = ' ';
      if (!*c) break;
    }
}
/* The body of "typedef struct { BODY } name;" in t (NULL: none), cut in place. */
static char *struct_body(char *t, const char *name)
{
  char end[128];
  snprintf(end, sizeof end, "} %s;", name);
  char *e = strstr(t, end);
  if (!e) return NULL;
  *e = '\0';
  char *b = NULL;
  for (char *c = strstr(t, "typedef struct {"); c; c = strstr(c + 1, "typedef struct {"))
    b = c;
  return b ? b + strlen("typedef struct {") : NULL;
}
/* The last identifier of s[0..n) before any '['. */
static int last_ident(const char *s, size_t n, char *out, size_t cap)
{
  const char *br = memchr(s, '[', n);
  if (br) n = (size_t)(br - s);
  while (n > 0 && !(isalnum((unsigned char)s[n - 1]) || s[n - 1] == '_'))
    n--;
  size_t e = n;
  while (n > 0 && (isalnum((unsigned char)s[n - 1]) || s[n - 1] == '_'))
    n--;
  if (e == n || e - n >= cap) return 0;
  memcpy(out, s + n, e - n), out[e - n] = '\0';
  return 1;
}

typedef struct {
  char name[96][128];
  int n;
} names;
static void add_name(names *out, const char *prefix, const char *nm)
{
  if (out->n < 96) snprintf(out->name[out->n++], sizeof out->name[0], "%s%s", prefix, nm);
}
/* Members of a struct body: each declaration "TYPE a, b[N];" up to ';', its
 * declarators split at ','; a member of type nested_type (dem_frm_params) is
 * listed by the members of nested_body, prefixed "member.". */
static void members(const char *body, const char *prefix, const char *nested_body, const char *nested_type,
                    names *out)
{
  for (const char *d = body, *semi; (semi = strchr(d, ';')); d = semi + 1) {
    while (d < semi && isspace((unsigned char)*d))
      d++;
    size_t len = (size_t)(semi - d), k = 0;
    while (k < len && !isspace((unsigned char)d[k]))
      k++;
    char nm[128];
    if (nested_body && k == strlen(nested_type) && strncmp(d, nested_type, k) == 0) {
      char p[200];
      if (last_ident(d, len, nm, sizeof nm)) {
        snprintf(p, sizeof p, "%s%s.", prefix, nm);
        members(nested_body, p, NULL, "", out);
      }
      continue;
    }
    for (const char *part = d, *comma; part < semi; part = comma + 1) {
      comma = memchr(part, ',', (size_t)(semi - part));
      if (!comma) comma = semi;
      if (last_ident(part, (size_t)(comma - part), nm, sizeof nm)) add_name(out, prefix, nm);
    }
  }
}

static int rows_match_the_header(void)
{
  PC_TEST_BEGIN();
  char *dem = slurp(PC_SOURCE_DIR "/dem/dem.h"), *frm = slurp(PC_SOURCE_DIR "/dem/frm_params.h");
  CHECK(dem && frm, "cannot read dem/dem.h or dem/frm_params.h under %s", PC_SOURCE_DIR);
  if (!dem || !frm) return free(dem), free(frm), 1;
  uncomment(dem), uncomment(frm);
  const char *body = struct_body(dem, "dem_params"), *fbody = struct_body(frm, "dem_frm_params");
  CHECK(body && fbody, "no 'typedef struct { ... } dem_params;' in dem.h or dem_frm_params in frm_params.h");
  static names got; /* (large: off the stack) */
  got.n = 0;
  if (body && fbody) members(body, "", fbody, "dem_frm_params", &got);
  /* the parse itself: some members it must find, nested ones included */
  static const char *const known[] = {"seed",
                                      "psd_lo",
                                      "psd_hi",
                                      "snapshot_stresses",
                                      "stress_step",
                                      "breakage.sigma0",
                                      "breakage.max_cycles",
                                      "threads"};
  for (size_t k = 0; k < sizeof known / sizeof known[0]; k++) {
    int found = 0;
    for (int i = 0; i < got.n; i++)
      found += strcmp(got.name[i], known[k]) == 0;
    CHECK(found == 1, "the header parse found member %s %d times", known[k], found);
  }
  for (int i = 0; i < got.n; i++)
    CHECK(row_of(got.name[i]) != NULL, "dem_params member %s has no row in dem/params_table.c", got.name[i]);
  for (size_t r = 0; r < dem_param_nrows; r++) {
    int found = 0, twice = 0;
    for (int i = 0; i < got.n; i++)
      found += strcmp(got.name[i], dem_param_rows[r].member) == 0;
    for (size_t q = 0; q < r; q++)
      twice += strcmp(dem_param_rows[q].member, dem_param_rows[r].member) == 0 ||
               strcmp(dem_param_rows[q].name, dem_param_rows[r].name) == 0;
    CHECK(found == 1, "row %s: no such member in dem.h (found %d)", dem_param_rows[r].member, found);
    CHECK(twice == 0, "row %s (%s) repeats a member or a name", dem_param_rows[r].member,
          dem_param_rows[r].name);
  }
  CHECK(got.n == (int)dem_param_nrows, "%d members in the header, %zu rows", got.n, dem_param_nrows);
  free(dem), free(frm);
  return PC_TEST_RESULT;
}

/* ---- the pack key ---- */
static int nchoices(const char *c)
{
  int n = 1;
  for (; *c; c++)
    n += *c == '|';
  return n;
}
/* Change row r's value in p (for the classes: class 0, which must exist). */
static void perturb(const dem_param_row *r, dem_params *p)
{
  char *f = (char *)p + r->off;
  switch (r->type) {
  case DEM_PAR_DOUBLE:
    *(double *)f = *(double *)f * 1.25 + 1e-3;
    break;
  case DEM_PAR_LONG:
    *(long *)f += 1;
    break;
  case DEM_PAR_INT:
    *(int *)f = r->choices ? (*(int *)f + 1) % nchoices(r->choices) : *(int *)f + 1;
    break;
  case DEM_PAR_TEXT:
    snprintf(f, r->size, "%s", f[0] == 'x' ? "y" : "x");
    break;
  case DEM_PAR_CLASSES:
    ((double *)f)[0] *= 1.25;
    break;
  case DEM_PAR_LIST: {
    pc_list *l = (pc_list *)f;
    if (l->n < 0 || l->n >= PC_LIST_MAX)
      l->n = 0; /* (the list changes either way) */
    else
      l->v[l->n] = l->n ? 2 * l->v[l->n - 1] : 1e6, l->n++;
  } break;
  }
}

static unsigned long long key(const dem_params *p, char *text)
{
  return dem_pack_key(p, text, DEM_PACK_KEY_MAX);
}

/* The tiny scene, with two size classes, in a cylinder or a periodic cell. */
static void base(dem_params *p, int periodic)
{
  dem_test_tiny_params(p);
  p->psd_n = 2;
  p->psd_lo[0] = 0.5e-3, p->psd_hi[0] = 0.6e-3, p->psd_mass[0] = 0.4;
  p->psd_lo[1] = 0.6e-3, p->psd_hi[1] = 0.7e-3, p->psd_mass[1] = 0.6;
  p->snapshot_stresses.n = 1, p->snapshot_stresses.v[0] = 1e6;
  p->cell_shape = periodic ? DEM_CELL_PERIODIC : DEM_CELL_CYLINDER;
}

static int pack_key_follows_the_table(void)
{
  PC_TEST_BEGIN();
  static char t0[DEM_PACK_KEY_MAX], t1[DEM_PACK_KEY_MAX];
  for (int periodic = 0; periodic < 2; periodic++) {
    dem_params p, q;
    base(&p, periodic);
    unsigned long long h0 = key(&p, t0);
    for (size_t i = 0; i < dem_param_nrows; i++) {
      const dem_param_row *r = &dem_param_rows[i];
      q = p;
      perturb(r, &q);
      int changed = key(&q, t1) != h0 || strcmp(t0, t1) != 0;
      /* cell.shape itself decides whether the periodic rows apply */
      int expect = (r->flags & DEM_PAR_PACK) && (dem_param_applies(r, &p) || dem_param_applies(r, &q));
      CHECK(changed == expect, "%s cell: changing %s %s the pack key, but its row says it is %s",
            periodic ? "periodic" : "cylinder", r->member, changed ? "changes" : "leaves",
            expect ? "read by the preparation" : "not read by the preparation");
      /* a class beyond psd_n is not read */
      if (r->type == DEM_PAR_CLASSES) {
        q = p;
        ((double *)((char *)&q + r->off))[p.psd_n] = 1.0;
        CHECK(key(&q, t1) == h0, "%s beyond the %d classes changes the key", r->member, p.psd_n);
      }
    }
  }
  /* The rows' flags for what the review asked by name (docs/grid.md): the
   * strength, the loading and the execution are not in the key; the seed,
   * the grains, the contact, the pack keys, the target stress (the lift-off
   * threshold, pack.c) and breakage.enabled are. */
  static const char *const out[] = {"breakage.sigma0",   "breakage.weibull_m",
                                    "breakage.d_ref",    "breakage.strength_mode",
                                    "breakage.scheme",   "loading_velocity",
                                    "loading_control",   "max_strain",
                                    "density_scaling",   "strain_increment",
                                    "snapshot_stresses", "threads",
                                    "product_name",      "product"};
  static const char *const in[] = {"seed",          "friction",         "void_ratio",     "particle_count",
                                   "psd_mass",      "pack_friction",    "pack_max_steps", "time_step",
                                   "target_stress", "breakage.enabled", "cell_width",     "cell_shape"};
  for (size_t k = 0; k < sizeof out / sizeof out[0]; k++)
    CHECK(row_of(out[k]) && !(row_of(out[k])->flags & DEM_PAR_PACK), "%s must not be in the pack key",
          out[k]);
  for (size_t k = 0; k < sizeof in / sizeof in[0]; k++)
    CHECK(row_of(in[k]) && (row_of(in[k])->flags & DEM_PAR_PACK), "%s must be in the pack key", in[k]);
  /* a cylinder's key does not depend on cell.width; a periodic cell's does */
  dem_params p, q;
  base(&p, 0);
  q = p, q.cell_width = 2e-3;
  CHECK(key(&p, t0) == key(&q, t1), "a cylinder's key depends on cell.width");
  CHECK(strstr(t0, "cell_width") == NULL && strstr(t0, "cell_shape") == NULL, "a cylinder's key:\n%s", t0);
  p.cell_shape = q.cell_shape = DEM_CELL_PERIODIC;
  CHECK(key(&p, t0) != key(&q, t1), "a periodic cell's key does not depend on cell.width");
  CHECK(strstr(t0, "\ncell_shape periodic\n") != NULL, "a periodic key:\n%s", t0);
  return PC_TEST_RESULT;
}

/* The longest key (every class, 17-digit values) fits DEM_PACK_KEY_MAX. */
static int pack_key_fits(void)
{
  PC_TEST_BEGIN();
  dem_params p;
  base(&p, 1);
  for (size_t i = 0; i < dem_param_nrows; i++) {
    const dem_param_row *r = &dem_param_rows[i];
    char *f = (char *)&p + r->off;
    if (r->type == DEM_PAR_DOUBLE) *(double *)f = -1.2345678901234567e-300;
    if (r->type == DEM_PAR_LONG) *(long *)f = -9223372036854775807L;
  }
  p.psd_n = DEM_PSD_MAX;
  for (int k = 0; k < DEM_PSD_MAX; k++)
    p.psd_lo[k] = p.psd_hi[k] = p.psd_mass[k] = -1.2345678901234567e-300;
  static char t[DEM_PACK_KEY_MAX + 1];
  size_t len = 0;
  dem_params_key_text(&p, t, sizeof t, &len);
  CHECK(len + 64 < DEM_PACK_KEY_MAX, "the longest key is %zu bytes (+ its header): DEM_PACK_KEY_MAX %d", len,
        DEM_PACK_KEY_MAX);
  return PC_TEST_RESULT;
}

/* dem_params_store writes each stored row that applies, and nothing else. */
static int store_round_trip(void)
{
  PC_TEST_BEGIN();
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  for (int periodic = 0; periodic < 2; periodic++) {
    dem_params p;
    base(&p, periodic);
    p.snapshot_stresses.n = 2, p.snapshot_stresses.v[1] = 2e6;
    snprintf(p.breakage.scheme, sizeof p.breakage.scheme, "two_equal");
    const char *path = PC_BINARY_DIR "/tests/dem_params_table.h5";
    pc_store *st = NULL;
    CHECK(pc_store_create(&ctx, path, &st) == PC_OK, "%s", ctx.msg);
    if (!st) return 1;
    CHECK(dem_params_store(st, "/run/params", &p) == PC_OK, "%s", ctx.msg);
    CHECK(pc_store_commit(&st) == PC_OK, "%s", ctx.msg);
    CHECK(pc_store_open(&ctx, path, PC_STORE_READ, &st) == PC_OK, "%s", ctx.msg);
    if (!st) return 1;
    int nstored = 0;
    for (size_t i = 0; i < dem_param_nrows; i++) {
      const dem_param_row *r = &dem_param_rows[i];
      int want = (r->flags & DEM_PAR_STORE) && dem_param_applies(r, &p);
      nstored += want;
      char ds[256];
      snprintf(ds, sizeof ds, "/run/params/%s", r->name);
      if (r->type == DEM_PAR_LIST) {
        CHECK(pc_store_exists(st, ds) == want, "%s: dataset %s", r->member, ds);
        continue;
      }
      char *s = NULL;
      double v = NAN;
      pc_status got = (r->type == DEM_PAR_TEXT || r->choices)
                          ? pc_store_get_attr_str(st, "/run/params", r->name, &s)
                          : pc_store_get_attr_double(st, "/run/params", r->name, &v);
      CHECK((got == PC_OK) == want, "%s: attribute %s %s", r->member, r->name, want ? "missing" : "written");
      if (got == PC_OK && s)
        CHECK(strcmp(s, r->type == DEM_PAR_TEXT ? (const char *)&p + r->off : "periodic") == 0, "%s = %s",
              r->name, s);
      else if (got == PC_OK)
        CHECK(v == dem_param_number(r, &p), "%s = %.17g, expected %.17g", r->name, v,
              dem_param_number(r, &p));
      if (s) pc_free(&ctx, s, strlen(s) + 1);
      pc_ctx_clear(&ctx);
    }
    /* what stores have always shown: 39 numbers, the scheme and the snapshot stresses; a
     * periodic cell's shape and side besides (readers: plot's breakage_enabled,
     * tests/cli/test_periodic_dem.sh's cell_shape) */
    CHECK(nstored == (periodic ? 43 : 41), "%d rows stored", nstored);
    pc_store_close(&st);
    remove(path);
  }
  return PC_TEST_RESULT;
}

/* The preparation really reads nothing outside the key: the tiny pack with
 * every other row changed (where the scene stays valid) is the same state,
 * bit for bit (dem_scene_digest); changing one key row does change it, so
 * the comparison can fail. */
static unsigned long long prepared(pc_ctx *ctx, const dem_params *p)
{
  dem_scene *s = dem_test_tiny_pack(ctx, p);
  CHECK(s != NULL, "preparation failed: %s", ctx->msg);
  unsigned long long h = s ? dem_scene_digest(s) : 0;
  dem_scene_destroy(&s);
  return h;
}
static int preparation_reads_only_the_key(void)
{
  PC_TEST_BEGIN();
  pc_ctx ctx;
  pc_ctx_init(&ctx);
  dem_params p, q;
  dem_test_tiny_params(&p);
  q = p;
  int changed = 0;
  for (size_t i = 0; i < dem_param_nrows; i++) {
    const dem_param_row *r = &dem_param_rows[i];
    if (r->flags & DEM_PAR_PACK) continue;
    dem_params t = q;
    perturb(r, &t);
    if (dem_params_check(&ctx, &t) == PC_OK)
      q = t, changed++;
    else
      printf("  (%s left as it is: %s)\n", r->member, ctx.msg);
    pc_ctx_clear(&ctx);
  }
  CHECK(changed >= 20, "only %d of the other rows could be changed", changed);
  static char t0[DEM_PACK_KEY_MAX], t1[DEM_PACK_KEY_MAX];
  CHECK(key(&p, t0) == key(&q, t1), "the other rows changed the key");
  unsigned long long a = prepared(&ctx, &p), b = prepared(&ctx, &q);
  CHECK(a == b, "the pack changed with rows outside the key (%d changed)", changed);
  q = p, q.friction *= 1.1;
  CHECK(prepared(&ctx, &q) != a, "a changed friction gives the same pack");
  return PC_TEST_RESULT;
}

int main(int argc, char **argv)
{
  static const pc_test_case cases[] = {
      {"rows_tile_the_struct", rows_tile_the_struct},
      {"rows_match_the_header", rows_match_the_header},
      {"pack_key_follows_the_table", pack_key_follows_the_table},
      {"pack_key_fits", pack_key_fits},
      {"store_round_trip", store_round_trip},
      {"preparation_reads_only_the_key", preparation_reads_only_the_key},
  };
  return pc_test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
