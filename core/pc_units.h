/* pc_units.h - quantities with units ("0.7 mm", "5000 psi", "225 degC"), parsed
 * with UDUNITS-2 and converted to SI. The unit system is loaded once per
 * pc_units object; UDUNITS' parser is not reentrant, so calls are serialised
 * inside units.c (documented exception to "no shared state": a lock, no data). */
#ifndef PC_UNITS_H
#define PC_UNITS_H
#include "pc_core.h"

typedef struct pc_units pc_units;

/* Load the UDUNITS-2 database (the system's default XML). */
pc_status pc_units_create(pc_ctx *ctx, pc_units **out);
void pc_units_destroy(pc_units **u);

/* Parse "<number> <unit>" and convert to the SI unit `si` ("m", "Pa", "K",
 * "m/s", "s", "kg/m^3", "1/K", "J/mol", "m^2"...). Offset units (degC, degF)
 * convert correctly. A bare number is an error (PC_ERR_UNITS) whose message
 * names the expected unit family; so is a unit of the wrong dimension.
 * The message does not carry file/key: the caller (the config) adds them. */
pc_status pc_units_parse(pc_units *u, pc_ctx *ctx, const char *text, const char *si, double *value);

/* Convert a value between two units ("Pa" -> "psi"), for printing tables. */
pc_status pc_units_convert(pc_units *u, pc_ctx *ctx, double value, const char *from, const char *to,
                           double *out);

/* Human name of the unit family of an SI unit ("length (e.g. mm, m, in)"). */
const char *pc_units_family(const char *si);
#endif
