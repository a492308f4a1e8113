/* inp_deck.c: lexical layer of the .inp reader: comments, keyword lines with parameters and
 * continuation lines, data lines split into fields, *INCLUDE spliced in place. The syntax is
 * that of the Abaqus Keywords Reference ("Input syntax rules") as CalculiX reads it
 * (CalculiX User's Manual, section "Input deck format"). See inp_deck.h for the rules. */
#include "fe/inp_deck.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- arena: every string and small array of a deck lives in a few big blocks ---- */
typedef struct arena_block {
    struct arena_block *next;
    size_t used, cap;
    max_align_t data[];
} arena_block;

struct hdd_inp_deck {
    hdd_allocator alloc; /* the reading call's: the arena and the arrays (and the reader's buffers) */
    arena_block *arena;
    hdd_inp_card *cards;
    size_t ncards, capcards;
    hdd_inp_dline *dlines;
    size_t ndlines, capdlines;
    size_t *card_first; /* index of each card's first data line */
    size_t capfirst;
};

static void *arena_alloc(hdd_inp_deck *d, size_t size)
{
    size = (size + sizeof(max_align_t) - 1) / sizeof(max_align_t) * sizeof(max_align_t);
    arena_block *b = d->arena;
    if (!b || b->cap - b->used < size) {
        size_t cap = size > 65536 ? size : 65536;
        b = hdd_mem_malloc(&d->alloc, sizeof *b + cap);
        if (!b) return NULL;
        b->next = d->arena;
        b->used = 0;
        b->cap = cap;
        d->arena = b;
    }
    void *p = (char *)b->data + b->used;
    b->used += size;
    return p;
}

static char *arena_strndup(hdd_inp_deck *d, const char *s, size_t n)
{
    char *p = arena_alloc(d, n + 1);
    if (!p) return NULL;
    memcpy(p, s, n);
    p[n] = '\0';
    return p;
}

void hdd_inp_deck_free(hdd_inp_deck *d)
{
    if (!d) return;
    hdd_allocator a = d->alloc; /* d itself is freed through it last */
    for (arena_block *b = d->arena, *n; b; b = n) {
        n = b->next;
        hdd_mem_free(&a, b);
    }
    hdd_mem_free(&a, d->cards);
    hdd_mem_free(&a, d->dlines);
    hdd_mem_free(&a, d->card_first);
    hdd_mem_free(&a, d);
}

size_t hdd_inp_deck_ncards(const hdd_inp_deck *d)
{
    return d ? d->ncards : 0;
}
hdd_inp_card *hdd_inp_deck_card(hdd_inp_deck *d, size_t i)
{
    return i < d->ncards ? &d->cards[i] : NULL;
}

/* ---- line sources: a FILE or a string ---- */
typedef struct src {
    const hdd_allocator *a; /* of buf: the deck's */
    FILE *f;
    const char *text; /* when reading from memory */
    size_t pos;
    const char *name; /* interned */
    long line;        /* number of the line last read */
    char *buf;
    size_t cap;
} src;

/* Reads the next physical line into s->buf without its end-of-line characters.
 * Returns 1 on a line, 0 at end of input, negative status on error. */
static int src_getline(src *s, hdd_error *err)
{
    size_t n = 0;
    int any = 0;
    for (;;) {
        int c;
        if (s->f) {
            c = getc(s->f);
            if (c == EOF) {
                if (ferror(s->f)) /* a directory, a device: the deck cannot be read, bad input */
                    return hdd_error_set(err, HDD_EPARSE, s->name, s->line + 1, "read error: %s", strerror(errno));
                break;
            }
            if (c == '\0') /* the rest of the line would be lost silently: not a text deck */
                return hdd_error_set(err, HDD_EPARSE, s->name, s->line + 1, "file contains a NUL byte (not a text file?)");
        } else {
            c = (unsigned char)s->text[s->pos];
            if (c == '\0') break;
            s->pos++;
        }
        any = 1;
        if (c == '\n') break;
        if (n + 1 >= s->cap) {
            if (s->cap >= HDD_INP_MAX_LINE)
                return hdd_error_set(err, HDD_EPARSE, s->name, s->line + 1, "line longer than %d characters",
                                     HDD_INP_MAX_LINE);
            size_t cap = s->cap ? 2 * s->cap : 256;
            char *b = hdd_mem_realloc(s->a, s->buf, cap);
            if (!b) return hdd_error_set(err, HDD_ENOMEM, s->name, s->line + 1, "out of memory");
            s->buf = b;
            s->cap = cap;
        }
        s->buf[n++] = (char)c;
    }
    if (!any) return 0;
    s->line++;
    while (n > 0 && (s->buf[n - 1] == '\r' || s->buf[n - 1] == '\n'))
        n--;
    if (!s->buf) {
        s->buf = hdd_mem_malloc(s->a, 1);
        if (!s->buf) return hdd_error_set(err, HDD_ENOMEM, s->name, s->line, "out of memory");
        s->cap = 1;
    }
    s->buf[n] = '\0';
    /* a UTF-8 byte-order mark on the first line is not part of the text */
    if (s->line == 1 && (unsigned char)s->buf[0] == 0xEF && (unsigned char)s->buf[1] == 0xBB &&
        (unsigned char)s->buf[2] == 0xBF)
        memmove(s->buf, s->buf + 3, n - 2);
    return 1;
}

