/* cmd_modal.c: `hddyn modal DECK.inp [--modes N] [--dofs LIST] [--solver S] [--plots N]
 * [--out DIR]`: natural frequencies and mode shapes of a beam/shell/mass/spring model read
 * from an Abaqus/CalculiX deck (thesis Chapter 3). The work is the library's modal job
 * (fe_job.h: hdd_modal_job, which checks the options, reads the deck, solves and writes); this
 * file maps the arguments to its options and the outcome to messages and exit codes: a bad
 * deck or option (exit 2) or a failed solve (exit 1) leaves DIR untouched. */
#include <stdio.h>

#include "cli.h"
#include "hddyn/fe_job.h"

void hdd_cmd_modal_help(void)
{
    printf("usage: hddyn modal DECK.inp [--modes N] [--dofs LIST] [--solver auto|dense|sparse] [--plots N]\n"
           "                   [--maxiter N] [--units SYSTEM] [--frf IN [--frf-out OUT] [--damping Z]\n"
           "                   [--frf-band LO:HI] [--frf-lines N]] [--out DIR] [--quiet]\n\n"
           "Natural frequencies and mode shapes, (K - w^2 M) x = 0 (thesis eq. 3.3), of a model of B31 beams,\n"
           "S3/S4/S4R shells, point masses, rotary inertias and springs read from an Abaqus/CalculiX input\n"
           "deck (the subset is listed in docs/modal.md; Gmsh's .inp export reads too).\n\n"
           "  --modes N        modes wanted (default: the deck's *FREQUENCY, else 10)\n"
           "  --dofs LIST      DOFs kept at every node, e.g. ux,uy (the thesis's in-plane case) or 1,2,6;\n"
           "                   default all six (ux,uy,uz,rx,ry,rz)\n"
           "  --solver S       auto (default: dense LAPACK up to 500 free DOFs, else ARPACK shift-invert\n"
           "                   on CHOLMOD), dense or sparse\n"
           "  --maxiter N      ARPACK restarts before the sparse solver gives up (default 1000; exit 1\n"
           "                   with the number of converged modes)\n"
           "  --plots N        mode-shape plots of the first N modes (default 6; 0 for none)\n"
           "  --units SYSTEM   the deck's unit system, for labels only: SI (m, kg), mm-t-s (mm, tonne),\n"
           "                   in-lbf-s; default consistent (a deck has no unit system of its own; values\n"
           "                   are never converted, frequencies are in Hz for a time unit of 1 s)\n"
           "  --frf IN         also synthesise receptance FRFs from the modes, with the forces at the DOFs IN\n"
           "                   (comma-separated labels: 11y,9-y), written as frf.csv and frf.uff (docs/ema.md)\n"
           "  --frf-out OUT    response DOFs (default: IN, the driving points)\n"
           "  --damping Z      modal damping ratio, or one per mode (Z1,Z2,...; the last repeats); default 0.01\n"
           "  --frf-band LO:HI band in Hz (default 0 to 1.25 x the highest mode computed)\n"
           "  --frf-lines N    lines f = HI k / N, k = 1..N, those >= LO kept (default 2000)\n"
           "  --out DIR        output directory (default out/modal)\n\n"
           "outputs in DIR: frequencies.csv (mode,freq_hz,rigid,gen_mass, participation factors, effective\n"
           "masses and cumulative fractions in ux..rz, residual), mode_shapes.csv, modes.vtu (ParaView),\n"
           "summary.json (total mass, centre of mass, inertia about the constrained point, solver,\n"
           "frequency table) and mode_K.png; with --frf also frf.csv and frf.uff\n\n"
           "exit codes: 0 success, 1 the solve failed, 2 bad usage or a bad deck (message with file:line),\n"
           "3 results written but fewer modes than requested: the model has no more finite modes (as many\n"
           "as its free DOFs with mass); stderr and summary.json (modes_limited) say so\n");
}

