/* scenario.c: INI scenario binding (see io.h). Files are read with libinih through
 * ini_parse_stream and a line reader of ours, so that every key knows the line it came from
 * (Debian's inih is built without INI_HANDLER_LINENO). Values are validated against the
 * command's hdd_key_spec table at the moment they are read. */
#include "hddyn/io.h"
#include "key_internal.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct entry {
    hdd_key_source src;
    double *vals;
    size_t n;
    char *text;
    const char *file; /* points into scenario's file list, "--set" or "default" */
    long line;
    char *warn;       /* plausibility warning of this value, or NULL */
} entry;

struct hdd_scenario {
    hdd_allocator alloc; /* the creating context's: the struct, its entries and lists */
    const hdd_key_spec *specs;
    size_t nspecs;
    entry *e;
    char **files; /* paths of loaded files (owned) */
    size_t nfiles;
    hdd_key_spec *own_specs; /* hdd_scenario_create_families: the expanded table (owned) */
    char **own_names;        /* its instance section names (owned) */
    size_t nown_names;
};

static const char SRC_SET[] = "--set";
static const char SRC_DEFAULT[] = "default";

static long find_spec(const hdd_scenario *sc, const char *section, const char *key)
{
    for (size_t i = 0; i < sc->nspecs; i++)
        if (strcmp(sc->specs[i].section, section) == 0 && strcmp(sc->specs[i].key, key) == 0) return (long)i;
    return -1;
}

int hdd_parse_real(const char *text, double *v)
{
    while (isspace((unsigned char)*text)) text++;
    if (*text == '\0') return HDD_EPARSE;
    char *end = NULL;
    errno = 0;
    double x = strtod(text, &end);
    if (end == text) return HDD_EPARSE;
    while (isspace((unsigned char)*end)) end++;
    if (*end != '\0') return HDD_EPARSE;
    if (!isfinite(x) || errno == ERANGE) return HDD_EPARSE;
    *v = x;
    return HDD_OK;
}

int hdd_parse_unsigned(const char *text, unsigned long long max, unsigned long long *v)
{
    if (!text || *text == '\0') return HDD_EPARSE;
    for (const char *c = text; *c; c++)
        if (*c < '0' || *c > '9') return HDD_EPARSE;
    errno = 0;
    unsigned long long x = strtoull(text, NULL, 10);
    if (errno == ERANGE || x > max) return HDD_ELIMIT;
    *v = x;
    return HDD_OK;
}

static void entry_clear(const hdd_allocator *a, entry *en)
{
    HDD_MEM_FREE_ALL(a, en->vals, en->text, en->warn);
    memset(en, 0, sizeof *en);
}

static void trim_copy(char *dst, size_t len, const char *src)
{
    while (isspace((unsigned char)*src)) src++;
    snprintf(dst, len, "%s", src);
    size_t n = strlen(dst);
    while (n > 0 && isspace((unsigned char)dst[n - 1])) dst[--n] = '\0';
}

/* A fresh copy of src without leading and trailing white space (NULL when out of memory). */
static char *trim_dup(const hdd_allocator *a, const char *src)
{
    while (isspace((unsigned char)*src)) src++;
    size_t n = strlen(src);
    while (n > 0 && isspace((unsigned char)src[n - 1])) n--;
    char *d = hdd_mem_malloc(a, n + 1);
    if (!d) return NULL;
    memcpy(d, src, n);
    d[n] = '\0';
    return d;
}

/* Messages quote a value with "%.*s%s", QUOTE(v): at most QUOTE_MAX characters of it, then
 * "..." when it is longer, so a long value is visibly elided and never cut silently. */
#define QUOTE_MAX 160
#define QUOTE(v) (strlen(v) > QUOTE_MAX ? QUOTE_MAX : (int)strlen(v)), (v), (strlen(v) > QUOTE_MAX ? "..." : "")

static int range_ok(const hdd_key_spec *s, double x)
{
    if (s->flags & HDD_KEY_MIN_OPEN) {
        if (!(x > s->min)) return 0;
    } else if (!(x >= s->min))
        return 0;
    if (s->flags & HDD_KEY_MAX_OPEN) {
        if (!(x < s->max)) return 0;
    } else if (!(x <= s->max))
        return 0;
    return 1;
}

static void describe_range(const hdd_key_spec *s, char *buf, size_t len)
{
    char lo[64] = "", hi[64] = "";
    if (isfinite(s->min)) snprintf(lo, sizeof lo, "%s %g", (s->flags & HDD_KEY_MIN_OPEN) ? ">" : ">=", s->min);
    if (isfinite(s->max)) snprintf(hi, sizeof hi, "%s %g", (s->flags & HDD_KEY_MAX_OPEN) ? "<" : "<=", s->max);
    if (lo[0] && hi[0]) snprintf(buf, len, "%s and %s", lo, hi);
    else if (lo[0]) snprintf(buf, len, "%s", lo);
    else if (hi[0]) snprintf(buf, len, "%s", hi);
    else snprintf(buf, len, "any finite number");
}

