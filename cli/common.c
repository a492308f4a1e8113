/* common.c: argument handling shared by the subcommands (see cli.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* --out DIR that cannot be made or written (a parent is a file, no such parent, read-only,
 * no permission): bad usage (2), said before any analysis runs. hdd_outset_create makes
 * these checks and leaves nothing behind. */
static int out_dir_check(const char *cmd, const char *dir)
{
    if (!dir[0]) {
        fprintf(stderr, "hddyn %s: --out needs a directory\n", cmd);
        return 2;
    }
    hdd_error err;
    hdd_error_clear(&err);
    hdd_outset *os = NULL;
    if (hdd_outset_create(dir, &os, &err)) return hdd_cli_report(cmd, &err);
    hdd_outset_free(os);
    return 0;
}

static int in_list(const char *const *list, const char *s)
{
    if (!list) return 0;
    for (size_t i = 0; list[i]; i++)
        if (strcmp(list[i], s) == 0) return 1;
    return 0;
}

int hdd_cli_parse(int argc, char **argv, const char *const *valued, const char *const *flags, hdd_cli_opts *opts)
{
    memset(opts, 0, sizeof *opts);
    const char *cmd = argv[0];
    opts->sets = calloc((size_t)argc + 1, sizeof(char *));
    opts->rest = calloc(2 * (size_t)argc + 1, sizeof(char *));
    if (!opts->sets || !opts->rest) {
        fprintf(stderr, "hddyn %s: out of memory\n", cmd);
        return 1;
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        char name[64];
        const char *inline_val = NULL;
        if (strncmp(a, "--", 2) == 0) {
            const char *eq = strchr(a, '=');
            size_t nl = eq ? (size_t)(eq - a) : strlen(a);
            if (nl >= sizeof name) nl = sizeof name - 1;
            memcpy(name, a, nl);
            name[nl] = '\0';
            if (eq && strcmp(name, "--set") != 0) inline_val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", a);
        }
        if (strcmp(a, "--set") == 0 || strcmp(a, "-s") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "hddyn %s: --set needs section.key=value\n", cmd);
                return 2;
            }
            opts->sets[opts->nsets++] = argv[++i];
        } else if (strncmp(a, "--set=", 6) == 0) {
            opts->sets[opts->nsets++] = a + 6;
        } else if (strcmp(name, "--out") == 0 || strcmp(name, "-o") == 0) {
            if (inline_val) opts->out_dir = inline_val;
            else if (i + 1 < argc) opts->out_dir = argv[++i];
            else {
                fprintf(stderr, "hddyn %s: --out needs a directory\n", cmd);
                return 2;
            }
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            opts->quiet = 1;
        } else if (in_list(valued, name)) {
            const char *v = inline_val;
            if (!v) {
                if (i + 1 >= argc) {
                    fprintf(stderr, "hddyn %s: %s needs a value\n", cmd, name);
                    return 2;
                }
                v = argv[++i];
            }
            size_t k = 0;
            while (strcmp(valued[k], name) != 0) k++;
            opts->rest[opts->nrest++] = (char *)valued[k];
            opts->rest[opts->nrest++] = (char *)v;
        } else if (in_list(flags, a)) {
            opts->rest[opts->nrest++] = argv[i];
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "hddyn %s: unknown option '%s' (try: hddyn help %s)\n", cmd, a, cmd);
            return 2;
        } else if (!opts->file) {
            opts->file = a;
        } else {
            fprintf(stderr, "hddyn %s: unexpected argument '%s' (one input file only)\n", cmd, a);
            return 2;
        }
    }
    return opts->out_dir ? out_dir_check(cmd, opts->out_dir) : 0;
}

void hdd_cli_opts_free(hdd_cli_opts *opts)
{
    free(opts->sets);
    free(opts->rest);
    memset(opts, 0, sizeof *opts);
}

const char *hdd_cli_opt(const hdd_cli_opts *opts, const char *name)
{
    const char *v = NULL;
    for (size_t i = 0; i + 1 < opts->nrest; i++)
        if (strcmp(opts->rest[i], name) == 0) v = opts->rest[++i];
    return v;
}

int hdd_cli_flag(const hdd_cli_opts *opts, const char *name)
{
    for (size_t i = 0; i < opts->nrest; i++)
        if (strcmp(opts->rest[i], name) == 0) return 1;
    return 0;
}

void hdd_cli_note_blas_threads(const char *cmd, int threads)
{
    if (threads == 1 || hdd_blas_thread_safe()) return;
    char blas[512];
    hdd_blas_describe(blas, sizeof blas);
    fprintf(stderr,
            "hddyn %s: note: the BLAS is OpenBLAS's sequential build, which is not safe to call from several "
            "threads (%s); running on 1 thread. A threaded build is safe: apt-get install libopenblas0-pthread, or "
            "update-alternatives --config libblas.so.3-x86_64-linux-gnu\n",
            cmd, blas);
}

void hdd_cli_print_warnings(const char *cmd, const hdd_scenario *sc)
{
    size_t n = sc ? hdd_scenario_warnings(sc, NULL, 0) : 0;
    const char **w = n ? calloc(n, sizeof *w) : NULL;
    if (!w) return;
    hdd_scenario_warnings(sc, w, n);
    for (size_t i = 0; i < n; i++) fprintf(stderr, "hddyn %s: warning: %s\n", cmd, w[i]);
    free(w);
}

int hdd_cli_report(const char *cmd, const hdd_error *err)
{
    char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 64];
    hdd_error_format(err, buf, sizeof buf);
    /* a library message that names its module ("actuator: state not finite") is not
     * prefixed twice when the command has the module's name ("hddyn actuator: ...") */
    const char *msg = buf;
    const size_t cl = strlen(cmd);
    if (strncmp(msg, cmd, cl) == 0 && msg[cl] == ':' && msg[cl + 1] == ' ') msg += cl + 2;
    fprintf(stderr, "hddyn %s: %s\n", cmd, msg);
    return hdd_status_exit_code(err->code ? err->code : HDD_EIO);
}

int hdd_cli_load_scenario(hdd_scenario *sc, const hdd_cli_opts *opts, const char *cmd)
{
    hdd_error err;
    hdd_error_clear(&err);
    if (opts->file && hdd_scenario_load_file(sc, opts->file, &err) != HDD_OK) return hdd_cli_report(cmd, &err);
    for (size_t i = 0; i < opts->nsets; i++)
        if (hdd_scenario_set(sc, opts->sets[i], &err) != HDD_OK) return hdd_cli_report(cmd, &err);
    return 0;
}
