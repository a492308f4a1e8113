/* plan.c: sweep plans: parsing --param KEY=SPEC against the scenario's key table, the
 * Cartesian product of grid parameters, and Monte Carlo draws per sample (see sweep.h for
 * the grammar and the point numbering). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/sweep.h"

#define PARAM_ERR "--param"

typedef struct sweep_param {
    char key[HDD_SWEEP_KEY_MAX];
    const hdd_key_spec *spec;
    hdd_sweep_kind kind;
    double a, b;   /* lin/log/uniform range; normal mean (a) and sd (b) */
    size_t n;      /* grid values */
    double *value; /* grid: n values (NAN for words) */
    char **word;   /* list: n words (NULL for numbers) */
    size_t stride; /* grid: points between successive values of this parameter */
    const hdd_allocator *alloc; /* the plan's (&plan->alloc): value, word and the words */
} sweep_param;

struct hdd_sweep_plan {
    const hdd_key_spec *specs;
    size_t nspecs;
    sweep_param *param;
    size_t nparams, cap;
    size_t samples;
    uint64_t seed;
    size_t npoints;
    int finished;
    char *describe;
    hdd_allocator alloc; /* the creating context's: every array of the plan */
};

int hdd_sweep_plan_create(const hdd_key_spec *specs, size_t n, hdd_sweep_plan **out, hdd_error *err)
{
    *out = NULL;
    hdd_sweep_plan *p = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *p);
    if (!p) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sweep plan: out of memory");
    p->alloc = *hdd_error_allocator(err);
    p->specs = specs;
    p->nspecs = n;
    *out = p;
    return HDD_OK;
}

const hdd_allocator *hdd_sweep_plan_allocator(const hdd_sweep_plan *p)
{
    return &p->alloc;
}

static void param_free(sweep_param *q)
{
    if (q->word)
        for (size_t i = 0; i < q->n; i++)
            hdd_mem_free(q->alloc, q->word[i]);
    hdd_mem_free(q->alloc, q->word);
    hdd_mem_free(q->alloc, q->value);
}

void hdd_sweep_plan_free(hdd_sweep_plan *p)
{
    if (!p) return;
    for (size_t j = 0; j < p->nparams; j++)
        param_free(&p->param[j]);
    hdd_allocator al = p->alloc;
    hdd_mem_free(&al, p->param);
    hdd_mem_free(&al, p->describe);
    hdd_mem_free(&al, p);
}

static const hdd_key_spec *find_key(const hdd_sweep_plan *p, const char *key)
{
    const char *dot = strchr(key, '.');
    if (!dot) return NULL;
    size_t ls = (size_t)(dot - key);
    for (size_t i = 0; i < p->nspecs; i++) {
        const hdd_key_spec *s = &p->specs[i];
        if (strlen(s->section) == ls && strncmp(s->section, key, ls) == 0 && strcmp(s->key, dot + 1) == 0) return s;
    }
    return NULL;
}

/* Checks a number against the key's type and range. */
static int check_number(const char *arg, const hdd_key_spec *s, double v, const char *what, hdd_error *err)
{
    if (s->type == HDD_KEY_INT && v != floor(v))
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: %s %.17g is not an integer (%s.%s is an integer key)",
                             arg, what, v, s->section, s->key);
    int lo_bad = (s->flags & HDD_KEY_MIN_OPEN) ? !(v > s->min) : !(v >= s->min);
    int hi_bad = (s->flags & HDD_KEY_MAX_OPEN) ? !(v < s->max) : !(v <= s->max);
    if (lo_bad || hi_bad)
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0,
                             "%s: %s %.17g is outside the range of %s.%s: %s%.17g, %.17g%s", arg, what, v, s->section,
                             s->key, (s->flags & HDD_KEY_MIN_OPEN) ? "(" : "[", s->min, s->max,
                             (s->flags & HDD_KEY_MAX_OPEN) ? ")" : "]");
    return HDD_OK;
}

