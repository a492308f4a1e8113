/* cmd_stability.c: `hddyn stability [FILE] [--set ...] [--out DIR]`: eigenvalues of the
 * linear regimes, a stability map over two keys, the periodic orbit and its Floquet
 * multipliers, a bifurcation diagram and a vibration-type map (docs/theory.md section 4). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "cli.h"
#include "hddyn/actuator.h"
#include "hddyn/plot.h"
#include "hddyn/stability.h"
#include "hddyn/sweep.h"

#define CMD "stability"

#define DEF_MAP_X "servo.Omega2=lin:1:40:79"
#define DEF_MAP_Y "servo.eta2=lin:0:30:61"
#define DEF_BIF "bearing.R=log:1e-5:1e-1:81"
#define DEF_VX "bearing.R=log:1e-5:1e-1:17"
#define DEF_VY "bearing.zeta=lin:0.02:0.3:8"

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
           "               " DEF_MAP_X " x " DEF_MAP_Y "), with the stability boundary\n"
           "  orbit        the periodic orbit under runout (one seek) by shooting, and its Floquet multipliers\n"
           "               from the monodromy matrix with saltation matrices at each contact transition\n"
           "  bifurcation  Poincare samples of Y_p and E_h once per revolution after the transient against\n"
           "               one key (default " DEF_BIF ", 60 revolutions of transient, 16 samples)\n"
           "  vtype        vibration type over two keys (default " DEF_VX " x " DEF_VY ")\n"
           "SPEC as in hddyn sweep (lin:a:b:n, log:a:b:n, v1,v2,...).\n\n"
           "outputs in DIR (default out/stability): summary.json (modes, contact_least_damping_ratio,\n"
           "free_flight_least_damping_ratio, floquet_multipliers as [re, im] pairs, orbit_period_rev,\n"
           "orbit_found, stable: true/false, or null when no orbit was found, ...), modes.csv,\n"
           "stability_map.csv/.png, bifurcation.csv, bifurcation_Yp.png, bifurcation_Eh.png,\n"
           "vibration_map.csv/.png\n"
           "exit codes: 0 done, 1 an analysis failed (no periodic orbit, ...), 2 bad usage or input\n");
}

typedef struct stab_args {
    hdd_cli_opts o;
    int modes, map, orbit, bif, vtype;
    int threads;
    double bif_transient, bif_samples, orbit_transient, orbit_max_period;
} stab_args;

static int parse_parts(const char *s, stab_args *a, hdd_error *err)
{
    a->modes = a->map = a->orbit = a->bif = a->vtype = 0;
    const char *c = s;
    while (*c) {
        const char *e = strchr(c, ',');
        size_t l = e ? (size_t)(e - c) : strlen(c);
        if (l == 5 && !strncmp(c, "modes", l))
            a->modes = 1;
        else if (l == 3 && !strncmp(c, "map", l))
            a->map = 1;
        else if (l == 5 && !strncmp(c, "orbit", l))
            a->orbit = 1;
        else if (l == 11 && !strncmp(c, "bifurcation", l))
            a->bif = 1;
        else if (l == 5 && !strncmp(c, "vtype", l))
            a->vtype = 1;
        else
            return hdd_error_set(err, HDD_EUSAGE, "--parts", 0,
                                 "unknown part '%.*s' (modes,map,orbit,bifurcation,vtype)", (int)l, c);
        c = e ? e + 1 : c + l;
    }
    return HDD_OK;
}

static int opt_count(const stab_args *a, const char *name, double def, double min, double max, double *out,
                     hdd_error *err)
{
    const char *v = hdd_cli_opt(&a->o, name);
    *out = def;
    if (!v) return HDD_OK;
    if (hdd_parse_real(v, out) || *out != floor(*out) || *out < min || *out > max)
        return hdd_error_set(err, HDD_EUSAGE, name, 0, "'%s' must be a whole number in [%g, %g]", v, min, max);
    return HDD_OK;
}

/* A finished plan over the actuator keys from KEY=SPEC arguments. */
static int make_plan(const char *const *specs, size_t n, hdd_sweep_plan **out, hdd_error *err)
{
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    int rc = hdd_sweep_plan_create(keys, nk, out, err);
    for (size_t i = 0; !rc && i < n; i++)
        rc = hdd_sweep_plan_add(*out, specs[i], err);
    if (!rc) rc = hdd_sweep_plan_finish(*out, err);
    for (size_t j = 0; !rc && j < hdd_sweep_plan_nparams(*out); j++)
        if (hdd_sweep_plan_grid_n(*out, j) == 0 || isnan(hdd_sweep_plan_grid_value(*out, j, 0)))
            rc = hdd_error_set(err, HDD_EUSAGE, "--param", 0,
                               "%s: maps need a numeric grid (lin:, log: or a list of numbers)",
                               hdd_sweep_plan_key(*out, j));
    return rc;
}

