/* cmd_rank.c - `propcond rank CONFIG [--surrogate SURR.h5] -o RANK.h5`:
 * integrates every candidate proppant of a `kind: rank` config over the
 * operating life and prints the ranking (text; CSV and Markdown on request),
 * writing it with each candidate's trajectory and CVODE statistics to HDF5. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_response.h"
#include "cpl_rank.h"
#include "pc_schema.h"
#include "pc_store.h"
#include "sur.h"

typedef pc_cli_cpl_opts rank_opts;

/* The surrogate read once in a child process first (pc_cli_run_isolated): a
 * corrupt file can crash libhdf5 itself, which must be a message and exit 2,
 * not a core dump of the ranking (found by corrupting surrogate stores). */
typedef struct {
  const char *path;
} surr_probe;

static int probe_surrogate(pc_cli_env *env, void *arg)
{
  const surr_probe *pr = arg;
  pc_store *st = NULL;
  if (pc_store_open(env->ctx, pr->path, PC_STORE_READ, &st) != PC_OK) return PC_EXIT_OK; /* reported below */
  sur_model *m = NULL;
  if (pc_store_exists(st, PC_PATH_SURROGATE) && sur_load(env->ctx, st, PC_PATH_SURROGATE, &m) == PC_OK) {
    char *src = NULL;
    if (pc_store_get_attr_str(st, PC_PATH_SURROGATE, "source", &src) == PC_OK)
      pc_free(env->ctx, src, strlen(src) + 1);
    sur_model_destroy(&m);
  }
  pc_store_close(&st);
  return PC_EXIT_OK;
}

/* The time mechanisms in force, after the response's name: every output that
 * names the response (rank, table, validate) then says which mechanisms ran
 * and which are off for want of a source (docs/coupling.md). */
static void append_mechanisms(char *name, size_t name_size, const cpl_study *s, double ref_time)
{
  char mech[256];
  cpl_mech_summary(&s->model, ref_time, mech, sizeof mech);
  size_t k = strlen(name);
  if (k < name_size) snprintf(name + k, name_size - k, "; time mechanisms: %s", mech);
}

int pc_cli_cpl_load(pc_cli_env *env, const char *cmd, const char *store_kind, const pc_cli_cpl_opts *o,
                    pc_cfg **cfg)
{
  *cfg = NULL;
  const char *in[] = {o->common.pos[0], o->surrogate};
  const pc_cli_out out[] = {{"-o", o->common.output, PC_CLI_OUT_STORE, store_kind, 0},
                            {"--csv", o->csv, PC_CLI_OUT_FILE, NULL, 0},
                            {"--markdown", o->markdown, PC_CLI_OUT_FILE, NULL, 0}};
  int rc = pc_cli_check_outputs(env, cmd, in, 2, out, 3);
  if (rc != PC_EXIT_OK) return rc;
  return pc_cli_load_config(env, o->common.pos[0], &o->common.set, cfg);
}

int pc_cli_cpl_open_study(pc_cli_env *env, const char *cmd, const pc_cli_cpl_opts *o, pc_cfg **cfg,
                          cpl_study **s)
{
  *s = NULL;
  int rc = pc_cli_cpl_load(env, cmd, cmd, o, cfg);
  if (rc != PC_EXIT_OK) return rc;
  *s = pc_malloc(env->ctx, sizeof **s);
  if (!*s) return pc_cli_fail(env, cmd);
  if (cpl_study_resolve(*cfg, *s) != PC_OK) {
    pc_cfg_print_diags(*cfg, stderr);
    return PC_EXIT_USAGE;
  }
  /* a product candidate says where its values came from (a type default
   * where the sheet has none: the sigma0 of a product without a strength
   * section is the one a reader must not mistake for the sheet's) */
  for (int i = 0; !o->common.quiet && i < pc_cfg_nresolved(*cfg); i++) {
    const pc_resolved *r = pc_cfg_resolved(*cfg, i);
    if (strncmp(r->path, "candidates.products[", 20) == 0)
      fprintf(stderr, "propcond %s: %s: %s\n", cmd, r->path, r->text);
  }
  env->ctx->interrupt = env->interrupted;
  return PC_EXIT_OK;
}