/* Checks a word of a list against an enum or bool key. */
static int check_word(const char *arg, const hdd_key_spec *s, const char *w, hdd_error *err)
{
    if (s->type == HDD_KEY_BOOL) {
        static const char *const words[] = {"true", "false", "yes", "no", "on", "off", "1", "0"};
        for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
            if (strcmp(w, words[i]) == 0) return HDD_OK;
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: '%s' is not a boolean (true/false)", arg, w);
    }
    if (s->type == HDD_KEY_ENUM && s->choices) {
        size_t lw = strlen(w);
        for (const char *c = s->choices; *c;) {
            const char *bar = strchr(c, '|');
            size_t lc = bar ? (size_t)(bar - c) : strlen(c);
            if (lc == lw && strncmp(c, w, lw) == 0) return HDD_OK;
            if (!bar) break;
            c = bar + 1;
        }
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: '%s' is not one of %s for %s.%s", arg, w, s->choices,
                             s->section, s->key);
    }
    return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: '%s' is not a number", arg, w);
}

/* Splits `s` at ':' into at most `max` fields (modifies s). Returns the field count. */
static size_t split_colon(char *s, char **f, size_t max)
{
    size_t n = 0;
    for (;;) {
        if (n == max) return max + 1;
        f[n++] = s;
        char *c = strchr(s, ':');
        if (!c) return n;
        *c = '\0';
        s = c + 1;
    }
}

static int parse_num(const char *arg, const char *text, const char *what, double *v, hdd_error *err)
{
    if (hdd_parse_real(text, v) != HDD_OK)
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: %s '%s' is not a finite number", arg, what, text);
    return HDD_OK;
}

/* The count n of lin:a:b:n and log:a:b:n, in [1, HDD_SWEEP_MAX_POINTS]. */
static int parse_count(const char *arg, const char *text, size_t *n, hdd_error *err)
{
    if (!*text) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: the count n is missing", arg);
    int neg = *text == '-'; /* a negative count is an integer below 1, not a malformed one */
    unsigned long long v = 0;
    int rc = hdd_parse_unsigned(text + neg, HDD_SWEEP_MAX_POINTS, &v);
    if (rc == HDD_EPARSE)
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: the count n '%s' is not an integer", arg, text);
    if (neg || (rc == HDD_OK && v < 1))
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: the count n must be at least 1 (got %s)", arg, text);
    if (rc)
        return hdd_error_set(err, HDD_ELIMIT, PARAM_ERR, 0, "%s: the count n %s exceeds the limit of %zu points", arg,
                             text, HDD_SWEEP_MAX_POINTS);
    *n = (size_t)v;
    return HDD_OK;
}

static int alloc_grid(sweep_param *q, size_t n, int words, hdd_error *err)
{
    q->n = n;
    q->value = hdd_mem_calloc(q->alloc, n, sizeof *q->value);
    if (words) q->word = hdd_mem_calloc(q->alloc, n, sizeof *q->word);
    if (!q->value || (words && !q->word)) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sweep plan: out of memory");
    return HDD_OK;
}

static int parse_list(const char *arg, const char *text, sweep_param *q, hdd_error *err)
{
    size_t n = 1;
    for (const char *c = text; *c; c++)
        n += *c == ',';
    int numeric = q->spec->type == HDD_KEY_REAL || q->spec->type == HDD_KEY_INT || q->spec->type == HDD_KEY_REAL_LIST;
    int rc = alloc_grid(q, n, !numeric, err);
    if (rc) return rc;
    const char *c = text;
    for (size_t i = 0; i < n; i++) {
        const char *e = strchr(c, ',');
        size_t len = e ? (size_t)(e - c) : strlen(c);
        char item[128];
        if (len == 0) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: list item %zu is empty", arg, i + 1);
        if (len >= sizeof item)
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: list item %zu is too long", arg, i + 1);
        memcpy(item, c, len);
        item[len] = '\0';
        if (numeric) {
            rc = parse_num(arg, item, "list item", &q->value[i], err);
            if (!rc) rc = check_number(arg, q->spec, q->value[i], "value", err);
        } else {
            q->value[i] = NAN;
            rc = check_word(arg, q->spec, item, err);
            if (!rc && !(q->word[i] = hdd_mem_strdup(q->alloc, item))) rc = hdd_error_nomem(err);
        }
        if (rc) return rc;
        c = e ? e + 1 : c + len;
    }
    return HDD_OK;
}

