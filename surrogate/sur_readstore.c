/* sur_readstore.c - fills a sur_dataset from a grid store (pc_store): one curve
 * per point group. Kept apart from sur_dataset.c so that users of datasets
 * that never touch a store do not link the store. */
#include "sur_internal.h"

#include <stdio.h>
#include <string.h>

/* ---------- grid store reader (layout assumed: docs/surrogate.md) ---------- */
static int col_index(char **names, int ncols, const char *want)
{
  for (int k = 0; k < ncols; k++)
    if (strcmp(names[k], want) == 0) return k;
  return -1;
}

static pc_status read_point(sur_dataset *ds, pc_store *st, const char *path)
{
  pc_ctx *ctx = sur_dataset_ctx(ds);
  pc_ctx *sctx = pc_store_ctx(st); /* absent optional attrs raise there; cleared */
  long complete = 1;
  if (pc_store_get_attr_long(st, path, "complete", &complete) == PC_OK && complete == 0) return PC_OK;
  pc_ctx_clear(sctx);
  sur_curve_info info;
  memset(&info, 0, sizeof info);
  PC_TRY(pc_store_get_attr_double(st, path, "diameter", &info.diameter));
  PC_TRY(pc_store_get_attr_double(st, path, "sigma0", &info.sigma0));
  PC_TRY(pc_store_get_attr_double(st, path, "weibull_m", &info.weibull_m));
  PC_TRY(pc_store_get_attr_double(st, path, "e0", &info.e0));
  if (pc_store_get_attr_long(st, path, "seed", &info.seed) != PC_OK) pc_ctx_clear(sctx);
  long hold = 0;
  if (pc_store_get_attr_long(st, path, "holdout", &hold) != PC_OK) pc_ctx_clear(sctx);
  info.holdout = hold != 0;

  char tpath[600];
  if (snprintf(tpath, sizeof tpath, "%s/records", path) >= (int)sizeof tpath)
    return pc_raise(ctx, PC_ERR_INVALID, "store path too long: %s", path);
  size_t nr = 0;
  int nc = 0;
  double *data = NULL;
  char **names = NULL, **units = NULL;
  PC_TRY(pc_store_read_table(st, tpath, &nr, &nc, &data, &names, &units));
  int is = col_index(names, nc, "stress_platen_MPa"), ie = col_index(names, nc, "void_ratio");
  int ik = col_index(names, nc, "k_over_k0"), ip = col_index(names, nc, "strain");
  pc_status s = PC_OK;
  double *cols = NULL;
  if (is < 0 || ie < 0 || ik < 0) {
    s = pc_raise(ctx, PC_ERR_FORMAT, "%s: table lacks stress_platen_MPa, void_ratio or k_over_k0", tpath);
    goto done;
  }
  cols = pc_malloc(ctx, 4 * (nr ? nr : 1) * sizeof(double));
  if (!cols) {
    s = PC_ERR_NOMEM;
    goto done;
  }
  for (size_t r = 0; r < nr; r++) {
    cols[r] = data[r * (size_t)nc + (size_t)is] * 1e6; /* MPa -> Pa */
    cols[nr + r] = data[r * (size_t)nc + (size_t)ie];
    cols[2 * nr + r] = ip >= 0 ? data[r * (size_t)nc + (size_t)ip] : 0;
    cols[3 * nr + r] = data[r * (size_t)nc + (size_t)ik];
  }
  s = sur_dataset_add(ds, &info, nr, cols, cols + nr, ip >= 0 ? cols + 2 * nr : NULL, cols + 3 * nr);
done:
  pc_free(ctx, cols, 4 * (nr ? nr : 1) * sizeof(double));
  pc_free(ctx, data, nr * (size_t)nc * sizeof(double));
  if (names) pc_store_free_names(st, names, nc);
  if (units) pc_store_free_names(st, units, nc);
  return s;
}

pc_status sur_dataset_read_store(sur_dataset *ds, pc_store *st, const char *group)
{
  if (!ds || !st) return PC_ERR_INVALID;
  if (!group) group = "/points";
  char **names = NULL;
  int n = 0;
  PC_TRY(pc_store_list(st, group, &names, &n));
  pc_status s = PC_OK;
  for (int i = 0; i < n && s == PC_OK; i++) {
    char path[512];
    if (snprintf(path, sizeof path, "%s/%s", group, names[i]) >= (int)sizeof path) {
      s = pc_raise(sur_dataset_ctx(ds), PC_ERR_INVALID, "store path too long: %s/%s", group, names[i]);
      break;
    }
    s = read_point(ds, st, path);
  }
  pc_store_free_names(st, names, n);
  return s;
}
