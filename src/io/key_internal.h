/* key_internal.h: what scenario.c and keybind.c share. */
#ifndef HDD_IO_KEY_INTERNAL_H
#define HDD_IO_KEY_INTERNAL_H

#include <stddef.h>

#include "hddyn/io.h"

/* Parses the trimmed text of a REAL, INT, BOOL or ENUM key into *x as a scenario stores it
 * (BOOL 0/1, ENUM the index of the word in choices), range included. 0, or HDD_EPARSE with the
 * reason in why (HDD_EINVAL for a text or list key: it has no single number). */
int key_parse_scalar(const hdd_key_spec *s, const char *buf, double *x, char *why, size_t whylen);

/* The key table the scenario was created over (the expanded one for families). */
const hdd_key_spec *key_scenario_specs(const hdd_scenario *sc, size_t *n);
/* The first value of the table's key i into *x: 1, or 0 when the key has none (optional, not
 * given). */
int key_scenario_value(const hdd_scenario *sc, size_t i, double *x);

#endif
