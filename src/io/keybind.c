/* keybind.c: keys bound to the members of a struct (see io.h): the key table's default strings
 * as the C API's defaults, and a scenario's values into the struct in one call. */
#include <limits.h>
#include <string.h>

#include "key_internal.h"

static const hdd_key_spec *find(const hdd_key_spec *specs, size_t n, const char *section, const char *key)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(specs[i].section, section) == 0 && strcmp(specs[i].key, key) == 0) return &specs[i];
    return NULL;
}

/* Why binding b does not fit spec s (NULL: it fits). */
static const char *misfit(const hdd_key_spec *s, const hdd_key_bind *b)
{
    if (!s) return "the key is not in the table";
    switch (b->field) {
    case HDD_FIELD_DOUBLE:
        if (s->type != HDD_KEY_REAL && s->type != HDD_KEY_INT) return "a double member takes a REAL or INT key";
        return b->size == sizeof(double) ? NULL : "the member is not a double";
    case HDD_FIELD_SIZE:
        if (s->type != HDD_KEY_INT || !(s->min >= 0)) return "a size_t member takes an INT key whose range is >= 0";
        return b->size == sizeof(size_t) ? NULL : "the member is not a size_t";
    case HDD_FIELD_INT:
        if (s->type != HDD_KEY_INT && s->type != HDD_KEY_BOOL && s->type != HDD_KEY_ENUM)
            return "an int member takes an INT, BOOL or ENUM key";
        if (s->type == HDD_KEY_INT && !(s->min >= INT_MIN && s->max <= INT_MAX)) return "the key's range exceeds int";
        return b->size == sizeof(int) ? NULL : "the member is not an int";
    }
    return "unknown field kind";
}

/* Stores x (a value of the key, within its range) into the member of b. */
static void store(const hdd_key_bind *b, double x, void *obj)
{
    unsigned char *m = (unsigned char *)obj + b->offset;
    if (b->field == HDD_FIELD_DOUBLE) {
        memcpy(m, &x, sizeof x);
    } else if (b->field == HDD_FIELD_SIZE) {
        const size_t v = (size_t)x;
        memcpy(m, &v, sizeof v);
    } else {
        const int v = (int)x;
        memcpy(m, &v, sizeof v);
    }
}

static int fail(hdd_error *err, size_t i, const hdd_key_bind *b, const char *why)
{
    return hdd_error_set(err, HDD_EINVAL, NULL, 0, "binding %zu (%s.%s): %s", i + 1, b->section, b->key, why);
}

int hdd_key_bind_check(const hdd_key_spec *specs, size_t nspecs, const hdd_key_bind *b, size_t nb, hdd_error *err)
{
    for (size_t i = 0; i < nb; i++) {
        const hdd_key_spec *s = find(specs, nspecs, b[i].section, b[i].key);
        const char *why = misfit(s, &b[i]);
        if (why) return fail(err, i, &b[i], why);
        for (size_t j = 0; j < i; j++)
            if (b[j].offset == b[i].offset) return fail(err, i, &b[i], "another binding sets the member");
        double x;
        char msg[256];
        if (s->def && key_parse_scalar(s, s->def, &x, msg, sizeof msg)) return fail(err, i, &b[i], msg);
    }
    return HDD_OK;
}

void hdd_key_defaults(const hdd_key_spec *specs, size_t nspecs, const hdd_key_bind *b, size_t nb, void *obj)
{
    for (size_t i = 0; i < nb; i++) {
        const hdd_key_spec *s = find(specs, nspecs, b[i].section, b[i].key);
        double x;
        char msg[256];
        if (misfit(s, &b[i]) || !s->def || key_parse_scalar(s, s->def, &x, msg, sizeof msg)) continue;
        store(&b[i], x, obj);
    }
}

int hdd_scenario_bind(const hdd_scenario *sc, const hdd_key_bind *b, size_t nb, void *obj, hdd_error *err)
{
    size_t nspecs;
    const hdd_key_spec *specs = key_scenario_specs(sc, &nspecs);
    for (size_t i = 0; i < nb; i++) {
        const hdd_key_spec *s = find(specs, nspecs, b[i].section, b[i].key);
        const char *why = misfit(s, &b[i]);
        if (why) return fail(err, i, &b[i], why);
        double x;
        if (key_scenario_value(sc, (size_t)(s - specs), &x)) store(&b[i], x, obj);
    }
    return HDD_OK;
}
