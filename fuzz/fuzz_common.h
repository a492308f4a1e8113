/* fuzz_common.h: shared helpers of the libFuzzer harnesses (see docs/hardening.md). */
#ifndef HDD_FUZZ_COMMON_H
#define HDD_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/core.h"

/* A NUL-terminated copy of the input (libFuzzer data is not terminated). */
static inline char *fuzz_text(const uint8_t *data, size_t size)
{
    char *t = malloc(size + 1);
    if (!t) abort();
    memcpy(t, data, size);
    t[size] = '\0';
    return t;
}

/* An error must be well formed: a known code, a non-empty message, a line only with a file. */
static inline void fuzz_check_error(int rc, const hdd_error *err)
{
    if (rc == HDD_OK) return;
    if (err->code != rc && err->code != 0) abort();
    if (err->code == 0 || err->msg[0] == '\0') abort();
    if (err->line != 0 && err->file[0] == '\0') abort();
    if (err->line < 0) abort();
    if (memchr(err->msg, '\0', sizeof err->msg) == NULL) abort();
}

#endif