static int parse_spec(const char *arg, char *text, sweep_param *q, hdd_error *err)
{
    char *f[6];
    size_t nf = split_colon(text, f, 5);
    const char *kind = f[0];
    int numeric = q->spec->type == HDD_KEY_REAL || q->spec->type == HDD_KEY_INT || q->spec->type == HDD_KEY_REAL_LIST;
    if (nf == 1) {
        q->kind = HDD_SWEEP_LIST;
        return parse_list(arg, f[0], q, err);
    }
    if (!numeric)
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: %s.%s takes words: give a list w1,w2,...", arg,
                             q->spec->section, q->spec->key);
    int rc;
    if (strcmp(kind, "lin") == 0 || strcmp(kind, "log") == 0) {
        q->kind = kind[1] == 'i' ? HDD_SWEEP_LIN : HDD_SWEEP_LOG;
        if (nf != 4) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: expected %s:a:b:n", arg, kind);
        size_t n = 0;
        if ((rc = parse_num(arg, f[1], "a", &q->a, err)) || (rc = parse_num(arg, f[2], "b", &q->b, err)) ||
            (rc = parse_count(arg, f[3], &n, err)))
            return rc;
        if (q->kind == HDD_SWEEP_LOG && (q->a == 0.0 || q->b == 0.0 || (q->a < 0.0) != (q->b < 0.0)))
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0,
                                 "%s: a log range must not include or cross zero (a = %.17g, b = %.17g)", arg, q->a,
                                 q->b);
        if ((rc = alloc_grid(q, n, 0, err))) return rc;
        for (size_t i = 0; i < n; i++) {
            double t = n > 1 ? (double)i / (double)(n - 1) : 0.0;
            double v;
            if (i == 0)
                v = q->a;
            else if (i == n - 1)
                v = q->b;
            else if (q->kind == HDD_SWEEP_LIN)
                v = q->a + (q->b - q->a) * t;
            else /* in decades, so that decade points such as 1e-4 come out exact */
                v = copysign(pow(10.0, log10(fabs(q->a)) + (log10(fabs(q->b)) - log10(fabs(q->a))) * t), q->a);
            if ((rc = check_number(arg, q->spec, v, "value", err))) return rc;
            q->value[i] = v;
        }
        return HDD_OK;
    }
    if (strcmp(kind, "normal") == 0 || strcmp(kind, "uniform") == 0) {
        q->kind = kind[0] == 'n' ? HDD_SWEEP_NORMAL : HDD_SWEEP_UNIFORM;
        if (nf != 3)
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: expected %s", arg,
                                 q->kind == HDD_SWEEP_NORMAL ? "normal:mean:sd" : "uniform:a:b");
        if ((rc = parse_num(arg, f[1], q->kind == HDD_SWEEP_NORMAL ? "mean" : "a", &q->a, err)) ||
            (rc = parse_num(arg, f[2], q->kind == HDD_SWEEP_NORMAL ? "sd" : "b", &q->b, err)))
            return rc;
        if (q->kind == HDD_SWEEP_NORMAL && q->b < 0.0)
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: the standard deviation must be >= 0 (got %.17g)",
                                 arg, q->b);
        if (q->kind == HDD_SWEEP_UNIFORM && !(q->a < q->b))
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: uniform:a:b needs a < b (got %.17g, %.17g)", arg,
                                 q->a, q->b);
        if (q->spec->type == HDD_KEY_INT)
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0,
                                 "%s: %s.%s is an integer key: random draws need a real key", arg, q->spec->section,
                                 q->spec->key);
        return HDD_OK;
    }
    return hdd_error_set(
        err, HDD_EPARSE, PARAM_ERR, 0,
        "%s: unknown spec kind '%s' (expected v1,v2,..., lin:a:b:n, log:a:b:n, normal:mean:sd or uniform:a:b)", arg,
        kind);
}