int key_parse_scalar(const hdd_key_spec *s, const char *buf, double *x, char *why, size_t whylen)
{
    switch (s->type) {
    case HDD_KEY_REAL:
    case HDD_KEY_INT:
        if (hdd_parse_real(buf, x) != HDD_OK) {
            snprintf(why, whylen, "'%.*s%s' is not a finite number", QUOTE(buf));
            return HDD_EPARSE;
        }
        if (s->type == HDD_KEY_INT && (*x != floor(*x) || fabs(*x) > 9.0e15)) {
            snprintf(why, whylen, "'%.*s%s' is not an integer", QUOTE(buf));
            return HDD_EPARSE;
        }
        if (!range_ok(s, *x)) {
            char r[160];
            describe_range(s, r, sizeof r);
            snprintf(why, whylen, "%.*s%s is out of range (must be %s)", QUOTE(buf), r);
            return HDD_EPARSE;
        }
        return HDD_OK;
    case HDD_KEY_BOOL:
        if (!strcasecmp(buf, "true") || !strcasecmp(buf, "yes") || !strcasecmp(buf, "on") || !strcmp(buf, "1")) *x = 1;
        else if (!strcasecmp(buf, "false") || !strcasecmp(buf, "no") || !strcasecmp(buf, "off") || !strcmp(buf, "0"))
            *x = 0;
        else {
            snprintf(why, whylen, "'%.*s%s' is not a boolean (true/false)", QUOTE(buf));
            return HDD_EPARSE;
        }
        return HDD_OK;
    case HDD_KEY_ENUM: {
        const char *c = s->choices ? s->choices : "";
        size_t len = strlen(buf);
        for (int idx = 0; *c; idx++) {
            const char *bar = strchr(c, '|');
            size_t wl = bar ? (size_t)(bar - c) : strlen(c);
            if (wl == len && strncmp(c, buf, len) == 0) {
                *x = idx;
                return HDD_OK;
            }
            if (!bar) break;
            c = bar + 1;
        }
        snprintf(why, whylen, "'%.*s%s' is not one of %s", QUOTE(buf), s->choices ? s->choices : "(none)");
        return HDD_EPARSE;
    }
    default:
        snprintf(why, whylen, "internal: a %s key has no single number", s->type == HDD_KEY_TEXT ? "text" : "list");
        return HDD_EINVAL;
    }
}

/* Makes x the entry's one value. Returns 0, or -1 when out of memory. */
static int store_one(const hdd_allocator *a, entry *out, double x)
{
    out->vals = hdd_mem_malloc(a, sizeof(double));
    if (!out->vals) return -1;
    out->vals[0] = x;
    out->n = 1;
    return 0;
}

/* Parses buf (trimmed, modified: list items are cut at their commas) for spec s into the
 * zeroed entry out, which takes a copy of buf as its text. On failure `why` says what is wrong
 * and *bad_item (if not NULL) is the 0-based index of the list item at fault, or SIZE_MAX. */
static int parse_trimmed(const hdd_allocator *a, const hdd_key_spec *s, char *buf, entry *out, char *why, size_t whylen,
                         size_t *bad_item)
{
    if (bad_item) *bad_item = SIZE_MAX;
    if (buf[0] == '\0') {
        snprintf(why, whylen, "empty value");
        return HDD_EPARSE;
    }
    out->text = hdd_mem_strdup(a, buf);
    if (!out->text) goto nomem; /* nomem says why: the caller quotes it */
    switch (s->type) {
    case HDD_KEY_REAL:
    case HDD_KEY_INT:
    case HDD_KEY_BOOL:
    case HDD_KEY_ENUM: {
        double x;
        if (key_parse_scalar(s, buf, &x, why, whylen)) goto fail;
        if (store_one(a, out, x)) goto nomem;
        return HDD_OK;
    }
    case HDD_KEY_REAL_LIST: {
        size_t cap = 1;
        for (const char *p = buf; *p; p++)
            if (*p == ',') cap++;
        out->vals = hdd_mem_malloc(a, cap * sizeof(double));
        if (!out->vals) goto nomem;
        size_t k = 0;
        /* strtok_r would skip empty items; walk by hand to reject "1,,2" */
        char *p = buf;
        for (;;) {
            char *comma = strchr(p, ',');
            if (comma) *comma = '\0';
            double x;
            if (hdd_parse_real(p, &x) != HDD_OK) {
                char *item = trim_dup(a, p);
                if (!item) goto nomem;
                snprintf(why, whylen, "item %zu of the list, '%.*s%s', is not a finite number", k + 1, QUOTE(item));
                hdd_mem_free(a, item);
                if (bad_item) *bad_item = k;
                goto fail;
            }
            if (!range_ok(s, x)) {
                char r[160];
                describe_range(s, r, sizeof r);
                snprintf(why, whylen, "item %zu of the list, %g, is out of range (must be %s)", k + 1, x, r);
                if (bad_item) *bad_item = k;
                goto fail;
            }
            out->vals[k++] = x;
            if (!comma) break;
            p = comma + 1;
        }
        out->n = k;
        return HDD_OK;
    }
    case HDD_KEY_TEXT:
        if (store_one(a, out, 0)) goto nomem;
        return HDD_OK;
    }
    snprintf(why, whylen, "internal: unknown key type");
fail:
    entry_clear(a, out);
    return HDD_EPARSE;
nomem:
    entry_clear(a, out);
    snprintf(why, whylen, "out of memory");
    return HDD_ENOMEM;
}

/* Parses `value` for spec s into a fresh entry. On failure writes the reason into why. */
static int parse_value(const hdd_allocator *a, const hdd_key_spec *s, const char *value, entry *out, char *why, size_t whylen,
                       size_t *bad_item)
{
    if (bad_item) *bad_item = SIZE_MAX;
    memset(out, 0, sizeof *out);
    char *buf = trim_dup(a, value);
    if (!buf) {
        snprintf(why, whylen, "out of memory");
        return HDD_ENOMEM;
    }
    int rc = parse_trimmed(a, s, buf, out, why, whylen, bad_item);
    hdd_mem_free(a, buf);
    return rc;
}

void hdd_scenario_free(hdd_scenario *sc)
{
    if (!sc) return;
    if (sc->e)
        for (size_t i = 0; i < sc->nspecs; i++) entry_clear(&sc->alloc, &sc->e[i]);
    hdd_mem_free(&sc->alloc, sc->e);
    hdd_mem_free_strings(&sc->alloc, sc->files, sc->nfiles);
    hdd_mem_free(&sc->alloc, sc->own_specs);
    hdd_mem_free_strings(&sc->alloc, sc->own_names, sc->nown_names);
    const hdd_allocator a = sc->alloc;
    hdd_mem_free(&a, sc);
}

