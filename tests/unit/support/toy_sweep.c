/* toy_sweep.c: the closed-form sweep model of the tests (toy_sweep.h). */
#include "toy_sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const hdd_key_spec toy_keys[2] = {
    {"p", "a", HDD_KEY_REAL, "1", "1", -HUGE_VAL, HUGE_VAL, 0, NULL, NULL, "a", 0, 0},
    {"p", "b", HDD_KEY_REAL, "1", "0", -HUGE_VAL, HUGE_VAL, 0, NULL, NULL, "b", 0, 0},
};

static const hdd_sweep_metric toy_metrics[TOY_NMETRICS] = {{"f", HDD_METRIC_REAL, NULL, 0},
                                                           {"n", HDD_METRIC_INT, NULL, 0}};

static int toy_create(void *ctx, void **w, hdd_error *err)
{
    (void)err;
    *w = ctx;
    return 0;
}

static void toy_free(void *w) { (void)w; }

static int toy_eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    toy_ctx *c = w;
    double a = 1, b = 0;
    for (size_t i = 0; i < n; i++) {
        const char *eq = strchr(assign[i], '=');
        if (strncmp(assign[i], "p.a=", 4) == 0) a = strtod(eq + 1, NULL);
        if (strncmp(assign[i], "p.b=", 4) == 0) b = strtod(eq + 1, NULL);
    }
    if (a >= 0 && a < 10 && a == floor(a)) { /* the grid's point: a slowest, as the plan orders it */
        int point = (int)a * 3 + (b == 0 ? 0 : b == 1 ? 1 : 2);
        __atomic_add_fetch(&c->point_evals[point], 1, __ATOMIC_SEQ_CST);
    }
    int k = __atomic_add_fetch(&c->evals, 1, __ATOMIC_SEQ_CST);
    if (c->cancel && k == c->cancel_after) *c->cancel = 1;
    if (a * a + b > 1e3) return hdd_error_set(err, HDD_ENOCONV, NULL, 0, "toy: too large");
    m[0] = a * a + b;
    m[1] = (double)n;
    return 0;
}

hdd_sweep_model toy_model(toy_ctx *c)
{
    hdd_sweep_model m = {"toy", toy_metrics, TOY_NMETRICS, c, toy_create, toy_free, toy_eval};
    return m;
}

hdd_sweep_target toy_target(const hdd_sweep_model *m)
{
    hdd_sweep_target t;
    memset(&t, 0, sizeof t);
    t.model = m;
    t.keys = toy_keys;
    t.nkeys = 2;
    t.base = "p.a=1\np.b=0\n";
    t.default_plots = "f";
    return t;
}
