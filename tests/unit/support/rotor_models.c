/* rotor_models.c: the rotors of the literature used by the tests (rotor_models.h). */
#include "rotor_models.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

hdd_rotordyn_model *friswell_591(double kxx, double kyy, double c)
{
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(7, 2, 2, &m, NULL), HDD_OK);
    for (size_t i = 0; i < 7; i++) m->z[i] = 0.25 * (double)i;
    for (size_t e = 0; e < 6; e++) m->od[e] = 0.05;
    m->E = 211e9;
    m->G = 81.2e9;
    m->rho = 7810;
    m->disks[0].node = 2;
    hdd_rotordyn_disk_annulus(0.07, 0.28, 0.05, 7810, &m->disks[0]);
    m->disks[1].node = 4;
    hdd_rotordyn_disk_annulus(0.07, 0.35, 0.05, 7810, &m->disks[1]);
    for (size_t b = 0; b < 2; b++) {
        assert_int_equal(hdd_rotordyn_bearing_alloc(m, b, 1, NULL), HDD_OK);
        m->bearings[b].node = b ? 6 : 0;
        m->bearings[b].k[HDD_RD_XX][0] = kxx;
        m->bearings[b].k[HDD_RD_YY][0] = kyy;
        m->bearings[b].c[HDD_RD_XX][0] = c;
        m->bearings[b].c[HDD_RD_YY][0] = c;
    }
    return m;
}
