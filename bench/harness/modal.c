/* modal.c: `hddyn bench modal`, the modal benchmark of issue 5.
 *
 * A square steel plate, 1 m x 1 m x 10 mm, clamped along x = 0, meshed with N x N S4
 * shells (N = 120: 14,641 nodes, 87,120 free DOFs; --quick: N = 20), 20 modes. The same
 * deck is solved by `hddyn modal` (this executable, as a child) and, when it is installed,
 * by CalculiX (`ccx`); both as child processes whose wall time, CPU time and peak resident
 * memory (wait4's ru_maxrss) are measured the same way. Accuracy: both against converged
 * values, the Richardson extrapolation f_N + (f_N - f_{N/2}) / 3 of hddyn's own N and N/2
 * meshes (MITC4 converges as h^2); for the first five modes it lies just below Leissa's
 * Ritz values (upper bounds), lambda = omega a^2 sqrt(rho t / D) = 3.492, 8.525, 21.43,
 * 27.33, 31.11 for nu = 0.3 (Leissa, Vibration of Plates, NASA SP-160, 1969).
 * Results in OUT/modal: the decks, both solvers' outputs, bench_modal.csv, bench_modal.json.
 */
#define _DEFAULT_SOURCE
#include "harness.h"

#include <jansson.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define MAXM 64

static const double E = 210e9, NU = 0.3, RHO = 7800, T = 0.01, A = 1.0;

static int write_deck(const char *path, int n, int modes)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "*HEADING\ncantilever plate %d x %d S4, 1 m x 1 m x 10 mm steel, clamped at x = 0\n", n, n);
    fprintf(f, "*NODE, NSET=ALL\n");
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++)
            fprintf(f, "%d, %.12g, %.12g, 0\n", 1 + i + j * (n + 1), A * i / n, A * j / n);
    fprintf(f, "*ELEMENT, TYPE=S4, ELSET=PLATE\n");
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = 1 + i + j * (n + 1);
            fprintf(f, "%d, %d, %d, %d, %d\n", 1 + i + j * n, a, a + 1, a + n + 2, a + n + 1);
        }
    fprintf(f, "*NSET, NSET=FIX\n");
    for (int j = 0; j <= n; j++)
        fprintf(f, "%d\n", 1 + j * (n + 1));
    fprintf(f, "*MATERIAL, NAME=STEEL\n*ELASTIC\n%.6g, %.3g\n*DENSITY\n%.6g\n", E, NU, RHO);
    fprintf(f, "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n%.6g\n", T);
    fprintf(f, "*BOUNDARY\nFIX, 1, 6\n*STEP\n*FREQUENCY\n%d\n*END STEP\n", modes);
    return fclose(f);
}

typedef struct run {
    double wall_s;
    double cpu_s; /* user + system of the child */
    double maxrss_mb;
    int status;
} run;

/* Runs argv in directory dir with stdout/stderr to log; measures wall time and peak RSS. */
static run spawn(char *const argv[], const char *dir, const char *log)
{
    run r = {0, 0, 0, -1};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) return r;
    if (pid == 0) {
        /* the log path is relative to the caller's directory: open it before changing to dir */
        FILE *lf = freopen(log, "w", stdout);
        if (!lf || dup2(fileno(stdout), 2) < 0) _exit(127);
        if (dir && chdir(dir) != 0) _exit(127);
        execvp(argv[0], argv);
        _exit(127);
    }
    int st = 0;
    struct rusage ru;
    if (wait4(pid, &st, 0, &ru) < 0) return r;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r.wall_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    r.maxrss_mb = (double)ru.ru_maxrss / 1024.0;
    r.cpu_s = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
              1e-6 * (double)ru.ru_stime.tv_usec;
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    return r;
}

/* freq_hz column of hddyn's frequencies.csv (mode,freq_hz,...). */
static int read_hddyn(const char *path, double *f, int max)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[8192];
    int n = 0;
    if (!fgets(line, sizeof line, fp)) {
        fclose(fp);
        return -1;
    }
    while (n < max && fgets(line, sizeof line, fp)) {
        int mode;
        double v;
        if (sscanf(line, "%d,%lf", &mode, &v) == 2) f[n++] = v;
    }
    fclose(fp);
    return n;
}

