/* status.c: status names, exit-code classes and the error context (see core.h). */
#include "hddyn/core.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *hdd_strerror(int code)
{
#define HDD_STATUS_CASE_(name, value, text, exitc) \
    case value:                                    \
        return text;
    switch (code) {
        HDD_STATUS_LIST(HDD_STATUS_CASE_)
    default:
        return "unknown status";
    }
#undef HDD_STATUS_CASE_
}

int hdd_status_exit_code(int code)
{
#define HDD_STATUS_EXIT_(name, value, text, exitc) \
    case value:                                    \
        return exitc;
    switch (code) {
        HDD_STATUS_LIST(HDD_STATUS_EXIT_)
    default:
        return 1;
    }
#undef HDD_STATUS_EXIT_
}

int hdd_error_init(hdd_error *err, const hdd_allocator *a)
{
    hdd_allocator keep = {0};
    if (a) keep = *a; /* a may be err's own (re-initialising a context with its allocator) */
    memset(err, 0, sizeof *err);
    if (!a) return HDD_OK;
    a = &keep;
    int set = (a->malloc_fn != NULL) + (a->realloc_fn != NULL) + (a->free_fn != NULL);
    if (set == 3) err->alloc = *a;
    else if (set != 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "allocator: malloc_fn, realloc_fn and free_fn must all be set or all be NULL");
    return HDD_OK;
}

void hdd_error_clear(hdd_error *err)
{
    if (err) memset(err, 0, sizeof *err);
}

void hdd_error_dismiss(hdd_error *err)
{
    if (!err) return;
    err->code = 0;
    err->file[0] = '\0';
    err->line = 0;
    err->msg[0] = '\0';
}

const hdd_allocator *hdd_error_allocator(const hdd_error *err)
{
    static const hdd_allocator dflt; /* all zero: the default; constant, not state */
    return err ? &err->alloc : &dflt;
}

int hdd_error_set(hdd_error *err, int code, const char *file, long line, const char *fmt, ...)
{
    if (!err || err->code != 0) return code;
    err->code = code;
    err->line = line;
    err->file[0] = '\0';
    if (file) {
        /* a path longer than the field keeps its end (the file's name), visibly elided */
        size_t n = strlen(file);
        if (n < sizeof err->file) memcpy(err->file, file, n + 1);
        else snprintf(err->file, sizeof err->file, "...%s", file + n - (sizeof err->file - 4));
    }
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    /* a message longer than the field ends in a visible "..." rather than a silent cut */
    if (n >= (int)sizeof err->msg) memcpy(err->msg + sizeof err->msg - 4, "...", 4);
    return code;
}

int hdd_error_nomem(hdd_error *err)
{
    return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
}

void hdd_error_format(const hdd_error *err, char *buf, size_t len)
{
    if (!buf || len == 0) return;
    if (!err) {
        snprintf(buf, len, "unknown error");
        return;
    }
    const char *msg = err->msg[0] ? err->msg : hdd_strerror(err->code);
    /* a message that already starts with its source ("--set bearing.zta: ...", source
     * "--set") is not prefixed with it again */
    const size_t fl = strlen(err->file);
    const int named = err->line <= 0 && fl > 0 && strncmp(msg, err->file, fl) == 0 && (msg[fl] == ' ' || msg[fl] == ':');
    if (err->file[0] && err->line > 0 && !named)
        snprintf(buf, len, "%s:%ld: %s", err->file, err->line, msg);
    else if (err->file[0] && !named)
        snprintf(buf, len, "%s: %s", err->file, msg);
    else
        snprintf(buf, len, "%s", msg);
}