static json_t *modes_json(const hdd_stability_mode *m)
{
    json_t *arr = json_array();
    for (int i = 0; i < 4; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "re_per_rev", json_real(m[i].re));
        json_object_set_new(o, "im_per_rev", json_real(m[i].im));
        json_object_set_new(o, "freq_hz", json_real(m[i].freq_hz));
        json_object_set_new(o, "damped_freq_hz", json_real(m[i].damped_freq_hz));
        json_object_set_new(o, "damping_ratio",
                            isnan(m[i].damping_ratio) ? json_null() : json_real(m[i].damping_ratio));
        json_array_append_new(arr, o);
    }
    return arr;
}

static void csv_real(FILE *f, double v, const char *sep)
{
    char b[40];
    if (isfinite(v))
        hdd_fmt_real(b, sizeof b, v);
    else
        b[0] = '\0';
    fprintf(f, "%s%s", b, sep);
}

/* Grid of a two-parameter plan as x (first key), y (second key) and z[i + nx j]. */
static void grid_of(const hdd_sweep_plan *p, const double *v, double *x, double *y, double *z)
{
    size_t nx = hdd_sweep_plan_grid_n(p, 0), ny = hdd_sweep_plan_grid_n(p, 1);
    for (size_t i = 0; i < nx; i++)
        x[i] = hdd_sweep_plan_grid_value(p, 0, i);
    for (size_t j = 0; j < ny; j++)
        y[j] = hdd_sweep_plan_grid_value(p, 1, j);
    for (size_t k = 0; k < nx * ny; k++)
        z[hdd_sweep_plan_grid_index(p, k, 0) + nx * hdd_sweep_plan_grid_index(p, k, 1)] = v[k];
}

/* cats, ncat: the names of a categorical v (a legend instead of a colour bar), or NULL, 0 */
static int plot_grid(hdd_outset *os, const char *name, const hdd_sweep_plan *p, const double *v, const char *title,
                     const char *zlabel, int contour, const char *const *cats, size_t ncat, hdd_error *err)
{
    size_t nx = hdd_sweep_plan_grid_n(p, 0), ny = hdd_sweep_plan_grid_n(p, 1);
    double *x = malloc(nx * sizeof *x), *y = malloc(ny * sizeof *y), *z = malloc(nx * ny * sizeof *z);
    int rc = (!x || !y || !z) ? hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory") : HDD_OK;
    const char *path;
    if (!rc) rc = hdd_outset_path(os, name, &path, err);
    if (!rc) {
        grid_of(p, v, x, y, z);
        hdd_plot_spec s;
        memset(&s, 0, sizeof s);
        s.title = title;
        s.xlabel = hdd_sweep_plan_key(p, 0);
        s.ylabel = hdd_sweep_plan_key(p, 1);
        s.logx = hdd_sweep_plan_kind(p, 0) == HDD_SWEEP_LOG && x[0] > 0;
        s.logy = hdd_sweep_plan_kind(p, 1) == HDD_SWEEP_LOG && y[0] > 0;
        hdd_plot_extra ex;
        memset(&ex, 0, sizeof ex);
        ex.categories = cats;
        ex.ncategories = ncat;
        rc = hdd_plot_map_ex(path, &s, &ex, x, nx, y, ny, z, zlabel, contour, 0.0, err);
    }
    free(x);
    free(y);
    free(z);
    return rc;
}

