/* uff58.c: Universal File Format dataset 58 (function at nodal DOF), ASCII and binary 58b,
 * reader and writer (record layout in include/hddyn/uff.h, after the UFF dataset 58
 * description of SDRC as kept by the University of Cincinnati's SDRL). */
#include "hddyn/uff.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Every dataset number the UFF standard lists (skipped when not 58): a number outside is an error. */
static const int known_datasets[] = {
    15,   18,   55,   58,   82,   151,  164,  1858, 2400, 2401, 2402, 2403, 2404, 2405, 2406, 2407, 2408,
    2409, 2410, 2411, 2412, 2413, 2414, 2415, 2416, 2417, 2418, 2419, 2420, 2421, 2422, 2423, 2424, 2425,
    2426, 2427, 2428, 2429, 2430, 2431, 2432, 2435, 2437, 2440, 2441, 2442, 2443, 2445, 2446, 2447, 2448,
    2449, 2450, 2451, 2452, 2453, 2454, 2455, 2456, 2457, 2461, 2462, 2463, 2464, 2465, 2466, 2467, 2468,
    2469, 2470, 2475, 2476, 2477, 773,  781,  788,  789,  790,  791,  792,  2453, 2467, 1860, 1861};
#define UFF_MAX_VALUES ((size_t)1 << 31)

typedef struct cursor {
    const char *name;
    const char *buf;
    size_t len, pos;
    long line; /* line number of the line that starts at pos (from 1) */
    size_t record;
} cursor;

/* Next line [*s, *s + *n) without its newline (and CR). 0 at the end of the buffer. */
static int next_line(cursor *c, const char **s, size_t *n)
{
    if (c->pos >= c->len) return 0;
    const char *p = c->buf + c->pos;
    const char *e = memchr(p, '\n', c->len - c->pos);
    size_t l = e ? (size_t)(e - p) : c->len - c->pos;
    c->pos += l + (e ? 1 : 0);
    c->line++;
    *s = p;
    *n = l;
    if (l && p[l - 1] == '\r') (*n)--;
    return 1;
}

static int is_delim(const char *s, size_t n)
{
    size_t i = 0;
    while (i < n && s[i] == ' ')
        i++;
    if (n - i < 2 || s[i] != '-' || s[i + 1] != '1') return 0;
    for (i += 2; i < n; i++)
        if (!isspace((unsigned char)s[i])) return 0;
    return 1;
}

/* Copies field [a, a + w) of line s (length n) into buf, blanks trimmed. */
static void field(const char *s, size_t n, size_t a, size_t w, char *buf, size_t len)
{
    size_t b = a + w > n ? n : a + w;
    if (a > n) a = n;
    while (a < b && isspace((unsigned char)s[a]))
        a++;
    while (b > a && isspace((unsigned char)s[b - 1]))
        b--;
    size_t k = b - a < len - 1 ? b - a : len - 1;
    memcpy(buf, s + a, k);
    buf[k] = '\0';
}

static int field_long(const char *s, size_t n, size_t a, size_t w, long *v)
{
    char b[64];
    field(s, n, a, w, b, sizeof b);
    if (!b[0]) {
        *v = 0; /* blank integer fields read as 0, as Fortran's list-directed I format does */
        return 0;
    }
    char *end;
    errno = 0;
    long x = strtol(b, &end, 10);
    if (errno || *end) return -1;
    *v = x;
    return 0;
}

/* Fortran E/D field: 'D' exponents allowed. */
static int parse_fortran_real(char *b, double *v)
{
    if (!b[0]) {
        *v = 0;
        return 0;
    }
    for (char *p = b; *p; p++)
        if (*p == 'D' || *p == 'd') *p = 'E';
    char *end;
    errno = 0;
    double x = strtod(b, &end);
    while (*end && isspace((unsigned char)*end))
        end++;
    if (end == b || *end) return -1;
    *v = x;
    return 0;
}

static int field_real(const char *s, size_t n, size_t a, size_t w, double *v)
{
    char b[64];
    field(s, n, a, w, b, sizeof b);
    return parse_fortran_real(b, v);
}

#define BAD(c, ln, ...)                                                                                                \
    do {                                                                                                               \
        char m_[640];                                                                                                  \
        snprintf(m_, sizeof m_, __VA_ARGS__);                                                                          \
        return hdd_error_set(err, HDD_EPARSE, (c)->name, (ln), "UFF record %zu (dataset 58): %s", (c)->record, m_);    \
    } while (0)