int hdd_scenario_create(const hdd_key_spec *specs, size_t n, hdd_scenario **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_scenario *sc = hdd_mem_calloc(a, 1, sizeof *sc);
    if (!sc) return hdd_error_nomem(err);
    sc->alloc = *a;
    sc->specs = specs;
    sc->nspecs = n;
    sc->e = hdd_mem_calloc(a, n ? n : 1, sizeof(entry));
    if (!sc->e) {
        hdd_scenario_free(sc);
        return hdd_error_nomem(err);
    }
    for (size_t i = 0; i < n; i++) {
        if (!specs[i].def) continue;
        char why[512];
        int rc = parse_value(&sc->alloc, &specs[i], specs[i].def, &sc->e[i], why, sizeof why, NULL);
        if (rc != HDD_OK) {
            hdd_scenario_free(sc);
            return hdd_error_set(err, rc == HDD_ENOMEM ? HDD_ENOMEM : HDD_EINVAL, NULL, 0,
                                 "internal: default of %s.%s: %s", specs[i].section, specs[i].key, why);
        }
        sc->e[i].src = HDD_SRC_DEFAULT;
        sc->e[i].file = SRC_DEFAULT;
    }
    *out = sc;
    return HDD_OK;
}

/* The plausibility warning of a value just parsed for spec s (NULL when it is plausible or the
 * key has no range): "file:line: [sec] key = v unit is far outside ..." or "--set sec.key=v: ...". */
static char *plausibility(const hdd_allocator *a, const hdd_key_spec *s, const entry *ne, const char *file, long line, hdd_key_source src)
{
    if (!(s->typ_min < s->typ_max) || (s->type != HDD_KEY_REAL && s->type != HDD_KEY_REAL_LIST && s->type != HDD_KEY_INT))
        return NULL;
    size_t bad = 0;
    while (bad < ne->n && ne->vals[bad] >= s->typ_min && ne->vals[bad] <= s->typ_max) bad++;
    if (bad == ne->n) return NULL;
    const char *unit = (s->unit && s->unit[0] && strcmp(s->unit, "1") != 0) ? s->unit : "";
    char where[600], item[64] = "";
    if (src == HDD_SRC_SET)
        snprintf(where, sizeof where, "--set %s.%s=%s", s->section, s->key, ne->text ? ne->text : "");
    else if (line > 0)
        snprintf(where, sizeof where, "%s:%ld: [%s] %s = %s", file, line, s->section, s->key, ne->text ? ne->text : "");
    else
        snprintf(where, sizeof where, "%s: [%s] %s = %s", file, s->section, s->key, ne->text ? ne->text : "");
    if (ne->n > 1) snprintf(item, sizeof item, " (item %zu, %g)", bad + 1, ne->vals[bad]);
    const char *fmt = "%s%s%s%s is far outside the range of real drives (%g to %g%s%s): check the value and its unit";
    int len = snprintf(NULL, 0, fmt, where, unit[0] ? " " : "", unit, item, s->typ_min, s->typ_max, unit[0] ? " " : "",
                       unit);
    if (len < 0) return NULL;
    char *w = hdd_mem_malloc(a, (size_t)len + 1);
    if (w) snprintf(w, (size_t)len + 1, fmt, where, unit[0] ? " " : "", unit, item, s->typ_min, s->typ_max,
                    unit[0] ? " " : "", unit);
    return w;
}

size_t hdd_scenario_warnings(const hdd_scenario *sc, const char **out, size_t max)
{
    size_t n = 0;
    for (size_t i = 0; i < sc->nspecs; i++)
        if (sc->e[i].warn) {
            if (out && n < max) out[n] = sc->e[i].warn;
            n++;
        }
    return n;
}

int hdd_scenario_warnings_copy(const hdd_scenario *sc, const hdd_allocator *a, char ***out, size_t *n, hdd_error *err)
{
    *out = NULL;
    *n = 0;
    const size_t nw = hdd_scenario_warnings(sc, NULL, 0);
    if (nw == 0) return HDD_OK;
    char **w = hdd_mem_calloc(a, nw, sizeof *w);
    if (!w) return hdd_error_nomem(err);
    size_t k = 0;
    for (size_t i = 0; i < sc->nspecs; i++)
        if (sc->e[i].warn && !(w[k++] = hdd_mem_strdup(a, sc->e[i].warn))) {
            hdd_mem_free_strings(a, w, k);
            return hdd_error_nomem(err);
        }
    *out = w;
    *n = k;
    return HDD_OK;
}

/* Applies a parsed value for spec index i coming from (file, line, src). item_lines (NULL
 * or nitems entries) gives the line of each list item, so that an error in an item of a list
 * continued over several lines names the line that holds it. */
static int apply(hdd_scenario *sc, size_t i, const char *value, const char *file, long line, hdd_key_source src,
                 const long *item_lines, size_t nitems, hdd_error *err)
{
    const hdd_key_spec *s = &sc->specs[i];
    char why[600];
    entry ne;
    size_t bad = SIZE_MAX;
    int rc = parse_value(&sc->alloc, s, value, &ne, why, sizeof why, &bad);
    if (rc != HDD_OK) {
        if (item_lines && bad < nitems) line = item_lines[bad];
        if (src == HDD_SRC_SET)
            return hdd_error_set(err, rc, file, line, "--set %s.%s: %s", s->section, s->key, why);
        return hdd_error_set(err, rc, file, line, "[%s] %s: %s", s->section, s->key, why);
    }
    if (src == HDD_SRC_FILE && sc->e[i].src == HDD_SRC_FILE && sc->e[i].file == file) {
        long first = sc->e[i].line;
        entry_clear(&sc->alloc, &ne);
        return hdd_error_set(err, HDD_EPARSE, file, line, "[%s] %s: duplicate key (first given at line %ld)", s->section,
                             s->key, first);
    }
    if (s->group) {
        for (size_t j = 0; j < sc->nspecs; j++) {
            if (j == i || !sc->specs[j].group || strcmp(sc->specs[j].group, s->group) != 0) continue;
            if (sc->specs[j].section != s->section && strcmp(sc->specs[j].section, s->section) != 0) continue;
            if (src == HDD_SRC_FILE && sc->e[j].src == HDD_SRC_FILE && sc->e[j].file == file) {
                long first = sc->e[j].line;
                entry_clear(&sc->alloc, &ne);
                return hdd_error_set(err, HDD_EPARSE, file, line,
                                     "[%s] %s conflicts with %s given at line %ld: they are two forms of one "
                                     "parameter, give only one",
                                     s->section, s->key, sc->specs[j].key, first);
            }
            entry_clear(&sc->alloc, &sc->e[j]); /* one form replaces the others */
        }
    }
    entry_clear(&sc->alloc, &sc->e[i]);
    ne.src = src;
    ne.file = file;
    ne.line = line;
    ne.warn = plausibility(&sc->alloc, s, &ne, file, line, src); /* (out of memory: no warning, not a failure) */
    sc->e[i] = ne;
    return HDD_OK;
}

