/* cmd_modal.c: `hddyn modal DECK.inp [--modes N] [--dofs LIST] [--solver S] [--plots N]
 * [--out DIR]`: natural frequencies and mode shapes of a beam/shell/mass/spring model read
 * from an Abaqus/CalculiX deck (thesis Chapter 3). Reads and validates the deck, solves,
 * then writes the output set atomically: a bad deck (exit 2) or a failed solve (exit 1)
 * leaves DIR untouched. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hddyn/fe.h"
#include "hddyn/fe_inp.h"
#include "hddyn/fe_write.h"

void hdd_cmd_modal_help(void)
{
    printf("usage: hddyn modal DECK.inp [--modes N] [--dofs LIST] [--solver auto|dense|sparse] [--plots N]\n"
           "                   [--out DIR] [--quiet]\n\n"
           "Natural frequencies and mode shapes, (K - w^2 M) x = 0 (thesis eq. 3.3), of a model of B31 beams,\n"
           "S3/S4/S4R shells, point masses, rotary inertias and springs read from an Abaqus/CalculiX input\n"
           "deck (the subset is listed in docs/modal.md; Gmsh's .inp export reads too).\n\n"
           "  --modes N        modes wanted (default: the deck's *FREQUENCY, else 10)\n"
           "  --dofs LIST      DOFs kept at every node, e.g. ux,uy (the thesis's in-plane case) or 1,2,6;\n"
           "                   default all six (ux,uy,uz,rx,ry,rz)\n"
           "  --solver S       auto (default: dense LAPACK up to 500 free DOFs, else ARPACK shift-invert\n"
           "                   on CHOLMOD), dense or sparse\n"
           "  --plots N        mode-shape plots of the first N modes (default 6; 0 for none)\n"
           "  --out DIR        output directory (default out/modal)\n\n"
           "outputs in DIR: frequencies.csv (mode,freq_hz,rigid,gen_mass, participation factors, effective\n"
           "masses and cumulative fractions in ux..rz, residual), mode_shapes.csv, modes.vtu (ParaView),\n"
           "summary.json (total mass, centre of mass, inertia about the constrained point, solver,\n"
           "frequency table) and mode_K.png\n\n"
           "exit codes: 0 success, 1 the solve failed, 2 bad usage or a bad deck (message with file:line)\n");
}

static int parse_count(const char *cmd, const char *opt, const char *v, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (errno || end == v || *end || x < lo || x > hi) {
        fprintf(stderr, "hddyn %s: %s wants an integer in [%ld, %ld], got '%s'\n", cmd, opt, lo, hi, v);
        return 2;
    }
    *out = x;
    return 0;
}

static void print_table(const hdd_fe_model *m, const hdd_fe_modes *r, const char *deck)
{
    printf("hddyn modal: %s: %zu nodes, %zu elements, %zu free DOFs; %s\n", deck, m->nnodes, m->nelems, r->ndof_free,
           r->solver);
    printf("  total mass %.6g kg, centre of mass (%.6g, %.6g, %.6g) m\n", r->total_mass, r->com[0], r->com[1],
           r->com[2]);
    printf("  inertia about (%.6g, %.6g, %.6g) m: Ixx %.6g, Iyy %.6g, Izz %.6g kg m^2\n", r->ref[0], r->ref[1],
           r->ref[2], r->inertia[0], r->inertia[4], r->inertia[8]);
    printf("  %4s %14s  %s\n", "mode", "freq_hz", "effective mass fraction ux uy uz rx ry rz");
    for (size_t k = 0; k < r->nmodes; k++) {
        printf("  %4zu %14.6g ", k + 1, r->freq_hz[k]);
        for (int d = 0; d < 6; d++) {
            double t = r->eff_total[d];
            if (t > 0) printf(" %5.3f", r->eff_mass[6 * k + (size_t)d] / t);
            else printf(" %5s", "-");
        }
        printf("%s\n", r->rigid && r->rigid[k] ? "  rigid" : "");
    }
}

int hdd_cmd_modal(int argc, char **argv)
{
    static const char *const valued[] = {"--modes", "--dofs", "--solver", "--plots", NULL};
    hdd_cli_opts o;
    int code = hdd_cli_parse(argc, argv, valued, NULL, &o);
    hdd_fe_model *m = NULL;
    hdd_fe_modes *r = NULL;
    hdd_outset *os = NULL;
    hdd_fe_inp_notes notes;
    memset(&notes, 0, sizeof notes);
    hdd_error err;
    hdd_error_clear(&err);
    if (code) goto done;
    if (!o.file) {
        fprintf(stderr, "hddyn modal: no deck given (usage: hddyn modal DECK.inp [options]; hddyn help modal)\n");
        code = 2;
        goto done;
    }
    if (o.nsets) {
        fprintf(stderr, "hddyn modal: --set does not apply to a deck; edit the .inp file instead\n");
        code = 2;
        goto done;
    }
    hdd_fe_options opt;
    hdd_fe_options_default(&opt);
    opt.cancel = &hdd_cli_interrupted;
    hdd_fe_write_opts wo;
    hdd_fe_write_opts_default(&wo);
    wo.deck = o.file;
    const char *v;
    long n;
    if ((v = hdd_cli_opt(&o, "--modes"))) {
        if ((code = parse_count("modal", "--modes", v, 1, 100000, &n))) goto done;
        opt.nmodes = (int)n;
    }
    if ((v = hdd_cli_opt(&o, "--plots"))) {
        if ((code = parse_count("modal", "--plots", v, 0, 1000, &n))) goto done;
        wo.nplots = (size_t)n;
    }
    if ((v = hdd_cli_opt(&o, "--dofs")) && hdd_fe_dofs_parse(v, &opt.dof_mask, &err)) {
        code = hdd_cli_report("modal", &err);
        goto done;
    }
    wo.dof_mask = opt.dof_mask;
    if ((v = hdd_cli_opt(&o, "--solver"))) {
        if (strcmp(v, "auto") == 0) opt.solver = HDD_FE_SOLVER_AUTO;
        else if (strcmp(v, "dense") == 0) opt.solver = HDD_FE_SOLVER_DENSE;
        else if (strcmp(v, "sparse") == 0) opt.solver = HDD_FE_SOLVER_SPARSE;
        else {
            fprintf(stderr, "hddyn modal: --solver wants auto, dense or sparse, got '%s'\n", v);
            code = 2;
            goto done;
        }
    }

    if (hdd_fe_inp_read(o.file, &m, &notes, &err)) {
        if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", o.file); /* a fault of the whole deck */
        code = hdd_cli_report("modal", &err);
        goto done;
    }
    if (!o.quiet) {
        for (size_t i = 0; i < notes.n; i++) fprintf(stderr, "hddyn modal: note: %s\n", notes.text[i]);
        if (notes.dropped) fprintf(stderr, "hddyn modal: note: %zu more notes not shown\n", notes.dropped);
    }
    if (hdd_fe_modal(m, &opt, &r, &err)) {
        if (!err.file[0]) snprintf(err.file, sizeof err.file, "%s", o.file);
        code = hdd_cli_report("modal", &err);
        goto done;
    }
    if (hdd_cli_interrupted) {
        fprintf(stderr, "hddyn modal: interrupted; nothing written\n");
        code = 1;
        goto done;
    }
    const char *dir = o.out_dir ? o.out_dir : "out/modal";
    if (hdd_outset_create(dir, &os, &err) || hdd_fe_write_results(os, m, r, &wo, &err) ||
        (hdd_cli_interrupted ? hdd_error_set(&err, HDD_EINTR, NULL, 0, "interrupted; nothing written") : 0) ||
        hdd_outset_commit(os, &err)) {
        code = hdd_cli_report("modal", &err);
        goto done;
    }
    if (!o.quiet) {
        print_table(m, r, o.file);
        printf("  results in %s/\n", dir);
    }
    code = 0;
done:
    hdd_outset_free(os);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
    hdd_fe_inp_notes_free(&notes);
    hdd_cli_opts_free(&o);
    return code;
}
