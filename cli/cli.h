/* cli.h: the command-line program's internal interface. Each subcommand lives in its own
 * cli/cmd_<name>.c and is listed once in the table in cli/main.c. The CLI only handles
 * arguments, calls the library, prints errors and maps status codes to exit codes. */
#ifndef HDDYN_CLI_H
#define HDDYN_CLI_H

#include <signal.h>
#include <stddef.h>

#include "hddyn/core.h"
#include "hddyn/io.h"

typedef struct hdd_cli_command {
    const char *name;
    const char *summary;                 /* one line for `hddyn help` */
    int (*run)(int argc, char **argv);   /* argv[0] is the command name; returns exit code */
    void (*help)(void);                  /* prints `hddyn help <name>` */
    const hdd_key_spec *keys;            /* scenario key table, or NULL */
    const size_t *nkeys;                 /* its length */
} hdd_cli_command;

/* Common options shared by the analysis commands. */
typedef struct hdd_cli_opts {
    const char *file;        /* positional scenario/deck file, or NULL */
    const char *out_dir;     /* --out, default given by the command */
    const char **sets;       /* --set values, in order */
    size_t nsets;
    int quiet;               /* --quiet */
    /* options the generic parser does not know are left here for the command: */
    char **rest;
    size_t nrest;
} hdd_cli_opts;

/* Parses argv[1..] into opts. Options listed in `valued` (NULL-terminated, e.g. "--method")
 * take a value and are kept in rest[] as "--name", "value" pairs; flags listed in `flags`
 * are kept in rest[] alone. Unknown options: message and returns 2. Returns 0 on success. */
int hdd_cli_parse(int argc, char **argv, const char *const *valued, const char *const *flags, hdd_cli_opts *opts);
void hdd_cli_opts_free(hdd_cli_opts *opts);
/* Value of a valued option from rest[] (last wins), or NULL. */
const char *hdd_cli_opt(const hdd_cli_opts *opts, const char *name);
int hdd_cli_flag(const hdd_cli_opts *opts, const char *name);

/* Loads opts->file (if any) and every --set into sc. Prints the error and returns the exit
 * code (2) on failure, 0 on success. */
int hdd_cli_load_scenario(hdd_scenario *sc, const hdd_cli_opts *opts, const char *cmd);

/* Prints the scenario's plausibility warnings (hdd_scenario_warnings; sc may be NULL) to stderr,
 * one "hddyn <cmd>: warning: ..." line each. Values far outside real drives run anyway; the
 * commands print them with a result (a failure stays one message). */
void hdd_cli_print_warnings(const char *cmd, const hdd_scenario *sc);

/* Prints "hddyn <cmd>: <formatted error>" to stderr and returns the exit code of err->code. */
int hdd_cli_report(const char *cmd, const hdd_error *err);
/* A note on stderr when -j asks for more than one thread (threads != 1; 0 is "all cores")
 * but the BLAS is not thread-safe, so the run uses one (hdd_blas_thread_safe). */
void hdd_cli_note_blas_threads(const char *cmd, int threads);
/* The skeleton of an analysis command that computes first and then writes one output set:
 * parse argv, create the scenario and load FILE and --set into it, run, write every file
 * under DIR atomically, print the summary, map the outcome to an exit code. A command keeps
 * only what is its own in the callbacks; all of them get `ud`, which the command owns. */
typedef struct hdd_cli_job {
    const char *cmd;                          /* "actuator": messages read "hddyn <cmd>: ..." */
    const char *out_default;                  /* DIR when --out is not given */
    const char *const *valued, *const *flags; /* command-specific options, as for hdd_cli_parse */
    const hdd_key_spec *keys;                 /* scenario key table; NULL: the command has no scenario */
    size_t nkeys;
    void *ud;
    /* Usage checks and scenario loading (sc is NULL without keys). Returns an exit code,
     * having printed the reason. NULL: hdd_cli_load_scenario. */
    int (*setup)(void *ud, const hdd_cli_opts *o, hdd_scenario *sc);
    /* The analysis. Returns a status with the detail in err (reported by the skeleton). */
    int (*run)(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err);
    /* Writes the results into os (the skeleton commits). Returns a status. */
    int (*write)(void *ud, hdd_outset *os, hdd_error *err);
    /* The summary on stdout, unless --quiet; the skeleton adds "  results in DIR/". May be NULL. */
    void (*print)(void *ud, const hdd_cli_opts *o);
    /* Frees what run made; called on every path once parsing succeeded. May be NULL. */
    void (*cleanup)(void *ud);
    /* After the results are committed: prints what the user must know about them on stderr
     * (also under --quiet) and returns the exit code: 0, or HDD_CLI_EXIT_PARTIAL when the
     * command's documented rule says the result is less than was asked. May be NULL (0). */
    int (*finish)(void *ud, const hdd_cli_opts *o);
} hdd_cli_job;

/* Exit code of a run that wrote its results but fewer than were asked for (hddyn modal:
 * more modes requested than the model has), documented per command. */
#define HDD_CLI_EXIT_PARTIAL 3

/* Runs job on argv (argv[0] is the command name). Returns the exit code: 0 ok, 1 the analysis
 * failed or was interrupted (nothing written), 2 bad usage or input, or what job->finish says. */
int hdd_cli_run_job(const hdd_cli_job *job, int argc, char **argv);

/* Set by SIGINT/SIGTERM (installed by main); analyses poll it through their cancel pointer. */
extern volatile hdd_cancel_flag hdd_cli_interrupted;

/* The commands */
int hdd_cmd_spindle(int argc, char **argv);
void hdd_cmd_spindle_help(void);
int hdd_cmd_rotor(int argc, char **argv);
void hdd_cmd_rotor_help(void);
int hdd_cmd_actuator(int argc, char **argv);
void hdd_cmd_actuator_help(void);
int hdd_cmd_bench(int argc, char **argv);
void hdd_cmd_bench_help(void);
int hdd_cmd_reproduce(int argc, char **argv);
void hdd_cmd_reproduce_help(void);
int hdd_cmd_modal(int argc, char **argv);
void hdd_cmd_modal_help(void);
int hdd_cmd_sweep(int argc, char **argv);
void hdd_cmd_sweep_help(void);
int hdd_cmd_stability(int argc, char **argv);
int hdd_cmd_servo(int argc, char **argv);
void hdd_cmd_servo_help(void);
void hdd_cmd_stability_help(void);
int hdd_cmd_frf(int argc, char **argv);
void hdd_cmd_frf_help(void);
int hdd_cmd_identify(int argc, char **argv);
void hdd_cmd_identify_help(void);
int hdd_cmd_correlate(int argc, char **argv);
void hdd_cmd_correlate_help(void);
int hdd_cmd_update(int argc, char **argv);
void hdd_cmd_update_help(void);



#endif