static int part_map(const stab_args *a, const hdd_sweep_actuator *act, hdd_outset *os, json_t *sum, hdd_error *err)
{
    const char *specs[2] = {hdd_cli_opt(&a->o, "--map-x"), hdd_cli_opt(&a->o, "--map-y")};
    if (!specs[0]) specs[0] = DEF_MAP_X;
    if (!specs[1]) specs[1] = DEF_MAP_Y;
    hdd_sweep_plan *p = NULL;
    double *least = NULL;
    int rc = make_plan(specs, 2, &p, err);
    size_t n = rc ? 0 : hdd_sweep_plan_npoints(p);
    if (!rc && !(least = malloc(n * sizeof *least))) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    if (!rc) rc = hdd_stability_map(act, p, 1, least, err);
    FILE *f;
    if (!rc) rc = hdd_outset_fopen(os, "stability_map.csv", &f, err);
    size_t unstable = 0;
    if (!rc) {
        fprintf(f, "%s,%s,least_damping_ratio\n", hdd_sweep_plan_key(p, 0), hdd_sweep_plan_key(p, 1));
        char b[64];
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < 2; j++) {
                hdd_sweep_plan_text(p, i, j, b, sizeof b);
                fprintf(f, "%s,", b);
            }
            csv_real(f, least[i], "\n");
            unstable += least[i] < 0;
        }
        char title[256];
        snprintf(title, sizeof title, "least damping ratio of the contact regime (boundary: 0)%s",
                 unstable ? "" : " - stable everywhere");
        rc = plot_grid(os, "stability_map.png", p, least, title, "least damping ratio", 1, NULL, 0, err);
    }
    if (!rc) {
        json_t *m = json_object();
        json_object_set_new(m, "x", json_string(specs[0]));
        json_object_set_new(m, "y", json_string(specs[1]));
        json_object_set_new(m, "points", json_integer((json_int_t)n));
        json_object_set_new(m, "unstable_points", json_integer((json_int_t)unstable));
        json_object_set_new(sum, "stability_map", m);
    }
    free(least);
    hdd_sweep_plan_free(p);
    return rc;
}

static int part_bif(const stab_args *a, const hdd_sweep_actuator *act, hdd_outset *os, json_t *sum, hdd_error *err)
{
    const char *spec = hdd_cli_opt(&a->o, "--bif");
    if (!spec) spec = DEF_BIF;
    hdd_sweep_plan *p = NULL;
    int rc = make_plan(&spec, 1, &p, err);
    size_t n = rc ? 0 : hdd_sweep_plan_npoints(p), ns = (size_t)a->bif_samples;
    double *Yp = NULL, *Eh = NULL, *x = NULL;
    int *st = NULL;
    if (!rc) {
        Yp = malloc(n * ns * sizeof *Yp);
        Eh = malloc(n * ns * sizeof *Eh);
        x = malloc(n * ns * sizeof *x);
        st = malloc(n * sizeof *st);
        if (!Yp || !Eh || !x || !st) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    }
    hdd_error perr;
    hdd_error_clear(&perr);
    if (!rc) hdd_cli_note_blas_threads("stability", a->threads);
    if (!rc) rc = hdd_stability_bifurcation(act, p, (size_t)a->bif_transient, ns, a->threads, Yp, Eh, st, &perr, err);
    size_t failed = 0;
    FILE *f;
    if (!rc) rc = hdd_outset_fopen(os, "bifurcation.csv", &f, err);
    if (!rc) {
        fprintf(f, "%s,sample,Yp,Eh\n", hdd_sweep_plan_key(p, 0));
        char b[64];
        for (size_t i = 0; i < n; i++) {
            failed += st[i] != 0;
            hdd_sweep_plan_text(p, i, 0, b, sizeof b);
            for (size_t k = 0; k < ns; k++) {
                x[i * ns + k] = hdd_sweep_plan_value(p, i, 0);
                fprintf(f, "%s,%zu,", b, k);
                csv_real(f, Yp[i * ns + k], ",");
                csv_real(f, Eh[i * ns + k], "\n");
            }
        }
        if (failed) {
            char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
            hdd_error_format(&perr, buf, sizeof buf);
            fprintf(stderr, "hddyn stability: bifurcation: %zu of %zu points failed (empty cells); first: %s\n", failed,
                    n, buf);
        }
    }
    for (int q = 0; !rc && q < 2; q++) {
        const char *name = q ? "bifurcation_Eh.png" : "bifurcation_Yp.png";
        const char *path;
        rc = hdd_outset_path(os, name, &path, err);
        if (rc) break;
        /* failed points are NAN: leave them out */
        double *yy = q ? Eh : Yp;
        size_t k = 0;
        for (size_t i = 0; i < n * ns; i++)
            if (isfinite(yy[i])) {
                x[k] = x[i];
                yy[k++] = yy[i];
            }
        char title[200];
        snprintf(title, sizeof title, "Poincare samples once per revolution after %.0f revolutions", a->bif_transient);
        hdd_plot_spec s;
        memset(&s, 0, sizeof s);
        s.title = title;
        s.xlabel = hdd_sweep_plan_key(p, 0);
        s.ylabel = q ? "E_h (Poincare)" : "Y_p (Poincare)";
        s.logx = hdd_sweep_plan_kind(p, 0) == HDD_SWEEP_LOG && x[0] > 0;
        hdd_series ser = {x, yy, k, NULL, 1};
        rc = hdd_plot_lines(path, &s, &ser, 1, err);
        /* restore x for the second plot */
        for (size_t i = 0; i < n; i++)
            for (size_t kk = 0; kk < ns; kk++)
                x[i * ns + kk] = hdd_sweep_plan_value(p, i, 0);
    }
    if (!rc) {
        json_t *b = json_object();
        json_object_set_new(b, "parameter", json_string(spec));
        json_object_set_new(b, "transient_revs", json_real(a->bif_transient));
        json_object_set_new(b, "samples_per_point", json_integer((json_int_t)ns));
        json_object_set_new(b, "failed_points", json_integer((json_int_t)failed));
        json_object_set_new(sum, "bifurcation", b);
    }
    free(Yp);
    free(Eh);
    free(x);
    free(st);
    hdd_sweep_plan_free(p);
    return rc;
}