static int want_line(cursor *c, const char **s, size_t *n, const char *what, hdd_error *err)
{
    if (!next_line(c, s, n) || is_delim(*s, *n)) BAD(c, c->line, "truncated: the file ends before %s", what);
    return 0;
}

/* Blank text fields ("NONE" entity names as other tools write), zero numbers, no arrays; the
 * arrays to come from a. */
static void record_defaults(hdd_uff58 *r, const hdd_allocator *a)
{
    memset(r, 0, sizeof *r);
    r->alloc = *a;
    for (int i = 0; i < 5; i++)
        strcpy(r->id[i], "NONE");
    strcpy(r->rsp_entity, "NONE");
    strcpy(r->ref_entity, "NONE");
    for (int i = 0; i < 4; i++) {
        strcpy(r->axis[i].label, "NONE");
        strcpy(r->axis[i].units, "NONE");
    }
    r->even = 1;
    r->ord_type = HDD_UFF_COMPLEX_DOUBLE;
}

/* Frees r's arrays (not r: the records of a file live in its array). */
static void record_clear(hdd_uff58 *r)
{
    hdd_mem_free(&r->alloc, r->x);
    hdd_mem_free(&r->alloc, r->re);
    hdd_mem_free(&r->alloc, r->im);
    r->x = r->re = r->im = NULL;
}

static int is_complex(int t)
{
    return t == HDD_UFF_COMPLEX_SINGLE || t == HDD_UFF_COMPLEX_DOUBLE;
}

int hdd_uff58_create(size_t n, int ord_type, hdd_uff58 **out, hdd_error *err)
{
    *out = NULL;
    if (ord_type != HDD_UFF_REAL_SINGLE && ord_type != HDD_UFF_REAL_DOUBLE && ord_type != HDD_UFF_COMPLEX_SINGLE &&
        ord_type != HDD_UFF_COMPLEX_DOUBLE)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "UFF 58: ordinate data type %d", ord_type);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_uff58 *r = hdd_mem_malloc(a, sizeof *r);
    if (!r) return hdd_error_nomem(err);
    record_defaults(r, a);
    r->ord_type = ord_type;
    r->n = n;
    const size_t m = n ? n : 1;
    r->x = hdd_mem_calloc(a, m, sizeof *r->x);
    r->re = hdd_mem_calloc(a, m, sizeof *r->re);
    if (is_complex(ord_type)) r->im = hdd_mem_calloc(a, m, sizeof *r->im);
    if (!r->x || !r->re || (is_complex(ord_type) && !r->im)) {
        hdd_uff58_free(r);
        return hdd_error_nomem(err);
    }
    *out = r;
    return HDD_OK;
}

void hdd_uff58_free(hdd_uff58 *r)
{
    if (!r) return;
    record_clear(r);
    hdd_allocator a = r->alloc;
    hdd_mem_free(&a, r);
}

void hdd_uff_file_free(hdd_uff_file *f)
{
    if (!f) return;
    hdd_allocator a = f->alloc; /* f itself is freed through it last */
    for (size_t i = 0; i < f->n; i++)
        record_clear(&f->rec[i]);
    hdd_mem_free(&a, f->rec);
    hdd_mem_free(&a, f->line);
    hdd_mem_free(&a, f->record);
    hdd_mem_free(&a, f);
}

int hdd_uff_sniff(const char *buf, size_t len)
{
    cursor c = {"", buf, len, 0, 0, 0};
    const char *s;
    size_t n;
    while (next_line(&c, &s, &n)) {
        size_t i = 0;
        while (i < n && isspace((unsigned char)s[i]))
            i++;
        if (i == n) continue;
        return is_delim(s, n);
    }
    return 0;
}

static int is_single(int t)
{
    return t == HDD_UFF_REAL_SINGLE || t == HDD_UFF_COMPLEX_SINGLE;
}

/* Values per point: abscissa (uneven only) + 1 or 2 ordinates. */
static size_t per_point(const hdd_uff58 *r)
{
    return (r->even ? 0u : 1u) + (is_complex(r->ord_type) ? 2u : 1u);
}