/* ---- reading files through inih with line tracking ---- */
typedef struct reader_state {
    const char *text; /* remaining text */
    long line;        /* number of the line last returned */
    int indented;     /* that line starts with white space */
    int too_long;     /* line number of a line longer than INI_MAX_LINE - 1, or 0 */
    long section_line;/* line of the last [section] header */
} reader_state;

static char *line_reader(char *str, int num, void *stream)
{
    reader_state *rs = stream;
    if (!rs->text || *rs->text == '\0') return NULL;
    const char *nl = strchr(rs->text, '\n');
    size_t len = nl ? (size_t)(nl - rs->text) + 1 : strlen(rs->text);
    rs->line++;
    rs->indented = (rs->text[0] == ' ' || rs->text[0] == '\t');
    {
        const char *q = rs->text;
        while (*q == ' ' || *q == '\t') q++;
        if (*q == '[') rs->section_line = rs->line;
    }
    if (len > (size_t)num - 1) {
        if (!rs->too_long) rs->too_long = (int)rs->line;
        len = (size_t)num - 1;
        memcpy(str, rs->text, len);
        str[len] = '\0';
        rs->text = nl ? nl + 1 : rs->text + strlen(rs->text);
        return str;
    }
    memcpy(str, rs->text, len);
    str[len] = '\0';
    rs->text += len;
    return str;
}

typedef struct parse_ctx {
    hdd_scenario *sc;
    reader_state rs;
    const char *file;
    hdd_error *err;
    int failed;
    char last_key[256];
    /* a list value being collected over continuation lines */
    long pend_i;
    long pend_line;
    char *pend_text;
    size_t pend_len, pend_cap;
    long *item_line; /* line of each item of the list being collected */
    size_t nitems, items_cap;
} parse_ctx;

/* Appends the part of a list on `line` (sep: a comma before it). Every item that starts in
 * this part is recorded as coming from `line`. */
static int pend_append(parse_ctx *pc, const char *v, int sep, long line)
{
    size_t vl = strlen(v);
    if (pc->pend_len + vl + 2 > pc->pend_cap) {
        size_t nc = (pc->pend_len + vl + 2) * 2;
        char *nt = hdd_mem_realloc(hdd_error_allocator(pc->err), pc->pend_text, nc);
        if (!nt) return HDD_ENOMEM;
        pc->pend_text = nt;
        pc->pend_cap = nc;
    }
    if (sep) pc->pend_text[pc->pend_len++] = ',';
    /* the items before this part: the commas so far (a part always starts a new item) */
    size_t first = 0;
    for (size_t k = 0; k < pc->pend_len; k++) first += pc->pend_text[k] == ',';
    size_t n = first + 1;
    for (size_t k = 0; k < vl; k++) n += v[k] == ',';
    if (n > pc->items_cap) {
        size_t nc = 2 * n;
        long *nl = hdd_mem_realloc(hdd_error_allocator(pc->err), pc->item_line, nc * sizeof *nl);
        if (!nl) return HDD_ENOMEM;
        pc->item_line = nl;
        pc->items_cap = nc;
    }
    for (size_t k = first; k < n; k++) pc->item_line[k] = line;
    pc->nitems = n;
    memcpy(pc->pend_text + pc->pend_len, v, vl + 1);
    pc->pend_len += vl;
    return HDD_OK;
}

/* Cuts an inline comment off a value: from the first ';' or '#' that starts the value or
 * follows white space (inih does this for ';' on a key's first line only, not on the
 * indented lines that continue a list, nor for '#'). */
static void strip_comment(char *v)
{
    for (char *p = v; *p; p++)
        if ((*p == ';' || *p == '#') && (p == v || isspace((unsigned char)p[-1]))) {
            *p = '\0';
            return;
        }
}

/* Applies a collected list value. */
static int pend_flush(parse_ctx *pc)
{
    if (pc->pend_i < 0) return HDD_OK;
    long i = pc->pend_i;
    pc->pend_i = -1;
    int rc = apply(pc->sc, (size_t)i, pc->pend_text ? pc->pend_text : "", pc->file, pc->pend_line, HDD_SRC_FILE,
                   pc->item_line, pc->nitems, pc->err);
    pc->pend_len = 0;
    if (pc->pend_text) pc->pend_text[0] = '\0';
    if (rc) pc->failed = 1;
    return rc;
}

static void suggest(const hdd_scenario *sc, const char *section, const char *key, char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t i = 0; i < sc->nspecs; i++) {
        if (strcasecmp(sc->specs[i].section, section) != 0) continue;
        if (key && strcasecmp(sc->specs[i].key, key) != 0) continue;
        if (key) snprintf(buf, len, " (did you mean [%s] %s?)", sc->specs[i].section, sc->specs[i].key);
        else snprintf(buf, len, " (did you mean [%s]?)", sc->specs[i].section);
        return;
    }
}

