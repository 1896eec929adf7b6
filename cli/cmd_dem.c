/* cmd_dem.c - `propcond dem CONFIG -o RUN.h5`: one DEM oedometer run of a
 * `kind: dem` config (pack preparation, loading), progress on stderr, a short
 * summary on stdout, the store of docs/store.md (records at /run/records)
 * and the XDMF sidecar RUN.xmf for the particle snapshots (ParaView). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "dem.h"
#include "pc_store.h"

typedef struct {
  pc_cli_common common;
} dem_opts;

typedef struct {
  pc_progress pr;
  pc_ctx *ctx;
} dem_prog;

static int on_progress(void *ud, const char *stage, double strain, double stress, double target, double elapsed)
{
  dem_prog *d = ud;
  double f = target > 0 ? stress / target : 0;
  if (strcmp(stage, "loading") == 0 && f > 0.02) {
    double eta = f < 1 ? elapsed * (1 - f) / f : 0;
    pc_progress_update(&d->pr, "dem: loading  strain %.4f  stress %7.3f MPa of %.3g  elapsed %.0f s  ETA ~%.0f s",
                       strain, stress * 1e-6, target * 1e-6, elapsed, eta);
  } else {
    pc_progress_update(&d->pr, "dem: %s  strain %.4f  stress %.4g MPa  elapsed %.0f s", stage, strain, stress * 1e-6,
                       elapsed);
  }
  return pc_ctx_interrupted(d->ctx);
}

static char *resolved_text(pc_cfg *cfg)
{
  char *buf = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  if (!f) return NULL;
  pc_cfg_print_resolved(cfg, f);
  fclose(f);
  return buf;
}

static int run_dem(pc_cli_env *env, void *vopts)
{
  dem_opts *o = vopts;
  if (!o->common.output) {
    fprintf(stderr, "propcond dem: -o RUN.h5 is required\n");
    return PC_EXIT_USAGE;
  }
  pc_cfg *cfg = NULL;
  int rc = pc_cli_load_config(env, o->common.pos[0], &o->common.set, &cfg);
  if (rc != PC_EXIT_OK) {
    pc_cfg_destroy(&cfg);
    return rc;
  }
  const char *kind = pc_cfg_kind(cfg);
  if (!kind || strcmp(kind, "dem") != 0) {
    fprintf(stderr, "%s:1:1: key 'kind': '%s' is not a DEM scene (allowed: dem)\n", o->common.pos[0],
            kind ? kind : "(missing)");
    pc_cfg_destroy(&cfg);
    return PC_EXIT_USAGE;
  }
  dem_params p;
  if (dem_params_from_config(cfg, &p) != PC_OK || pc_cfg_check_unknown(cfg) != PC_OK) {
    pc_cfg_print_diags(cfg, stderr);
    pc_cfg_destroy(&cfg);
    return PC_EXIT_USAGE;
  }
  env->ctx->interrupt = env->interrupted;
  pc_store *st = NULL;
  if (pc_store_create(env->ctx, o->common.output, &st) != PC_OK) {
    pc_cfg_destroy(&cfg);
    return pc_cli_fail(env, "creating the store");
  }
  char *res = resolved_text(cfg);
  pc_status w = pc_store_attr_str(st, "/", "pc_kind", "dem");
  if (w == PC_OK) w = pc_store_attr_str(st, "/", "pc_main_table", "/run/records");
  if (w == PC_OK) w = pc_store_write_text(st, "/input/config", pc_cfg_text(cfg));
  if (w == PC_OK && res) w = pc_store_write_text(st, "/input/resolved", res);
  if (w != PC_OK) {
    free(res);
    pc_store_close(&st);
    pc_cfg_destroy(&cfg);
    return pc_cli_fail(env, "writing the store");
  }
  dem_prog d;
  pc_progress_init(&d.pr, o->common.quiet);
  d.ctx = env->ctx;
  dem_summary sum;
  pc_status r = dem_run_to_store(env->ctx, &p, st, "/run", res, on_progress, &d, &sum);
  free(res);
  pc_ctx saved = *env->ctx;
  const char *status = r == PC_OK ? "complete" : (r == PC_ERR_INTERRUPTED ? "incomplete: interrupted" : NULL);
  char failed[PC_MSG_MAX + 16];
  if (!status) {
    snprintf(failed, sizeof failed, "failed: %s", saved.msg);
    status = failed;
  }
  pc_progress_done(&d.pr, "dem: %s  strain %.4f  stress %.3f MPa  %.1f s", r == PC_OK ? "done" : "stopped",
                   sum.final_strain, sum.final_stress * 1e-6, sum.wall_s);
  if (pc_store_write_runinfo(st, "/run", sum.wall_s, p.seed, status) != PC_OK) {
    pc_store_close(&st);
    pc_cfg_destroy(&cfg);
    return pc_cli_fail(env, "writing the store");
  }
  if (r != PC_OK) {
    pc_store_close(&st); /* keeps RUN.h5.partial with what was recorded */
    *env->ctx = saved;
    fprintf(stderr, "propcond dem: the records so far are in %s.partial\n", o->common.output);
    pc_cfg_destroy(&cfg);
    return pc_cli_fail(env, "dem run");
  }
  if (pc_store_commit(&st) != PC_OK) {
    pc_cfg_destroy(&cfg);
    return pc_cli_fail(env, "committing the store");
  }
  /* XDMF sidecar next to the store: RUN.xmf for RUN.h5 */
  char xmf[4096];
  snprintf(xmf, sizeof xmf, "%s", o->common.output);
  char *dot = strrchr(xmf, '.');
  char *slash = strrchr(xmf, '/');
  if (dot && (!slash || dot > slash)) *dot = '\0';
  strncat(xmf, ".xmf", sizeof xmf - strlen(xmf) - 1);
  if (dem_write_xdmf(env->ctx, o->common.output, "/run", xmf) != PC_OK) {
    pc_cfg_destroy(&cfg);
    return pc_cli_fail(env, "writing the XDMF sidecar");
  }
  if (!o->common.quiet) {
    printf("dem: %ld particles, reached e0 = %.4f (target %.4g), pack height %.4g mm\n", sum.particles, sum.e0,
           p.void_ratio, sum.h0 * 1e3);
    printf("dem: final stress %.3f MPa at strain %.4f, %ld records\n", sum.final_stress * 1e-6, sum.final_strain,
           sum.records);
    printf("dem: steps %ld (preparation %ld, loading %ld), dt %.3g s (critical %.3g s, factor %g)\n",
           sum.steps_prep + sum.steps_load, sum.steps_prep, sum.steps_load, sum.dt, sum.dt_critical, p.safety_factor);
    printf("dem: wall time %.2f s, loading %.3g particle-steps/s, max inertial number %.3g\n", sum.wall_s,
           sum.particle_steps_per_s, sum.max_inertial);
    printf("dem: wrote %s and %s\n", o->common.output, xmf);
  }
  pc_cfg_destroy(&cfg);
  return PC_EXIT_OK;
}

const pc_cli_command pc_cmd_dem = {
    .name = "dem",
    .summary = "run one DEM oedometer scene (kind: dem) and write its curves to an HDF5 store",
    .usage = "CONFIG -o RUN.h5 [--set KEY=VALUE]...",
    .description = "Prepares the pack of a `kind: dem` config to its void ratio (radius growth in the closed\n"
                   "cell, settling under gravity), then moves the platen down at loading.velocity until\n"
                   "loading.target_stress or loading.max_strain. Writes the records table (/run/records:\n"
                   "strain, platen and base stress, void ratio, Kozeny-Carman permeability, coordination,\n"
                   "...), snapshots and size distributions at records.snapshot_stresses, counters and\n"
                   "timers, and RUN.xmf beside RUN.h5 for ParaView. Progress goes to stderr.",
    .opts = NULL,
    .nopts = 0,
    .opts_size = sizeof(dem_opts),
    .min_pos = 1,
    .max_pos = 1,
    .run = run_dem,
};
