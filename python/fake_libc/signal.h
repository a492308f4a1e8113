/* python/fake_libc: what the public headers use of the C library, as cffi's cdef takes it
 * (python/hddyn/_build.py preprocesses the headers over these). sig_atomic_t: "some integer
 * type", whose size cffi takes from the compiled C. */
#ifndef HDD_FAKE_SIGNAL_H
#define HDD_FAKE_SIGNAL_H
typedef int... sig_atomic_t;
#endif
