/* threads.h: running a test's function on several threads at once. */
#ifndef HDD_TEST_THREADS_H
#define HDD_TEST_THREADS_H

#include <stddef.h>

#define TEST_THREADS_MAX 16

/* Runs fn(args + k * size) for k = 0 .. n-1, each on a thread of its own, all at once, and
 * waits for all of them (n <= TEST_THREADS_MAX; a thread that cannot start fails the test).
 * args is an array of n structs of size bytes each, one per thread. */
void test_threads_run(size_t n, void *(*fn)(void *), void *args, size_t size);

#endif