static int known_section(const hdd_scenario *sc, const char *section)
{
    for (size_t i = 0; i < sc->nspecs; i++)
        if (strcmp(sc->specs[i].section, section) == 0) return 1;
    return 0;
}

/* Appends item to the comma-separated list in buf (len >= 8); a list that does not fit ends
 * in a visible ", ..." and takes no more items (nothing is cut silently). */
static void list_append(char *buf, size_t len, const char *item)
{
    size_t used = strlen(buf);
    if (used >= 5 && strcmp(buf + used - 5, ", ...") == 0) return;
    size_t need = (used ? 2 : 0) + strlen(item);
    if (used + need + 6 <= len) {
        snprintf(buf + used, len - used, "%s%s", used ? ", " : "", item);
        return;
    }
    snprintf(buf + (used + 6 <= len ? used : len - 6), 6, ", ...");
}

static void list_keys(const hdd_scenario *sc, const char *section, char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t i = 0; i < sc->nspecs; i++)
        if (strcmp(sc->specs[i].section, section) == 0) list_append(buf, len, sc->specs[i].key);
}

static int ini_handler_fn(void *user, const char *section, const char *name, const char *value)
{
    parse_ctx *pc = user;
    if (pc->failed) return 0;
    long line = pc->rs.line;
    if (pc->rs.indented && pc->pend_i >= 0 && strcmp(name, pc->sc->specs[pc->pend_i].key) == 0 &&
        strcmp(section, pc->sc->specs[pc->pend_i].section) == 0) {
        /* continuation of a list: join with a comma unless the previous line ended in one */
        int sep = pc->pend_len > 0 && pc->pend_text[pc->pend_len - 1] != ',';
        char raw[INI_MAX_LINE + 1], tmp[INI_MAX_LINE + 1];
        snprintf(raw, sizeof raw, "%s", value);
        strip_comment(raw);
        trim_copy(tmp, sizeof tmp, raw);
        if (!tmp[0]) return 1; /* a continuation line holding only a comment */
        if (pend_append(pc, tmp, sep, line)) {
            pc->failed = 1;
            hdd_error_set(pc->err, HDD_ENOMEM, pc->file, line, "out of memory");
            return 0;
        }
        return 1;
    }
    if (pend_flush(pc)) return 0;
    if (pc->rs.indented && pc->last_key[0]) {
        pc->failed = 1;
        hdd_error_set(pc->err, HDD_EPARSE, pc->file, line,
                      "indented line continues the value of '%s'; values must fit on one line", pc->last_key);
        return 0;
    }
    snprintf(pc->last_key, sizeof pc->last_key, "%s", name);
    if (section[0] == '\0') {
        pc->failed = 1;
        hdd_error_set(pc->err, HDD_EPARSE, pc->file, line, "key '%s' appears before any [section]", name);
        return 0;
    }
    if (!known_section(pc->sc, section)) {
        char s[256];
        suggest(pc->sc, section, NULL, s, sizeof s);
        pc->failed = 1;
        hdd_error_set(pc->err, HDD_EPARSE, pc->file, pc->rs.section_line ? pc->rs.section_line : line,
                      "unknown section [%s]%s", section, s);
        return 0;
    }
    long i = find_spec(pc->sc, section, name);
    if (i < 0) {
        char s[256], keys[768]; /* with the message around it, within HDD_ERROR_MSG_MAX */
        suggest(pc->sc, section, name, s, sizeof s);
        list_keys(pc->sc, section, keys, sizeof keys);
        pc->failed = 1;
        if (s[0])
            hdd_error_set(pc->err, HDD_EPARSE, pc->file, line, "unknown key '%s' in [%s]%s", name, section, s);
        else
            hdd_error_set(pc->err, HDD_EPARSE, pc->file, line, "unknown key '%s' in [%s] (known: %s)", name, section,
                          keys);
        return 0;
    }
    if (pc->sc->specs[i].type == HDD_KEY_REAL_LIST) {
        /* collect: the value may continue on indented lines */
        pc->pend_i = i;
        pc->pend_line = line;
        pc->pend_len = 0;
        pc->nitems = 0;
        char raw[INI_MAX_LINE + 1], tmp[INI_MAX_LINE + 1];
        snprintf(raw, sizeof raw, "%s", value);
        strip_comment(raw);
        trim_copy(tmp, sizeof tmp, raw);
        if (pend_append(pc, tmp, 0, line)) {
            pc->failed = 1;
            hdd_error_set(pc->err, HDD_ENOMEM, pc->file, line, "out of memory");
            return 0;
        }
        return 1;
    }
    char raw[INI_MAX_LINE + 1];
    snprintf(raw, sizeof raw, "%s", value);
    strip_comment(raw);
    if (apply(pc->sc, (size_t)i, raw, pc->file, line, HDD_SRC_FILE, NULL, 0, pc->err) != HDD_OK) {
        pc->failed = 1;
        return 0;
    }
    return 1;
}

