/* python/fake_libc: empty, cffi knows size_t, FILE, uint64_t, bool itself (see signal.h) */
