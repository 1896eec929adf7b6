/* frm.c - the breakage hook the engine's step loop calls (dem_frm_check).
 * Placeholder until dem/dem_internal.h (the scene struct) exists: it reports
 * that breakage is unavailable instead of silently doing nothing. */
#include "frm.h"

pc_status dem_frm_check(dem_scene *s, int *n_broken)
{
  (void)s;
  if (n_broken) *n_broken = 0;
  return PC_ERR_INVALID; /* breakage not wired to the engine yet */
}