int hdd_scenario_load_string(hdd_scenario *sc, const char *name, const char *text, hdd_error *err)
{
    char **nf = hdd_mem_realloc(&sc->alloc, sc->files, (sc->nfiles + 1) * sizeof(char *));
    if (!nf) return hdd_error_set(err, HDD_ENOMEM, name, 0, "out of memory");
    sc->files = nf;
    sc->files[sc->nfiles] = hdd_mem_strdup(&sc->alloc, name);
    if (!sc->files[sc->nfiles]) return hdd_error_set(err, HDD_ENOMEM, name, 0, "out of memory");
    const char *file = sc->files[sc->nfiles++];

    if (memchr(text, '\0', 1) == NULL) { /* never: text is a C string */
    }
    parse_ctx pc;
    memset(&pc, 0, sizeof pc);
    pc.sc = sc;
    pc.rs.text = text;
    pc.file = file;
    hdd_error local;
    hdd_error_init(&local, hdd_error_allocator(err));
    pc.err = &local;
    pc.pend_i = -1;
    int rc = ini_parse_stream(line_reader, &pc.rs, ini_handler_fn, &pc);
    if (!pc.failed) pend_flush(&pc);
    hdd_mem_free(hdd_error_allocator(err), pc.pend_text);
    hdd_mem_free(hdd_error_allocator(err), pc.item_line);
    /* report whichever fault comes first in the file */
    if (pc.rs.too_long && (!pc.failed || pc.rs.too_long <= local.line) && (rc <= 0 || pc.rs.too_long <= rc))
        return hdd_error_set(err, HDD_EPARSE, file, pc.rs.too_long,
                             "line is longer than %d characters (continue a list on indented lines)",
                             INI_MAX_LINE - 1);
    if (pc.failed && (rc <= 0 || local.line <= rc)) {
        if (err && err->code == 0) *err = local;
        return local.code;
    }
    if (rc > 0)
        return hdd_error_set(err, HDD_EPARSE, file, rc,
                             "syntax error: expected '[section]', 'key = value', or a comment starting with ; or #");
    if (rc < 0) return hdd_error_set(err, HDD_EIO, file, 0, "cannot read");
    return HDD_OK;
}

int hdd_scenario_load_file(hdd_scenario *sc, const char *path, hdd_error *err)
{
    char *buf = NULL;
    int rc = hdd_io_read_text(path, HDD_IO_SCENARIO_MAX, &buf, err);
    if (rc) return rc;
    rc = hdd_scenario_load_string(sc, path, buf, err);
    hdd_mem_free(hdd_error_allocator(err), buf);
    return rc;
}

int hdd_scenario_set(hdd_scenario *sc, const char *assignment, hdd_error *err)
{
    const char *eq = strchr(assignment, '=');
    const char *dot = strchr(assignment, '.');
    if (!eq || !dot || dot > eq)
        return hdd_error_set(err, HDD_EPARSE, SRC_SET, 0, "--set '%s': expected section.key=value", assignment);
    char section[128], key[128];
    size_t sl = (size_t)(dot - assignment), kl = (size_t)(eq - dot - 1);
    if (sl == 0 || kl == 0 || sl >= sizeof section || kl >= sizeof key)
        return hdd_error_set(err, HDD_EPARSE, SRC_SET, 0, "--set '%s': expected section.key=value", assignment);
    memcpy(section, assignment, sl);
    section[sl] = '\0';
    memcpy(key, dot + 1, kl);
    key[kl] = '\0';
    char tmp[128];
    trim_copy(tmp, sizeof tmp, section);
    memcpy(section, tmp, sizeof tmp);
    trim_copy(tmp, sizeof tmp, key);
    memcpy(key, tmp, sizeof tmp);
    long i = find_spec(sc, section, key);
    const char *last = dot;
    for (const char *q = dot + 1; q < eq; q++)
        if (*q == '.') last = q;
    if (i < 0 && last != dot) {
        /* a named section (disk.left.mass = ...): split at the last dot instead */
        sl = (size_t)(last - assignment);
        kl = (size_t)(eq - last - 1);
        if (kl > 0 && sl < sizeof section && kl < sizeof key) {
            char s2[128], k2[128];
            memcpy(tmp, assignment, sl);
            tmp[sl] = '\0';
            trim_copy(s2, sizeof s2, tmp);
            memcpy(tmp, last + 1, kl);
            tmp[kl] = '\0';
            trim_copy(k2, sizeof k2, tmp);
            long i2 = find_spec(sc, s2, k2);
            if (i2 >= 0 || known_section(sc, s2)) {
                i = i2;
                memcpy(section, s2, sizeof s2);
                memcpy(key, k2, sizeof k2);
            }
        }
    }
    if (i < 0) {
        char s[256];
        suggest(sc, section, known_section(sc, section) ? key : NULL, s, sizeof s);
        if (!known_section(sc, section))
            return hdd_error_set(err, HDD_EPARSE, SRC_SET, 0, "--set %s.%s: unknown section [%s]%s", section, key,
                                 section, s);
        char keys[768]; /* with the message around it, within HDD_ERROR_MSG_MAX */
        list_keys(sc, section, keys, sizeof keys);
        if (s[0]) return hdd_error_set(err, HDD_EPARSE, SRC_SET, 0, "--set %s.%s: unknown key%s", section, key, s);
        return hdd_error_set(err, HDD_EPARSE, SRC_SET, 0, "--set %s.%s: unknown key (known in [%s]: %s)", section, key,
                             section, keys);
    }
    return apply(sc, (size_t)i, eq + 1, SRC_SET, 0, HDD_SRC_SET, NULL, 0, err);
}

const hdd_key_spec *key_scenario_specs(const hdd_scenario *sc, size_t *n)
{
    *n = sc->nspecs;
    return sc->specs;
}

int key_scenario_value(const hdd_scenario *sc, size_t i, double *x)
{
    const entry *en = &sc->e[i];
    if (en->src == HDD_SRC_NONE || en->n < 1) return 0;
    *x = en->vals[0];
    return 1;
}

static const entry *get(const hdd_scenario *sc, const char *section, const char *key)
{
    long i = find_spec(sc, section, key);
    return i < 0 ? NULL : &sc->e[i];
}

hdd_key_source hdd_scenario_source(const hdd_scenario *sc, const char *section, const char *key)
{
    const entry *en = get(sc, section, key);
    return en ? en->src : HDD_SRC_NONE;
}

double hdd_scenario_real(const hdd_scenario *sc, const char *section, const char *key)
{
    const entry *en = get(sc, section, key);
    if (!en || en->src == HDD_SRC_NONE || en->n < 1) return NAN;
    return en->vals[0];
}

int hdd_scenario_list(const hdd_scenario *sc, const char *section, const char *key, const double **v, size_t *n)
{
    const entry *en = get(sc, section, key);
    if (!en) return HDD_EINVAL;
    *v = en->vals;
    *n = en->src == HDD_SRC_NONE ? 0 : en->n;
    return HDD_OK;
}

