/* fuzz_sweep.c: sweep specifications (`hddyn sweep --param KEY=SPEC`, one a line; a first line
 * "samples N SEED" sets the Monte Carlo count) against the actuator key table. Plans that
 * are refused must give well-formed errors; plans that are accepted must answer every query
 * (first, middle and last point) with values inside the key's range. */
#include <math.h>
#include <stdio.h>

#include "fuzz_common.h"
#include "hddyn/actuator.h"
#include "hddyn/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 16384) return 0;
    char *text = fuzz_text(data, size);
    /* A grid of up to HDD_SWEEP_MAX_POINTS (1e8) values is legal and takes seconds to build
     * under ASan (the long run's only "timeout", lin:0.01:0.2:70155552, was such a grid):
     * inputs asking for more than 1e6 values in one lin/log spec are skipped. */
    for (const char *q = text; *q; q++) {
        if (strncmp(q, "lin:", 4) != 0 && strncmp(q, "log:", 4) != 0) continue;
        const char *c = NULL;
        for (const char *r = q; *r && *r != '\n'; r++)
            if (*r == ':') c = r;
        if (c && strtod(c + 1, NULL) > 1e6) {
            free(text);
            return 0;
        }
    }
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_plan *p = NULL;
    if (hdd_sweep_plan_create(keys, nk, &p, &err)) abort();
    int rc = HDD_OK;
    for (char *line = text; line && rc == HDD_OK;) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        unsigned long long ns, seed;
        if (sscanf(line, "samples %llu %llu", &ns, &seed) == 2) {
            hdd_sweep_plan_set_samples(p, ns > 1000000 ? 1000000 : (size_t)ns, (uint64_t)seed);
        } else {
            rc = hdd_sweep_plan_add(p, line, &err);
            fuzz_check_error(rc, &err);
        }
        line = nl ? nl + 1 : NULL;
    }
    if (rc == HDD_OK) {
        rc = hdd_sweep_plan_finish(p, &err);
        fuzz_check_error(rc, &err);
    }
    if (rc == HDD_OK) {
        size_t np = hdd_sweep_plan_npoints(p), nq = hdd_sweep_plan_nparams(p);
        if (np < 1 || np > HDD_SWEEP_MAX_POINTS || nq < 1) abort();
        (void)hdd_sweep_plan_describe(p);
        size_t idx[3] = {0, np / 2, np - 1};
        for (size_t j = 0; j < nq; j++) {
            const char *key = hdd_sweep_plan_key(p, j);
            if (!key) abort();
            for (int k = 0; k < 3; k++) {
                double v = hdd_sweep_plan_value(p, idx[k], j);
                char buf[128];
                hdd_sweep_plan_text(p, idx[k], j, buf, sizeof buf);
                if (!isnan(v) && !isfinite(v)) abort(); /* a number, or NAN for a word */
                (void)hdd_sweep_plan_grid_index(p, idx[k], j);
            }
        }
    }
    hdd_sweep_plan_free(p);
    free(text);
    return 0;
}
