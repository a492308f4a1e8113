/* inp_deck.h: the lexical layer of the Abaqus/CalculiX .inp reader (private to src/fe).
 *
 * hdd_inp_deck_read() turns a deck file, with every *INCLUDE expanded in place, into a flat
 * list of cards: one keyword line (with its continuation lines) and the data lines that
 * follow it. It knows the syntax of the format and nothing of its meaning:
 *   - a line starting with "**" is a comment; blank lines are skipped;
 *   - a line starting with '*' is a keyword line: the keyword (upper-cased, runs of blanks
 *     collapsed to one space) up to the first comma, then comma-separated parameters
 *     NAME or NAME=VALUE (names upper-cased; values trimmed, double quotes removed; upper-
 *     cased unless the parameter is INPUT, a file name); a keyword line that ends with a
 *     comma continues on the next line;
 *   - every other line is a data line of the card above it: comma-separated fields, trimmed.
 *     A trailing comma adds no empty field. For the keywords that allow it (*ELEMENT) a data
 *     line ending with a comma continues on the next data line;
 *   - *INCLUDE, INPUT=path splices the lines of path (relative to the directory of the file
 *     that names it, unless absolute) at that point: data lines in the included file belong
 *     to the card open before the *INCLUDE, as Abaqus and CalculiX read them. Nesting is
 *     limited to HDD_INP_MAX_INCLUDE_DEPTH (which also stops include cycles).
 * Every card and data line records its file and line for error messages. */
#ifndef HDDYN_FE_INP_DECK_H
#define HDDYN_FE_INP_DECK_H

#include <stddef.h>

#include "hddyn/core.h"

#define HDD_INP_MAX_INCLUDE_DEPTH 16
#define HDD_INP_MAX_LINE 65536 /* characters in one physical line; longer: HDD_EPARSE */

typedef struct hdd_inp_param {
    const char *name;  /* upper case, never NULL */
    const char *value; /* NULL when the parameter has no '=' */
    int used;          /* set by the interpreter when it consumed the parameter */
} hdd_inp_param;

typedef struct hdd_inp_dline {
    const char *file; /* interned path, owned by the deck */
    long line;        /* line of the first physical line */
    const char **field;
    size_t nfield;
} hdd_inp_dline;

typedef struct hdd_inp_card {
    const char *keyword; /* "NODE", "BEAM SECTION", ... */
    const char *file;
    long line;
    hdd_inp_param *param;
    size_t nparam;
    hdd_inp_dline *data; /* pointer into the deck's data-line array */
    size_t ndata;
} hdd_inp_card;

typedef struct hdd_inp_deck hdd_inp_deck;

/* Reads path and everything it includes. *out is owned by the caller (hdd_inp_deck_free); it
 * and the reading's temporaries come from err's allocator.
 * Returns 0, HDD_EPARSE (cannot open or read a file, syntax, a missing include, a
 * line too long; err names file:line), or HDD_ENOMEM. */
int hdd_inp_deck_read(const char *path, hdd_inp_deck **out, hdd_error *err);
/* Same, on text held in memory; `name` stands for the file name in messages and is the
 * base for relative *INCLUDE paths (its directory). */
int hdd_inp_deck_read_string(const char *name, const char *text, hdd_inp_deck **out, hdd_error *err);
void hdd_inp_deck_free(hdd_inp_deck *d);

size_t hdd_inp_deck_ncards(const hdd_inp_deck *d);
hdd_inp_card *hdd_inp_deck_card(hdd_inp_deck *d, size_t i);

/* Parameter `name` (upper case) of a card, or NULL; marks it used. */
hdd_inp_param *hdd_inp_card_param(hdd_inp_card *c, const char *name);
/* Value of a parameter, NULL if absent or given without '='; marks it used. */
const char *hdd_inp_card_value(hdd_inp_card *c, const char *name);

/* Field parsers: the whole field must be the number. An empty field gives `def` when
 * empty_ok, an error otherwise. Errors are HDD_EPARSE naming the data line's file:line and
 * `what` ("node id", "x coordinate"). */
int hdd_inp_field_real(const hdd_inp_dline *l, size_t i, int empty_ok, double def, const char *what, double *v,
                       hdd_error *err);
/* Integers within [lo, hi]; out-of-range ids are refused here, before anything is sized
 * on them. */
int hdd_inp_field_long(const hdd_inp_dline *l, size_t i, long lo, long hi, const char *what, long *v, hdd_error *err);
/* 1 if the field parses as an integer (used to tell set names from ids in set lists). */
int hdd_inp_field_is_int(const char *text);
/* A real number the way deck fields are read: strtod syntax plus Fortran D exponents
 * (1.5D3), whole string, finite. 0 or HDD_EPARSE. */
int hdd_inp_parse_real(const char *text, double *v);

/* Expands a GENERATE data line "first, last[, step]" into *n ids written to a buffer from
 * err's allocator (the caller frees it with hdd_mem_free(hdd_error_allocator(err), ids)). Refuses last < first, step <= 0, ids out of [1, hi] and more than
 * max_count ids. */
int hdd_inp_generate(const hdd_inp_dline *l, long hi, size_t max_count, long **ids, size_t *n, hdd_error *err);

#endif
