/* write_internal.h: helpers shared by the modal output writers (private to src/fe/write*.c). */
#ifndef HDDYN_FE_WRITE_INTERNAL_H
#define HDDYN_FE_WRITE_INTERNAL_H

#include "hddyn/fe.h"
#include "hddyn/fe_write.h"

/* Node id -> model index map built from the plain node array (sorted pairs). */
typedef struct hdd_fe_idmap {
    hdd_allocator alloc; /* of the hdd_fe_idmap_build call: its arrays */
    long *id;
    size_t *index;
    size_t n;
} hdd_fe_idmap;

int hdd_fe_idmap_build(const hdd_fe_model *m, hdd_fe_idmap *map, hdd_error *err);
/* Index of node id, or -1. */
long hdd_fe_idmap_find(const hdd_fe_idmap *map, long id);
void hdd_fe_idmap_free(hdd_fe_idmap *map);

/* 0, or HDD_ENUMERIC when a result array holds NaN or Inf. */
int hdd_fe_modes_check_finite(const hdd_fe_modes *r, hdd_error *err);

/* The bulk arrays of mode_shapes.csv and modes.vtu (a 88,000-DOF model with 20 modes has 10
 * million numbers) are written with 12 significant digits, hdd_fmt_real_digits(b, 32, v,
 * HDD_FE_SHAPE_DIGITS) (io.h: "%.12g" exactly, by integer digit generation). */
#define HDD_FE_SHAPE_DIGITS 12

/* Direction names ux uy uz rx ry rz. */
extern const char *const hdd_fe_dir_names[6];

#endif
