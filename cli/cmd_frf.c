/* cmd_frf.c: `hddyn frf DATA --ref NAME[@DOF] [--ref ...] [--config INI] [--set ...] [--out DIR]`:
 * FRFs from measured time histories (src/frf). The command maps arguments and exit codes. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/frf.h"

void hdd_cmd_frf_help(void)
{
    printf("usage: hddyn frf DATA --ref NAME[@DOF] [--ref ...] [--config INI] [--set section.key=value ...]\n"
           "                 [--out DIR] [--quiet]\n\n"
           "Frequency response functions from time histories: Welch-averaged spectra (or one record per\n"
           "impact hit with force and exponential windows), estimators H1, H2, Hv, coherence; several\n"
           "references give the MIMO estimate with multiple coherence (docs/ema.md).\n\n"
           "DATA is a CSV file (first column time_s, uniform; one column per channel, responses named by\n"
           "their DOF: 3z, 12y, 7-x, 5rz) or a UFF file of dataset 58 time records (ASCII or binary).\n"
           "  --ref NAME[@DOF]  an excitation channel (repeat, or a comma-separated list, for several);\n"
           "                    @DOF says where the force acts (default: NAME itself if it is a DOF label)\n"
           "  --config INI      scenario file with the keys below (--set overrides it)\n"
           "  --out DIR         output directory (default out/frf)\n\n"
           "outputs in DIR: frf.csv (freq_hz, H_<resp>_<ref>_re, _im, coh_<resp>_<ref>), frf.uff (dataset 58),\n"
           "summary.json, frf_mag.png, frf_phase.png, coherence.png, spectra.csv (output.spectra = true)\n\n"
           "exit codes: 0 success, 1 the estimate failed (singular references), 2 bad usage or input\n\n"
           "scenario keys:\n");
    hdd_scenario_write_doc(hdd_frf_keys, hdd_frf_nkeys, stdout, 0);
}

typedef struct frf_cli {
    hdd_frf_job *job;
    char refbuf[4096];
    const char *refs[256];
    size_t nrefs;
} frf_cli;

static int frf_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    frf_cli *c = ud;
    if (!o->file) {
        fprintf(stderr, "hddyn frf: no data file given (usage: hddyn frf DATA --ref NAME; hddyn help frf)\n");
        return 2;
    }
    size_t used = 0;
    for (size_t k = 0; k + 1 < o->nrest; k++) {
        if (strcmp(o->rest[k], "--ref") != 0) continue;
        const char *v = o->rest[++k];
        size_t l = strlen(v);
        if (used + l + 1 > sizeof c->refbuf) {
            fprintf(stderr, "hddyn frf: --ref lists too long\n");
            return 2;
        }
        char *p = c->refbuf + used;
        memcpy(p, v, l + 1);
        used += l + 1;
        for (char *t = p;;) {
            char *comma = strchr(t, ',');
            if (comma) *comma = '\0';
            if (!*t) {
                fprintf(stderr, "hddyn frf: --ref '%s': empty name\n", v);
                return 2;
            }
            if (c->nrefs == sizeof c->refs / sizeof c->refs[0]) {
                fprintf(stderr, "hddyn frf: more than %zu references\n", sizeof c->refs / sizeof c->refs[0]);
                return 2;
            }
            c->refs[c->nrefs++] = t;
            if (!comma) break;
            t = comma + 1;
        }
    }
    hdd_error err;
    hdd_error_clear(&err);
    const char *ini = hdd_cli_opt(o, "--config");
    if (ini && hdd_scenario_load_file(sc, ini, &err)) return hdd_cli_report("frf", &err);
    for (size_t i = 0; i < o->nsets; i++)
        if (hdd_scenario_set(sc, o->sets[i], &err)) return hdd_cli_report("frf", &err);
    return 0;
}

static int frf_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    frf_cli *c = ud;
    int rc = hdd_frf_job_create(sc, o->file, c->refs, c->nrefs, &c->job, err);
    return rc ? rc : hdd_frf_job_run(c->job, &hdd_cli_interrupted, err);
}

static int frf_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_frf_job_write(((frf_cli *)ud)->job, os, err);
}

static void frf_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_frf_job_print(((frf_cli *)ud)->job, stdout);
}

static void frf_cleanup(void *ud)
{
    hdd_frf_job_free(((frf_cli *)ud)->job);
}

int hdd_cmd_frf(int argc, char **argv)
{
    static const char *const valued[] = {"--ref", "--config", NULL};
    frf_cli c = {0}; /* the run's state, on this call's stack: the CLI keeps none of its own */
    const hdd_cli_job cj = {.cmd = "frf",
                            .out_default = "out/frf",
                            .valued = valued,
                            .keys = hdd_frf_keys,
                            .nkeys = hdd_frf_nkeys,
                            .ud = &c,
                            .setup = frf_setup,
                            .run = frf_run,
                            .write = frf_write,
                            .print = frf_print,
                            .cleanup = frf_cleanup};
    return hdd_cli_run_job(&cj, argc, argv);
}