int pc_cpl_open_response(pc_cli_env *env, const char *surr_path, cpl_study *s, sur_model **sm,
                         cpl_response *resp, char *name, size_t name_size)
{
  *sm = NULL;
  if (!surr_path) {
    snprintf(
        name, name_size,
        "analytic no-DEM estimate (Weibull crushing + Hertzian compaction + Kozeny-Carman, calibrated on "
        "the CARBOHSP bauxite table; lower fidelity than a DEM-fitted surrogate; stated K error %.0f %%)",
        100 * s->analytic.k_rel_err);
    *resp = (cpl_response){cpl_response_analytic, &s->analytic, name, s->analytic.ref_time};
    append_mechanisms(name, name_size, s, resp->ref_time);
    return PC_EXIT_OK;
  }
  surr_probe pr = {surr_path};
  int prc = pc_cli_run_isolated(env, surr_path, probe_surrogate, &pr, 120, 2ULL << 30);
  if (prc != PC_EXIT_OK) return prc;
  pc_store *st = NULL;
  /* A file that is not a fitted surrogate is bad input (exit 2), not a failed run. */
  if (pc_store_open(env->ctx, surr_path, PC_STORE_READ, &st) != PC_OK) {
    pc_cli_fail(env, "opening the surrogate");
    return PC_EXIT_USAGE;
  }
  if (!pc_store_exists(st, PC_PATH_SURROGATE)) {
    char *kind = NULL;
    if (pc_store_get_attr_str(st, "/", PC_ATTR_KIND, &kind) != PC_OK) kind = NULL;
    fprintf(stderr,
            "propcond: error: %s is a '%s' store without /surrogate: give --surrogate the output of propcond "
            "fit\n",
            surr_path, kind ? kind : "?");
    if (kind) pc_free(env->ctx, kind, strlen(kind) + 1);
    pc_store_close(&st);
    return PC_EXIT_USAGE;
  }
  pc_status r = sur_load(env->ctx, st, "/surrogate", sm);
  char *src = NULL;
  if (r == PC_OK && pc_store_get_attr_str(st, PC_PATH_SURROGATE, "source", &src) != PC_OK) {
    src = NULL;
    pc_ctx_clear(env->ctx);
  }
  pc_store_close(&st);
  if (r != PC_OK) {
    pc_cli_fail(env, "loading the surrogate (group /surrogate)");
    return PC_EXIT_USAGE;
  }
  double lo[3], hi[3], smax;
  sur_model_domain(*sm, lo, hi, &smax);
  snprintf(name, name_size,
           "surrogate %s (fitted to %.80s; domain d %.3g-%.3g mm, sigma0 %.3g-%.3g MPa, m %.3g-%.3g, stress "
           "<= %.3g MPa)",
           surr_path, src ? src : "curves of unrecorded origin", lo[0] * 1e3, hi[0] * 1e3, lo[1] / 1e6,
           hi[1] / 1e6, lo[2], hi[2], smax / 1e6);
  if (src) pc_free(env->ctx, src, strlen(src) + 1);
  *resp =
      (cpl_response){cpl_response_surrogate, *sm, name, 0}; /* a DEM pack is quasi-static: no time in it */
  append_mechanisms(name, name_size, s, 0);
  return PC_EXIT_OK;
}

static int write_text_file(pc_cli_env *env, const char *path, cpl_format fmt, const cpl_rank_entry *e, int n,
                           const cpl_study *s, const char *name, const cpl_uq_result *uq)
{
  FILE *f = pc_cli_text_open(env, path, "writing the ranking");
  if (!f) return PC_EXIT_FAILED;
  cpl_rank_print(f, fmt, e, n, &s->model, &s->rank, name);
  if (uq) cpl_uq_print(f, fmt, uq, s, e);
  return pc_cli_text_close(env, f, path, "writing the ranking");
}

