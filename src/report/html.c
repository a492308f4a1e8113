/* html.c: a minimal HTML document builder for the reproduction report (see report.h).
 * Self-contained output: inline CSS, images referenced by relative path, no scripts, no
 * network. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/report.h"

struct hdd_report {
    char *buf;
    size_t len, cap;
    int oom;
    char *title;
    char *toc;
    size_t toc_len, toc_cap;
    char **strs; /* hdd_report_strf's strings */
    size_t nstrs, cap_strs;
    int quick;
    hdd_allocator alloc; /* of the context that created it: every buffer comes from it */
};

/* Appends n bytes of s to one of r's buffers (grown through r's allocator). */
static void put_to(hdd_report *r, char **buf, size_t *len, size_t *cap, const char *s, size_t n)
{
    if (r->oom) return;
    if (*len + n + 1 > *cap) {
        size_t nc = (*cap ? *cap : 4096);
        while (nc < *len + n + 1) nc *= 2;
        char *nb = hdd_mem_realloc(&r->alloc, *buf, nc);
        if (!nb) {
            r->oom = 1;
            return;
        }
        *buf = nb;
        *cap = nc;
    }
    memcpy(*buf + *len, s, n);
    *len += n;
    (*buf)[*len] = '\0';
}

static void put(hdd_report *r, const char *s) { put_to(r, &r->buf, &r->len, &r->cap, s, strlen(s)); }

static void put_esc_to(hdd_report *r, char **buf, size_t *len, size_t *cap, const char *s)
{
    for (const char *p = s; *p; p++) {
        const char *e = NULL;
        switch (*p) {
        case '&': e = "&amp;"; break;
        case '<': e = "&lt;"; break;
        case '>': e = "&gt;"; break;
        case '"': e = "&quot;"; break;
        default: break;
        }
        if (e) put_to(r, buf, len, cap, e, strlen(e));
        else put_to(r, buf, len, cap, p, 1);
    }
}

static void esc(hdd_report *r, const char *s) { put_esc_to(r, &r->buf, &r->len, &r->cap, s ? s : ""); }

int hdd_report_create(const char *title, hdd_report **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_report *r = hdd_mem_calloc(a, 1, sizeof *r);
    if (r) r->alloc = *a;
    if (!r || !(r->title = hdd_mem_strdup(a, title))) {
        hdd_mem_free(a, r);
        return hdd_error_nomem(err);
    }
    *out = r;
    return HDD_OK;
}

void hdd_report_free(hdd_report *r)
{
    if (!r) return;
    const hdd_allocator a = r->alloc;
    for (size_t i = 0; i < r->nstrs; i++) hdd_mem_free(&a, r->strs[i]);
    HDD_MEM_FREE_ALL(&a, r->buf, r->title, r->toc, r->strs, r);
}

/* The formatted string (the caller frees it through r->alloc), or NULL with the report marked out of memory. */
static char *vformat(hdd_report *r, const char *fmt, va_list ap)
{
    char *s = hdd_mem_vstrdupf(&r->alloc, fmt, ap);
    if (!s) r->oom = 1;
    return s;
}

const char *hdd_report_strf(hdd_report *r, const char *fmt, ...)
{
    if (r->oom) return "";
    if (r->nstrs == r->cap_strs) {
        size_t nc = r->cap_strs ? 2 * r->cap_strs : 64;
        char **ns = hdd_mem_realloc(&r->alloc, r->strs, nc * sizeof *ns);
        if (!ns) {
            r->oom = 1;
            return "";
        }
        r->strs = ns;
        r->cap_strs = nc;
    }
    va_list ap;
    va_start(ap, fmt);
    char *s = vformat(r, fmt, ap);
    va_end(ap);
    if (!s) return "";
    r->strs[r->nstrs++] = s;
    return s;
}

int hdd_report_failed(const hdd_report *r) { return r->oom; }

void hdd_report_set_quick(hdd_report *r, int quick) { r->quick = quick != 0; }

int hdd_report_quick(const hdd_report *r) { return r->quick; }

void hdd_report_section(hdd_report *r, const char *id, const char *title)
{
    put(r, "<h2 id=\"");
    esc(r, id);
    put(r, "\">");
    esc(r, title);
    put(r, "</h2>\n");
    const char *a = "<li><a href=\"#";
    put_to(r, &r->toc, &r->toc_len, &r->toc_cap, a, strlen(a));
    put_esc_to(r, &r->toc, &r->toc_len, &r->toc_cap, id);
    put_to(r, &r->toc, &r->toc_len, &r->toc_cap, "\">", 2);
    put_esc_to(r, &r->toc, &r->toc_len, &r->toc_cap, title);
    put_to(r, &r->toc, &r->toc_len, &r->toc_cap, "</a></li>\n", 10);
}