static int part_vtype(const stab_args *a, const hdd_sweep_actuator *act, hdd_outset *os, json_t *sum, hdd_error *err)
{
    const char *specs[2] = {hdd_cli_opt(&a->o, "--vmap-x"), hdd_cli_opt(&a->o, "--vmap-y")};
    if (!specs[0]) specs[0] = DEF_VX;
    if (!specs[1]) specs[1] = DEF_VY;
    hdd_sweep_plan *p = NULL;
    int rc = make_plan(specs, 2, &p, err);
    const hdd_sweep_model *m = hdd_sweep_actuator_model(act);
    hdd_sweep_results *r = NULL;
    if (!rc) rc = hdd_sweep_actuator_check(act, p, err);
    if (!rc) rc = hdd_sweep_results_create(hdd_sweep_plan_npoints(p), m->nmetrics, &r, err);
    hdd_error perr;
    hdd_error_clear(&perr);
    if (!rc) {
        hdd_sweep_run_opts o;
        memset(&o, 0, sizeof o);
        o.threads = a->threads;
        hdd_cli_note_blas_threads("stability", a->threads);
        o.cancel = &hdd_cli_interrupted;
        o.point_error = &perr;
        rc = hdd_sweep_run(p, m, &o, r, err);
    }
    size_t k = 0;
    while (k < m->nmetrics && strcmp(m->metrics[k].name, "vibration_type") != 0)
        k++;
    size_t n = r ? r->npoints : 0, counts[HDD_ACTUATOR_NVIBRATION] = {0}, failed = 0;
    double *v = NULL;
    if (!rc && !(v = malloc(n * sizeof *v))) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    FILE *f;
    if (!rc) rc = hdd_outset_fopen(os, "vibration_map.csv", &f, err);
    if (!rc) {
        fprintf(f, "%s,%s,vibration_type,eh_amplification\n", hdd_sweep_plan_key(p, 0), hdd_sweep_plan_key(p, 1));
        size_t kamp = 0;
        while (kamp < m->nmetrics && strcmp(m->metrics[kamp].name, "eh_amplification") != 0)
            kamp++;
        char b[64];
        for (size_t i = 0; i < n; i++) {
            v[i] = r->status[i] ? NAN : r->metrics[i * m->nmetrics + k];
            for (size_t j = 0; j < 2; j++) {
                hdd_sweep_plan_text(p, i, j, b, sizeof b);
                fprintf(f, "%s,", b);
            }
            if (isnan(v[i])) {
                failed++;
                fprintf(f, ",\n");
                continue;
            }
            counts[(size_t)v[i]]++;
            fprintf(f, "%s,", m->metrics[k].categories[(size_t)v[i]]);
            csv_real(f, r->metrics[i * m->nmetrics + kamp], "\n");
        }
        rc = plot_grid(os, "vibration_map.png", p, v, "vibration type", "vibration type", 0, m->metrics[k].categories,
                       m->metrics[k].ncategories, err);
    }
    if (!rc) {
        json_t *o = json_object();
        json_object_set_new(o, "x", json_string(specs[0]));
        json_object_set_new(o, "y", json_string(specs[1]));
        json_object_set_new(o, "sinusoidal", json_integer((json_int_t)counts[0]));
        json_object_set_new(o, "fundamental_impact", json_integer((json_int_t)counts[1]));
        json_object_set_new(o, "high_frequency_impact", json_integer((json_int_t)counts[2]));
        json_object_set_new(o, "no_contact", json_integer((json_int_t)counts[3]));
        json_object_set_new(o, "failed_points", json_integer((json_int_t)failed));
        json_object_set_new(sum, "vibration_map", o);
        if (failed) {
            char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
            hdd_error_format(&perr, buf, sizeof buf);
            fprintf(stderr, "hddyn stability: vibration map: %zu of %zu points failed; first: %s\n", failed, n, buf);
        }
    }
    free(v);
    hdd_sweep_results_free(r);
    hdd_sweep_plan_free(p);
    return rc;
}