int hdd_scenario_bool(const hdd_scenario *sc, const char *section, const char *key)
{
    const entry *en = get(sc, section, key);
    if (!en || en->src == HDD_SRC_NONE || en->n < 1) return -1;
    return en->vals[0] != 0.0;
}

const char *hdd_scenario_text(const hdd_scenario *sc, const char *section, const char *key)
{
    const entry *en = get(sc, section, key);
    if (!en || en->src == HDD_SRC_NONE) return NULL;
    return en->text;
}

void hdd_scenario_where(const hdd_scenario *sc, const char *section, const char *key, const char **file, long *line)
{
    const entry *en = get(sc, section, key);
    *file = (en && en->file) ? en->file : SRC_DEFAULT;
    *line = en ? en->line : 0;
}

int hdd_scenario_path(const hdd_scenario *sc, const char *section, const char *key, char *buf, size_t len)
{
    const entry *en = get(sc, section, key);
    if (!en || !en->text || en->src == HDD_SRC_NONE) return HDD_EINVAL;
    const char *t = en->text;
    size_t dl = 0;
    if (t[0] != '/' && en->src == HDD_SRC_FILE && en->file) {
        const char *slash = strrchr(en->file, '/');
        if (slash) dl = (size_t)(slash - en->file) + 1;
    }
    if (dl + strlen(t) + 1 > len) return HDD_ELIMIT;
    memcpy(buf, en->file ? en->file : "", dl);
    memcpy(buf + dl, t, strlen(t) + 1);
    return HDD_OK;
}

