/* list.c: the benchmarks of `hddyn bench`, one line each; add a line (and its file) to add one. */
#include "harness.h"

static const hdd_bench benches[] = {
    {"actuator", "exact steps/s, work-precision of exact/thesis/rkgill/cvode/scipy, 1e6 history rows",
     hdd_bench_actuator},
    {"sweep", "3000-point R and zeta sweeps: points/s/core, 2-thread and 2-rank MPI speed-ups (bench/harness/sweep.c)",
     hdd_bench_sweep},
    {"servo",
     "IEEJ HDD benchmark, 30 cases x 1000 revolutions: 1/2-thread times, numpy peer ratio (bench/harness/servo.c)",
     hdd_bench_servo},
    {"rotor", "FE rotor on fluid-film journals: 50 elements x 400 speeds (numpy/scipy peer ratio), 500 x 100",
     hdd_bench_rotor},
    {"modal", "120x120 S4 cantilever plate, 20 modes: hddyn vs ccx time, memory, error (bench/harness/modal.c)",
     hdd_bench_modal},
    {"pivot", "servo pivot plant: cost per sample and per contact transition (bench/harness/pivot.c)", hdd_bench_pivot},
};

const hdd_bench *hdd_bench_list(size_t *n)
{
    *n = sizeof benches / sizeof benches[0];
    return benches;
}