/* CYCLES/TIME column of ccx's eigenvalue table in the .dat file. */
static int read_ccx(const char *path, double *f, int max)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[1024];
    int n = 0, in = 0;
    while (n < max && fgets(line, sizeof line, fp)) {
        if (strstr(line, "E I G E N V A L U E   O U T P U T")) {
            in = 1;
            continue;
        }
        if (!in) continue;
        int mode;
        double ev, wr, fr;
        if (sscanf(line, "%d %lf %lf %lf", &mode, &ev, &wr, &fr) == 4 && mode == n + 1)
            f[n++] = fr;
        else if (n > 0 && strstr(line, "P A R T I C I P A T I O N"))
            break;
    }
    fclose(fp);
    return n;
}

static int on_path(const char *prog)
{
    if (strchr(prog, '/')) return access(prog, X_OK) == 0;
    const char *p = getenv("PATH");
    if (!p) return 0;
    char buf[4096];
    while (*p) {
        const char *q = strchr(p, ':');
        size_t len = q ? (size_t)(q - p) : strlen(p);
        snprintf(buf, sizeof buf, "%.*s/%s", (int)len, p, prog);
        if (access(buf, X_OK) == 0) return 1;
        if (!q) break;
        p = q + 1;
    }
    return 0;
}

/* The converged values (the Richardson limit of N and N/2), hddyn's and ccx's errors against
 * them, and Leissa's upper bounds beside them: on stdout and in bench_modal.csv. */
static int write_table(hdd_outset *os, const double *fh, const double *fhalf, const double *fc, int modes, int have_c,
                       double *eh, double *ec, hdd_error *err)
{
    const double D = E * T * T * T / (12 * (1 - NU * NU)), scale = sqrt(D / (RHO * T)) / (2 * M_PI * A * A);
    const double leissa[5] = {3.492, 8.525, 21.43, 27.33, 31.11};
    FILE *csv;
    int rc = hdd_outset_fopen(os, "bench_modal.csv", &csv, err);
    if (rc) return rc;
    fprintf(csv, "mode,converged_hz,hddyn_hz,hddyn_err_pct,ccx_hz,ccx_err_pct\n");
    printf("\n mode   converged_hz   hddyn_hz  err_%%   %s   leissa_ritz_hz (upper bounds)\n",
           have_c ? "  ccx_hz  err_%" : "");
    *eh = *ec = 0;
    for (int k = 0; k < modes; k++) {
        double ref = fh[k] + (fh[k] - fhalf[k]) / 3.0;
        double e1 = 100 * (fh[k] - ref) / ref;
        *eh = fmax(*eh, fabs(e1));
        printf(" %4d %13.5f %10.5f %+7.3f", k + 1, ref, fh[k], e1);
        fprintf(csv, "%d,%.10g,%.10g,%.6g", k + 1, ref, fh[k], e1);
        if (have_c) {
            double e2 = 100 * (fc[k] - ref) / ref;
            *ec = fmax(*ec, fabs(e2));
            printf("  %10.5f %+7.3f", fc[k], e2);
            fprintf(csv, ",%.10g,%.6g\n", fc[k], e2);
        } else {
            fprintf(csv, ",,\n");
        }
        if (k < 5) printf("   %9.4f", leissa[k] * scale);
        printf("\n");
    }
    return HDD_OK;
}

/* The BLAS's description as a JSON string (escaped by jansson), or null. */
static void write_blas(FILE *js, const char *blas)
{
    json_t *bs = json_string(blas);
    char *bstr = bs ? json_dumps(bs, JSON_ENCODE_ANY) : NULL;
    fprintf(js, "  \"blas\": %s,\n", bstr ? bstr : "null");
    free(bstr);
    json_decref(bs);
}

/* The state of one `bench modal` run, shared by its steps below. */
typedef struct modal_bench {
    int quick, n, modes;
    long ndof;
    hdd_error *err;
    char hddyn[4096], dir[4096];
    run rh, rhalf, rp, rc; /* hddyn on N and on N/2, hddyn with its default plots, ccx */
    double fh[MAXM], fhalf[MAXM], fc[MAXM];
    int have_ccx, have_c; /* ccx installed; it gave every mode */
    double eh, ec;        /* largest |error| of hddyn and of ccx, % */
    double plot_cpu, plot_frac;
} modal_bench;

/* `hddyn modal DECK` (this executable as a child) into DIR/out: its frequencies into f. The
 * run fails unless it gives every mode; `what` names it in the message. */
