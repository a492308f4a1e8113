/* fuzz_scenario.c: INI scenario binding. The input is a scenario file; it is loaded against
 * the key tables of `hddyn spindle` and `hddyn actuator`, then bound the way the commands bind
 * it (spindle job / actuator parameters and plan). A bad file must give a well-formed error
 * (HDD_EPARSE / HDD_ELIMIT with file:line), never a crash, leak, hang or large allocation;
 * a small spindle model that binds is also solved, whose failures must be reported codes. */
#include <math.h>

#include "fuzz_common.h"
#include "hddyn/actuator.h"
#include "hddyn/io.h"
#include "hddyn/rotor.h"

static void spindle(const char *text)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_scenario *sc = NULL;
    if (hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &sc, &err)) abort();
    int rc = hdd_scenario_load_string(sc, "fuzz.ini", text, &err);
    fuzz_check_error(rc, &err);
    if (rc == HDD_OK) {
        hdd_spindle_job *job = NULL;
        rc = hdd_spindle_job_create(sc, &job, &err);
        fuzz_check_error(rc, &err);
        if (rc == HDD_OK) {
            /* solve only small models: the fuzzer looks for faults, not for big problems */
            const hdd_rotor_model *m = hdd_spindle_job_model(job);
            if (m->n <= 16 && hdd_scenario_real(sc, "response", "points") <= 400) {
                rc = hdd_spindle_job_run(job, NULL, &err);
                fuzz_check_error(rc, &err);
            }
        }
        hdd_spindle_job_free(job);
    }
    hdd_scenario_free(sc);
}

static void actuator(const char *text)
{
    hdd_error err;
    hdd_error_clear(&err);
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    hdd_scenario *sc = NULL;
    if (hdd_scenario_create(keys, nk, &sc, &err)) abort();
    int rc = hdd_scenario_load_string(sc, "fuzz.ini", text, &err);
    fuzz_check_error(rc, &err);
    if (rc == HDD_OK) {
        hdd_actuator_params p;
        hdd_actuator_options o;
        int history = 0;
        rc = hdd_actuator_params_from_scenario(sc, &p, &o, &history, &err);
        fuzz_check_error(rc, &err);
        if (rc == HDD_OK) {
            hdd_actuator_plan *pl = NULL;
            rc = hdd_actuator_plan_create(&p, &o, &pl, &err);
            fuzz_check_error(rc, &err);
            /* the plan is where absurd sizes must be refused: a workspace is allocated for
             * every accepted plan (libFuzzer's -malloc_limit_mb catches a huge one) */
            if (rc == HDD_OK) {
                hdd_actuator_work *w = NULL;
                rc = hdd_actuator_work_create(pl, &w, &err);
                fuzz_check_error(rc, &err);
                hdd_actuator_work_free(w);
            }
            hdd_actuator_plan_free(pl);
        }
    }
    hdd_scenario_free(sc);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536) return 0;
    char *text = fuzz_text(data, size);
    spindle(text);
    actuator(text);
    free(text);
    return 0;
}