/* ASCII field widths of value k (0-based within a point) and values per line. */
static void ascii_layout(const hdd_uff58 *r, size_t *per_line, size_t widths[6])
{
    if (is_single(r->ord_type)) {
        *per_line = 6;
        for (int i = 0; i < 6; i++)
            widths[i] = 13;
    } else if (r->even) {
        *per_line = 4;
        for (int i = 0; i < 4; i++)
            widths[i] = 20;
    } else if (!is_complex(r->ord_type)) { /* 2(E13.5,E20.12) */
        *per_line = 4;
        widths[0] = widths[2] = 13;
        widths[1] = widths[3] = 20;
    } else { /* E13.5,2E20.12 */
        *per_line = 3;
        widths[0] = 13;
        widths[1] = widths[2] = 20;
    }
}

static int store_values(hdd_uff58 *r, const double *v)
{
    size_t pp = per_point(r);
    for (size_t k = 0; k < r->n; k++) {
        const double *p = v + pp * k;
        size_t j = 0;
        r->x[k] = r->even ? r->xmin + (double)k * r->dx : p[j++];
        r->re[k] = p[j++];
        if (r->im) r->im[k] = p[j];
    }
    return 0;
}

static uint64_t load_u(const unsigned char *p, int nbytes, int big)
{
    uint64_t u = 0;
    for (int i = 0; i < nbytes; i++) {
        int b = big ? i : nbytes - 1 - i;
        u = (u << 8) | p[b];
    }
    return u;
}

/* The dataset line: "    58", or "    58b" and its binary header (byte order, IEEE 754, 11
 * ASCII lines, *nbytes of data). */
static int read58_dataset_line(cursor *c, const char *hdr, size_t hn, hdd_uff58 *r, size_t *nbytes, hdd_error *err)
{
    *nbytes = 0;
    if (!(hn >= 7 && (hdr[6] == 'b' || hdr[6] == 'B'))) return 0;
    long bo, fp, na, nb;
    if (field_long(hdr, hn, 7, 6, &bo) || field_long(hdr, hn, 13, 6, &fp) || field_long(hdr, hn, 19, 12, &na) ||
        field_long(hdr, hn, 31, 12, &nb))
        BAD(c, c->line, "58b header is not (I6,A1,I6,I6,I12,I12,...)");
    if (bo != 1 && bo != 2) BAD(c, c->line, "58b byte ordering %ld (1 little-endian or 2 big-endian)", bo);
    if (fp != 2) BAD(c, c->line, "58b floating-point format %ld: only 2 (IEEE 754) is read", fp);
    if (na != 11) BAD(c, c->line, "58b announces %ld ASCII lines; dataset 58 has 11", na);
    if (nb < 0) BAD(c, c->line, "58b byte count %ld", nb);
    r->binary = 1;
    r->big_endian = bo == 2;
    *nbytes = (size_t)nb;
    return 0;
}

/* Record 6, DOF identification: 2(I5,I10),2(1X,10A1,I10,I4). */
static int read58_record6(cursor *c, hdd_uff58 *r, hdd_error *err)
{
    const char *s = NULL;
    size_t n = 0;
    int rc;
    if ((rc = want_line(c, &s, &n, "record 6", err))) return rc;
    long ft, fid, ver, lc, rn, rd, fn, fd;
    if (field_long(s, n, 0, 5, &ft) || field_long(s, n, 5, 10, &fid) || field_long(s, n, 15, 5, &ver) ||
        field_long(s, n, 20, 10, &lc) || field_long(s, n, 41, 10, &rn) || field_long(s, n, 51, 4, &rd) ||
        field_long(s, n, 66, 10, &fn) || field_long(s, n, 76, 4, &fd))
        BAD(c, c->line, "record 6 is not 2(I5,I10),2(1X,10A1,I10,I4)");
    field(s, n, 31, 10, r->rsp_entity, sizeof r->rsp_entity);
    field(s, n, 56, 10, r->ref_entity, sizeof r->ref_entity);
    if (rd < -6 || rd > 6 || fd < -6 || fd > 6) BAD(c, c->line, "direction code %ld/%ld outside -6..6", rd, fd);
    r->func_type = (int)ft;
    r->func_id = fid;
    r->version = ver;
    r->load_case = lc;
    r->rsp_node = rn;
    r->rsp_dir = (int)rd;
    r->ref_node = fn;
    r->ref_dir = (int)fd;
    return 0;
}