static int mb_hddyn(modal_bench *b, const char *deck, const char *out, const char *plots, const char *what, double *f,
                    run *r)
{
    char mstr[16], deckp[4200], outp[4200], logp[4300], csv[4300];
    snprintf(mstr, sizeof mstr, "%d", b->modes);
    snprintf(deckp, sizeof deckp, "%s/%s", b->dir, deck);
    snprintf(outp, sizeof outp, "%s/%s", b->dir, out);
    snprintf(logp, sizeof logp, "%s/%s.log", b->dir, out);
    char *argv[] = {b->hddyn,      "modal", deckp, "--modes", mstr, "--plots",
                    (char *)plots, "--out", outp,  "--quiet", NULL};
    *r = spawn(argv, NULL, logp);
    snprintf(csv, sizeof csv, "%s/frequencies.csv", outp);
    if (r->status == 0 && read_hddyn(csv, f, MAXM) >= b->modes) return HDD_OK;
    return hdd_error_set(b->err, HDD_ESOLVER, NULL, 0, "hddyn modal%s failed (exit %d), see %s", what, r->status, logp);
}

/* The decks of N x N and N/2 x N/2 elements in DIR, which is made now: the solvers write there. */
static int mb_decks(modal_bench *b)
{
    char deck[4200], half[4200];
    int rc = hdd_io_mkdir_p(b->dir, NULL, b->err);
    if (rc) return rc;
    snprintf(deck, sizeof deck, "%s/plate.inp", b->dir);
    snprintf(half, sizeof half, "%s/plate_half.inp", b->dir);
    if (write_deck(deck, b->n, b->modes) != 0 || write_deck(half, b->n / 2, b->modes) != 0)
        return hdd_error_set(b->err, HDD_EIO, b->dir, 0, "cannot write the decks");
    printf("bench modal: cantilever plate %d x %d S4 (%ld free DOFs), %d modes%s, in %s\n", b->n, b->n, b->ndof,
           b->modes, b->quick ? " (--quick: not the benchmark's size)" : "", b->dir);
    return HDD_OK;
}

/* hddyn on both meshes, and a user's default run: the same solve with the six default mode
 * plots (issue 12 item 19: the plots must cost a small fraction of the solve); then ccx when it
 * is installed. */
static int mb_solve(modal_bench *b)
{
    double fp[MAXM];
    int rc = mb_hddyn(b, "plate.inp", "hddyn", "0", "", b->fh, &b->rh);
    if (!rc) rc = mb_hddyn(b, "plate_half.inp", "hddyn_half", "0", " (N/2)", b->fhalf, &b->rhalf);
    if (!rc) rc = mb_hddyn(b, "plate.inp", "hddyn_plots", "6", " with plots", fp, &b->rp);
    if (rc) return rc;
    b->plot_cpu = b->rp.cpu_s - b->rh.cpu_s;
    b->plot_frac = b->plot_cpu / b->rh.cpu_s;
    b->rc = (run){0, 0, 0, -1};
    b->have_ccx = on_path("ccx");
    if (b->have_ccx) {
        char logp[4200], datp[4200];
        char *cargv[] = {"ccx", "-i", "plate", NULL};
        snprintf(logp, sizeof logp, "%s/ccx.log", b->dir);
        b->rc = spawn(cargv, b->dir, logp);
        snprintf(datp, sizeof datp, "%s/plate.dat", b->dir);
        b->have_c = b->rc.status == 0 && read_ccx(datp, b->fc, MAXM) >= b->modes;
    }
    return HDD_OK;
}

