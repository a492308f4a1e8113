/* peer.h: running a peer program (tests/peer/) whose numbers a test compares with hddyn's. */
#ifndef HDD_TEST_PEER_H
#define HDD_TEST_PEER_H

#include <stddef.h>

/* Runs the Octave script tests/peer/<script> (with the control package) with a fresh scratch
 * directory as its argument, which it writes its CSV files into; the directory's name goes to
 * dir (len bytes; the caller removes it). Skips the test when Octave or its control package is
 * missing; a failing script fails it (its output: dir/octave.log). */
void peer_octave(const char *script, char *dir, size_t len);

#endif