/* Record 7, data form: 3I10,3E13.5 (ordinate type, values, spacing, xmin, dx, z). */
static int read58_record7(cursor *c, hdd_uff58 *r, hdd_error *err)
{
    const char *s = NULL;
    size_t n = 0;
    int rc;
    if ((rc = want_line(c, &s, &n, "record 7", err))) return rc;
    long ot, np, sp;
    if (field_long(s, n, 0, 10, &ot) || field_long(s, n, 10, 10, &np) || field_long(s, n, 20, 10, &sp) ||
        field_real(s, n, 30, 13, &r->xmin) || field_real(s, n, 43, 13, &r->dx) || field_real(s, n, 56, 13, &r->zval))
        BAD(c, c->line, "record 7 is not 3I10,3E13.5");
    if (ot != 2 && ot != 4 && ot != 5 && ot != 6)
        BAD(c, c->line, "ordinate data type %ld (2, 4, 5 or 6: real/complex, single/double)", ot);
    if (np <= 0) BAD(c, c->line, "number of values %ld", np);
    if ((size_t)np > UFF_MAX_VALUES) BAD(c, c->line, "%ld values: over the limit of 2^31", np);
    if (sp != 0 && sp != 1) BAD(c, c->line, "abscissa spacing %ld (0 uneven, 1 even)", sp);
    r->ord_type = (int)ot;
    r->n = (size_t)np;
    r->even = (int)sp;
    if (r->even && !(r->dx > 0)) BAD(c, c->line, "even abscissa with increment %g", r->dx);
    return 0;
}

/* Records 1-11: ID lines 1-5, records 6 and 7, axes 8-11 (I10,3I5,2(1X,20A1)). */
static int read58_header(cursor *c, hdd_uff58 *r, hdd_error *err)
{
    const char *s = NULL;
    size_t n = 0;
    int rc;
    for (int i = 0; i < 5; i++) {
        if ((rc = want_line(c, &s, &n, "ID lines 1-5", err))) return rc;
        field(s, n, 0, 80, r->id[i], sizeof r->id[i]);
    }
    rc = read58_record6(c, r, err);
    if (!rc) rc = read58_record7(c, r, err);
    if (rc) return rc;
    for (int a = 0; a < 4; a++) {
        if ((rc = want_line(c, &s, &n, "records 8-11", err))) return rc;
        long st, le, fe, te;
        if (field_long(s, n, 0, 10, &st) || field_long(s, n, 10, 5, &le) || field_long(s, n, 15, 5, &fe) ||
            field_long(s, n, 20, 5, &te))
            BAD(c, c->line, "record %d is not I10,3I5,2(1X,20A1)", 8 + a);
        r->axis[a].spec_type = (int)st;
        r->axis[a].len_exp = (int)le;
        r->axis[a].force_exp = (int)fe;
        r->axis[a].temp_exp = (int)te;
        field(s, n, 26, 20, r->axis[a].label, sizeof r->axis[a].label);
        field(s, n, 47, 20, r->axis[a].units, sizeof r->axis[a].units);
    }
    return 0;
}

/* Record 12 of a 58b dataset: nv values in nbytes of IEEE 754 in r's byte order, then the
 * closing delimiter (the dataset started at start_line). */
static int read58_binary_values(cursor *c, const hdd_uff58 *r, size_t nbytes, long start_line, double *v, size_t nv,
                                hdd_error *err)
{
    size_t w = is_single(r->ord_type) ? 4 : 8;
    if (nbytes != nv * w)
        BAD(c, start_line + 1, "58b header announces %zu bytes; %zu values of %zu bytes need %zu", nbytes, nv, w,
            nv * w);
    if (c->len - c->pos < nbytes) {
        size_t have = c->len - c->pos;
        BAD(c, c->line + 1, "truncated: binary data of %zu bytes, the file holds %zu more", nbytes, have);
    }
    const unsigned char *p = (const unsigned char *)c->buf + c->pos;
    for (size_t k = 0; k < nv; k++) {
        uint64_t u = load_u(p + w * k, (int)w, r->big_endian);
        if (w == 4) {
            uint32_t u32 = (uint32_t)u;
            float f;
            memcpy(&f, &u32, 4);
            v[k] = (double)f;
        } else
            memcpy(&v[k], &u, 8);
    }
    /* count the newlines inside the binary block so that later line numbers stay right */
    for (size_t k = 0; k < nbytes; k++)
        if (p[k] == '\n') c->line++;
    c->pos += nbytes;
    /* the delimiter follows, on the same line as the data's end or after a newline */
    const char *q = c->buf + c->pos;
    size_t rest = c->len - c->pos, k = 0;
    while (k < rest && (q[k] == '\n' || q[k] == '\r')) {
        if (q[k] == '\n') c->line++;
        k++;
    }
    c->pos += k;
    const char *s = NULL;
    size_t n = 0;
    if (!next_line(c, &s, &n) || !is_delim(s, n))
        BAD(c, c->line, "no closing -1 after the binary data (truncated or a wrong byte count)");
    return 0;
}

