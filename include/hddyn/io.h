/* io.h: scenario files (INI, through libinih), command-line overrides, and the output set
 * that writes every result file atomically.
 *
 * Scenario binding. A command describes its keys once, in a table of hdd_key_spec (type,
 * unit, default, range, documentation, and the "form" group of alternative spellings of
 * one physical parameter, such as bearing.k | bearing.Omega1). hdd_scenario then loads a
 * file and --set overrides against that table:
 *   - unknown section or key, duplicate key, non-numeric / out-of-range / NaN / Inf value,
 *     a wrong list length, two forms of one parameter in one file: HDD_EPARSE with the
 *     file and line in the error context;
 *   - a form given in the file or by --set replaces every other form of the same group
 *     that a default, the file or an earlier --set gave.
 * The docs (hddyn help <command>) are printed from the same table, with each key's plausible
 * range (that of real drives), which is written once there: a value given outside it is not an
 * error but gets a warning (hdd_scenario_warnings) that the commands print and record.
 */
#ifndef HDDYN_IO_H
#define HDDYN_IO_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hdd_key_type {
    HDD_KEY_REAL,      /* one double */
    HDD_KEY_REAL_LIST, /* comma-separated doubles */
    HDD_KEY_INT,       /* one integer (stored as double too) */
    HDD_KEY_BOOL,      /* true/false, yes/no, on/off, 1/0 */
    HDD_KEY_ENUM,      /* one word of `choices` ("linear|hertz") */
    HDD_KEY_TEXT       /* free text, such as a file name (hdd_scenario_text; relative paths: hdd_scenario_path) */
} hdd_key_type;

/* Range flags */
#define HDD_KEY_MIN_OPEN 1u /* value must be > min (not >=) */
#define HDD_KEY_MAX_OPEN 2u /* value must be < max */

typedef struct hdd_key_spec {
    const char *section;
    const char *key;
    hdd_key_type type;
    const char *unit;    /* "m", "kg m^2", "1" for nondimensional, "" for none */
    const char *def;     /* default in file syntax, or NULL: no default (optional key) */
    double min, max;     /* inclusive unless flags say open; use -HUGE_VAL/HUGE_VAL for none */
    unsigned flags;
    const char *choices; /* HDD_KEY_ENUM only: words separated by '|' */
    const char *group;   /* keys sharing a group are alternative forms; NULL: none */
    const char *doc;     /* one line */
    double typ_min, typ_max; /* plausibility: the range of real drives, inclusive, when typ_min < typ_max
                                (0, 0: none). A value given outside it (far off, e.g. millimetres typed
                                as metres) is warned about, never refused: hdd_scenario_warnings */
} hdd_key_spec;

typedef enum hdd_key_source {
    HDD_SRC_NONE = 0, /* not given and no default */
    HDD_SRC_DEFAULT,
    HDD_SRC_FILE,
    HDD_SRC_SET
} hdd_key_source;

typedef struct hdd_scenario hdd_scenario;

/* Creates a scenario over `n` specs (the table must outlive the scenario) and applies the
 * defaults. Returns 0, HDD_ENOMEM, or HDD_EINVAL (a default that does not parse: a bug). */
int hdd_scenario_create(const hdd_key_spec *specs, size_t n, hdd_scenario **out, hdd_error *err);
void hdd_scenario_free(hdd_scenario *sc);

/* Loads an INI file. Errors name path and line. */
int hdd_scenario_load_file(hdd_scenario *sc, const char *path, hdd_error *err);
/* Loads INI text held in memory; `name` is used in error messages. */
int hdd_scenario_load_string(hdd_scenario *sc, const char *name, const char *text, hdd_error *err);
/* Applies "section.key=value" (a --set argument). Errors name "--set". */
int hdd_scenario_set(hdd_scenario *sc, const char *assignment, hdd_error *err);