int hdd_sweep_plan_add(hdd_sweep_plan *p, const char *arg, hdd_error *err)
{
    p->finished = 0;
    const char *eq = strchr(arg, '=');
    if (!eq)
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "'%s': expected KEY=SPEC, e.g. bearing.R=log:1e-5:1e-1:9",
                             arg);
    size_t lk = (size_t)(eq - arg);
    if (lk == 0) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "'%s': the key is missing before '='", arg);
    if (lk >= HDD_SWEEP_KEY_MAX) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "'%s': the key is too long", arg);
    if (!eq[1]) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "'%s': the spec after '=' is empty", arg);
    sweep_param q;
    memset(&q, 0, sizeof q);
    memcpy(q.key, arg, lk);
    q.key[lk] = '\0';
    q.alloc = &p->alloc;
    q.spec = find_key(p, q.key);
    if (!q.spec)
        return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: unknown scenario key '%s' (see hddyn help sweep)", arg,
                             q.key);
    /* a list-valued key (notch.freq_hz) takes one number per point: the list of that one value */
    for (size_t j = 0; j < p->nparams; j++) {
        const hdd_key_spec *o = p->param[j].spec;
        if (o == q.spec) return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0, "%s: %s is swept twice", arg, q.key);
        if (o->group && q.spec->group && strcmp(o->group, q.spec->group) == 0 &&
            strcmp(o->section, q.spec->section) == 0)
            return hdd_error_set(err, HDD_EPARSE, PARAM_ERR, 0,
                                 "%s: %s and %s are two forms of one parameter: sweep one of them", arg,
                                 p->param[j].key, q.key);
    }
    const hdd_allocator *tmp = hdd_error_allocator(err);
    char *text = hdd_mem_strdup(tmp, eq + 1);
    if (!text) return hdd_error_nomem(err);
    int rc = parse_spec(arg, text, &q, err);
    hdd_mem_free(tmp, text);
    if (rc) {
        param_free(&q);
        return rc;
    }
    if (p->nparams == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 4;
        sweep_param *np = hdd_mem_realloc(&p->alloc, p->param, cap * sizeof *np);
        if (!np) {
            param_free(&q);
            return hdd_error_nomem(err);
        }
        p->param = np;
        p->cap = cap;
    }
    p->param[p->nparams++] = q;
    return HDD_OK;
}

void hdd_sweep_plan_set_samples(hdd_sweep_plan *p, size_t samples, uint64_t seed)
{
    p->samples = samples;
    p->seed = seed;
    p->finished = 0;
}

static int is_random(hdd_sweep_kind k)
{
    return k == HDD_SWEEP_NORMAL || k == HDD_SWEEP_UNIFORM;
}

/* Appends to a growing string (of allocator a). */
static int sappend(const hdd_allocator *a, char **s, size_t *len, size_t *cap, const char *t)
{
    size_t lt = strlen(t);
    if (*len + lt + 1 > *cap) {
        size_t nc = (*cap ? *cap * 2 : 256);
        while (nc < *len + lt + 1)
            nc *= 2;
        char *n = hdd_mem_realloc(a, *s, nc);
        if (!n) return HDD_ENOMEM;
        *s = n;
        *cap = nc;
    }
    memcpy(*s + *len, t, lt + 1);
    *len += lt;
    return HDD_OK;
}