static int part_orbit(const stab_args *a, const hdd_actuator_params *p, const hdd_actuator_options *o, hdd_outset *os,
                      json_t *sum, int *orbit_failed, hdd_error *err)
{
    (void)os;
    hdd_floquet_opts fo;
    hdd_floquet_opts_default(&fo);
    fo.transient_revs = a->orbit_transient;
    fo.max_period = (size_t)a->orbit_max_period;
    hdd_floquet_result fr;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_stability_floquet(p, o, &fo, &fr, &e);
    if (rc == HDD_ENOCONV || rc == HDD_ENUMERIC || rc == HDD_ESINGULAR || rc == HDD_EUNSTABLE) {
        /* no periodic orbit: an analysis outcome, reported; the other parts still run. Whether
         * the motion is stable is then unknown (null), unless it was seen to grow without
         * bound (HDD_EUNSTABLE: the run before the search failed the actuator's growth test),
         * which is an answer: unstable */
        char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
        hdd_error_format(&e, buf, sizeof buf);
        json_object_set_new(sum, "orbit_found", json_false());
        json_object_set_new(sum, "orbit_error", json_string(buf));
        json_object_set_new(sum, "floquet_multipliers", json_null());
        json_object_set_new(sum, "orbit_period_rev", json_null());
        json_object_set_new(sum, "stable", rc == HDD_EUNSTABLE ? json_false() : json_null());
        *orbit_failed = 1;
        fprintf(stderr, "hddyn stability: orbit: %s\n", buf);
        return HDD_OK;
    }
    if (rc) return hdd_error_set(err, rc, e.file, e.line, "%s", e.msg);
    json_object_set_new(sum, "orbit_found", json_true());
    json_t *mult = json_array(), *mods = json_array(), *z0 = json_array(), *mono = json_array();
    for (int i = 0; i < 4; i++) {
        json_array_append_new(mult, json_pack("[f,f]", fr.mult_re[i], fr.mult_im[i]));
        json_array_append_new(mods, json_real(hypot(fr.mult_re[i], fr.mult_im[i])));
        json_array_append_new(z0, json_real(fr.z0[i]));
    }
    for (int i = 0; i < 4; i++) {
        json_t *row = json_array();
        for (int j = 0; j < 4; j++)
            json_array_append_new(row, json_real(fr.monodromy[i + 4 * j]));
        json_array_append_new(mono, row);
    }
    json_object_set_new(sum, "floquet_multipliers", mult);
    json_object_set_new(sum, "floquet_moduli", mods);
    json_object_set_new(sum, "orbit_period_rev", json_integer((json_int_t)fr.period_rev));
    json_object_set_new(sum, "stable", json_boolean(fr.stable));
    json_object_set_new(sum, "orbit_period_detected", json_boolean(fr.detected));
    json_object_set_new(sum, "orbit_tau0_rev", json_real(fr.tau0));
    json_object_set_new(sum, "orbit_z0", z0);
    json_object_set_new(sum, "orbit_transitions_per_period", json_integer((json_int_t)fr.transitions));
    json_object_set_new(sum, "orbit_newton_iterations", json_integer(fr.iterations));
    json_object_set_new(sum, "orbit_residual", json_real(fr.residual));
    json_object_set_new(sum, "monodromy", mono);
    return HDD_OK;
}