/* Accessors: return 0 and the value, or HDD_EINVAL when the key is not in the table
 * (a programming error), or HDD_EPARSE... never; absent optional keys give source NONE. */
hdd_key_source hdd_scenario_source(const hdd_scenario *sc, const char *section, const char *key);
double hdd_scenario_real(const hdd_scenario *sc, const char *section, const char *key); /* NAN if absent */
/* List values: *n elements at *v (owned by the scenario). A scalar key gives n = 1. */
int hdd_scenario_list(const hdd_scenario *sc, const char *section, const char *key, const double **v, size_t *n);
int hdd_scenario_bool(const hdd_scenario *sc, const char *section, const char *key);  /* 0/1, -1 absent */
const char *hdd_scenario_text(const hdd_scenario *sc, const char *section, const char *key); /* raw text or NULL */

/* Plausibility warnings: one sentence for each key whose value, given in a file or by --set (a
 * default never warns), lies outside the key's range of real drives (typ_min..typ_max; for a
 * list, any item). Each names where the value came from ("arm.ini:4: [geometry] D = 63.5 m ..."
 * or "--set geometry.D=63.5: ..."). Stores up to `max` pointers (owned by sc, valid until the
 * key is set again or sc is freed) in out (may be NULL) in table order; returns the count. */
size_t hdd_scenario_warnings(const hdd_scenario *sc, const char **out, size_t max);

/* Copies of the plausibility warnings (hdd_scenario_warnings, in table order), the strings and the
 * array from allocator a, for an object that outlives the scenario: *out (NULL when there are
 * none) holds *n of them, freed with hdd_mem_free_strings(a, *out, *n). 0, or HDD_ENOMEM with
 * nothing kept (*out NULL, *n 0). */
int hdd_scenario_warnings_copy(const hdd_scenario *sc, const hdd_allocator *a, char ***out, size_t *n, hdd_error *err);

/* The value of a text key taken as a path: relative to the directory of the file that gave it
 * (as given for --set and defaults). Writes into buf (len bytes); 0, HDD_EINVAL absent, HDD_ELIMIT too long. */
int hdd_scenario_path(const hdd_scenario *sc, const char *section, const char *key, char *buf, size_t len);

/* Where a key's value came from, for error messages raised by the analysis (for example
 * "unbalance.me has 7 values, the model has 8 disks"). *file is "--set", the file path,
 * or "default"; *line is 0 when there is no line. */
