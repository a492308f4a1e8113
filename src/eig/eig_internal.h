/* eig_internal.h: declarations shared by the library's ARPACK users (not public).
 *
 * ARPACK (arpack-ng 3.8) keeps the state of a reverse-communication run in Fortran SAVE
 * variables: dsaupd/dnaupd and the routines under them (dsaup2, dsaitr, dnaup2, dnaitr, and
 * dgetv0, which both drivers share), so two runs in two threads at once corrupt each other
 * (scipy serialises its ARPACK calls for the same reason, scipy PR 5848). Every run of the
 * library, from its first *aupd call to its *eupd, holds this process-wide lock; nothing
 * else is done under it. A host program that calls ARPACK itself must not do so while a
 * hddyn sparse eigensolve runs. */
#ifndef HDDYN_EIG_INTERNAL_H
#define HDDYN_EIG_INTERNAL_H

void hdd_arpack_lock(void);
void hdd_arpack_unlock(void);

#endif
