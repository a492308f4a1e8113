/* bench_fe_modal.c: `bench modal`, the modal benchmark of issue 5.
 *
 * A square steel plate, 1 m x 1 m x 10 mm, clamped along x = 0, meshed with N x N S4
 * shells (default N = 120: 14,641 nodes, 87,120 free DOFs), 20 modes. The same deck is
 * solved by `hddyn modal` and, when it is installed, by CalculiX (`ccx`), each as a child
 * process whose wall time and peak resident memory (wait4's ru_maxrss) are measured the
 * same way. Accuracy: both are compared with converged values, the Richardson extrapolation
 * f_N + (f_N - f_{N/2}) / 3 of hddyn's own N and N/2 meshes (MITC4 converges as h^2; the
 * extrapolation lies just below Leissa's Ritz values, which are upper bounds, for the first
 * five modes: lambda = omega a^2 sqrt(rho t / D) = 3.492, 8.525, 21.43, 27.33, 31.11 for
 * nu = 0.3; Leissa, Vibration of Plates, NASA SP-160, 1969).
 *
 * usage: bench_fe_modal [--n N] [--modes K] [--hddyn PATH] [--ccx PATH|none] [--dir DIR]
 * Prints a table and the figures as key = value lines. Exit 0 when both runs succeed.
 */
#define _DEFAULT_SOURCE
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
        if (dir && chdir(dir) != 0) _exit(127);
        FILE *lf = freopen(log, "w", stdout);
        if (!lf || dup2(fileno(stdout), 2) < 0) _exit(127);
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

static run run_hddyn(const char *hddyn, const char *dir, const char *deck, int modes, const char *out, double *f,
                     int *nf)
{
    char mstr[16], deckp[4096], outp[4096], logp[4096], csv[4200];
    snprintf(mstr, sizeof mstr, "%d", modes);
    snprintf(deckp, sizeof deckp, "%s/%s", dir, deck);
    snprintf(outp, sizeof outp, "%s/%s", dir, out);
    snprintf(logp, sizeof logp, "%s/%s.log", dir, out);
    char *argv[] = {(char *)hddyn, "modal", deckp, "--modes", mstr, "--plots", "0", "--out", outp, "--quiet", NULL};
    run r = spawn(argv, NULL, logp);
    snprintf(csv, sizeof csv, "%s/frequencies.csv", outp);
    *nf = r.status == 0 ? read_hddyn(csv, f, MAXM) : -1;
    return r;
}