typedef struct modal_cli {
    hdd_modal_job *job;
    size_t nnotes; /* notes printed before the run */
} modal_cli;

/* The command's own usage rules; the options are the job's. */
static int modal_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    (void)ud;
    (void)sc;
    if (!o->file) {
        fprintf(stderr, "hddyn modal: no deck given (usage: hddyn modal DECK.inp [options]; hddyn help modal)\n");
        return 2;
    }
    if (o->nsets) {
        fprintf(stderr, "hddyn modal: --set does not apply to a deck; edit the .inp file instead\n");
        return 2;
    }
    return 0;
}

static void print_notes(const modal_cli *c, size_t from, size_t *to)
{
    const char *const *notes;
    size_t n = hdd_modal_job_notes(c->job, &notes);
    for (size_t i = from; i < n; i++)
        fprintf(stderr, "hddyn modal: note: %s\n", notes[i]);
    if (to) *to = n;
}

static int modal_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    (void)sc;
    modal_cli *c = ud;
    hdd_modal_job_opts mo;
    hdd_modal_job_opts_default(&mo);
    mo.modes = hdd_cli_opt(o, "--modes");
    mo.dofs = hdd_cli_opt(o, "--dofs");
    mo.solver = hdd_cli_opt(o, "--solver");
    mo.maxiter = hdd_cli_opt(o, "--maxiter");
    mo.plots = hdd_cli_opt(o, "--plots");
    mo.units = hdd_cli_opt(o, "--units");
    mo.frf = hdd_cli_opt(o, "--frf");
    mo.frf_out = hdd_cli_opt(o, "--frf-out");
    mo.damping = hdd_cli_opt(o, "--damping");
    mo.frf_band = hdd_cli_opt(o, "--frf-band");
    mo.frf_lines = hdd_cli_opt(o, "--frf-lines");
    int rc = hdd_modal_job_create(o->file, &mo, &c->job, err);
    if (rc) return rc;
    if (!o->quiet) print_notes(c, 0, &c->nnotes);
    return hdd_modal_job_run(c->job, &hdd_cli_interrupted, err);
}

static int modal_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_modal_job_write(((modal_cli *)ud)->job, os, err);
}

static void modal_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_modal_job_print(((modal_cli *)ud)->job, stdout);
}

/* After the results are committed: the run's notes (fewer plots than asked), and fewer modes
 * than requested (the model has no more finite modes), said on stderr and in summary.json,
 * exits HDD_CLI_EXIT_PARTIAL. */
static int modal_finish(void *ud, const hdd_cli_opts *o)
{
    const modal_cli *c = ud;
    if (!o->quiet) print_notes(c, c->nnotes, NULL);
    const char *limit = hdd_modal_job_limit(c->job);
    if (!limit) return 0;
    fprintf(stderr, "hddyn modal: warning: %s (summary.json: modes_limited; exit status %d)\n", limit,
            HDD_CLI_EXIT_PARTIAL);
    return HDD_CLI_EXIT_PARTIAL;
}

static void modal_cleanup(void *ud)
{
    hdd_modal_job_free(((modal_cli *)ud)->job);
}

int hdd_cmd_modal(int argc, char **argv)
{
    static const char *const valued[] = {"--modes", "--dofs",    "--solver",  "--plots",    "--maxiter",   "--units",
                                         "--frf",   "--frf-out", "--damping", "--frf-band", "--frf-lines", NULL};
    modal_cli c = {NULL, 0};
    const hdd_cli_job cj = {.cmd = "modal",
                            .out_default = "out/modal",
                            .valued = valued,
                            .ud = &c,
                            .setup = modal_setup,
                            .run = modal_run,
                            .write = modal_write,
                            .print = modal_print,
                            .cleanup = modal_cleanup,
                            .finish = modal_finish};
    return hdd_cli_run_job(&cj, argc, argv);
}