static int write_json(FILE *f, json_t *o, hdd_error *err)
{
    if (hdd_json_dumpf(o, f) != 0)
        return hdd_error_set(err, HDD_EIO, NULL, 0, "summary.json: write error");
    fputc('\n', f);
    return HDD_OK;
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
    stab_args a;
    memset(&a, 0, sizeof a);
    int code = hdd_cli_parse(argc, argv, valued, NULL, &a.o);
    if (code) {
        hdd_cli_opts_free(&a.o);
        return code;
    }
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_actuator *act = NULL;
    hdd_outset *os = NULL;
    json_t *sum = json_object();
    const char *parts = hdd_cli_opt(&a.o, "--parts");
    double j = 0;
    int rc = parse_parts(parts ? parts : "modes,map,orbit,bifurcation,vtype", &a, &err);
    if (!rc) rc = opt_count(&a, "--bif-transient", 60, 0, 1e6, &a.bif_transient, &err);
    if (!rc) rc = opt_count(&a, "--bif-samples", 16, 1, 1e5, &a.bif_samples, &err);
    if (!rc) rc = opt_count(&a, "--orbit-transient", 60, 1, 1e6, &a.orbit_transient, &err);
    if (!rc) rc = opt_count(&a, "--orbit-max-period", 16, 1, 256, &a.orbit_max_period, &err);
    if (!rc) rc = opt_count(&a, "-j", 0, 0, 4096, &j, &err);
    a.threads = (int)j;
    if (!rc) rc = hdd_sweep_actuator_create(a.o.file, a.o.sets, a.o.nsets, &act, &err);
    hdd_actuator_params p;
    hdd_actuator_options o;
    if (!rc) rc = hdd_sweep_actuator_params(act, NULL, 0, &p, &o, &err);

    if (rc) {
        code = hdd_cli_report(CMD, &err);
        goto done;
    }
    /* every map spec is checked before anything is written */
    const char *checks[][2] = {
        {"--map-x", DEF_MAP_X}, {"--map-y", DEF_MAP_Y}, {"--bif", DEF_BIF}, {"--vmap-x", DEF_VX}, {"--vmap-y", DEF_VY}};
    for (size_t c = 0; !rc && c < sizeof checks / sizeof checks[0]; c++) {
        const char *spec = hdd_cli_opt(&a.o, checks[c][0]);
        hdd_sweep_plan *pl = NULL;
        rc = make_plan(spec ? &spec : &checks[c][1], 1, &pl, &err);
        hdd_sweep_plan_free(pl);
    }
    if (rc) {
        code = hdd_cli_report(CMD, &err);
        goto done;
    }
    const char *dir = a.o.out_dir ? a.o.out_dir : "out/stability";
    rc = hdd_outset_create(dir, &os, &err);
    /* modes of both regimes, always: they are cheap and every other part refers to them */
    hdd_stability_mode mc[4], mf[4];
    if (!rc) rc = hdd_stability_modes(&p, 1, mc, &err);
    if (!rc) rc = hdd_stability_modes(&p, 0, mf, &err);
    if (!rc) {
        json_object_set_new(sum, "contact_modes", modes_json(mc));
        json_object_set_new(sum, "free_flight_modes", modes_json(mf));
        /* least damping ratio of each regime; the free regime's double zero eigenvalue (the
         * rigid drift inside the clearance) is neutral and has none (hdd_stability_modes) */
        double lz = hdd_stability_least_damping(mc), lf = hdd_stability_least_damping(mf);
        json_object_set_new(sum, "contact_least_damping_ratio", isnan(lz) ? json_null() : json_real(lz));
        json_object_set_new(sum, "contact_stable", isnan(lz) ? json_null() : json_boolean(lz > 0));
        json_object_set_new(sum, "free_flight_least_damping_ratio", isnan(lf) ? json_null() : json_real(lf));
        json_object_set_new(sum, "free_flight_stable", isnan(lf) ? json_null() : json_boolean(lf > 0));
        FILE *f;
        rc = hdd_outset_fopen(os, "modes.csv", &f, &err);
        if (!rc) {
            fprintf(f, "regime,re_per_rev,im_per_rev,freq_hz,damped_freq_hz,damping_ratio\n");
            for (int r = 0; r < 2; r++)
                for (int i = 0; i < 4; i++) {
                    const hdd_stability_mode *m = r ? &mf[i] : &mc[i];
                    fprintf(f, "%s,", r ? "free_flight" : "contact");
                    csv_real(f, m->re, ",");
                    csv_real(f, m->im, ",");
                    csv_real(f, m->freq_hz, ",");
                    csv_real(f, m->damped_freq_hz, ",");
                    csv_real(f, m->damping_ratio, "\n");
                }
        }
    }
    if (!rc && a.map) rc = part_map(&a, act, os, sum, &err);
    int orbit_failed = 0;
    if (!rc && a.orbit) rc = part_orbit(&a, &p, &o, os, sum, &orbit_failed, &err);
    if (!rc && a.bif) rc = part_bif(&a, act, os, sum, &err);
    if (!rc && a.vtype) rc = part_vtype(&a, act, os, sum, &err);
    if (!rc && hdd_cli_interrupted) rc = hdd_error_set(&err, HDD_EINTR, NULL, 0, "interrupted; nothing written");
    FILE *f;
    if (!rc) {
        json_object_set_new(sum, "R", json_real(p.nd.R));
        json_object_set_new(sum, "Omega1", json_real(p.nd.Omega1));
        json_object_set_new(sum, "zeta", json_real(p.nd.zeta));
        json_object_set_new(sum, "Omega2", json_real(p.nd.Omega2));
        json_object_set_new(sum, "eta2", json_real(p.nd.eta2));
        json_object_set_new(sum, "rpm", json_real(p.dim.rpm));
        rc = hdd_outset_fopen(os, "summary.json", &f, &err);
    }
    if (!rc) rc = write_json(f, sum, &err);
    if (!rc) rc = hdd_outset_commit(os, &err);
    if (rc) {
        code = hdd_cli_report(CMD, &err);
        goto done;
    }
    { /* values far outside real drives: warned (with the result), never refused */
        const char *const *w;
        size_t nw = hdd_sweep_actuator_warnings(act, &w);
        for (size_t i = 0; i < nw; i++) fprintf(stderr, "hddyn stability: warning: %s\n", w[i]);
    }
    if (!a.o.quiet) {
        const double lz = hdd_stability_least_damping(mc), lf = hdd_stability_least_damping(mf);
        const double tol = HDD_ACTUATOR_NEUTRAL_DAMPING; /* within it: undamped, neutral */
        printf("contact regime: %.1f Hz (damping ratio %.4f), %.1f Hz (%.4f); least damping ratio %.4f%s\n",
               mc[0].freq_hz, mc[0].damping_ratio, mc[2].freq_hz, mc[2].damping_ratio, lz,
               lz < -tol ? " UNSTABLE" : fabs(lz) <= tol ? " (undamped: neutral)" : "");
        printf("free flight:    %.1f Hz (damping ratio %.4f) and a neutral rigid drift mode; least damping ratio "
               "%.4f%s\n",
               mf[0].freq_hz, mf[0].damping_ratio, lf, lf < -tol ? " UNSTABLE" : fabs(lf) <= tol ? " (undamped: neutral)" : "");
        json_t *pr = json_object_get(sum, "orbit_period_rev");
        if (pr && json_is_integer(pr))
            printf("periodic orbit: %lld revolution(s), max |Floquet multiplier| %.6f: %s\n",
                   (long long)json_integer_value(pr),
                   json_real_value(json_array_get(json_object_get(sum, "floquet_moduli"), 0)),
                   json_is_true(json_object_get(sum, "stable")) ? "stable" : "unstable");
        else if (a.orbit)
            printf("periodic orbit: none found: %s (orbit_error in summary.json)\n",
                   json_is_false(json_object_get(sum, "stable")) ? "the motion grows without bound, unstable"
                                                                  : "stability unknown");
        printf("results in %s/\n", dir);
    }
    code = orbit_failed ? 1 : 0;
done:
    json_decref(sum);
    hdd_outset_free(os);
    hdd_sweep_actuator_free(act);
    hdd_cli_opts_free(&a.o);
    return code;
}