static int run_rank(pc_cli_env *env, void *vopts)
{
  rank_opts *o = vopts;
  pc_ctx *ctx = env->ctx;
  pc_cfg *cfg = NULL;
  cpl_study *s = NULL;
  cpl_rank_entry *e = NULL;
  sur_model *sm = NULL;
  char name[512];
  cpl_uq_result uqr; /* the ranking under uncertainty (empty without one) */
  memset(&uqr, 0, sizeof uqr);
  int have_uq = 0;
  int rc = pc_cli_cpl_open_study(env, "rank", o, &cfg, &s);
  if (rc != PC_EXIT_OK) goto out;
  /* Under an `uncertainty:` section the response's error is one of the
   * sampled inputs (response.z_error): the -1/+1 sigma runs would count it
   * twice, and their columns give way to the sampled bands. */
  if (s->uq.n > 0) s->rank.bounds = 0;
  cpl_response resp;
  rc = pc_cpl_open_response(env, o->surrogate, s, &sm, &resp, name, sizeof name);
  if (rc != PC_EXIT_OK) goto out;
  if (!o->common.quiet) fprintf(stderr, "propcond rank: pack response: %s\n", name);
  e = pc_calloc(ctx, (size_t)s->ncand, sizeof *e);
  if (!e) {
    rc = pc_cli_fail(env, "rank");
    goto out;
  }
  for (int i = 0; i < s->ncand; i++) {
    e[i].pp = s->cand[i];
    e[i].concentration = s->cand_conc[i];
    e[i].price = s->cand_price[i];
  }
  cpl_rank_summary sum;
  pc_status rs = cpl_rank_run(ctx, &s->model, &resp, &s->rank, e, s->ncand, o->common.quiet, &sum);
  if (rs != PC_OK && rs != PC_ERR_INTERRUPTED) {
    rc = pc_cli_fail(env, "rank");
    goto out;
  }
  int interrupted = rs == PC_ERR_INTERRUPTED;
  char stopmsg[PC_MSG_MAX] = "";
  if (interrupted) {
    snprintf(stopmsg, sizeof stopmsg, "%s", ctx->msg);
    pc_ctx_clear(ctx);
  }
  /* An interrupted ranking keeps the candidates that finished (as grid and dem
   * keep their finished points): only those are printed and stored. */
  int nkeep = interrupted ? sum.ndone : s->ncand;
  /* the ranking under uncertainty: every candidate at the same samples */
  if (s->uq.n > 0 && !interrupted) {
    pc_status us = cpl_uq_rank_run(ctx, cfg, s, &resp, sm, e, o->common.quiet, &uqr);
    if (us == PC_ERR_INTERRUPTED) {
      interrupted = 1;
      snprintf(stopmsg, sizeof stopmsg, "%s", ctx->msg);
      pc_ctx_clear(ctx);
    } else if (us != PC_OK) {
      rc = pc_cli_fail(env, "rank: sampling the uncertainty");
      goto out;
    } else
      have_uq = 1;
  }
  cpl_rank_print(stdout, CPL_FMT_TEXT, e, nkeep, &s->model, &s->rank, name);
  if (have_uq) cpl_uq_print(stdout, CPL_FMT_TEXT, &uqr, s, e);
  int nfail = 0;
  for (int i = 0; i < nkeep; i++)
    nfail += !e[i].ok;
  if (o->csv && (rc = write_text_file(env, o->csv, CPL_FMT_CSV, e, nkeep, s, name, NULL)) != PC_EXIT_OK)
    goto out;
  if (o->markdown && (rc = write_text_file(env, o->markdown, CPL_FMT_MARKDOWN, e, nkeep, s, name,
                                           have_uq ? &uqr : NULL)) != PC_EXIT_OK)
    goto out;
  char status[256];
  if (interrupted)
    snprintf(status, sizeof status,
             "incomplete: interrupted (%d of %d candidates done, %d of %d runs failed)", sum.ndone, s->ncand,
             sum.nfailed, sum.nruns);
  else if (sum.nfailed)
    snprintf(status, sizeof status,
             "complete (%d of %d runs failed: %d nominal, %d -1 sigma, %d +1 sigma, %d rtol/10)", sum.nfailed,
             sum.nruns, sum.failed[CPL_RUN_NOMINAL], sum.failed[CPL_RUN_LO], sum.failed[CPL_RUN_HI],
             sum.failed[CPL_RUN_FINE]);
  else
    snprintf(status, sizeof status, "%s", PC_STATUS_COMPLETE);
  if (o->common.output && nkeep > 0) {
    pc_store *st = NULL;
    if (pc_store_create(ctx, o->common.output, &st) != PC_OK ||
        cpl_rank_write(st, PC_PATH_RANK, e, nkeep, &s->model, &s->rank, name) != PC_OK ||
        pc_store_write_text(st, PC_PATH_RANK_CONFIG, pc_cfg_text(cfg)) != PC_OK ||
        pc_store_attr_str(st, "/", PC_ATTR_KIND, PC_KIND_RANK) != PC_OK ||
        pc_store_attr_str(st, "/", PC_ATTR_MAIN_TABLE, PC_PATH_RANK_RANKING) != PC_OK ||
        pc_store_attr_long(st, PC_PATH_RANK, "candidates_done", sum.ndone) != PC_OK ||
        pc_store_attr_long(st, PC_PATH_RANK, "candidates_total", s->ncand) != PC_OK ||
        pc_store_attr_long(st, PC_PATH_RANK, "runs_failed", sum.nfailed) != PC_OK ||
        (have_uq && cpl_uq_write(st, PC_PATH_RANK_UNCERTAINTY, &uqr, s, e) != PC_OK) ||
        pc_store_write_runinfo(st, PC_PATH_RANK, sum.wall, 0, status) != PC_OK) {
      rc = pc_cli_fail(env, "writing the store");
      pc_store_close(&st);
      goto out;
    }
    if (pc_store_commit(&st) != PC_OK) rc = pc_cli_fail(env, "committing the store");
  }
  if (isfinite(sum.err_max) && !o->common.quiet)
    fprintf(stderr,
            "propcond rank: integration error (rerun at rtol %.3g): largest %.2g relative; the reruns took "
            "%.3g s "
            "of %.3g s\n",
            s->model.rtol / 10, sum.err_max, sum.wall_fine, sum.wall);
  /* The last line counts what failed; any failed run (a bound included) is a
   * failed command (exit 1), though its table and store are kept. */
  if (have_uq && !o->common.quiet)
    fprintf(stderr, "propcond rank: sampling cost: %ld samples x %d candidates = %ld integrations, %.3g s\n",
            uqr.nrows, uqr.ncand, uqr.nruns, uqr.wall);
  if (interrupted) {
    fprintf(stderr, "propcond rank: %s; interrupted: %d of %d candidates done and kept%s%s\n", stopmsg,
            sum.ndone, s->ncand, o->common.output && nkeep > 0 ? " in " : "",
            o->common.output && nkeep > 0 ? o->common.output : "");
    if (rc == PC_EXIT_OK) rc = PC_EXIT_FAILED;
  } else if (rc == PC_EXIT_OK && sum.nfailed) {
    fprintf(stderr,
            "propcond rank: error: %d of %d runs failed (%d nominal, %d -1 sigma, %d +1 sigma, %d rtol/10; "
            "%d of %d "
            "candidates unranked): see the table's \"failed runs\"\n",
            sum.nfailed, sum.nruns, sum.failed[CPL_RUN_NOMINAL], sum.failed[CPL_RUN_LO],
            sum.failed[CPL_RUN_HI], sum.failed[CPL_RUN_FINE], nfail, s->ncand);
    rc = PC_EXIT_FAILED;
  } else if (rc == PC_EXIT_OK && have_uq && uqr.nfailed) {
    /* a failed sample is a failed run like any other: counted, kept (NAN in
     * /rank/uncertainty/metric), and the command fails */
    fprintf(
        stderr,
        "propcond rank: error: %ld of %ld sampled runs failed (in %ld of %ld samples; the bands use the runs "
        "that "
        "succeeded, ranks and P(best) the %ld samples where every candidate ran): see \"failed in sample\"\n",
        uqr.nfailed, uqr.nruns, uqr.rows_failed, uqr.nrows, uqr.ncomplete);
    rc = PC_EXIT_FAILED;
  } else if (rc == PC_EXIT_OK && !o->common.quiet) {
    fprintf(stderr, "propcond rank: %d candidates, %d runs, none failed (%.3g s)\n", s->ncand, sum.nruns,
            sum.wall);
  }
out:
  cpl_uq_result_free(ctx, &uqr);
  if (e) {
    cpl_rank_free(ctx, e, s->ncand);
    pc_free(ctx, e, (size_t)s->ncand * sizeof *e);
  }
  sur_model_destroy(&sm);
  pc_free(ctx, s, sizeof *s);
  pc_cfg_destroy(&cfg);
  return rc;
}

static const pc_cli_opt rank_cli_opts[] = {
    PC_CLI_CPL_OPTION_ROWS("also write the ranking as CSV", "also write the ranking as Markdown"),
};

/* name, summary, usage and description: cli/help/rank.txt */
PC_CLI_COMMAND(rank, run_rank, 1, 1, PC_CLI_OPTIONS(rank_cli_opts, NULL, rank_opts));
