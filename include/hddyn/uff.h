/* uff.h: Universal File Format (UFF, "universal file", the I-DEAS/SDRC exchange format of test
 * systems) dataset 58, "function at nodal DOF", in its ASCII form and its binary form 58b
 * (little- or big-endian IEEE 754, single or double precision). The record layout is the
 * one of the UFF dataset 58 description (SDRC, University of Cincinnati SDRL archive):
 *
 *     "    -1" delimiter, dataset number (I6; "58b" followed by the binary header
 *     (I6,A1,I6,I6,I12,I12,I6,I6,I12,I12): byte order 1 little / 2 big, float format 2 IEEE,
 *     11 ASCII lines, bytes of data, four zeros), records 1-5 ID lines (A80), record 6 DOF
 *     identification (2(I5,I10),2(1X,10A1,I10,I4)), record 7 data form (3I10,3E13.5),
 *     records 8-11 axis characteristics (I10,3I5,2(1X,20A1)), record 12 the values
 *     (ASCII: real single 6E13.5, real double 4E20.12, complex single 6E13.5, complex double
 *     4E20.12; uneven abscissa interleaved, E13.5 abscissa), "    -1" delimiter.
 *
 * The reader also skips every other dataset the standard defines (units 164, header 151,
 * nodes 15/2411, ...) and refuses a number that is no UFF dataset, a truncated dataset and
 * binary forms of other datasets, naming the record (the dataset's position in the file,
 * from 1) and the line. Values read are kept as double; a single-precision value converts
 * exactly, so that writing a record read from a file gives the same values bit for bit
 * (and, for files written by hdd_uff58_write, the same bytes).
 */
#ifndef HDDYN_UFF_H
#define HDDYN_UFF_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Function types (record 6 field 1) used here. */
#define HDD_UFF_TIME 1
#define HDD_UFF_FRF 4
#define HDD_UFF_COHERENCE 6

/* Ordinate data types (record 7 field 1). */
#define HDD_UFF_REAL_SINGLE 2
#define HDD_UFF_REAL_DOUBLE 4
#define HDD_UFF_COMPLEX_SINGLE 5
#define HDD_UFF_COMPLEX_DOUBLE 6

typedef struct hdd_uff_axis {
    int spec_type; /* specific data type (0 unknown, 17 time, 18 frequency, 13 force ...) */
    int len_exp, force_exp, temp_exp;
    char label[21], units[21];
} hdd_uff_axis;

typedef struct hdd_uff58 {
    char id[5][81]; /* ID lines 1-5 (trailing blanks removed) */
    int func_type;
    long func_id, version, load_case;
    char rsp_entity[11], ref_entity[11];
    long rsp_node, ref_node;
    int rsp_dir, ref_dir; /* -6..6 */
    int ord_type;         /* HDD_UFF_REAL_SINGLE .. HDD_UFF_COMPLEX_DOUBLE */
    size_t n;             /* number of values (pairs when uneven) */
    int even;             /* 1 even abscissa (xmin, dx), 0 uneven (x[] stored) */
    double xmin, dx, zval;
    hdd_uff_axis axis[4]; /* abscissa, ordinate numerator, denominator, z axis */
    double *x;            /* abscissa values (n): given when uneven, xmin + k dx when even */
    double *re, *im;      /* ordinate (n each; im NULL for real data) */
    /* form on file */
    int binary;     /* 1 for 58b */
    int big_endian; /* 58b: 1 byte order 2 (MSB first) */
    hdd_allocator alloc; /* the allocator x, re, im (and a record made by hdd_uff58_create) came
                            from (set by the library; read-only) */
} hdd_uff58;

typedef struct hdd_uff_file {
    size_t n;
    hdd_uff58 *rec; /* the dataset 58 records, in file order */
    long *line;     /* line of each record's "-1" delimiter */
    size_t *record; /* position of each among all datasets of the file (from 1) */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_uff_file;

/* Reads every dataset 58 record of path into a new file from err's allocator (as the read's
 * temporaries). Returns 0, HDD_EPARSE (message names path, record and
 * line), HDD_EIO, HDD_ENOMEM, HDD_ELIMIT (over 2^31 values in a record). */
int hdd_uff_read(const char *path, hdd_uff_file **out, hdd_error *err);
/* The same from memory; name is used in messages. */
int hdd_uff_read_buffer(const char *name, const char *buf, size_t len, hdd_uff_file **out, hdd_error *err);
void hdd_uff_file_free(hdd_uff_file *f);
/* 1 when the first non-blank line of buf is a UFF delimiter "-1". */
int hdd_uff_sniff(const char *buf, size_t len);

/* Makes a record to write (*out from err's allocator, as its arrays; freed with hdd_uff58_free): blank text fields ("NONE" entity
 * names as other tools write), zero numbers, an even abscissa (set r->xmin, r->dx; or clear
 * r->even and fill r->x), ordinate type ord_type (HDD_UFF_REAL_SINGLE .. HDD_UFF_COMPLEX_DOUBLE)
 * and its n values zeroed: r->x and r->re of n, r->im of n for a complex type (NULL otherwise),
 * owned by the record. Returns 0, HDD_EINVAL (an unknown ord_type), HDD_ENOMEM (*out NULL).
 * The records of an hdd_uff_file belong to the file (hdd_uff_file_free). */
int hdd_uff58_create(size_t n, int ord_type, hdd_uff58 **out, hdd_error *err);
/* Frees the record and its arrays; NULL is allowed. */
void hdd_uff58_free(hdd_uff58 *r);
/* Writes r as one dataset (ASCII, or 58b when r->binary, in r->big_endian order) in
 * r->ord_type precision. Returns 0, HDD_EINVAL (bad field: type, direction, n 0) or HDD_EIO. */
int hdd_uff58_write(FILE *f, const hdd_uff58 *r, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