/* ---- small text helpers ---- */
static const char *skip_blank(const char *p)
{
    while (*p == ' ' || *p == '\t')
        p++;
    return p;
}

static int is_blank_line(const char *p)
{
    return *skip_blank(p) == '\0';
}

static size_t trimmed_len(const char *p, size_t n)
{
    while (n > 0 && (p[n - 1] == ' ' || p[n - 1] == '\t'))
        n--;
    return n;
}

/* Copies [p, p+n) trimmed, without surrounding double quotes, optionally upper-cased and
 * with runs of blanks collapsed to one space. */
static char *clean_token(hdd_inp_deck *d, const char *p, size_t n, int upper, int collapse)
{
    while (n > 0 && (*p == ' ' || *p == '\t'))
        p++, n--;
    n = trimmed_len(p, n);
    if (n >= 2 && p[0] == '"' && p[n - 1] == '"') p++, n -= 2;
    char *t = arena_alloc(d, n + 1);
    if (!t) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        char c = p[i];
        if (c == '\t') c = ' ';
        if (collapse && c == ' ' && k > 0 && t[k - 1] == ' ') continue;
        t[k++] = upper ? (char)toupper((unsigned char)c) : c;
    }
    t[k] = '\0';
    return t;
}

/* Splits at commas outside double quotes. Returns the number of pieces; *starts and *lens
 * hold up to max of them. */
static size_t split_commas(const char *p, const char **starts, size_t *lens, size_t max, size_t *total)
{
    size_t n = 0, count = 0;
    int quoted = 0;
    const char *start = p;
    for (const char *q = p;; q++) {
        if (*q == '"') quoted = !quoted;
        if ((*q == ',' && !quoted) || *q == '\0') {
            if (n < max) {
                starts[n] = start;
                lens[n] = (size_t)(q - start);
                n++;
            }
            count++;
            if (*q == '\0') break;
            start = q + 1;
        }
    }
    *total = count;
    return n;
}

/* Every piece of split_commas in arrays of their own from a (*starts, *lens: free through a),
 * *total of them. 0, or HDD_ENOMEM with both NULL. */
static int split_commas_alloc(const hdd_allocator *a, const char *p, const char ***starts, size_t **lens,
                              size_t *total)
{
    const char *st[1];
    size_t ln[1];
    split_commas(p, st, ln, 0, total);
    *starts = hdd_mem_malloc(a, *total * sizeof **starts);
    *lens = hdd_mem_malloc(a, *total * sizeof **lens);
    if (!*starts || !*lens) {
        hdd_mem_free(a, *starts);
        hdd_mem_free(a, *lens);
        *starts = NULL;
        *lens = NULL;
        return HDD_ENOMEM;
    }
    split_commas(p, *starts, *lens, *total, total);
    return HDD_OK;
}

/* ---- the reader ---- */
typedef struct reader {
    hdd_inp_deck *d;
    hdd_error *err;
    int depth;
    char *join; /* pending data line with continuation (ELEMENT) */
    size_t joinlen, joincap;
    const char *join_file;
    long join_line;
} reader;

