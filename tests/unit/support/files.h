/* files.h: reading whole files in the tests. */
#ifndef HDD_TEST_FILES_H
#define HDD_TEST_FILES_H

#include <stddef.h>

/* The contents of path, NUL-terminated, from malloc (the caller frees); its length in *n
 * (n may be NULL). NULL when the file cannot be opened or read. */
char *test_slurp(const char *path, size_t *n);

/* test_slurp that fails the test when the file cannot be read. */
#define test_slurp_must(path, n) test_slurp_must_at((path), (n), __FILE__, __LINE__)
char *test_slurp_must_at(const char *path, size_t *n, const char *file, int line);

#endif