/* Record 12 in ASCII: nv values in the fixed fields of r's layout (or, where a line does not
 * parse so, blank-separated), then the closing delimiter. */
static int read58_ascii_values(cursor *c, const hdd_uff58 *r, double *v, size_t nv, hdd_error *err)
{
    const char *s = NULL;
    size_t n = 0;
    size_t per_line, widths[6], k = 0;
    ascii_layout(r, &per_line, widths);
    while (k < nv) {
        if (!next_line(c, &s, &n) || is_delim(s, n))
            BAD(c, c->line, "truncated: %zu of %zu values (%zu points) before the end of the dataset", k, nv, r->n);
        size_t a = 0;
        int fixed_ok = 1;
        size_t k0 = k;
        for (size_t j = 0; j < per_line && k < nv && a < n; j++) {
            char b[64];
            field(s, n, a, widths[j], b, sizeof b);
            a += widths[j];
            if (!b[0]) break;
            if (parse_fortran_real(b, &v[k])) {
                fixed_ok = 0;
                break;
            }
            k++;
        }
        if (!fixed_ok) { /* free-format line: blank-separated numbers */
            k = k0;
            char tmp[512];
            size_t l = n < sizeof tmp - 1 ? n : sizeof tmp - 1;
            memcpy(tmp, s, l);
            tmp[l] = '\0';
            char *save = NULL;
            for (char *t = strtok_r(tmp, " \t", &save); t && k < nv; t = strtok_r(NULL, " \t", &save)) {
                if (parse_fortran_real(t, &v[k])) BAD(c, c->line, "'%s' is not a number", t);
                k++;
            }
        }
        if (k == k0) BAD(c, c->line, "a data line without values");
    }
    if (!next_line(c, &s, &n) || !is_delim(s, n)) BAD(c, c->line, "%zu values expected, more found (or no closing -1)", nv);
    return 0;
}

static int read58(cursor *c, const char *hdr, size_t hn, hdd_uff58 *r, const hdd_allocator *a, hdd_error *err)
{
    const long start_line = c->line;
    record_defaults(r, a);
    size_t nbytes;
    int rc = read58_dataset_line(c, hdr, hn, r, &nbytes, err);
    if (!rc) rc = read58_header(c, r, err);
    if (rc) return rc;
    size_t pp = per_point(r), nv = pp * r->n;
    r->x = hdd_mem_malloc(a, r->n * sizeof(double));
    r->re = hdd_mem_malloc(a, r->n * sizeof(double));
    if (is_complex(r->ord_type)) r->im = hdd_mem_malloc(a, r->n * sizeof(double));
    double *v = hdd_mem_malloc(a, nv * sizeof(double));
    if (!r->x || !r->re || (is_complex(r->ord_type) && !r->im) || !v) {
        hdd_mem_free(a, v);
        return hdd_error_set(err, HDD_ENOMEM, c->name, c->line, "out of memory");
    }
    rc = r->binary ? read58_binary_values(c, r, nbytes, start_line, v, nv, err) : read58_ascii_values(c, r, v, nv, err);
    if (!rc) store_values(r, v);
    hdd_mem_free(a, v);
    if (rc) return rc;
    for (size_t k = 0; k < r->n; k++) {
        int finite = isfinite(r->re[k]) && (!r->im || isfinite(r->im[k])) && isfinite(r->x[k]);
        if (!finite) BAD(c, start_line, "value %zu is not finite", k + 1);
    }
    return 0;
}

