/* spindle_modes.c: the thesis's eight-disk spindle (Table 4.1) through libhddyn's job API,
 * the same steps `hddyn spindle` takes (scenario, create, run, read the results): whirl and
 * torsion natural frequencies (Table 4.2). An optional argument is a spindle INI file, and
 * further arguments are section.key=value overrides. Build as actuator_run.c. */
#include <stdio.h>

#include <hddyn/core.h>
#include <hddyn/io.h>
#include <hddyn/rotor.h>

int main(int argc, char **argv)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_scenario *sc = NULL;
    hdd_spindle_job *job = NULL;
    int rc = hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &sc, &err);
    if (rc == 0 && argc > 1) rc = hdd_scenario_load_file(sc, argv[1], &err);
    for (int i = 2; rc == 0 && i < argc; i++) rc = hdd_scenario_set(sc, argv[i], &err);
    if (rc == 0) rc = hdd_spindle_job_create(sc, &job, &err);
    if (rc == 0) rc = hdd_spindle_job_run(job, NULL, &err);
    if (rc == 0) {
        const hdd_rotor_modes *w = hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL);
        const hdd_rotor_modes *t = hdd_spindle_job_modes(job, HDD_ROTOR_TORSION);
        printf("%4s %14s %14s\n", "mode", "whirl (Hz)", "torsion (Hz)");
        for (size_t i = 0; i < w->n && i < t->n; i++) printf("%4zu %14.6g %14.6g\n", i + 1, w->freq_hz[i], t->freq_hz[i]);
    } else {
        char msg[1024];
        hdd_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "spindle_modes: %s\n", msg);
    }
    hdd_spindle_job_free(job);
    hdd_scenario_free(sc);
    return hdd_status_exit_code(rc); /* 0, 1 analysis failed, 2 bad input */
}