static int build_describe(hdd_sweep_plan *p)
{
    char *s = NULL;
    size_t len = 0, cap = 0;
    char line[512], a[40], b[40];
    int rc = HDD_OK;
    for (size_t j = 0; j < p->nparams && !rc; j++) {
        const sweep_param *q = &p->param[j];
        hdd_fmt_real(a, sizeof a, q->a);
        hdd_fmt_real(b, sizeof b, q->b);
        switch (q->kind) {
        case HDD_SWEEP_LIST:
            snprintf(line, sizeof line, "param %s=list:", q->key);
            rc = sappend(&p->alloc, &s, &len, &cap, line);
            for (size_t i = 0; i < q->n && !rc; i++) {
                char v[40];
                if (q->word)
                    snprintf(v, sizeof v, "%s", q->word[i]);
                else
                    hdd_fmt_real(v, sizeof v, q->value[i]);
                rc = sappend(&p->alloc, &s, &len, &cap, i ? "," : "");
                if (!rc) rc = sappend(&p->alloc, &s, &len, &cap, v);
            }
            if (!rc) rc = sappend(&p->alloc, &s, &len, &cap, "\n");
            continue;
        case HDD_SWEEP_LIN:
            snprintf(line, sizeof line, "param %s=lin:%s:%s:%zu\n", q->key, a, b, q->n);
            break;
        case HDD_SWEEP_LOG:
            snprintf(line, sizeof line, "param %s=log:%s:%s:%zu\n", q->key, a, b, q->n);
            break;
        case HDD_SWEEP_NORMAL:
            snprintf(line, sizeof line, "param %s=normal:%s:%s\n", q->key, a, b);
            break;
        case HDD_SWEEP_UNIFORM:
            snprintf(line, sizeof line, "param %s=uniform:%s:%s\n", q->key, a, b);
            break;
        }
        rc = sappend(&p->alloc, &s, &len, &cap, line);
    }
    if (!rc) {
        snprintf(line, sizeof line, "samples %zu\nseed %llu\n", p->samples, (unsigned long long)p->seed);
        rc = sappend(&p->alloc, &s, &len, &cap, line);
    }
    if (rc) {
        hdd_mem_free(&p->alloc, s);
        return rc;
    }
    hdd_mem_free(&p->alloc, p->describe);
    p->describe = s;
    return HDD_OK;
}

int hdd_sweep_plan_finish(hdd_sweep_plan *p, hdd_error *err)
{
    if (p->nparams == 0)
        return hdd_error_set(err, HDD_EUSAGE, PARAM_ERR, 0, "a sweep needs at least one --param KEY=SPEC");
    size_t nrandom = 0, grid = 1;
    for (size_t j = 0; j < p->nparams; j++) {
        if (is_random(p->param[j].kind)) {
            nrandom++;
            continue;
        }
        if (grid > HDD_SWEEP_MAX_POINTS / p->param[j].n)
            return hdd_error_set(err, HDD_ELIMIT, PARAM_ERR, 0, "the sweep has more than %zu points",
                                 HDD_SWEEP_MAX_POINTS);
        grid *= p->param[j].n;
    }
    if (nrandom && p->samples == 0)
        return hdd_error_set(err, HDD_EUSAGE, "--samples", 0,
                             "normal: and uniform: parameters need --samples N (N >= 1)");
    if (!nrandom && p->samples > 0)
        return hdd_error_set(err, HDD_EUSAGE, "--samples", 0, "--samples needs a normal: or uniform: parameter");
    size_t s = nrandom ? p->samples : 1;
    if (grid > HDD_SWEEP_MAX_POINTS / s)
        return hdd_error_set(err, HDD_ELIMIT, PARAM_ERR, 0, "the sweep has more than %zu points", HDD_SWEEP_MAX_POINTS);
    p->npoints = grid * s;
    /* strides: the first grid parameter varies slowest, the sample index fastest */
    size_t stride = s;
    for (size_t j = p->nparams; j-- > 0;) {
        if (is_random(p->param[j].kind)) continue;
        p->param[j].stride = stride;
        stride *= p->param[j].n;
    }
    p->finished = 1;
    /* every Monte Carlo draw must be a valid value of its key */
    for (size_t j = 0; j < p->nparams; j++) {
        const sweep_param *q = &p->param[j];
        if (!is_random(q->kind)) continue;
        char arg[HDD_SWEEP_KEY_MAX + 64];
        snprintf(arg, sizeof arg, "%s (sample draws)", q->key);
        for (size_t smp = 0; smp < p->samples; smp++) {
            double v = hdd_sweep_plan_value(p, smp, j);
            char what[48];
            snprintf(what, sizeof what, "sample %zu draws", smp);
            int rc = check_number(arg, q->spec, v, what, err);
            if (rc) {
                p->finished = 0;
                return rc;
            }
        }
    }
    if (build_describe(p)) {
        p->finished = 0;
        return hdd_error_nomem(err);
    }
    return HDD_OK;
}