int hdd_uff_read_buffer(const char *name, const char *buf, size_t len, hdd_uff_file **out, hdd_error *err)
{
    *out = NULL;
    hdd_uff_file *f = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *f);
    if (!f) return hdd_error_nomem(err);
    f->alloc = *hdd_error_allocator(err);
    cursor c = {name, buf, len, 0, 0, 0};
    const char *s;
    size_t n, cap = 0;
    int rc = 0;
    while (next_line(&c, &s, &n)) {
        size_t i = 0;
        while (i < n && isspace((unsigned char)s[i]))
            i++;
        if (i == n) continue;
        if (!is_delim(s, n)) {
            rc = hdd_error_set(err, HDD_EPARSE, name, c.line,
                               "not a Universal File Format file: expected the -1 "
                               "that opens a dataset");
            goto fail;
        }
        long dline = c.line;
        c.record++;
        if (!next_line(&c, &s, &n)) {
            rc = hdd_error_set(err, HDD_EPARSE, name, dline, "UFF record %zu: truncated: no dataset number", c.record);
            goto fail;
        }
        char num[16];
        field(s, n, 0, 6, num, sizeof num);
        char *end;
        long ds = strtol(num, &end, 10);
        if (!num[0] || *end) {
            rc = hdd_error_set(err, HDD_EPARSE, name, c.line, "UFF record %zu: '%s' is not a dataset number", c.record,
                               num);
            goto fail;
        }
        int binary = n >= 7 && (s[6] == 'b' || s[6] == 'B');
        if (ds == 58) {
            if (f->n == cap) {
                size_t nc = cap ? 2 * cap : 16;
                hdd_uff58 *nr = hdd_mem_realloc(&f->alloc, f->rec, nc * sizeof *nr);
                if (nr) f->rec = nr;
                long *nl = hdd_mem_realloc(&f->alloc, f->line, nc * sizeof *nl);
                if (nl) f->line = nl;
                size_t *nd = hdd_mem_realloc(&f->alloc, f->record, nc * sizeof *nd);
                if (nd) f->record = nd;
                if (!nr || !nl || !nd) {
                    rc = hdd_error_nomem(err);
                    goto fail;
                }
                cap = nc;
            }
            hdd_uff58 *r = &f->rec[f->n];
            f->line[f->n] = dline;
            f->record[f->n] = c.record;
            f->n++;
            if ((rc = read58(&c, s, n, r, &f->alloc, err))) goto fail;
            continue;
        }
        int known = 0;
        for (size_t k = 0; k < sizeof known_datasets / sizeof known_datasets[0]; k++)
            if (known_datasets[k] == ds) known = 1;
        if (!known) {
            rc = hdd_error_set(err, HDD_EPARSE, name, c.line, "UFF record %zu: unknown dataset %ld", c.record, ds);
            goto fail;
        }
        if (binary) {
            rc = hdd_error_set(err, HDD_EPARSE, name, c.line,
                               "UFF record %zu: binary dataset %ldb is not read (only 58b); convert it to ASCII",
                               c.record, ds);
            goto fail;
        }
        int closed = 0;
        while (next_line(&c, &s, &n))
            if (is_delim(s, n)) {
                closed = 1;
                break;
            }
        if (!closed) {
            rc = hdd_error_set(err, HDD_EPARSE, name, dline, "UFF record %zu (dataset %ld): truncated: no closing -1",
                               c.record, ds);
            goto fail;
        }
    }
    *out = f;
    return 0;
fail:
    hdd_uff_file_free(f);
    return rc;
}

