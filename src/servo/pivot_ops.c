/* pivot_ops.c: the pivot plant as a kind of the servo's plant (hdd_servo_plant_ops, servo.h):
 * the simulation loop calls step() once per input period Tu with the held inputs u0 over the
 * first tau seconds (the fractional part of the input delay) and u1 over the rest; the plant's
 * plan is made for that split (pivot_plan.c). Its output is the head position in metres (thesis
 * sign). With r = 0 the kind is linear and exposes its state, so the loop forms its closed-loop
 * poles by stepping basis vectors; with clearance it is not linear. The family of the servo's
 * modal table applies to the pivot kind as its loop gains only (the modes' frequencies and
 * damping are the plant's own, servo_pivot.h). */
#include <string.h>

#include "hddyn/servo.h"
#include "pivot_internal.h"

typedef struct pivot_state {
    hdd_servo_pivot_plan *pl;
    hdd_servo_pivot_work *w;
    hdd_allocator alloc; /* of the context that created it (destroy has none) */
} pivot_state;

static void pv_destroy(void *s)
{
    pivot_state *ps = s;
    if (!ps) return;
    hdd_servo_pivot_work_free(ps->w);
    hdd_servo_pivot_plan_free(ps->pl);
    const hdd_allocator a = ps->alloc;
    hdd_mem_free(&a, ps);
}

static int pv_create(const hdd_servo_plant *p, size_t icase, double tu, double tau, void **state, hdd_error *err)
{
    (void)icase;
    *state = NULL;
    const hdd_servo_pivot_kind *k = p->kind_data;
    if (!k) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: no parameters");
    pivot_state *ps = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *ps);
    if (!ps) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    ps->alloc = *hdd_error_allocator(err);
    int rc = hdd_servo_pivot_plan_create(&k->params, tu, tau, &k->options, &ps->pl, err);
    if (!rc) rc = hdd_servo_pivot_work_create(ps->pl, &ps->w, err);
    if (rc) {
        pv_destroy(ps);
        return rc;
    }
    *state = ps;
    return HDD_OK;
}

static void pv_reset(void *s)
{
    pivot_state *ps = s;
    hdd_servo_pivot_work_reset(ps->w, NULL);
}

static int pv_step(void *s, double u0, double u1, double *y, hdd_error *err)
{
    pivot_state *ps = s;
    int rc = hdd_servo_pivot_step(ps->pl, ps->w, u0, u1, err);
    *y = hdd_servo_pivot_head(ps->pl, ps->w);
    return rc;
}

static size_t pv_nstate(const void *s)
{
    const pivot_state *ps = s;
    return ps->pl->n;
}

static double *pv_state_vector(void *s)
{
    pivot_state *ps = s;
    return ps->w->x; /* the step swaps its buffers: valid until the next step */
}

static double pv_output(const void *s)
{
    const pivot_state *ps = s;
    return hdd_servo_pivot_head(ps->pl, ps->w);
}

const hdd_servo_plant_ops hdd_servo_pivot_ops = {
    .name = "pivot",
    .create = pv_create,
    .reset = pv_reset,
    .step = pv_step,
    .nstate = pv_nstate,
    .state_vector = pv_state_vector,
    .output = pv_output,
    .destroy = pv_destroy,
};

/* The plant of a servo job with plant.kind = pivot: the [pivot] keys (pivot_keys.c), the input
 * delay and loop gains of [plant]; no modal table (its family is the loop gains alone). The
 * output is in metres: servo.unit must be m. */
int hdd_servo_pivot_build_plant(const hdd_scenario *sc, hdd_servo_plant *plant, hdd_servo_pivot_kind *kind,
                                hdd_error *err)
{
    if (strcmp(hdd_scenario_text(sc, "servo", "unit"), "m") != 0)
        return hdd_scenario_fail(sc, "servo", "unit", err,
                                 "plant.kind = pivot gives the head position in metres: servo.unit must be m");
    static const char *const modal_keys[] = {"freq_hz", "zeta", "gain", "dF_pct", "dZ_pct", "dG_pct"};
    for (size_t i = 0; i < sizeof modal_keys / sizeof modal_keys[0]; i++) {
        const hdd_key_source s = hdd_scenario_source(sc, "plant", modal_keys[i]);
        if (s == HDD_SRC_FILE || s == HDD_SRC_SET)
            return hdd_scenario_fail(sc, "plant", modal_keys[i], err,
                                     "plant.%s belongs to the modal plant; the pivot plant's modes are in [pivot]",
                                     modal_keys[i]);
    }
    int rc = hdd_servo_pivot_from_scenario(sc, kind, err);
    if (rc) return rc;
    hdd_servo_modal *m = &plant->modal;
    memset(m, 0, sizeof *m);
    m->alloc = *hdd_error_allocator(err);
    m->kp = 1.0;
    m->delay_s = hdd_scenario_real(sc, "plant", "delay_s");
    m->nf = m->nz = m->ng = 1;
    const double *g;
    size_t ng;
    hdd_scenario_list(sc, "plant", "loopgain", &g, &ng);
    m->loopgain = hdd_mem_malloc(&m->alloc, ng * sizeof *m->loopgain);
    if (!m->loopgain) return hdd_error_nomem(err);
    memcpy(m->loopgain, g, ng * sizeof *g);
    m->ngains = ng;
    plant->ops = &hdd_servo_pivot_ops;
    plant->kind_data = kind;
    plant->unit = HDD_SERVO_UNIT_M;
    plant->linear = kind->params.r == 0.0;
    return HDD_OK;
}
