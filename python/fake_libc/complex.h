/* python/fake_libc: C99 complex as cffi spells it */
#define complex _Complex
