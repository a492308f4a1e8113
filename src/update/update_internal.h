/* update_internal.h: what the files of the update module share beyond update.h. */
#ifndef HDDYN_UPDATE_INTERNAL_H
#define HDDYN_UPDATE_INTERNAL_H

#include "hddyn/io.h"
#include "hddyn/update.h"

/* The hdd_update_options members that [update] keys of hdd_update_keys set (keys.c): their
 * defaults are the table's (hdd_update_options_default) and the job reads them in one call. */
extern const hdd_key_bind update_option_binds[];
extern const size_t update_noption_binds;

/* hdd_update_run with the result (and every array it owns) from ra, the temporaries from err's
 * allocator: for the job, whose result belongs to the job's allocator whichever context runs it
 * (solve.c). */
int update_run(hdd_fe_model *m, const hdd_mode_set *target, const char *target_name, const hdd_update_param *p,
               size_t np, const hdd_update_options *o, const hdd_allocator *ra, hdd_update_result **out,
               hdd_error *err);

#endif