void hdd_report_subsection(hdd_report *r, const char *title)
{
    put(r, "<h3>");
    esc(r, title);
    put(r, "</h3>\n");
}

void hdd_report_text(hdd_report *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *tmp = vformat(r, fmt, ap);
    va_end(ap);
    if (!tmp) return;
    put(r, "<p>");
    esc(r, tmp);
    put(r, "</p>\n");
    hdd_mem_free(&r->alloc, tmp);
}

void hdd_report_table(hdd_report *r, const char *caption, size_t ncols, const char *const *header, size_t nrows,
                      const char *const *cells)
{
    put(r, "<table>\n");
    if (caption) {
        put(r, "<caption>");
        esc(r, caption);
        put(r, "</caption>\n");
    }
    put(r, "<tr>");
    for (size_t c = 0; c < ncols; c++) {
        put(r, "<th>");
        esc(r, header[c]);
        put(r, "</th>");
    }
    put(r, "</tr>\n");
    for (size_t i = 0; i < nrows; i++) {
        put(r, "<tr>");
        for (size_t c = 0; c < ncols; c++) {
            put(r, "<td>");
            esc(r, cells[i * ncols + c]);
            put(r, "</td>");
        }
        put(r, "</tr>\n");
    }
    put(r, "</table>\n");
}

void hdd_report_figure(hdd_report *r, const char *file, const char *caption)
{
    put(r, "<figure><img src=\"");
    esc(r, file);
    put(r, "\" alt=\"");
    esc(r, caption);
    put(r, "\"><figcaption>");
    esc(r, caption);
    put(r, "</figcaption></figure>\n");
}

void hdd_report_check(hdd_report *r, int passed, const char *statement, const char *evidence)
{
    put(r, passed ? "<div class=\"check pass\"><b>&#10003; holds:</b> " : "<div class=\"check fail\"><b>&#10007; does not hold:</b> ");
    esc(r, statement);
    if (evidence) {
        put(r, "<br><span class=\"ev\">");
        esc(r, evidence);
        put(r, "</span>");
    }
    put(r, "</div>\n");
}

void hdd_report_missing(hdd_report *r, const char *what, const char *why)
{
    put(r, "<div class=\"missing\"><b>Missing:</b> ");
    esc(r, what);
    put(r, " &mdash; ");
    esc(r, why);
    put(r, "</div>\n");
}

void hdd_report_code(hdd_report *r, const char *text)
{
    put(r, "<pre>");
    esc(r, text);
    put(r, "</pre>\n");
}

int hdd_report_write(const hdd_report *r, FILE *f, hdd_error *err)
{
    if (r->oom) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory while building the report");
    fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>");
    for (const char *p = r->title; *p; p++) {
        if (*p == '<') fputs("&lt;", f);
        else if (*p == '&') fputs("&amp;", f);
        else fputc(*p, f);
    }
    fprintf(f, "</title>\n<style>\n"
               "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\n"
               "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}\n"
               "th{background:#eee}caption{font-weight:bold;text-align:left;padding:4px 0}\n"
               "figure{display:inline-block;margin:0.5em;vertical-align:top;max-width:520px}"
               "figure img{max-width:100%%;border:1px solid #ddd}\n"
               "figcaption{font-size:0.9em}.check{margin:0.4em 0;padding:0.4em;border-left:4px solid}\n"
               ".pass{border-color:#2a2;background:#efe}.fail{border-color:#c22;background:#fee}\n"
               ".missing{margin:0.4em 0;padding:0.4em;border-left:4px solid #c80;background:#ffe}"
               ".ev{font-size:0.9em;color:#444}\n"
               "pre{background:#f6f6f6;padding:0.5em;overflow-x:auto}\n</style>\n</head>\n<body>\n<h1>");
    for (const char *p = r->title; *p; p++) {
        if (*p == '<') fputs("&lt;", f);
        else if (*p == '&') fputs("&amp;", f);
        else fputc(*p, f);
    }
    fprintf(f, "</h1>\n<nav><ul>\n%s</ul></nav>\n", r->toc ? r->toc : "");
    if (r->buf) fputs(r->buf, f);
    fprintf(f, "</body>\n</html>\n");
    return ferror(f) ? hdd_error_set(err, HDD_EIO, "index.html", 0, "write failed") : HDD_OK;
}
