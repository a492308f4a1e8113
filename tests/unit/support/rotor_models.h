/* rotor_models.h: finite-element rotors of the literature that several tests analyse. */
#ifndef HDD_TEST_ROTOR_MODELS_H
#define HDD_TEST_ROTOR_MODELS_H

#include "hddyn/rotordyn.h"

/* Friswell, Penny, Garvey and Lees, Dynamics of Rotating Machines (2010), example 5.9.1: a
 * steel shaft of 1.5 m, diameter 50 mm, in 6 elements (E 211 GPa, G 81.2 GPa, 7810 kg/m^3),
 * disks (70 mm thick, outer diameters 280 and 350 mm) at nodes 2 and 4, bearings at nodes 0
 * and 6 of stiffness kxx, kyy and damping c in both directions (the book: 1 MN/m, undamped).
 * The model's defaults otherwise (shear, rotary inertia, gyroscopic terms on). The caller
 * frees it (hdd_rotordyn_model_free); a failure fails the test. */
hdd_rotordyn_model *friswell_591(double kxx, double kyy, double c);

#endif
