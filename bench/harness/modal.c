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

static run run_hddyn(const char *hddyn, const char *dir, const char *deck, int modes, const char *out,
                     const char *plots, double *f, int *nf)
{
    char mstr[16], deckp[4096], outp[4096], logp[4096], csv[4200];
    snprintf(mstr, sizeof mstr, "%d", modes);
    snprintf(deckp, sizeof deckp, "%s/%s", dir, deck);
    snprintf(outp, sizeof outp, "%s/%s", dir, out);
    snprintf(logp, sizeof logp, "%s/%s.log", dir, out);
    char *argv[] = {(char *)hddyn, "modal", deckp, "--modes", mstr, "--plots",
                    (char *)plots, "--out", outp,  "--quiet", NULL};
    run r = spawn(argv, NULL, logp);
    snprintf(csv, sizeof csv, "%s/frequencies.csv", outp);
    *nf = r.status == 0 ? read_hddyn(csv, f, MAXM) : -1;
    return r;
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

int hdd_bench_modal(const hdd_bench_opts *o, hdd_error *err)
{
    const int quick = o->quick, n = quick ? 20 : 120, modes = quick ? 10 : 20;
    const char *ccx = "ccx";
    char hddyn[4096], dir[4096];
    if (hdd_bench_self_exe(hddyn, sizeof hddyn))
        return hdd_error_set(err, HDD_EIO, NULL, 0, "cannot find the hddyn executable");
    /* the result files are written atomically (hdd_outset), as every command's are; the decks
     * and the solvers' outputs go into the directory first */
    hdd_outset *os = NULL;
    int rc = hdd_bench_outset(o, "modal", dir, sizeof dir, &os, err);
    if (!rc) rc = hdd_io_mkdir_p(dir, NULL, err);
    char deck[4200], half[4200];
    snprintf(deck, sizeof deck, "%s/plate.inp", dir);
    snprintf(half, sizeof half, "%s/plate_half.inp", dir);
    if (!rc && (write_deck(deck, n, modes) != 0 || write_deck(half, n / 2, modes) != 0))
        rc = hdd_error_set(err, HDD_EIO, dir, 0, "cannot write the decks");
    if (rc) goto done;
    long ndof = 6L * (n + 1) * n;
    printf("bench modal: cantilever plate %d x %d S4 (%ld free DOFs), %d modes%s, in %s\n", n, n, ndof, modes,
           quick ? " (--quick: not the benchmark's size)" : "", dir);

    double fh[MAXM], fhalf[MAXM], fc[MAXM];
    int nh = 0, nhalf = 0, nc = -1;
    run rh = run_hddyn(hddyn, dir, "plate.inp", modes, "hddyn", "0", fh, &nh);
    if (rh.status != 0 || nh < modes) {
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "hddyn modal failed (exit %d), see %s/hddyn.log", rh.status, dir);
        goto done;
    }
    run rhalf = run_hddyn(hddyn, dir, "plate_half.inp", modes, "hddyn_half", "0", fhalf, &nhalf);
    if (rhalf.status != 0 || nhalf < modes) {
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "hddyn modal (N/2) failed, see %s/hddyn_half.log", dir);
        goto done;
    }
    /* a user's default run: the same solve with the six default mode plots (issue 12 item 19:
     * the plots must cost a small fraction of the solve) */
    double fp[MAXM];
    int np = 0;
    run rp = run_hddyn(hddyn, dir, "plate.inp", modes, "hddyn_plots", "6", fp, &np);
    if (rp.status != 0 || np < modes) {
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "hddyn modal with plots failed, see %s/hddyn_plots.log", dir);
        goto done;
    }
    const double plot_cpu = rp.cpu_s - rh.cpu_s, plot_frac = plot_cpu / rh.cpu_s;
    run rc_ccx = {0, 0, 0, -1};
    char ccx_log[4200];
    snprintf(ccx_log, sizeof ccx_log, "%s/ccx.log", dir);
    int have_ccx = on_path(ccx);
    if (have_ccx) {
        char datp[4200];
        char *cargv[] = {(char *)ccx, "-i", "plate", NULL};
        rc_ccx = spawn(cargv, dir, ccx_log);
        snprintf(datp, sizeof datp, "%s/plate.dat", dir);
        nc = rc_ccx.status == 0 ? read_ccx(datp, fc, MAXM) : -1;
    }
    const int have_c = nc >= modes;
    double eh, ec;
    if ((rc = write_table(os, fh, fhalf, fc, modes, have_c, &eh, &ec, err))) goto done;
    const double load = hdd_bench_loadavg(); /* not measured: n/a, null */
    char fl[2][32];
    FILE *js;
    if ((rc = hdd_outset_fopen(os, "bench_modal.json", &js, err))) goto done;
    fprintf(js, "{\n  \"n\": %d,\n  \"free_dofs\": %ld,\n  \"modes\": %d,\n  \"quick\": %s,\n", n, ndof, modes,
            quick ? "true" : "false");
    fprintf(js, "  \"load_average_1min\": %s,\n", hdd_bench_figure(fl[0], sizeof fl[0], "%.2f", load, 1));
    char blas[512];
    hdd_blas_describe(blas, sizeof blas);
    write_blas(js, blas);
    fprintf(js, "  \"hddyn\": {\"wall_s\": %.3f, \"cpu_s\": %.3f, \"peak_rss_mb\": %.1f, \"max_err_pct\": %.5f}",
            rh.wall_s, rh.cpu_s, rh.maxrss_mb, eh);
    fprintf(js,
            ",\n  \"hddyn_default_plots\": {\"wall_s\": %.3f, \"cpu_s\": %.3f, \"plots\": 6, "
            "\"plot_cpu_s\": %.3f, \"plot_cpu_fraction_of_solve\": %.4f}",
            rp.wall_s, rp.cpu_s, plot_cpu, plot_frac);
    if (have_c)
        fprintf(js,
                ",\n  \"ccx\": {\"wall_s\": %.3f, \"cpu_s\": %.3f, \"peak_rss_mb\": %.1f, \"max_err_pct\": %.5f}\n}\n",
                rc_ccx.wall_s, rc_ccx.cpu_s, rc_ccx.maxrss_mb, ec);
    else
        fprintf(js, ",\n  \"ccx\": null\n}\n");
    if ((rc = hdd_outset_commit(os, err))) goto done;
    printf("\nload average %s (wall times compare only on an idle machine; CPU times are less affected)\n",
           hdd_bench_figure(fl[1], sizeof fl[1], "%.2f", load, 0));
    printf("BLAS (hddyn and ccx): %s\n", blas);
    printf("hddyn: wall %.2f s, CPU %.2f s, peak RSS %.1f MB, max error %.4f %%\n", rh.wall_s, rh.cpu_s, rh.maxrss_mb,
           eh);
    printf("hddyn with its 6 default mode plots: wall %.2f s, CPU %.2f s; the plots cost %.2f CPU-s, %.1f %% of the "
           "solve\n",
           rp.wall_s, rp.cpu_s, plot_cpu, 100 * plot_frac);
    if (have_c) {
        printf("ccx:   wall %.2f s, CPU %.2f s, peak RSS %.1f MB, max error %.4f %%\n", rc_ccx.wall_s, rc_ccx.cpu_s,
               rc_ccx.maxrss_mb, ec);
        printf("hddyn / ccx: wall %.3f, CPU %.3f, memory %.3f\n", rh.wall_s / rc_ccx.wall_s, rh.cpu_s / rc_ccx.cpu_s,
               rh.maxrss_mb / rc_ccx.maxrss_mb);
    } else {
        printf("ccx: %s\n", have_ccx ? "failed" : "not installed (scripts/install-deps --test)");
    }
    /* the results are written; a ccx that is installed but failed still fails the benchmark */
    if (have_ccx && !have_c)
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "ccx failed (exit %d), see %s", rc_ccx.status, ccx_log);
done:
    hdd_outset_free(os);
    return rc;
}
