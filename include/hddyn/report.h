/* report.h: the HTML report of `hddyn reproduce`: every table and figure of the thesis
 * regenerated beside the published values, and the analyses that go past it.
 *
 * hdd_report is a small HTML document builder (sections, paragraphs, tables, figures,
 * checks, notes on missing parts); hdd_reproduce_run drives every analysis on its built-in
 * default and writes DIR/index.html and its figures through one atomic output set. */
#ifndef HDDYN_REPORT_H
#define HDDYN_REPORT_H

#include <signal.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hdd_report hdd_report;

int hdd_report_create(const char *title, hdd_report **out, hdd_error *err);
void hdd_report_free(hdd_report *r);

/* All text arguments are plain text (escaped here) unless the name says html. */
void hdd_report_section(hdd_report *r, const char *id, const char *title);
void hdd_report_subsection(hdd_report *r, const char *title);
void hdd_report_text(hdd_report *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* A formatted string of any length that the report owns (freed with it), for table cells
 * and captions that no fixed buffer may cut; on out of memory "" (and the report is marked
 * failed, hdd_report_failed). */
const char *hdd_report_strf(hdd_report *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* A table of nrows x ncols plain-text cells, row-major. */
void hdd_report_table(hdd_report *r, const char *caption, size_t ncols, const char *const *header, size_t nrows,
                      const char *const *cells);
/* A figure: `file` relative to the report's directory. */
void hdd_report_figure(hdd_report *r, const char *file, const char *caption);
/* A checked statement: passed / failed with the numbers that decide it. */
void hdd_report_check(hdd_report *r, int passed, const char *statement, const char *evidence);
/* A part that could not be produced, and why. Never a fake result. */
void hdd_report_missing(hdd_report *r, const char *what, const char *why);
void hdd_report_code(hdd_report *r, const char *text);
/* A quick report (hddyn reproduce --quick, the memcheck stage's smoke run): sections that offer a
 * smaller run take it and say so in their text. Default 0. */
void hdd_report_set_quick(hdd_report *r, int quick);
int hdd_report_quick(const hdd_report *r);
/* Nonzero if any builder call ran out of memory (the document is then incomplete). */
int hdd_report_failed(const hdd_report *r);
/* Writes the whole document. */
int hdd_report_write(const hdd_report *r, FILE *f, hdd_error *err);

/* Progress callback: called before each stage with its number, the number of stages and a name. */
typedef void (*hdd_reproduce_progress)(void *ud, int stage, int nstages, const char *name);

typedef struct hdd_reproduce_options {
    const char *command_line;  /* shown in the report */
    hdd_reproduce_progress progress;
    void *progress_ud;
    const volatile hdd_cancel_flag *cancel; /* polled between stages (may be NULL) */
    int quick; /* 1: sections with a smaller run take it (hdd_report_set_quick) */
} hdd_reproduce_options;

/* Runs every analysis and writes index.html with its figures into os (the caller commits). */
int hdd_reproduce_run(hdd_outset *os, const hdd_reproduce_options *opt, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