/* bench_modal.json: the load average that was not read is null */
static int mb_json(const modal_bench *b, hdd_outset *os, double load, const char *blas)
{
    FILE *js;
    char fl[32];
    int rc = hdd_outset_fopen(os, "bench_modal.json", &js, b->err);
    if (rc) return rc;
    fprintf(js, "{\n  \"n\": %d,\n  \"free_dofs\": %ld,\n  \"modes\": %d,\n  \"quick\": %s,\n", b->n, b->ndof, b->modes,
            b->quick ? "true" : "false");
    fprintf(js, "  \"load_average_1min\": %s,\n", hdd_bench_figure(fl, sizeof fl, "%.2f", load, 1));
    write_blas(js, blas);
    fprintf(js, "  \"hddyn\": {\"wall_s\": %.3f, \"cpu_s\": %.3f, \"peak_rss_mb\": %.1f, \"max_err_pct\": %.5f}",
            b->rh.wall_s, b->rh.cpu_s, b->rh.maxrss_mb, b->eh);
    fprintf(js,
            ",\n  \"hddyn_default_plots\": {\"wall_s\": %.3f, \"cpu_s\": %.3f, \"plots\": 6, "
            "\"plot_cpu_s\": %.3f, \"plot_cpu_fraction_of_solve\": %.4f}",
            b->rp.wall_s, b->rp.cpu_s, b->plot_cpu, b->plot_frac);
    if (b->have_c)
        fprintf(js,
                ",\n  \"ccx\": {\"wall_s\": %.3f, \"cpu_s\": %.3f, \"peak_rss_mb\": %.1f, \"max_err_pct\": %.5f}\n}\n",
                b->rc.wall_s, b->rc.cpu_s, b->rc.maxrss_mb, b->ec);
    else
        fprintf(js, ",\n  \"ccx\": null\n}\n");
    return HDD_OK;
}

/* the summary on stdout, after the results are committed */
static void mb_print(const modal_bench *b, double load, const char *blas)
{
    char fl[32];
    const run *rh = &b->rh, *rp = &b->rp, *rc = &b->rc;
    printf("\nload average %s (wall times compare only on an idle machine; CPU times are less affected)\n",
           hdd_bench_figure(fl, sizeof fl, "%.2f", load, 0));
    printf("BLAS (hddyn and ccx): %s\n", blas);
    printf("hddyn: wall %.2f s, CPU %.2f s, peak RSS %.1f MB, max error %.4f %%\n", rh->wall_s, rh->cpu_s,
           rh->maxrss_mb, b->eh);
    printf("hddyn with its 6 default mode plots: wall %.2f s, CPU %.2f s; the plots cost %.2f CPU-s, %.1f %% of the "
           "solve\n",
           rp->wall_s, rp->cpu_s, b->plot_cpu, 100 * b->plot_frac);
    if (b->have_c) {
        printf("ccx:   wall %.2f s, CPU %.2f s, peak RSS %.1f MB, max error %.4f %%\n", rc->wall_s, rc->cpu_s,
               rc->maxrss_mb, b->ec);
        printf("hddyn / ccx: wall %.3f, CPU %.3f, memory %.3f\n", rh->wall_s / rc->wall_s, rh->cpu_s / rc->cpu_s,
               rh->maxrss_mb / rc->maxrss_mb);
    } else {
        printf("ccx: %s\n", b->have_ccx ? "failed" : "not installed (scripts/install-deps --test)");
    }
}
int hdd_bench_modal(const hdd_bench_opts *o, hdd_error *err)
{
    modal_bench b = {.quick = o->quick, .n = o->quick ? 20 : 120, .modes = o->quick ? 10 : 20, .err = err};
    b.ndof = 6L * (b.n + 1) * b.n;
    if (hdd_bench_self_exe(b.hddyn, sizeof b.hddyn))
        return hdd_error_set(err, HDD_EIO, NULL, 0, "cannot find the hddyn executable");
    /* the result files are written atomically (hdd_outset), as every command's are; the decks
     * and the solvers' outputs go into the directory first */
    hdd_outset *os = NULL;
    char blas[512];
    hdd_blas_describe(blas, sizeof blas);
    int rc = hdd_bench_outset(o, "modal", b.dir, sizeof b.dir, &os, err);
    if (!rc) rc = mb_decks(&b);
    if (!rc) rc = mb_solve(&b);
    if (!rc) rc = write_table(os, b.fh, b.fhalf, b.fc, b.modes, b.have_c, &b.eh, &b.ec, err);
    const double load = hdd_bench_loadavg(); /* not measured: n/a, null */
    if (!rc) rc = mb_json(&b, os, load, blas);
    if (!rc) rc = hdd_outset_commit(os, err);
    hdd_outset_free(os);
    if (rc) return rc;
    mb_print(&b, load, blas);
    /* the results are written; a ccx that is installed but failed still fails the benchmark */
    if (b.have_ccx && !b.have_c)
        return hdd_error_set(err, HDD_ESOLVER, NULL, 0, "ccx failed (exit %d), see %s/ccx.log", b.rc.status, b.dir);
    return HDD_OK;
}