void hdd_scenario_where(const hdd_scenario *sc, const char *section, const char *key, const char **file, long *line);
/* Records an HDD_EPARSE error about key `section.key` at its source location. Returns HDD_EPARSE. */
int hdd_scenario_fail(const hdd_scenario *sc, const char *section, const char *key, hdd_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Families of named sections. A spec whose section ends in ".NAME" ("disk.NAME") is a
 * template: every section [disk.x] of the file (and every --set disk.x.key=value) gets its own
 * copy of the template's keys, defaults and checks. Creates the scenario over the expanded
 * table (owned by the scenario), then loads `path` (may be NULL) and applies the `sets` in
 * order. With `text` not NULL, that text is loaded under the name `path` instead of the file. Errors as hdd_scenario_create, _load_file and _set. */
int hdd_scenario_create_families(const hdd_key_spec *specs, size_t n, const char *path, const char *text,
                                 const char *const *sets, size_t nsets, hdd_scenario **out, hdd_error *err);
/* The instances of family `family` ("disk"): their full section names ("disk.left") in
 * order of first appearance, at most max into names (strings owned by the scenario).
 * Returns how many exist. */
size_t hdd_scenario_family(const hdd_scenario *sc, const char *family, const char **names, size_t max);

/* Writes the key table (section, key, type, unit, default, range, doc, alternative forms)
 * as text for `hddyn help <command>`; markdown != 0 writes a Markdown table instead. */
void hdd_scenario_write_doc(const hdd_key_spec *specs, size_t n, FILE *f, int markdown);

/* Parses a real number the way scenario values are parsed (whole string, finite). 0 or HDD_EPARSE. */
int hdd_parse_real(const char *text, double *v);
/* Parses a whole non-negative decimal integer (digits only: no sign, space or exponent) of at
 * most max into *v: 0, HDD_EPARSE (not such an integer; *v untouched) or HDD_ELIMIT (larger
 * than max, however large). The caller's message names its option and range: the one parser
 * of the library's and the CLI's integer options (counts, seeds, thread numbers). */
int hdd_parse_unsigned(const char *text, unsigned long long max, unsigned long long *v);

/* ---- Keys bound to the members of a struct: each option's default written once ----
 * A binding names a key of a table and a member of a C struct. The key's default string is then
 * the default of the C API as well (hdd_key_defaults: an hdd_*_options_default function applies
 * its table's defaults) and a scenario's values fill the struct in one call (hdd_scenario_bind):
 * a default and a range stand in the key's row and nowhere else. */
typedef enum hdd_key_field {
    HDD_FIELD_DOUBLE, /* double, from a REAL or INT key */
    HDD_FIELD_SIZE,   /* size_t, from an INT key whose range is >= 0 */
    HDD_FIELD_INT     /* int (or an enum of int's size), from an INT key within int's range, a BOOL
                         (0/1) or an ENUM key (the index of the word in choices: "exact|thesis" gives
                         0 for exact) */
} hdd_key_field;

typedef struct hdd_key_bind {
    const char *section, *key;
    hdd_key_field field;
    size_t offset, size; /* offsetof and sizeof the member: HDD_KEY_BIND fills both */
} hdd_key_bind;

#define HDD_KEY_BIND(type, member, field, section, key) \
    {(section), (key), (field), offsetof(type, member), sizeof(((type *)0)->member)}

/* Whether each binding fits the table: its key is in specs, the field kind suits the key's type
 * and the member's size the kind, no two bindings set one member, and a default that is given
 * parses. 0, or HDD_EINVAL naming the first binding at fault (a programming error: the library's
 * tables are checked by its tests). */
int hdd_key_bind_check(const hdd_key_spec *specs, size_t nspecs, const hdd_key_bind *b, size_t nb, hdd_error *err);
/* Stores the defaults of the bound keys (their `def` strings, parsed as a file's values are)
 * into the struct at obj; a key without a default leaves its member as it was, as does a binding
 * that fails hdd_key_bind_check. No allocation. */
void hdd_key_defaults(const hdd_key_spec *specs, size_t nspecs, const hdd_key_bind *b, size_t nb, void *obj);
/* Stores the scenario's values of the bound keys into the struct at obj; a key without value
 * (optional, not given) leaves its member as it was. 0, or HDD_EINVAL (as hdd_key_bind_check,
 * against the scenario's table). */
int hdd_scenario_bind(const hdd_scenario *sc, const hdd_key_bind *b, size_t nb, void *obj, hdd_error *err);

/* ---- Output set: every result file is written under a temporary name in DIR and renamed
 * into place by hdd_outset_commit(), so a failed or interrupted run leaves earlier results
 * intact and never leaves a half-written file. ---- */
typedef struct hdd_outset hdd_outset;

/* Creates DIR (and parents) if needed. Nothing is written into it until a file is opened. */
int hdd_outset_create(const char *dir, hdd_outset **out, hdd_error *err);
/* Opens DIR/name for writing under a temporary name (name may hold subdirectories). The FILE belongs to the outset:
 * do not fclose it. */
int hdd_outset_fopen(hdd_outset *os, const char *name, FILE **f, hdd_error *err);
/* Prepends `prefix` (for example "ch4/") to every later name; subdirectories are created on
 * demand (and removed again if the set is not committed and they are empty). */
void hdd_outset_set_prefix(hdd_outset *os, const char *prefix);
/* For files written by another library (PLplot): returns the temporary path to write to;
 * the string belongs to the outset. */
int hdd_outset_path(hdd_outset *os, const char *name, const char **tmp_path, hdd_error *err);
/* Flushes, fsyncs and renames every file into place. Checks write errors. */
int hdd_outset_commit(hdd_outset *os, hdd_error *err);
/* Removes temporaries that were not committed; frees. NULL is allowed. */
void hdd_outset_free(hdd_outset *os);
const char *hdd_outset_dir(const hdd_outset *os);

/* ---- Files (src/io/files.c) ---- */
/* Reads the text file `path` whole into a NUL-terminated buffer (*out, the caller's: free it with
 * hdd_mem_free(hdd_error_allocator(err), *out), the allocator of the context given here).
 * Errors: HDD_EPARSE (cannot open, a read error such as a directory, a NUL byte: the message
 * gives its line), HDD_ELIMIT (longer than max_size bytes), HDD_ENOMEM; *out NULL then. */
int hdd_io_read_text(const char *path, size_t max_size, char **out, hdd_error *err);
/* The size limit of a scenario file (what hdd_scenario_load_file reads): 16 MiB. */
#define HDD_IO_SCENARIO_MAX ((size_t)16 << 20)
/* Makes directory `dir` and its missing parents (mkdir -p, mode 0777 less the umask).
 * *created (may be NULL) is set to 1 when the last component was made here, 0 when it
 * existed. Errors: HDD_EIO (a component cannot be made, or `dir` is not a directory),
 * HDD_EINVAL (empty name), HDD_ENOMEM. */
int hdd_io_mkdir_p(const char *dir, int *created, hdd_error *err);

/* Writes a single file atomically (temp + rename) with a callback. */
int hdd_write_atomic(const char *path, int (*write_fn)(FILE *f, void *ud), void *ud, hdd_error *err);

/* The number formatter of every file hddyn writes (CSV, JSON, VTK, summaries): the text of
 * "%.15g", "%.16g" or "%.17g", the first that strtod reads back to the same double (so 0.1
 * is "0.1" and every value reads back bit for bit). Returns the length (as snprintf).
 * len >= 32 holds any double; a shorter buffer truncates as snprintf does. */
int hdd_fmt_real(char *buf, size_t len, double v);
/* The text of "%.{digits}g" (1 <= digits <= 17), from the same exact digit generation: for
 * bulk data written deliberately shorter (mode shapes, 12 digits); len >= 32. */
int hdd_fmt_real_digits(char *buf, size_t len, double v, int digits);
/* v rounded to `digits` significant digits (1..17) in positional notation, trailing zeros
 * dropped: 57680 Hz, not 5.768e+04; 0.00066, not 6.6e-04; for titles, captions and
 * messages that people read. Magnitudes outside [1e-6, 1e15) keep the exponent ("%.{digits}g").
 * Returns the length (as snprintf); len >= 48 holds every result. */
int hdd_fmt_real_plain(char *buf, size_t len, double v, int digits);
/* hdd_fmt_real by its definition (three snprintf/strtod tries); for tests. */
int hdd_fmt_real_reference(char *buf, size_t len, double v);

struct json_t;
/* Writes a jansson value as JSON with two-space indentation, like json_dumpf(JSON_INDENT(2))
 * (insertion order), except that reals are written by hdd_fmt_real (a real with an integer
 * value keeps a ".0"; NaN and infinities, which JSON cannot hold, are written as null).
 * Returns 0, or HDD_EIO if the stream reports an error, HDD_ENOMEM. Does not add a newline. */
int hdd_json_dumpf(const struct json_t *v, FILE *f);
/* Writes root as the file `name` of the output set (hdd_json_dumpf and a final newline); root
 * stays the caller's. Errors: those of hdd_outset_fopen, HDD_EIO, HDD_ENOMEM, HDD_EINVAL (root NULL). */
int hdd_outset_write_json(hdd_outset *os, const char *name, const struct json_t *root, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
