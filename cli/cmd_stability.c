/* cmd_stability.c: `hddyn stability [FILE] [--set ...] [--out DIR]`: eigenvalues of the
 * linear regimes, a stability map over two keys, the periodic orbit and its Floquet
 * multipliers, a bifurcation diagram and a vibration-type map (docs/theory.md section 4). The
 * work is the library's stability job (stability.h: hdd_stability_job); this file maps the
 * arguments to its options and the outcome to messages and exit codes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/stability.h"

#define CMD "stability"

void hdd_cmd_stability_help(void)
{
    printf("usage: hddyn stability [FILE] [--set section.key=value ...] [--out DIR] [--quiet] [-j N]\n"
           "          [--parts modes,map,orbit,bifurcation,vtype] [--map-x KEY=SPEC] [--map-y KEY=SPEC]\n"
           "          [--bif KEY=SPEC] [--bif-transient REVS] [--bif-samples N] [--vmap-x KEY=SPEC]\n"
           "          [--vmap-y KEY=SPEC] [--orbit-transient REVS] [--orbit-max-period REVS]\n\n"
           "Stability of the actuator scenario (same FILE and keys as hddyn actuator):\n"
           "  modes        eigenvalues of the contact and free-flight state matrices: natural frequency\n"
           "               (Hz), damped frequency, damping ratio\n"
           "  map          least damping ratio of the contact regime over two keys (default\n"
           "               " HDD_STABILITY_DEF_MAP_X " x " HDD_STABILITY_DEF_MAP_Y "), with the stability boundary\n"
           "  orbit        the periodic orbit under runout (one seek) by shooting, and its Floquet multipliers\n"
           "               from the monodromy matrix with saltation matrices at each contact transition\n"
           "  bifurcation  Poincare samples of Y_p and E_h once per revolution after the transient against\n"
           "               one key (default " HDD_STABILITY_DEF_BIF ", 60 revolutions of transient, 16 samples)\n"
           "  vtype        vibration type over two keys (default " HDD_STABILITY_DEF_VMAP_X
           " x " HDD_STABILITY_DEF_VMAP_Y ")\n"
           "SPEC as in hddyn sweep (lin:a:b:n, log:a:b:n, v1,v2,...).\n\n"
           "outputs in DIR (default out/stability): summary.json (modes, contact_least_damping_ratio,\n"
           "free_flight_least_damping_ratio, floquet_multipliers as [re, im] pairs, orbit_period_rev,\n"
           "orbit_found, stable: true/false, or null when no orbit was found, ...), modes.csv,\n"
           "stability_map.csv/.png, bifurcation.csv, bifurcation_Yp.png, bifurcation_Eh.png,\n"
           "vibration_map.csv/.png\n"
           "exit codes: 0 done, 1 an analysis failed (no periodic orbit, ...), 2 bad usage or input\n");
}

/* A whole-number option in [min, max] (def when not given). */
static int opt_count(const hdd_cli_opts *o, const char *name, double def, double min, double max, double *out,
                     hdd_error *err)
{
    const char *v = hdd_cli_opt(o, name);
    *out = def;
    if (!v) return HDD_OK;
    if (hdd_parse_real(v, out) || *out != floor(*out) || *out < min || *out > max)
        return hdd_error_set(err, HDD_EUSAGE, name, 0, "'%s' must be a whole number in [%g, %g]", v, min, max);
    return HDD_OK;
}

static int parse_opts(const hdd_cli_opts *a, hdd_stability_job_opts *o, hdd_error *err)
{
    hdd_stability_job_opts_default(o);
    const char *parts = hdd_cli_opt(a, "--parts");
    double bs, mp, j;
    int rc = hdd_stability_parts_parse(parts ? parts : "modes,map,orbit,bifurcation,vtype", &o->parts, err);
    if (!rc) rc = opt_count(a, "--bif-transient", 60, 0, 1e6, &o->bif_transient_revs, err);
    if (!rc) rc = opt_count(a, "--bif-samples", 16, 1, 1e5, &bs, err);
    if (!rc) rc = opt_count(a, "--orbit-transient", 60, 1, 1e6, &o->orbit_transient_revs, err);
    if (!rc) rc = opt_count(a, "--orbit-max-period", 16, 1, 256, &mp, err);
    if (!rc) rc = opt_count(a, "-j", 0, 0, 4096, &j, err);
    if (rc) return rc;
    o->bif_samples = (size_t)bs;
    o->orbit_max_period = (size_t)mp;
    o->threads = (int)j;
    o->map_x = hdd_cli_opt(a, "--map-x");
    o->map_y = hdd_cli_opt(a, "--map-y");
    o->bif = hdd_cli_opt(a, "--bif");
    o->vmap_x = hdd_cli_opt(a, "--vmap-x");
    o->vmap_y = hdd_cli_opt(a, "--vmap-y");
    return HDD_OK;
}

/* What the run found that the user must know (no orbit, failed map points). */
static void print_notes(const hdd_stability_job *job)
{
    const char *const *w;
    size_t n = hdd_stability_job_notes(job, &w);
    for (size_t i = 0; i < n; i++)
        fprintf(stderr, "hddyn stability: %s\n", w[i]);
}

int hdd_cmd_stability(int argc, char **argv)
{
    static const char *const valued[] = {"--parts",
                                         "--map-x",
                                         "--map-y",
                                         "--bif",
                                         "--bif-transient",
                                         "--bif-samples",
                                         "--vmap-x",
                                         "--vmap-y",
                                         "--orbit-transient",
                                         "--orbit-max-period",
                                         "-j",
                                         NULL};
    hdd_cli_opts a;
    int code = hdd_cli_parse(argc, argv, valued, NULL, &a);
    if (code) {
        hdd_cli_opts_free(&a);
        return code;
    }
    hdd_error err;
    hdd_error_clear(&err);
    hdd_stability_job *job = NULL;
    hdd_outset *os = NULL;
    hdd_stability_job_opts o;
    int rc = parse_opts(&a, &o, &err);
    if (!rc) rc = hdd_stability_job_create(a.file, a.sets, a.nsets, &o, &job, &err);
    if (!rc && (o.parts & (HDD_STABILITY_BIFURCATION | HDD_STABILITY_VTYPE))) hdd_cli_note_blas_threads(CMD, o.threads);
    if (!rc) rc = hdd_stability_job_run(job, &hdd_cli_interrupted, NULL, NULL, &err);
    if (job) print_notes(job);
    const char *dir = a.out_dir ? a.out_dir : "out/stability";
    if (!rc) rc = hdd_outset_create(dir, &os, &err);
    if (!rc) rc = hdd_stability_job_write(job, os, &err);
    if (!rc && hdd_cli_interrupted) rc = hdd_error_set(&err, HDD_EINTR, NULL, 0, "interrupted; nothing written");
    if (!rc) rc = hdd_outset_commit(os, &err);
    if (rc) {
        code = hdd_cli_report(CMD, &err);
        goto done;
    }
    { /* values far outside real drives: warned (with the result), never refused */
        const char *const *w;
        size_t nw = hdd_stability_job_warnings(job, &w);
        for (size_t i = 0; i < nw; i++)
            fprintf(stderr, "hddyn stability: warning: %s\n", w[i]);
    }
    if (!a.quiet) {
        hdd_stability_job_print(job, stdout);
        printf("results in %s/\n", dir);
    }
    code = hdd_stability_job_orbit_failed(job) ? 1 : 0;
done:
    hdd_outset_free(os);
    hdd_stability_job_free(job);
    hdd_cli_opts_free(&a);
    return code;
}
