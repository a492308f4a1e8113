/* manifest.c: the sweep identity (model, metrics, plan, base scenario) and DIR/sweep.json,
 * which records it so that --resume can refuse a directory holding a different sweep. The
 * identity is compared as text, not only by its hash, so a hash collision cannot merge two
 * sweeps; the hash (fingerprint) tags the journals. */
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "hddyn/sweep.h"

#define MANIFEST "sweep.json"

int hdd_sweep_identity(const hdd_sweep_plan *p, const hdd_sweep_model *m, const char *base, char **out, hdd_error *err)
{
    *out = NULL;
    size_t len = 64 + strlen(m->name) + strlen(hdd_sweep_plan_describe(p)) + strlen(base);
    for (size_t k = 0; k < m->nmetrics; k++)
        len += strlen(m->metrics[k].name) + 1;
    char *s = hdd_mem_malloc(hdd_error_allocator(err), len);
    if (!s) return hdd_error_nomem(err);
    size_t at = (size_t)snprintf(s, len, "hddyn-sweep 1\nmodel %s\nmetrics ", m->name);
    for (size_t k = 0; k < m->nmetrics; k++)
        at += (size_t)snprintf(s + at, len - at, "%s%s", k ? "," : "", m->metrics[k].name);
    snprintf(s + at, len - at, "\n%sbase:\n%s", hdd_sweep_plan_describe(p), base);
    *out = s;
    return HDD_OK;
}

typedef struct manifest_ctx {
    const char *identity;
    size_t npoints;
} manifest_ctx;

static int write_manifest(FILE *f, void *ud)
{
    const manifest_ctx *c = ud;
    char fp[32];
    snprintf(fp, sizeof fp, "%016llx",
             (unsigned long long)hdd_sweep_hash(c->identity, strlen(c->identity), HDD_SWEEP_HASH_INIT));
    json_t *o = json_pack("{s:s, s:i, s:s, s:I, s:s}", "format", "hddyn-sweep", "version", 1, "fingerprint", fp,
                          "npoints", (json_int_t)c->npoints, "identity", c->identity);
    if (!o) return HDD_ENOMEM;
    int rc = hdd_json_dumpf(o, f) == 0 ? HDD_OK : HDD_EIO;
    fputc('\n', f);
    json_decref(o);
    return rc;
}

int hdd_sweep_manifest_write(const char *dir, const char *identity, size_t npoints, hdd_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, MANIFEST);
    manifest_ctx c = {identity, npoints};
    return hdd_write_atomic(path, write_manifest, &c, err);
}

int hdd_sweep_manifest_check(const char *dir, const char *identity, int *present, hdd_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, MANIFEST);
    *present = 0;
    if (access(path, F_OK) != 0) {
        if (errno == ENOENT) return HDD_OK;
        return hdd_error_set(err, HDD_EIO, path, 0, "cannot access: %s", strerror(errno));
    }
    *present = 1;
    json_error_t je;
    json_t *o = json_load_file(path, 0, &je);
    if (!o) return hdd_error_set(err, HDD_EPARSE, path, je.line, "not a sweep manifest: %s", je.text);
    const char *fmt = json_string_value(json_object_get(o, "format"));
    const char *id = json_string_value(json_object_get(o, "identity"));
    int rc = HDD_OK;
    if (!fmt || strcmp(fmt, "hddyn-sweep") != 0 || !id)
        rc = hdd_error_set(err, HDD_EPARSE, path, 0, "not a sweep manifest");
    else if (strcmp(id, identity) != 0) {
        /* name the first line that differs, to tell the user what changed */
        const char *a = id, *b = identity;
        while (*a && *a == *b)
            a++, b++;
        while (a > id && a[-1] != '\n')
            a--;
        const char *ea = strchr(a, '\n');
        int la = ea ? (int)(ea - a) : (int)strlen(a);
        rc = hdd_error_set(
            err, HDD_EPARSE, path, 0,
            "%s holds a different sweep (it has \"%.*s\"): resume it with its own settings, or use another --out", dir,
            la, a);
    }
    json_decref(o);
    return rc;
}