static int push_card(reader *r, const char *kw, hdd_inp_param *par, size_t npar, const char *file, long line)
{
    hdd_inp_deck *d = r->d;
    if (d->ncards == d->capcards) {
        size_t cap = d->capcards ? 2 * d->capcards : 64;
        hdd_inp_card *c = hdd_mem_realloc(&d->alloc, d->cards, cap * sizeof *c);
        size_t *f = hdd_mem_realloc(&d->alloc, d->card_first, cap * sizeof *f);
        if (c) d->cards = c;
        if (f) d->card_first = f;
        if (!c || !f) return hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
        d->capcards = cap;
    }
    hdd_inp_card *c = &d->cards[d->ncards];
    memset(c, 0, sizeof *c);
    c->keyword = kw;
    c->param = par;
    c->nparam = npar;
    c->file = file;
    c->line = line;
    d->card_first[d->ncards] = d->ndlines;
    d->ncards++;
    return 0;
}

static int push_dline(reader *r, const char **field, size_t nf, const char *file, long line)
{
    hdd_inp_deck *d = r->d;
    if (d->ndlines == d->capdlines) {
        size_t cap = d->capdlines ? 2 * d->capdlines : 256;
        hdd_inp_dline *l = hdd_mem_realloc(&d->alloc, d->dlines, cap * sizeof *l);
        if (!l) return hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
        d->dlines = l;
        d->capdlines = cap;
    }
    hdd_inp_dline *l = &d->dlines[d->ndlines++];
    l->file = file;
    l->line = line;
    l->field = field;
    l->nfield = nf;
    return 0;
}

/* *HEADING text: one field, the line as written (trimmed), case kept. */
static int push_text(reader *r, const char *text, const char *file, long line)
{
    const char **field = arena_alloc(r->d, sizeof *field);
    if (!field || !(field[0] = clean_token(r->d, text, strlen(text), 0, 0)))
        return hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
    return push_dline(r, field, 1, file, line);
}

/* Adds one (joined) data line to the open card. */
static int push_data(reader *r, const char *text, const char *file, long line)
{
    hdd_inp_deck *d = r->d;
    if (d->ncards == 0) return hdd_error_set(r->err, HDD_EPARSE, file, line, "data line before the first keyword");
    if (strcmp(d->cards[d->ncards - 1].keyword, "HEADING") == 0) return push_text(r, text, file, line);
    size_t total;
    const char **starts;
    size_t *lens;
    if (split_commas_alloc(&d->alloc, text, &starts, &lens, &total))
        return hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
    size_t nf = total;
    /* a trailing comma (Gmsh writes set lists that way) adds no field */
    if (nf > 1 && trimmed_len(starts[nf - 1], lens[nf - 1]) == 0 && *skip_blank(starts[nf - 1]) == '\0') nf--;
    const char **field = arena_alloc(d, nf * sizeof *field);
    int rc = 0;
    if (!field) rc = HDD_ENOMEM;
    for (size_t i = 0; !rc && i < nf; i++) {
        field[i] = clean_token(d, starts[i], lens[i], 1, 0);
        if (!field[i]) rc = HDD_ENOMEM;
    }
    hdd_mem_free(&d->alloc, starts);
    hdd_mem_free(&d->alloc, lens);
    if (rc) return hdd_error_set(r->err, rc, file, line, "out of memory");
    return push_dline(r, field, nf, file, line);
}

static int flush_join(reader *r)
{
    if (!r->join || r->joinlen == 0) return 0;
    r->join[r->joinlen] = '\0';
    r->joinlen = 0;
    return push_data(r, r->join, r->join_file, r->join_line);
}

static int append_join(reader *r, const char *text, const char *file, long line)
{
    size_t n = strlen(text);
    if (r->joinlen == 0) {
        r->join_file = file;
        r->join_line = line;
    }
    if (r->joinlen + n + 1 > r->joincap) {
        size_t cap = (r->joinlen + n + 1) * 2;
        char *b = hdd_mem_realloc(&r->d->alloc, r->join, cap);
        if (!b) return hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
        r->join = b;
        r->joincap = cap;
    }
    memcpy(r->join + r->joinlen, text, n);
    r->joinlen += n;
    r->join[r->joinlen] = '\0';
    return 0;
}

/* Keywords whose data lines continue when they end with a comma. */
static int joins_data(const char *kw)
{
    return strcmp(kw, "ELEMENT") == 0;
}

static int read_source(reader *r, src *s);

