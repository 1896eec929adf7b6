/* params_table.h - one table of every dem_params field (params_table.c), the
 * single source of the two lists that used to be written by hand in run.c and
 * drifted: the parameters a run writes to its store (group/params) and the
 * parameters hashed into the prepared-pack key (dem_pack_key, docs/grid.md
 * "Prepared packs"). A field added to dem_params gets one row here, whose
 * flags say whether the store shows it and whether the pack preparation reads
 * it; tests/dem/test_params_table.c fails while a field has no row. */
#ifndef DEM_PARAMS_TABLE_H
#define DEM_PARAMS_TABLE_H
#include <stddef.h>

#include "dem.h"

/* How a row's bytes are read; the compiler picks it from the member's type
 * (DEM_PAR_ROW), so a row cannot read a long as a double. */
typedef enum {
  DEM_PAR_DOUBLE,  /* double */
  DEM_PAR_LONG,    /* long */
  DEM_PAR_INT,     /* int (an enum when `choices` is set) */
  DEM_PAR_TEXT,    /* char[size], NUL-terminated */
  DEM_PAR_CLASSES, /* double[DEM_PSD_MAX] of which the first psd_n count (the size classes) */
  DEM_PAR_LIST     /* pc_list */
} dem_par_type;

enum {
  DEM_PAR_STORE = 1u << 0,   /* written to group/params (an attribute; a list is a dataset) */
  DEM_PAR_PACK = 1u << 1,    /* read by the pack preparation: part of the pack key */
  DEM_PAR_PERIODIC = 1u << 2 /* only for a periodic cell (store and key leave it out for a cylinder) */
};

typedef struct {
  const char *name;    /* attribute in group/params (the key's line has the same name) */
  const char *unit;    /* SI unit of the value ("" dimensionless; a list dataset carries it) */
  const char *member;  /* the C member, "breakage.sigma0" */
  size_t off, size;    /* offsetof and sizeof of the member in dem_params */
  dem_par_type type;   /* how its bytes are read */
  unsigned flags;      /* DEM_PAR_* */
  const char *choices; /* an enum written by name ("cylinder|periodic"; index = value); NULL: a number */
  double (*value)(const dem_params *p); /* the value shown instead of the field's (NULL: the field) */
} dem_param_row;

#define DEM_PAR_TYPE_OF(m)                                                                                   \
  _Generic(((dem_params *)0)->m,                                                                             \
      double: DEM_PAR_DOUBLE,                                                                                \
      long: DEM_PAR_LONG,                                                                                    \
      int: DEM_PAR_INT,                                                                                      \
      char *: DEM_PAR_TEXT,                                                                                  \
      double *: DEM_PAR_CLASSES,                                                                             \
      pc_list: DEM_PAR_LIST)

extern const dem_param_row dem_param_rows[];
extern const size_t dem_param_nrows;

/* Whether row r applies to p (DEM_PAR_PERIODIC rows: only to a periodic cell). */
int dem_param_applies(const dem_param_row *r, const dem_params *p);
/* A scalar row's value as a double (r->value when set; ints and longs
 * converted); NAN for the other types. */
double dem_param_number(const dem_param_row *r, const dem_params *p);

/* Write every DEM_PAR_STORE row that applies to p under group g (created):
 * numbers as double attributes, enums with choices and texts as string
 * attributes, a non-empty list as a dataset g/<name> in its unit. */
pc_status dem_params_store(pc_store *st, const char *g, const dem_params *p);
/* Append one line "name value" per DEM_PAR_PACK row that applies to p to
 * text (len bytes used so far, cap in all; stops at cap, *len then >= cap):
 * doubles at 17 digits, a list or the classes as its count and values. */
void dem_params_key_text(const dem_params *p, char *text, size_t cap, size_t *len);
#endif
