/* pc_store.h - the HDF5 store: the only code that calls HDF5 (store.c).
 *
 * A store is one HDF5 file. Paths are "/"-separated group paths ("/run",
 * "/points/p0003"). Tables are 2-D float64 datasets (rows x columns) with the
 * column names and units as string-array attributes "columns" and "units", so
 * h5py/h5dump users see self-describing data. Layout: docs/store.md.
 *
 * Crash safety: pc_store_create writes to "<path>.partial" and only
 * pc_store_commit renames it to <path>; a killed run never leaves a file at
 * <path> that looks complete. Stores opened for append (grids) are written in
 * place and flushed after each point; completeness is an attribute written last.
 * HDF5's automatic error printing is off; every negative return becomes
 * PC_ERR_HDF5 (or PC_ERR_DISK_FULL when errno says ENOSPC) naming the call. */
#ifndef PC_STORE_H
#define PC_STORE_H
#include <stddef.h>
#include "pc_core.h"

typedef struct pc_store pc_store;

typedef enum { PC_STORE_READ, PC_STORE_APPEND } pc_store_mode;

/* New store: writes "<path>.partial"; commit renames it onto path. */
pc_status pc_store_create(pc_ctx *ctx, const char *path, pc_store **out);
/* Existing store. READ rejects non-HDF5 / foreign files with PC_ERR_FORMAT.
 * APPEND creates the file (in place) if absent. */
pc_status pc_store_open(pc_ctx *ctx, const char *path, pc_store_mode mode, pc_store **out);
/* Flush everything to disk (grids: after each point). */
pc_status pc_store_flush(pc_store *st);
/* Close; for created stores, rename .partial onto the final path. */
pc_status pc_store_commit(pc_store **st);
/* Close without committing (created stores keep the .partial file so that
 * finished records survive; the caller says so to the user). NULL is a no-op. */
void pc_store_close(pc_store **st);
const char *pc_store_path(const pc_store *st);

/* Groups: created with parents as needed. */
pc_status pc_store_group(pc_store *st, const char *path);
int pc_store_exists(pc_store *st, const char *path);
/* Remove a link (a half-written point before rewriting it). */
pc_status pc_store_unlink(pc_store *st, const char *path);
/* Names of the direct children of a group: *names is an array of n strings,
 * free with pc_store_free_names. */
pc_status pc_store_list(pc_store *st, const char *group, char ***names, int *n);
void pc_store_free_names(pc_store *st, char **names, int n);

/* Attributes on a group or dataset (replaced if present). */
pc_status pc_store_attr_str(pc_store *st, const char *obj, const char *name, const char *value);
pc_status pc_store_attr_double(pc_store *st, const char *obj, const char *name, double value);
pc_status pc_store_attr_long(pc_store *st, const char *obj, const char *name, long value);
/* Read attributes; *value of attr_get_str is allocated through ctx, free with
 * pc_free(ctx, p, strlen(p)+1). PC_ERR_NOT_FOUND if absent. */
pc_status pc_store_get_attr_str(pc_store *st, const char *obj, const char *name, char **value);
pc_status pc_store_get_attr_double(pc_store *st, const char *obj, const char *name, double *value);
pc_status pc_store_get_attr_long(pc_store *st, const char *obj, const char *name, long *value);

/* Table: nrows x ncols float64, row-major `data` (borrowed). colnames/units
 * have ncols entries (units may be NULL: all ""). Replaces an existing one. */
pc_status pc_store_write_table(pc_store *st, const char *path, int ncols, const char *const *colnames,
                               const char *const *units, size_t nrows, const double *data);
/* Read a table written by write_table: *data (row-major, allocated through
 * ctx, size nrows*ncols doubles) and, if colnames != NULL, the column names
 * (free with pc_store_free_names). */
pc_status pc_store_read_table(pc_store *st, const char *path, size_t *nrows, int *ncols,
                              double **data, char ***colnames, char ***units);
/* 1-D arrays. */
pc_status pc_store_write_doubles(pc_store *st, const char *path, const char *unit, size_t n,
                                 const double *v);
pc_status pc_store_write_longs(pc_store *st, const char *path, size_t n, const long *v);
pc_status pc_store_read_doubles(pc_store *st, const char *path, size_t *n, double **v);
/* A text dataset (the config file, the resolved parameter listing). */
pc_status pc_store_write_text(pc_store *st, const char *path, const char *text);
pc_status pc_store_read_text(pc_store *st, const char *path, char **text);

/* Standard run metadata under `group`: build info, host, start/end time (UTC
 * ISO 8601), wall time (s), seed, and any extra counters given. */
pc_status pc_store_write_runinfo(pc_store *st, const char *group, double wall_s, long seed,
                                 const char *status_text);
#endif