int hdd_scenario_fail(const hdd_scenario *sc, const char *section, const char *key, hdd_error *err, const char *fmt,
                      ...)
{
    const char *file;
    long line;
    hdd_scenario_where(sc, section, key, &file, &line);
    char msg[HDD_ERROR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (file == SRC_SET) return hdd_error_set(err, HDD_EPARSE, SRC_SET, 0, "--set %s.%s: %s", section, key, msg);
    if (file == SRC_DEFAULT) {
        const entry *en = get(sc, section, key);
        const char *scen = sc->nfiles ? sc->files[sc->nfiles - 1] : NULL;
        if (en && en->src == HDD_SRC_NONE)
            return hdd_error_set(err, HDD_EPARSE, scen, 0, "[%s] %s: %s", section, key, msg);
        return hdd_error_set(err, HDD_EPARSE, scen, 0, "[%s] %s (default value): %s", section, key, msg);
    }
    return hdd_error_set(err, HDD_EPARSE, file, line, "[%s] %s: %s", section, key, msg);
}

static const char *type_name(hdd_key_type t)
{
    switch (t) {
    case HDD_KEY_REAL: return "real";
    case HDD_KEY_REAL_LIST: return "list of reals";
    case HDD_KEY_INT: return "integer";
    case HDD_KEY_BOOL: return "true/false";
    case HDD_KEY_ENUM: return "word";
    case HDD_KEY_TEXT: return "text";
    }
    return "?";
}

static void forms_of(const hdd_key_spec *specs, size_t n, const hdd_key_spec *s, char *buf, size_t len)
{
    buf[0] = '\0';
    if (!s->group) return;
    for (size_t j = 0; j < n; j++)
        if (specs[j].group && strcmp(specs[j].group, s->group) == 0 && strcmp(specs[j].section, s->section) == 0 &&
            &specs[j] != s)
            list_append(buf, len, specs[j].key);
}

void hdd_scenario_write_doc(const hdd_key_spec *specs, size_t n, FILE *f, int markdown)
{
    const char *cur = NULL;
    if (markdown) fprintf(f, "| section | key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < n; i++) {
        const hdd_key_spec *s = &specs[i];
        char range[160] = "", forms[256];
        if (s->type == HDD_KEY_ENUM) snprintf(range, sizeof range, "one of %s", s->choices);
        else if (s->type != HDD_KEY_BOOL && s->type != HDD_KEY_TEXT) describe_range(s, range, sizeof range);
        char typ[160] = "";
        if (s->typ_min < s->typ_max)
            snprintf(typ, sizeof typ, "%g to %g%s%s", s->typ_min, s->typ_max,
                     (s->unit && s->unit[0] && strcmp(s->unit, "1") != 0) ? " " : "",
                     (s->unit && s->unit[0] && strcmp(s->unit, "1") != 0) ? s->unit : "");
        forms_of(specs, n, s, forms, sizeof forms);
        const char *unit = (s->unit && s->unit[0]) ? s->unit : "-";
        const char *def = s->def ? s->def : "(none)";
        if (markdown) {
            for (char *q = range; *q; q++)
                if (*q == '|') *q = '/';
            fprintf(f, "| %s | `%s` | %s | %s | %s | %s%s%s | %s%s%s%s |\n", s->section, s->key, type_name(s->type),
                    unit, def, range, typ[0] ? "; real drives: " : "", typ, s->doc ? s->doc : "",
                    forms[0] ? " Alternative to " : "", forms, forms[0] ? "; giving one form replaces the others." : "");
            continue;
        }
        if (!cur || strcmp(cur, s->section) != 0) {
            cur = s->section;
            fprintf(f, "\n  [%s]\n", cur);
        }
        fprintf(f, "    %-16s %-13s %-12s default %-12s %s\n", s->key, type_name(s->type), unit, def,
                s->doc ? s->doc : "");
        if (range[0]) fprintf(f, "    %-16s allowed: %s\n", "", range);
        if (typ[0]) fprintf(f, "    %-16s real drives: %s (a value outside is warned about, not refused)\n", "", typ);
        if (forms[0]) fprintf(f, "    %-16s alternative to: %s (giving one replaces the others)\n", "", forms);
    }
}

/* ---- families of named sections ([disk.NAME]) ---- */

static const char FAMILY_MARK[] = ".NAME";

/* The family prefix length of a template section "disk.NAME" (4), or 0. */
static size_t family_len(const char *section)
{
    size_t l = strlen(section), m = sizeof FAMILY_MARK - 1;
    return l > m && strcmp(section + l - m, FAMILY_MARK) == 0 ? l - m : 0;
}

/* Whether `section` is an instance "fam.x" of some template in specs. */
static int is_instance(const hdd_key_spec *specs, size_t n, const char *section)
{
    for (size_t i = 0; i < n; i++) {
        size_t fl = family_len(specs[i].section);
        if (fl && strncmp(specs[i].section, section, fl) == 0 && section[fl] == '.' && section[fl + 1] != '\0' &&
            strchr(section + fl + 1, '.') == NULL)
            return 1;
    }
    return 0;
}

static int add_name(const hdd_allocator *a, char ***names, size_t *n, const char *name, size_t len)
{
    for (size_t i = 0; i < *n; i++)
        if (strlen((*names)[i]) == len && strncmp((*names)[i], name, len) == 0) return HDD_OK;
    char **nn = hdd_mem_realloc(a, *names, (*n + 1) * sizeof(char *));
    if (!nn) return HDD_ENOMEM;
    *names = nn;
    char *c = hdd_mem_malloc(a, len + 1);
    if (!c) return HDD_ENOMEM;
    memcpy(c, name, len);
    c[len] = '\0';
    nn[(*n)++] = c;
    return HDD_OK;
}

int hdd_scenario_create_families(const hdd_key_spec *specs, size_t n, const char *path, const char *text,
                                 const char *const *sets, size_t nsets, hdd_scenario **out, hdd_error *err)
{
    *out = NULL;
    char **names = NULL, *own = NULL;
    size_t nn = 0;
    int rc = HDD_OK;
    hdd_key_spec *ex = NULL;
    hdd_scenario *sc = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    /* instance sections named by the file's headers and by --set, in that order (a file that
     * cannot be read is reported by the load below) */
    const char *src = text;
    hdd_error quiet;
    hdd_error_init(&quiet, a);
    if (path && !text && hdd_io_read_text(path, HDD_IO_SCENARIO_MAX, &own, &quiet) == HDD_OK) src = own;
    if (src) {
        for (const char *l = src; *l;) {
            const char *e = strchr(l, '\n');
            const char *q = l;
            while (*q == ' ' || *q == '\t') q++;
            if (*q == '[') {
                const char *c = q + 1, *r = c;
                while (r < (e ? e : q + strlen(q)) && *r != ']') r++;
                if (*r == ']') {
                    char name[256];
                    size_t len = (size_t)(r - c);
                    if (len < sizeof name) {
                        memcpy(name, c, len);
                        name[len] = '\0';
                        char t[256];
                        trim_copy(t, sizeof t, name);
                        if (is_instance(specs, n, t) && add_name(a, &names, &nn, t, strlen(t))) goto nomem;
                    }
                }
            }
            if (!e) break;
            l = e + 1;
        }
    }
    for (size_t k = 0; k < nsets; k++) {
        const char *eq = strchr(sets[k], '=');
        if (!eq) continue;
        const char *last = NULL;
        for (const char *q = sets[k]; q < eq; q++)
            if (*q == '.') last = q;
        if (!last || (size_t)(last - sets[k]) >= 256) continue;
        char name[256], t[256];
        memcpy(name, sets[k], (size_t)(last - sets[k]));
        name[last - sets[k]] = '\0';
        trim_copy(t, sizeof t, name);
        if (is_instance(specs, n, t) && add_name(a, &names, &nn, t, strlen(t))) goto nomem;
    }
    /* expanded table: plain keys, then every instance's copy of its template */
    size_t nex = 0;
    for (size_t i = 0; i < n; i++)
        if (!family_len(specs[i].section)) nex++;
    for (size_t j = 0; j < nn; j++)
        for (size_t i = 0; i < n; i++) {
            size_t fl = family_len(specs[i].section);
            if (fl && strncmp(specs[i].section, names[j], fl) == 0 && names[j][fl] == '.') nex++;
        }
    ex = hdd_mem_malloc(a, (nex ? nex : 1) * sizeof *ex);
    if (!ex) goto nomem;
    size_t w = 0;
    for (size_t i = 0; i < n; i++)
        if (!family_len(specs[i].section)) ex[w++] = specs[i];
    for (size_t j = 0; j < nn; j++)
        for (size_t i = 0; i < n; i++) {
            size_t fl = family_len(specs[i].section);
            if (fl && strncmp(specs[i].section, names[j], fl) == 0 && names[j][fl] == '.') {
                ex[w] = specs[i];
                ex[w++].section = names[j];
            }
        }
    rc = hdd_scenario_create(ex, nex, &sc, err);
    if (rc) goto done;
    sc->own_specs = ex;
    sc->own_names = names;
    sc->nown_names = nn;
    ex = NULL;
    names = NULL;
    nn = 0;
    if (path && text && (rc = hdd_scenario_load_string(sc, path, text, err))) goto done;
    if (path && !text && (rc = hdd_scenario_load_file(sc, path, err))) goto done;
    for (size_t k = 0; k < nsets; k++)
        if ((rc = hdd_scenario_set(sc, sets[k], err))) goto done;
    *out = sc;
    sc = NULL; /* the caller's */
    goto done;
nomem:
    rc = hdd_error_nomem(err);
done:
    hdd_mem_free(a, own);
    hdd_mem_free(a, ex);
    hdd_mem_free_strings(a, names, nn);
    hdd_scenario_free(sc);
    return rc;
}

size_t hdd_scenario_family(const hdd_scenario *sc, const char *family, const char **names, size_t max)
{
    size_t fl = strlen(family), k = 0;
    for (size_t j = 0; j < sc->nown_names; j++) {
        const char *s = sc->own_names[j];
        if (strncmp(s, family, fl) == 0 && s[fl] == '.') {
            if (k < max) names[k] = s;
            k++;
        }
    }
    return k;
}