int main(int argc, char **argv)
{
    int n = 120, modes = 20;
    const char *hddyn = NULL, *ccx = "ccx", *dir = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--n") && i + 1 < argc)
            n = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--modes") && i + 1 < argc)
            modes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--hddyn") && i + 1 < argc)
            hddyn = argv[++i];
        else if (!strcmp(argv[i], "--ccx") && i + 1 < argc)
            ccx = argv[++i];
        else if (!strcmp(argv[i], "--dir") && i + 1 < argc)
            dir = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--n N] [--modes K] [--hddyn PATH] [--ccx PATH|none] [--dir DIR]\n", argv[0]);
            return 2;
        }
    }
    if (n < 4 || n > 1000 || n % 2 || modes < 5 || modes > MAXM) {
        fprintf(stderr, "bench_fe_modal: need an even N in 4..1000 and 5..%d modes\n", MAXM);
        return 2;
    }
    /* hddyn next to this program (build/bench_fe_modal -> build/hddyn) unless given */
    static char selfdir[4096], hpath[4200];
    if (!hddyn) {
        ssize_t len = readlink("/proc/self/exe", selfdir, sizeof selfdir - 1);
        if (len > 0) {
            selfdir[len] = '\0';
            char *slash = strrchr(selfdir, '/');
            if (slash) *slash = '\0';
            snprintf(hpath, sizeof hpath, "%s/hddyn", selfdir);
            hddyn = hpath;
        } else
            hddyn = "hddyn";
    }
    static char tmpl[] = "/tmp/hddyn_bench_modal_XXXXXX";
    if (!dir) {
        dir = mkdtemp(tmpl);
        if (!dir) {
            perror("mkdtemp");
            return 1;
        }
    } else if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        perror(dir);
        return 1;
    }
    char deck[4096], half[4096];
    snprintf(deck, sizeof deck, "%s/plate.inp", dir);
    snprintf(half, sizeof half, "%s/plate_half.inp", dir);
    if (write_deck(deck, n, modes) != 0 || write_deck(half, n / 2, modes) != 0) {
        fprintf(stderr, "bench_fe_modal: cannot write decks in %s\n", dir);
        return 1;
    }
    long ndof = 6L * (n + 1) * n;
    printf("bench modal: cantilever plate %d x %d S4 (%ld free DOFs), %d modes, decks in %s\n", n, n, ndof, modes, dir);

    double fh[MAXM], fhalf[MAXM], fc[MAXM];
    int nh = 0, nhalf = 0, nc = -1;
    run rh = run_hddyn(hddyn, dir, "plate.inp", modes, "hddyn", fh, &nh);
    if (rh.status != 0 || nh < modes) {
        fprintf(stderr, "bench_fe_modal: hddyn failed (exit %d), see %s/hddyn.log\n", rh.status, dir);
        return 1;
    }
    run rhalf = run_hddyn(hddyn, dir, "plate_half.inp", modes, "hddyn_half", fhalf, &nhalf);
    if (rhalf.status != 0 || nhalf < modes) {
        fprintf(stderr, "bench_fe_modal: hddyn (N/2) failed, see %s/hddyn_half.log\n", dir);
        return 1;
    }
    run rc = {0, 0, 0, -1};
    int have_ccx = strcmp(ccx, "none") != 0 && on_path(ccx);
    if (have_ccx) {
        char logp[4200], datp[4200];
        snprintf(logp, sizeof logp, "%s/ccx.log", dir);
        char *cargv[] = {(char *)ccx, "-i", "plate", NULL};
        rc = spawn(cargv, dir, logp);
        snprintf(datp, sizeof datp, "%s/plate.dat", dir);
        nc = rc.status == 0 ? read_ccx(datp, fc, MAXM) : -1;
        if (nc < modes) fprintf(stderr, "bench_fe_modal: ccx failed (exit %d), see %s\n", rc.status, logp);
    }
    double D = E * T * T * T / (12 * (1 - NU * NU)), scale = sqrt(D / (RHO * T)) / (2 * M_PI * A * A);
    const double leissa[5] = {3.492, 8.525, 21.43, 27.33, 31.11};
    printf("\n mode   converged_hz   hddyn_hz  err_%%   %s   leissa_ritz_hz (upper bounds)\n",
           have_ccx ? "  ccx_hz  err_%" : "");
    double eh = 0, ec = 0;
    for (int k = 0; k < modes; k++) {
        double ref = fh[k] + (fh[k] - fhalf[k]) / 3.0;
        double e1 = 100 * (fh[k] - ref) / ref;
        eh = fmax(eh, fabs(e1));
        printf(" %4d %13.5f %10.5f %+7.3f", k + 1, ref, fh[k], e1);
        if (nc >= modes) {
            double e2 = 100 * (fc[k] - ref) / ref;
            ec = fmax(ec, fabs(e2));
            printf("  %10.5f %+7.3f", fc[k], e2);
        }
        if (k < 5) printf("   %9.4f", leissa[k] * scale);
        printf("\n");
    }
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) < 1) load[0] = -1;
    printf("\nload_average_1min = %.2f (wall times are only comparable on an idle machine; CPU times less "
           "affected)\n",
           load[0]);
    printf("hddyn_wall_s = %.2f\nhddyn_cpu_s = %.2f\nhddyn_peak_rss_mb = %.1f\nhddyn_max_err_pct = %.4f\n", rh.wall_s,
           rh.cpu_s, rh.maxrss_mb, eh);
    printf("hddyn_half_wall_s = %.2f\n", rhalf.wall_s);
    if (nc >= modes) {
        printf("ccx_wall_s = %.2f\nccx_cpu_s = %.2f\nccx_peak_rss_mb = %.1f\nccx_max_err_pct = %.4f\n", rc.wall_s,
               rc.cpu_s, rc.maxrss_mb, ec);
        printf(
            "wall_ratio_hddyn_over_ccx = %.3f\ncpu_ratio_hddyn_over_ccx = %.3f\nmemory_ratio_hddyn_over_ccx = %.3f\n",
            rh.wall_s / rc.wall_s, rh.cpu_s / rc.cpu_s, rh.maxrss_mb / rc.maxrss_mb);
    } else {
        printf("ccx = %s\n", have_ccx ? "failed" : "not installed");
    }
    return (have_ccx && nc < modes) ? 1 : 0;
}
