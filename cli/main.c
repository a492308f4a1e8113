/* main.c: hddyn's entry point: --version, help, and dispatch to the subcommands. */
#include <signal.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/update.h" /* fe.h before <complex.h> (ema.h): complex.h's macro I is a field name of fe.h */
#include "hddyn/actuator.h"
#include "hddyn/ema.h"
#include "hddyn/frf.h"
#include "hddyn/rotor.h"
#include "hddyn/servo.h"
#include "hddyn/rotordyn.h"

volatile hdd_cancel_flag hdd_cli_interrupted = 0;

/* First SIGINT/SIGTERM: ask the analysis to stop (it polls hdd_cli_interrupted, writes
 * nothing and exits 1). A second one, for a stage that does not poll, ends the process at
 * once with the default action: its temporaries stay behind, hidden and never taken for
 * results (docs/hardening.md). */
static void on_signal(int sig)
{
    if (hdd_cli_interrupted) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    hdd_cli_interrupted = 1;
}

/* A command: its name, its summary for `hddyn help`, and its scenario key table (NULL, NULL: none);
 * it runs hdd_cmd_<name> and prints hdd_cmd_<name>_help (cli.h). */
#define COMMAND(name, summary, keys, nkeys) {#name, summary, hdd_cmd_##name, hdd_cmd_##name##_help, keys, nkeys}
static const hdd_cli_command commands[] = {
    COMMAND(spindle, "natural frequencies, mode shapes, critical speeds and forced response of the disk spindle (thesis ch. 4)",
            hdd_spindle_keys, &hdd_spindle_nkeys),
    COMMAND(rotor, "gyroscopic finite-element rotor: Campbell diagram, critical speeds, stability, unbalance response",
            hdd_rotordyn_keys, &hdd_rotordyn_nkeys),
    COMMAND(actuator, "rotary actuator with pivot clearance: bearing displacement and head positioning error (thesis ch. 2)",
            hdd_actuator_key_table, &hdd_actuator_nkeys),
    COMMAND(reproduce, "every table and figure of the thesis in one HTML report, beside the published values",
            NULL, NULL),
    COMMAND(modal, "natural frequencies and mode shapes of an arm model read from an Abaqus/CalculiX deck (thesis ch. 3)",
            NULL, NULL),
    COMMAND(sweep, "parameter study of the actuator: grids and Monte Carlo on threads and MPI ranks, resumable",
            NULL, NULL),
    COMMAND(stability, "eigenvalues of the regimes, stability map, periodic orbit and Floquet multipliers, bifurcation",
            NULL, NULL),
    COMMAND(frf, "frequency response functions from measured time histories (Welch or impact; H1, H2, Hv; MIMO)",
            hdd_frf_keys, &hdd_frf_nkeys),
    COMMAND(identify, "modal parameters from FRFs: pLSCF poles, stabilisation diagram, LSFD mode shapes",
            hdd_identify_keys, &hdd_identify_nkeys),
    COMMAND(correlate, "MAC, mode pairs, frequency differences and COMAC of two mode sets (identified or FE)",
            hdd_correlate_keys, &hdd_correlate_nkeys),
    COMMAND(update, "FE model updating: deck values within bounds fitted to target modes (frequencies and MAC)",
            hdd_update_keys, &hdd_update_nkeys),
    COMMAND(servo, "sampled-data track-following servo: position-error budget (RPE, NRPE) over a family of plant models",
            hdd_servo_keys, &hdd_servo_nkeys),
    COMMAND(bench, "benchmarks: timings and work-precision diagrams (hddyn help bench)",
            NULL, NULL),
    {NULL, NULL, NULL, NULL, NULL, NULL},
};
#undef COMMAND
static const size_t ncommands = sizeof commands / sizeof commands[0] - 1;

static void usage(FILE *f)
{
    fprintf(f, "hddyn %s: vibration analysis of hard-disk-drive mechanics\n\n", HDD_VERSION_STRING);
    fprintf(f, "usage: hddyn <command> [FILE] [--set section.key=value ...] [--out DIR]\n\ncommands:\n");
    for (size_t i = 0; i < ncommands; i++) fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "  %-10s %s\n", "help", "help [command]: this text, or a command's options and scenario keys");
    fprintf(f, "\noptions: hddyn --help (-h), hddyn COMMAND --help (-h), hddyn --version (-V)\n");
    fprintf(f, "\nexit codes: 0 success, 1 analysis failure, 2 bad usage or bad input\n");
}

static void help_help(void)
{
    printf("usage: hddyn help [COMMAND [--markdown]]\n\n"
           "Without COMMAND: the list of commands (also hddyn --help, hddyn -h). With COMMAND: its\n"
           "options, outputs, exit codes and scenario keys (also hddyn COMMAND --help, -h); --markdown\n"
           "prints the scenario keys as the Markdown table of the docs.\n"
           "hddyn --version (-V) prints the version and the BLAS library in use.\n");
}

/* `hddyn COMMAND ... --help` (or -h) anywhere among the command's arguments, except as the
 * value of --set or --out, asks for the command's help, as in other command-line tools. */
static int wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        const char *p = argv[i - 1];
        if (i > 1 && (strcmp(p, "--set") == 0 || strcmp(p, "-s") == 0 || strcmp(p, "--out") == 0 ||
                      strcmp(p, "-o") == 0))
            continue;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return 1;
    }
    return 0;
}

static const hdd_cli_command *find(const char *name)
{
    for (size_t i = 0; i < ncommands; i++)
        if (strcmp(commands[i].name, name) == 0) return &commands[i];
    return NULL;
}

int main(int argc, char **argv)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    /* one BLAS thread unless the user chose (hdd_blas_set_threads, docs/modal.md) */
    const char *bt = getenv("OPENBLAS_NUM_THREADS");
    if (!bt || !*bt) hdd_blas_set_threads(1);

    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0 || strcmp(cmd, "version") == 0) {
        char blas[512];
        hdd_blas_describe(blas, sizeof blas);
        printf("hddyn %s\nBLAS: %s\n", HDD_VERSION_STRING, blas);
        return 0;
    }
    if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        if (argc < 3) {
            usage(stdout);
            return 0;
        }
        if (strcmp(argv[2], "help") == 0 || strcmp(argv[2], "--help") == 0 || strcmp(argv[2], "-h") == 0) {
            help_help();
            return 0;
        }
        const hdd_cli_command *c = find(argv[2]);
        if (!c) {
            fprintf(stderr, "hddyn help: unknown command '%s' (try: hddyn help)\n", argv[2]);
            return 2;
        }
        if (argc > 3 && strcmp(argv[3], "--markdown") == 0) {
            if (!c->keys) {
                fprintf(stderr, "hddyn help: '%s' has no scenario keys\n", argv[2]);
                return 2;
            }
            hdd_scenario_write_doc(c->keys, *c->nkeys, stdout, 1);
            return 0;
        }
        c->help();
        return 0;
    }
    const hdd_cli_command *c = find(cmd);
    if (!c) {
        fprintf(stderr, "hddyn: unknown command '%s' (try: hddyn help)\n", cmd);
        return 2;
    }
    if (wants_help(argc - 1, argv + 1)) {
        c->help();
        return 0;
    }
    return c->run(argc - 1, argv + 1);
}
