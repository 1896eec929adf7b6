/* sur_store.c - sur_save / sur_load: the packed model (sur_persist.c) written
 * to and read from a store group as float64 tables and string attrs. */
#include "sur_internal.h"

#include <stdio.h>
#include <string.h>

#define SUR_FORMAT "propcond-surrogate"

/* ---------- store adapter ---------- */
static void join(char *out, size_t n, const char *group, const char *name)
{
  snprintf(out, n, "%s/%s", strcmp(group, "/") == 0 ? "" : group, name);
}

pc_status sur_save(const sur_model *m, pc_store *st, const char *group)
{
  if (!m || !st || !group) return PC_ERR_INVALID;
  pc_ctx *ctx = pc_store_ctx(st);
  sur_pack pk;
  PC_TRY(sur_model_pack(ctx, m, &pk));
  pc_status s = pc_store_group(st, group);
  if (s == PC_OK) s = pc_store_attr_str(st, group, "format", SUR_FORMAT);
  if (s == PC_OK) s = pc_store_attr_str(st, group, "form", pk.form);
  if (s == PC_OK) s = pc_store_attr_str(st, group, "interpolator", pk.interp);
  if (s == PC_OK) s = pc_store_attr_str(st, group, "inputs_hash", pk.hash);
  if (s == PC_OK) s = pc_store_attr_str(st, group, "candidates", pk.candidates);
  if (s == PC_OK) s = pc_store_attr_double(st, group, "stress_max_Pa", m->smax);
  for (int i = 0; i < SUR_PACK_TABLES && s == PC_OK; i++) {
    char path[512];
    join(path, sizeof path, group, pk.t[i].name);
    s = pc_store_write_table(st, path, pk.t[i].ncols, (const char *const *)pk.t[i].cols, NULL, pk.t[i].nrows,
                             pk.t[i].data);
  }
  sur_pack_free(ctx, &pk);
  return s;
}

/* Carry a store failure into the caller's context (once; none if it is the same). */
static pc_status relay(pc_ctx *ctx, pc_ctx *sctx, pc_status s)
{
  if (ctx && ctx != sctx) pc_raise(ctx, s, "%s", sctx->msg);
  return s;
}

static pc_status get_str(pc_ctx *ctx, pc_store *st, const char *g, const char *name, char *out, size_t n)
{
  char *v = NULL;
  PC_TRY(pc_store_get_attr_str(st, g, name, &v));
  snprintf(out, n, "%s", v);
  pc_free(pc_store_ctx(st), v, strlen(v) + 1);
  (void)ctx;
  return PC_OK;
}

pc_status sur_load(pc_ctx *ctx, pc_store *st, const char *group, sur_model **out)
{
  if (!st || !group || !out) return pc_raise(ctx, PC_ERR_INVALID, "sur_load: NULL argument");
  *out = NULL;
  pc_ctx *sctx = pc_store_ctx(st);
  sur_pack pk;
  memset(&pk, 0, sizeof pk);
  char fmt[64];
  pc_status s = get_str(ctx, st, group, "format", fmt, sizeof fmt);
  if (s != PC_OK) return relay(ctx, sctx, s);
  if (strcmp(fmt, SUR_FORMAT) != 0)
    return pc_raise(ctx, PC_ERR_FORMAT, "%s: not a propcond surrogate (format '%s')", group, fmt);
  if ((s = get_str(ctx, st, group, "form", pk.form, sizeof pk.form)) != PC_OK ||
      (s = get_str(ctx, st, group, "interpolator", pk.interp, sizeof pk.interp)) != PC_OK ||
      (s = get_str(ctx, st, group, "inputs_hash", pk.hash, sizeof pk.hash)) != PC_OK ||
      (s = get_str(ctx, st, group, "candidates", pk.candidates, sizeof pk.candidates)) != PC_OK)
    return relay(ctx, sctx, s);
  static const char *const tn[SUR_PACK_TABLES] = {"meta", "nodes", "errors"};
  for (int i = 0; i < SUR_PACK_TABLES && s == PC_OK; i++) {
    char path[512];
    join(path, sizeof path, group, tn[i]);
    pk.t[i].name = tn[i];
    char **units = NULL;
    s = pc_store_read_table(st, path, &pk.t[i].nrows, &pk.t[i].ncols, &pk.t[i].data, &pk.t[i].cols, &units);
    if (units) pc_store_free_names(st, units, pk.t[i].ncols);
    if (s != PC_OK) relay(ctx, sctx, s);
  }
  if (s == PC_OK) s = sur_model_unpack(ctx, &pk, out);
  /* the tables were allocated by the store: free them its way */
  for (int i = 0; i < SUR_PACK_TABLES; i++) {
    if (pk.t[i].cols) pc_store_free_names(st, pk.t[i].cols, pk.t[i].ncols);
    pc_free(sctx, pk.t[i].data, pk.t[i].nrows * (size_t)pk.t[i].ncols * sizeof(double));
  }
  return s;
}
