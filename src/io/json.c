/* json.c: hdd_json_dumpf (io.h), the JSON writer of every summary hddyn writes. jansson
 * builds the tree; this writes it in jansson's JSON_INDENT(2) layout, but with the reals
 * written by hdd_fmt_real (fmt.c), because jansson writes every real with "%.17g"
 * (0.1 as 0.10000000000000001). Strings are escaped by jansson itself. */
#include <jansson.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/io.h"

static void indent(FILE *f, int depth)
{
    fputc('\n', f);
    for (int i = 0; i < depth; i++)
        fputs("  ", f);
}

static int put_string(FILE *f, const char *s)
{
    json_t *j = json_string(s);
    char *t = j ? json_dumps(j, JSON_ENCODE_ANY) : NULL;
    json_decref(j);
    if (!t) return HDD_ENOMEM;
    fputs(t, f);
    free(t);
    return HDD_OK;
}

/* A real as JSON: hdd_fmt_real's text, ".0" added to an integer value (so it reads back as
 * a real), the exponent as jansson writes it (no '+', no leading zeros: 1e-8, 1e16). */
static void put_real(FILE *f, double v)
{
    char b[40];
    hdd_fmt_real(b, sizeof b, v);
    if (!strpbrk(b, "0123456789")) { /* nan, inf */
        fputs("null", f);
        return;
    }
    char *e = strchr(b, 'e');
    if (!e) {
        fputs(b, f);
        if (!strchr(b, '.')) fputs(".0", f);
        return;
    }
    *e = '\0';
    const char *x = e + 1;
    int neg = *x == '-';
    if (*x == '-' || *x == '+') x++;
    while (x[0] == '0' && x[1])
        x++;
    fprintf(f, "%se%s%s", b, neg ? "-" : "", x);
}

static int dump(FILE *f, const json_t *v, int depth)
{
    int rc = HDD_OK;
    switch (json_typeof(v)) {
    case JSON_OBJECT: {
        if (json_object_size(v) == 0) {
            fputs("{}", f);
            break;
        }
        fputc('{', f);
        const char *key;
        json_t *val;
        size_t i = 0;
        json_object_foreach((json_t *)v, key, val)
        {
            if (i++) fputc(',', f);
            indent(f, depth + 1);
            if ((rc = put_string(f, key)) != HDD_OK) return rc;
            fputs(": ", f);
            if ((rc = dump(f, val, depth + 1)) != HDD_OK) return rc;
        }
        indent(f, depth);
        fputc('}', f);
        break;
    }
    case JSON_ARRAY: {
        size_t n = json_array_size(v);
        if (n == 0) {
            fputs("[]", f);
            break;
        }
        fputc('[', f);
        for (size_t i = 0; i < n; i++) {
            if (i) fputc(',', f);
            indent(f, depth + 1);
            if ((rc = dump(f, json_array_get(v, i), depth + 1)) != HDD_OK) return rc;
        }
        indent(f, depth);
        fputc(']', f);
        break;
    }
    case JSON_STRING:
        rc = put_string(f, json_string_value(v));
        break;
    case JSON_INTEGER:
        fprintf(f, "%" JSON_INTEGER_FORMAT, json_integer_value(v));
        break;
    case JSON_REAL:
        put_real(f, json_real_value(v));
        break;
    case JSON_TRUE:
        fputs("true", f);
        break;
    case JSON_FALSE:
        fputs("false", f);
        break;
    case JSON_NULL:
        fputs("null", f);
        break;
    }
    return rc;
}

int hdd_json_dumpf(const struct json_t *v, FILE *f)
{
    if (!v) return HDD_EINVAL;
    int rc = dump(f, v, 0);
    if (rc == HDD_OK && ferror(f)) rc = HDD_EIO;
    return rc;
}

int hdd_outset_write_json(hdd_outset *os, const char *name, const struct json_t *root, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, name, &f, err);
    if (rc) return rc;
    rc = hdd_json_dumpf(root, f);
    if (rc) return hdd_error_set(err, rc, name, 0, "JSON write failed");
    fputc('\n', f);
    return HDD_OK;
}