static char *dir_join(hdd_inp_deck *d, const char *base, const char *rel)
{
    if (rel[0] == '/') return arena_strndup(d, rel, strlen(rel));
    const char *slash = strrchr(base, '/');
    size_t dn = slash ? (size_t)(slash - base) + 1 : 0;
    size_t rn = strlen(rel);
    char *p = arena_alloc(d, dn + rn + 1);
    if (!p) return NULL;
    memcpy(p, base, dn);
    memcpy(p + dn, rel, rn + 1);
    return p;
}

static int do_include(reader *r, const char *file, long line, const char *input)
{
    if (r->depth >= HDD_INP_MAX_INCLUDE_DEPTH)
        return hdd_error_set(r->err, HDD_EPARSE, file, line, "*INCLUDE nested deeper than %d (an include cycle?)",
                             HDD_INP_MAX_INCLUDE_DEPTH);
    char *path = dir_join(r->d, file, input);
    if (!path) return hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) /* a device or FIFO could block or never end */
        return hdd_error_set(r->err, HDD_EPARSE, file, line, "*INCLUDE: '%s' is not a regular file", path);
    FILE *f = fopen(path, "r");
    if (!f)
        return hdd_error_set(r->err, HDD_EPARSE, file, line, "*INCLUDE: cannot open '%s': %s", path, strerror(errno));
    src s = {0};
    s.a = &r->d->alloc;
    s.f = f;
    s.name = path;
    r->depth++;
    int rc = read_source(r, &s);
    r->depth--;
    fclose(f);
    hdd_mem_free(s.a, s.buf);
    return rc;
}

/* Parses one (already continued) keyword line, without the leading '*'. */
static int keyword_line(reader *r, const char *text, const char *file, long line)
{
    hdd_inp_deck *d = r->d;
    size_t total;
    const char **starts;
    size_t *lens;
    int rc = split_commas_alloc(&d->alloc, text, &starts, &lens, &total);
    hdd_inp_param *par = !rc && total > 1 ? arena_alloc(d, (total - 1) * sizeof *par) : NULL;
    if (rc || (total > 1 && !par)) {
        rc = hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
        goto done;
    }
    char *kw = clean_token(d, starts[0], lens[0], 1, 1);
    if (!kw) {
        rc = hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
        goto done;
    }
    if (kw[0] == '\0') {
        rc = hdd_error_set(r->err, HDD_EPARSE, file, line, "empty keyword");
        goto done;
    }
    size_t np = 0;
    for (size_t i = 1; i < total; i++) {
        const char *p = starts[i];
        size_t n = lens[i];
        if (trimmed_len(p, n) == 0) continue; /* empty parameter (a trailing comma) */
        const char *eq = memchr(p, '=', n);
        size_t nn = eq ? (size_t)(eq - p) : n;
        char *name = clean_token(d, p, nn, 1, 1);
        if (!name) {
            rc = hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
            goto done;
        }
        if (name[0] == '\0') {
            rc = hdd_error_set(r->err, HDD_EPARSE, file, line, "*%s: parameter without a name", kw);
            goto done;
        }
        char *value = NULL;
        if (eq) {
            value = clean_token(d, eq + 1, n - nn - 1, strcmp(name, "INPUT") != 0, 0);
            if (!value) {
                rc = hdd_error_set(r->err, HDD_ENOMEM, file, line, "out of memory");
                goto done;
            }
        }
        for (size_t j = 0; j < np; j++)
            if (strcmp(par[j].name, name) == 0) {
                rc = hdd_error_set(r->err, HDD_EPARSE, file, line, "*%s: parameter %s given twice", kw, name);
                goto done;
            }
        par[np].name = name;
        par[np].value = value;
        par[np].used = 0;
        np++;
    }
    if (strcmp(kw, "INCLUDE") == 0) {
        const char *input = NULL;
        for (size_t j = 0; j < np; j++) {
            if (strcmp(par[j].name, "INPUT") == 0)
                input = par[j].value;
            else {
                rc = hdd_error_set(r->err, HDD_EPARSE, file, line, "*INCLUDE: unknown parameter %s", par[j].name);
                goto done;
            }
        }
        if (!input || !input[0]) {
            rc = hdd_error_set(r->err, HDD_EPARSE, file, line, "*INCLUDE needs INPUT=file");
            goto done;
        }
        rc = do_include(r, file, line, input);
        goto done;
    }
    rc = push_card(r, kw, par, np, file, line);
done:
    hdd_mem_free(&d->alloc, starts);
    hdd_mem_free(&d->alloc, lens);
    return rc;
}

