/* reproduce_internal.h: one function per part of the report (reproduce*.c). Each adds its
 * section to the report and its figures to the output set. */
#ifndef HDDYN_REPRODUCE_INTERNAL_H
#define HDDYN_REPRODUCE_INTERNAL_H

#include "hddyn/report.h"

int hdd_repro_chapter2(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_chapter3(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_chapter4(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_beyond(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_rotor(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_ema(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_beyond_stability(hdd_report *r, hdd_outset *os, hdd_error *err);
int hdd_repro_servo(hdd_report *r, hdd_outset *os, hdd_error *err); /* reproduce_servo.c */

#endif
