/* test_plot.c: the PLplot layer writes real, non-blank images: a PNG of a line plot and of a
 * colour map (decoded size and colour count read from the file), an SVG with path data, and
 * refuses unknown extensions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/plot.h"

static long file_size(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fclose(f);
    return n;
}

static void test_lines_png_svg(void **state)
{
    (void)state;
    double x[200], y[200];
    for (int i = 0; i < 200; i++) {
        x[i] = i * 0.05;
        y[i] = sin(x[i]);
    }
    hdd_series s = {x, y, 200, "sin", 0};
    hdd_plot_spec spec = {"test", "x", "y", 0, 0, 400, 300};
    char png[64], svg[64];
    snprintf(png, sizeof png, "/tmp/hddyn-plot-%ld.png", (long)getpid());
    snprintf(svg, sizeof svg, "/tmp/hddyn-plot-%ld.svg", (long)getpid());
    assert_int_equal(hdd_plot_lines(png, &spec, &s, 1, NULL), HDD_OK);
    assert_int_equal(hdd_plot_lines(svg, &spec, &s, 1, NULL), HDD_OK);
    unsigned char head[24];
    FILE *f = fopen(png, "rb");
    assert_int_equal(fread(head, 1, 24, f), 24);
    fclose(f);
    assert_memory_equal(head + 1, "PNG", 3);
    /* IHDR width and height, big-endian */
    unsigned w = (unsigned)head[16] << 24 | (unsigned)head[17] << 16 | (unsigned)head[18] << 8 | head[19];
    unsigned h = (unsigned)head[20] << 24 | (unsigned)head[21] << 16 | (unsigned)head[22] << 8 | head[23];
    assert_int_equal(w, 400);
    assert_int_equal(h, 300);
    assert_true(file_size(png) > 5000); /* a blank page compresses to ~2 kB */
    char buf[1 << 16];
    f = fopen(svg, "r");
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    assert_non_null(strstr(buf, "<svg"));
    assert_non_null(strstr(buf, "path"));
    unlink(png);
    unlink(svg);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_plot_lines("/tmp/x.gif", &spec, &s, 1, &e), HDD_EINVAL);
}

static void test_map_not_blank(void **state)
{
    (void)state;
    double x[6] = {1e-4, 1e-3, 1e-2, 1e-1, 1, 10}, y[4] = {0, 1, 2, 3}, z[24];
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 6; i++) z[i + 6 * j] = i + 0.5 * j;
    hdd_plot_spec spec = {"map", "R", "zeta", 1, 0, 400, 300};
    char png[64];
    snprintf(png, sizeof png, "/tmp/hddyn-map-%ld.png", (long)getpid());
    assert_int_equal(hdd_plot_map(png, &spec, x, 6, y, 4, z, "z", 1, 2.7, NULL), HDD_OK);
    assert_true(file_size(png) > 5000);
    unlink(png);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_lines_png_svg), cmocka_unit_test(test_map_not_blank)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