static int read_source(reader *r, src *s)
{
    int rc;
    char *kwbuf = NULL; /* keyword line being continued */
    size_t kwlen = 0, kwcap = 0;
    long kwline = 0;
    while ((rc = src_getline(s, r->err)) == 1) {
        const char *p = skip_blank(s->buf);
        if (p[0] == '*' && p[1] == '*') continue;
        if (kwbuf == NULL && is_blank_line(p)) continue;
        if (kwbuf || p[0] == '*') {
            if (!kwbuf) {
                rc = flush_join(r);
                if (rc) break;
                kwline = s->line;
                p++; /* the '*' */
            }
            size_t n = strlen(p);
            if (kwlen + n + 2 > kwcap) {
                size_t cap = (kwlen + n + 2) * 2;
                char *b = hdd_mem_realloc(s->a, kwbuf, cap);
                if (!b) {
                    rc = hdd_error_set(r->err, HDD_ENOMEM, s->name, s->line, "out of memory");
                    break;
                }
                kwbuf = b;
                kwcap = cap;
            }
            memcpy(kwbuf + kwlen, p, n + 1);
            kwlen += n;
            size_t t = trimmed_len(kwbuf, kwlen);
            if (t > 0 && kwbuf[t - 1] == ',') continue; /* continues on the next line */
            rc = keyword_line(r, kwbuf, s->name, kwline);
            hdd_mem_free(s->a, kwbuf);
            kwbuf = NULL;
            kwlen = kwcap = 0;
            if (rc) break;
            continue;
        }
        /* a data line */
        hdd_inp_deck *d = r->d;
        int join = d->ncards > 0 && joins_data(d->cards[d->ncards - 1].keyword);
        size_t t = trimmed_len(s->buf, strlen(s->buf));
        if (join && t > 0 && s->buf[t - 1] == ',') {
            rc = append_join(r, s->buf, s->name, s->line);
            if (rc) break;
            continue;
        }
        if (r->joinlen > 0) {
            rc = append_join(r, s->buf, s->name, s->line);
            if (!rc) rc = flush_join(r);
        } else {
            rc = push_data(r, s->buf, s->name, s->line);
        }
        if (rc) break;
    }
    if (rc == 0 && kwbuf) rc = keyword_line(r, kwbuf, s->name, kwline); /* ended on a trailing comma */
    if (rc == 0) rc = flush_join(r);
    hdd_mem_free(s->a, kwbuf);
    return rc < 0 ? rc : 0;
}

static int finish(hdd_inp_deck *d)
{
    for (size_t i = 0; i < d->ncards; i++) {
        size_t first = d->card_first[i];
        size_t last = i + 1 < d->ncards ? d->card_first[i + 1] : d->ndlines;
        d->cards[i].data = d->dlines ? d->dlines + first : NULL;
        d->cards[i].ndata = last - first;
    }
    return 0;
}

static int read_common(const char *name, FILE *f, const char *text, hdd_inp_deck **out, hdd_error *err)
{
    *out = NULL;
    hdd_inp_deck *d = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *d);
    if (!d) return hdd_error_set(err, HDD_ENOMEM, name, 0, "out of memory");
    d->alloc = *hdd_error_allocator(err);
    reader r = {0};
    r.d = d;
    r.err = err;
    src s = {0};
    s.a = &d->alloc;
    s.f = f;
    s.text = text;
    s.name = arena_strndup(d, name, strlen(name));
    int rc = s.name ? read_source(&r, &s) : hdd_error_set(err, HDD_ENOMEM, name, 0, "out of memory");
    hdd_mem_free(&d->alloc, s.buf);
    hdd_mem_free(&d->alloc, r.join);
    if (rc == 0) rc = finish(d);
    if (rc) {
        hdd_inp_deck_free(d);
        return rc;
    }
    *out = d;
    return 0;
}

int hdd_inp_deck_read(const char *path, hdd_inp_deck **out, hdd_error *err)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    int rc = read_common(path, f, NULL, out, err);
    fclose(f);
    return rc;
}

int hdd_inp_deck_read_string(const char *name, const char *text, hdd_inp_deck **out, hdd_error *err)
{
    return read_common(name, NULL, text, out, err);
}