size_t hdd_sweep_plan_npoints(const hdd_sweep_plan *p)
{
    return p->finished ? p->npoints : 0;
}
size_t hdd_sweep_plan_nparams(const hdd_sweep_plan *p)
{
    return p->nparams;
}
const char *hdd_sweep_plan_key(const hdd_sweep_plan *p, size_t j)
{
    return p->param[j].key;
}
hdd_sweep_kind hdd_sweep_plan_kind(const hdd_sweep_plan *p, size_t j)
{
    return p->param[j].kind;
}
size_t hdd_sweep_plan_grid_n(const hdd_sweep_plan *p, size_t j)
{
    return is_random(p->param[j].kind) ? 0 : p->param[j].n;
}
double hdd_sweep_plan_grid_value(const hdd_sweep_plan *p, size_t j, size_t i)
{
    return p->param[j].value[i];
}
const char *hdd_sweep_plan_describe(const hdd_sweep_plan *p)
{
    return p->describe ? p->describe : "";
}

size_t hdd_sweep_plan_grid_index(const hdd_sweep_plan *p, size_t index, size_t j)
{
    const sweep_param *q = &p->param[j];
    if (is_random(q->kind)) return 0;
    return (index / q->stride) % q->n;
}

double hdd_sweep_plan_value(const hdd_sweep_plan *p, size_t index, size_t j)
{
    const sweep_param *q = &p->param[j];
    if (!is_random(q->kind)) return q->value[hdd_sweep_plan_grid_index(p, index, j)];
    uint64_t smp = (uint64_t)(index % p->samples);
    if (q->kind == HDD_SWEEP_NORMAL) return q->a + q->b * hdd_sweep_normal(p->seed, smp, (uint64_t)j);
    double u[2];
    hdd_sweep_uniform2(p->seed, smp, (uint64_t)j, u);
    double v = q->a + (q->b - q->a) * u[0];
    return v < q->b ? v : q->a; /* rounding can reach b; [a, b) is the contract */
}

void hdd_sweep_plan_text(const hdd_sweep_plan *p, size_t index, size_t j, char *buf, size_t len)
{
    const sweep_param *q = &p->param[j];
    if (q->word) {
        snprintf(buf, len, "%s", q->word[hdd_sweep_plan_grid_index(p, index, j)]);
        return;
    }
    hdd_fmt_real(buf, len, hdd_sweep_plan_value(p, index, j));
}

void hdd_sweep_plan_assign(const hdd_sweep_plan *p, size_t index, char *buf, const char **ptrs)
{
    for (size_t j = 0; j < p->nparams; j++) {
        char *a = buf + j * HDD_SWEEP_ASSIGN_MAX;
        size_t lk = strlen(p->param[j].key);
        memcpy(a, p->param[j].key, lk);
        a[lk] = '=';
        hdd_sweep_plan_text(p, index, j, a + lk + 1, HDD_SWEEP_ASSIGN_MAX - lk - 1);
        ptrs[j] = a;
    }
}