int hdd_uff_read(const char *path, hdd_uff_file **out, hdd_error *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    size_t cap = 1 << 16, len = 0;
    const hdd_allocator *a = hdd_error_allocator(err);
    char *buf = hdd_mem_malloc(a, cap);
    int rc = 0;
    if (!buf) {
        fclose(fp);
        return hdd_error_nomem(err);
    }
    for (;;) {
        if (len == cap) {
            char *nb = hdd_mem_realloc(a, buf, 2 * cap);
            if (!nb) {
                rc = hdd_error_nomem(err);
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t k = fread(buf + len, 1, cap - len, fp);
        len += k;
        if (k == 0) {
            if (ferror(fp)) rc = hdd_error_set(err, HDD_EIO, path, 0, "read error");
            break;
        }
    }
    fclose(fp);
    if (!rc) rc = hdd_uff_read_buffer(path, buf, len, out, err);
    hdd_mem_free(a, buf);
    return rc;
}

/* ---- writer ---- */

static void put_u(unsigned char *p, uint64_t u, int nbytes, int big)
{
    for (int i = 0; i < nbytes; i++) {
        int b = big ? nbytes - 1 - i : i;
        p[b] = (unsigned char)(u & 0xffu);
        u >>= 8;
    }
}

/* The values of point k as record 12 holds them: the abscissa (uneven only), re, im (complex). */
static size_t point_values(const hdd_uff58 *r, size_t k, double vals[3])
{
    size_t j = 0;
    if (!r->even) vals[j++] = r->x[k];
    vals[j++] = r->re[k];
    if (is_complex(r->ord_type)) vals[j++] = r->im[k];
    return j;
}

int hdd_uff58_write(FILE *f, const hdd_uff58 *r, hdd_error *err)
{
    int ot = r->ord_type;
    if (ot != 2 && ot != 4 && ot != 5 && ot != 6)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "UFF 58: ordinate data type %d", ot);
    if (r->n == 0 || !r->re || (is_complex(ot) && !r->im) || (!r->even && !r->x))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "UFF 58: no values");
    if (r->rsp_dir < -6 || r->rsp_dir > 6 || r->ref_dir < -6 || r->ref_dir > 6)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "UFF 58: direction code outside -6..6");
    size_t pp = per_point(r), nv = pp * r->n, w = is_single(ot) ? 4 : 8;
    fprintf(f, "%6d\n", -1);
    if (r->binary)
        fprintf(f, "%6d%c%6d%6d%12d%12zu%6d%6d%12d%12d\n", 58, 'b', r->big_endian ? 2 : 1, 2, 11, nv * w, 0, 0, 0, 0);
    else
        fprintf(f, "%6d\n", 58);
    for (int i = 0; i < 5; i++)
        fprintf(f, "%-80.80s\n", r->id[i]);
    fprintf(f, "%5d%10ld%5ld%10ld %-10.10s%10ld%4d %-10.10s%10ld%4d\n", r->func_type, r->func_id, r->version,
            r->load_case, r->rsp_entity, r->rsp_node, r->rsp_dir, r->ref_entity, r->ref_node, r->ref_dir);
    fprintf(f, "%10d%10zu%10d%13.5E%13.5E%13.5E\n", ot, r->n, r->even, r->even ? r->xmin : 0.0, r->even ? r->dx : 0.0,
            r->zval);
    for (int a = 0; a < 4; a++)
        fprintf(f, "%10d%5d%5d%5d %-20.20s %-20.20s\n", r->axis[a].spec_type, r->axis[a].len_exp, r->axis[a].force_exp,
                r->axis[a].temp_exp, r->axis[a].label, r->axis[a].units);
    if (r->binary) {
        unsigned char b[8];
        for (size_t k = 0; k < r->n; k++) {
            double vals[3];
            const size_t j = point_values(r, k, vals);
            for (size_t q = 0; q < j; q++) {
                uint64_t u;
                if (w == 4) {
                    float fl = (float)vals[q];
                    uint32_t u32;
                    memcpy(&u32, &fl, 4);
                    u = u32;
                } else
                    memcpy(&u, &vals[q], 8);
                put_u(b, u, (int)w, r->big_endian);
                if (fwrite(b, 1, w, f) != w) return hdd_error_set(err, HDD_EIO, NULL, 0, "UFF 58: write error");
            }
        }
        fprintf(f, "%6d\n", -1);
    } else {
        size_t per_line, widths[6], col = 0;
        ascii_layout(r, &per_line, widths);
        for (size_t k = 0; k < r->n; k++) {
            double vals[3];
            const size_t j = point_values(r, k, vals);
            for (size_t q = 0; q < j; q++) {
                if (widths[col] == 13)
                    fprintf(f, "%13.5E", vals[q]);
                else
                    fprintf(f, "%20.12E", vals[q]);
                if (++col == per_line) {
                    fputc('\n', f);
                    col = 0;
                }
            }
        }
        if (col) fputc('\n', f);
        fprintf(f, "%6d\n", -1);
    }
    (void)nv;
    return ferror(f) ? hdd_error_set(err, HDD_EIO, NULL, 0, "UFF 58: write error") : 0;
}
