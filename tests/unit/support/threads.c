/* threads.c: running a function on several threads at once (threads.h). */
#include "threads.h"

#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <cmocka.h>

void test_threads_run(size_t n, void *(*fn)(void *), void *args, size_t size)
{
    assert_true(n <= TEST_THREADS_MAX);
    pthread_t th[TEST_THREADS_MAX];
    for (size_t k = 0; k < n; k++) assert_int_equal(pthread_create(&th[k], NULL, fn, (char *)args + k * size), 0);
    for (size_t k = 0; k < n; k++) assert_int_equal(pthread_join(th[k], NULL), 0);
}