/* ---- parameters ---- */
hdd_inp_param *hdd_inp_card_param(hdd_inp_card *c, const char *name)
{
    for (size_t i = 0; i < c->nparam; i++)
        if (strcmp(c->param[i].name, name) == 0) {
            c->param[i].used = 1;
            return &c->param[i];
        }
    return NULL;
}

const char *hdd_inp_card_value(hdd_inp_card *c, const char *name)
{
    hdd_inp_param *p = hdd_inp_card_param(c, name);
    return p ? p->value : NULL;
}

/* ---- fields ---- */
int hdd_inp_parse_real(const char *text, double *v)
{
    char buf[128];
    size_t n = strlen(text);
    if (n == 0 || n >= sizeof buf) return HDD_EPARSE;
    int digits = 0;
    for (size_t i = 0; i < n; i++) {
        char c = text[i];
        if (isdigit((unsigned char)c))
            digits = 1;
        else if (c == 'D' || c == 'd')
            c = 'E'; /* Fortran double-precision exponent */
        else if (!(c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'))
            return HDD_EPARSE;
        buf[i] = c;
    }
    buf[n] = '\0';
    if (!digits) return HDD_EPARSE;
    char *end;
    errno = 0;
    double x = strtod(buf, &end);
    if (end != buf + n || !isfinite(x) || errno == ERANGE) return HDD_EPARSE;
    *v = x;
    return 0;
}

int hdd_inp_field_real(const hdd_inp_dline *l, size_t i, int empty_ok, double def, const char *what, double *v,
                       hdd_error *err)
{
    const char *t = i < l->nfield ? l->field[i] : "";
    if (t[0] == '\0') {
        if (empty_ok) {
            *v = def;
            return 0;
        }
        return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "missing %s (field %zu)", what, i + 1);
    }
    if (hdd_inp_parse_real(t, v))
        return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "%s: '%s' is not a finite number", what, t);
    return 0;
}

int hdd_inp_field_is_int(const char *t)
{
    if (*t == '+' || *t == '-') t++;
    if (!*t) return 0;
    for (; *t; t++)
        if (!isdigit((unsigned char)*t)) return 0;
    return 1;
}

int hdd_inp_field_long(const hdd_inp_dline *l, size_t i, long lo, long hi, const char *what, long *v, hdd_error *err)
{
    const char *t = i < l->nfield ? l->field[i] : "";
    if (t[0] == '\0') return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "missing %s (field %zu)", what, i + 1);
    if (!hdd_inp_field_is_int(t))
        return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "%s: '%s' is not an integer", what, t);
    errno = 0;
    long long x = strtoll(t, NULL, 10);
    if (errno == ERANGE || x < lo || x > hi)
        return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "%s %s is out of range [%ld, %ld]", what, t, lo, hi);
    *v = (long)x;
    return 0;
}

int hdd_inp_generate(const hdd_inp_dline *l, long hi, size_t max_count, long **ids, size_t *n, hdd_error *err)
{
    *ids = NULL;
    *n = 0;
    long a, b, step = 1;
    if (l->nfield < 2 || l->nfield > 3)
        return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "GENERATE needs 'first, last[, step]', got %zu fields",
                             l->nfield);
    int rc = hdd_inp_field_long(l, 0, 1, hi, "GENERATE first id", &a, err);
    if (!rc) rc = hdd_inp_field_long(l, 1, 1, hi, "GENERATE last id", &b, err);
    if (!rc && l->nfield == 3 && l->field[2][0]) rc = hdd_inp_field_long(l, 2, 1, hi, "GENERATE step", &step, err);
    if (rc) return rc;
    if (b < a) return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "GENERATE: last id %ld < first id %ld", b, a);
    size_t count = (size_t)((b - a) / step) + 1;
    if (count > max_count)
        return hdd_error_set(err, HDD_EPARSE, l->file, l->line, "GENERATE: %zu ids exceed the limit %zu", count,
                             max_count);
    long *v = hdd_mem_malloc(hdd_error_allocator(err), count * sizeof *v);
    if (!v) return hdd_error_set(err, HDD_ENOMEM, l->file, l->line, "out of memory");
    for (size_t k = 0; k < count; k++)
        v[k] = a + (long)k * step;
    *ids = v;
    *n = count;
    return 0;
}
