/* common.c: helpers shared by the benchmarks (harness.h). */
#define _DEFAULT_SOURCE /* readlink, mkdtemp, getloadavg */
#include "harness.h"

#include <jansson.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *hdd_bench_figure(char *buf, size_t len, const char *fmt, double v, int json)
{
    if (isfinite(v))
        snprintf(buf, len, fmt, v);
    else
        snprintf(buf, len, "%s", json ? "null" : "n/a");
    return buf;
}

double hdd_bench_median(double *v, size_t n)
{
    for (size_t i = 1; i < n; i++) /* insertion sort: a benchmark's few repetitions */
        for (size_t j = i; j > 0 && v[j - 1] > v[j]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    if (!n) return NAN;
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double hdd_bench_clock_s(clockid_t c)
{
    struct timespec t;
    clock_gettime(c, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double hdd_bench_loadavg(void)
{
    double l[3];
    return getloadavg(l, 3) < 1 ? NAN : l[0];
}

int hdd_bench_tmpdir(char *buf, size_t len, hdd_error *err)
{
    const char *td = getenv("TMPDIR");
    if ((size_t)snprintf(buf, len, "%s/hddyn-bench-XXXXXX", td && td[0] ? td : "/tmp") < len && mkdtemp(buf))
        return HDD_OK;
    return hdd_error_set(err, HDD_EIO, NULL, 0, "cannot create a temporary directory");
}

int hdd_bench_self_exe(char *buf, size_t len)
{
    if (!buf || len < 2) return -1;
    ssize_t n = readlink("/proc/self/exe", buf, len - 1);
    if (n <= 0 || (size_t)n >= len - 1) return -1; /* error, or possibly truncated */
    buf[n] = '\0';
    return 0;
}

int hdd_bench_beside_exe(const char *rel, char *buf, size_t len)
{
    char exe[4096];
    if (hdd_bench_self_exe(exe, sizeof exe)) return -1;
    char *slash = strrchr(exe, '/');
    if (!slash) return -1;
    *slash = '\0';
    if ((size_t)snprintf(buf, len, "%s/../%s", exe, rel) >= len) return -1;
    return access(buf, R_OK) == 0 ? 0 : -1;
}

int hdd_bench_have_scipy(void)
{
    return system("/usr/bin/python3 -c 'import numpy, scipy' 2>/dev/null") == 0;
}

int hdd_bench_python(const char *env, const char *script, const char *const *args, size_t nargs,
                     const char *result_json, double *cpu)
{
    char cmd[32768];
    size_t len = (size_t)snprintf(cmd, sizeof cmd, "%s%s/usr/bin/python3 '%s'", env, env[0] ? " " : "", script);
    for (size_t i = 0; i < nargs && len < sizeof cmd; i++)
        len += (size_t)snprintf(cmd + len, sizeof cmd - len, " '%s'", args[i]);
    if (len >= sizeof cmd || system(cmd) != 0) return -1;
    json_t *j = json_load_file(result_json, 0, NULL);
    json_t *c = j ? json_object_get(j, "cpu_s") : NULL;
    int rc = json_is_number(c) ? 0 : -1;
    if (!rc) *cpu = json_number_value(c);
    json_decref(j);
    return rc;
}

int hdd_bench_write_raw(const char *path, const double *v, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    size_t w = fwrite(v, sizeof(double), n, f);
    return (fclose(f) == 0 && w == n) ? 0 : -1;
}

int hdd_bench_read_raw(const char *path, double *v, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    size_t r = fread(v, sizeof(double), n, f);
    fclose(f);
    return r == n ? 0 : -1;
}

int hdd_bench_outset(const hdd_bench_opts *o, const char *name, char *dir, size_t len, hdd_outset **os, hdd_error *err)
{
    if ((size_t)snprintf(dir, len, "%s/%s", o->out_dir, name) >= len)
        return hdd_error_set(err, HDD_ELIMIT, o->out_dir, 0, "path too long");
    return hdd_outset_create(dir, os, err);
}

int hdd_bench_commit(hdd_outset *os, const char *files, hdd_error *err)
{
    int rc = hdd_outset_commit(os, err);
    if (!rc)
        printf("  results in %s/%s%s%s\n", hdd_outset_dir(os), files ? " (" : "", files ? files : "", files ? ")" : "");
    return rc;
}
