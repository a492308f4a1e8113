/* pivot_internal.h: layouts of the pivot plant's plan and work (pivot_plan.c, pivot_step.c)
 * and the model helpers of pivot.c. */
#ifndef HDDYN_SERVO_PIVOT_INTERNAL_H
#define HDDYN_SERVO_PIVOT_INTERNAL_H

#include "hddyn/io.h"
#include "hddyn/servo_pivot.h"

/* The [pivot] keys (HDD_SERVO_PIVOT_KEY_SPECS) as a table of their own, and the members they set
 * (pivot_keys.c): the rigid arm's and the bearing's (hdd_servo_pivot_params) and the stepping
 * options (hdd_servo_pivot_options). The C defaults are the table's; the reader binds them. */
extern const hdd_key_spec sp_keys[];
extern const size_t sp_nkeys;
extern const hdd_key_bind sp_rigid_binds[], sp_bearing_binds[], sp_option_binds[];
extern const size_t sp_nrigid_binds, sp_nbearing_binds, sp_noption_binds;

/* Taylor terms of the event search: at most this many (with rho h <= 0.5 the criterion
 * (rho h)^K / K! <= 1e-22 needs about 18). */
#define SP_TAYLOR_MAX 40

/* Positions along the arm from the pivot (FE frame): centre of mass, head, coil. */
typedef struct sp_geometry {
    double xg, xh, xc;
} sp_geometry;

static inline sp_geometry sp_geometry_of(const hdd_servo_pivot_params *p)
{
    sp_geometry g = {p->l2, p->l1 + p->l2, p->l2 - p->l3};
    return g;
}

/* Mass matrix M_f (d x d, d = 2 + nmodes, column-major). */
void sp_mass_matrix(const hdd_servo_pivot_params *p, double *Mf);
/* Output row: y_h = C x (n entries). */
void sp_output_row(const hdd_servo_pivot_params *p, double *C);

/* One regime over the sub-step: the first n rows of exp(Maug h) (n x (n + 2), column-major;
 * columns n, n + 1 multiply F_m and 1), and the Taylor terms T_k = rows of (Maug h)^k / k!,
 * k = 0 .. nterms - 1, each n x (n + 2). */
typedef struct sp_regime {
    double *E;
    double *T;
    double *Ty; /* row 0 (y_p) of each T_k, contiguous: nterms x (n + 2) */
    int nterms;
} sp_regime;

/* One part of the period with one held input: [0, tau) with u0, [tau, T) with u1. */
typedef struct sp_segment {
    double len;       /* s (0: the segment is absent) */
    size_t m;         /* sub-steps (1 when linear) */
    double h;         /* sub-step, s */
    sp_regime reg[3]; /* index side + 1; linear: reg[2] over len only */
} sp_segment;

struct hdd_servo_pivot_plan {
    hdd_servo_pivot_params p;
    hdd_servo_pivot_options o;
    size_t n, d;       /* states, generalised coordinates */
    double T, tau;     /* fast period, split of the held input, s */
    int linear;        /* r = 0: one regime (contact), one step per segment */
    double rho;        /* largest eigenvalue modulus over the regimes, 1/s */
    double out[64];    /* output row c: y_h = c . x (first n entries; n <= 2 (2 + MAX) = 52) */
    sp_segment seg[2];
    hdd_allocator alloc; /* of the context that created it: every member comes from it */
};

struct hdd_servo_pivot_work {
    const hdd_servo_pivot_plan *pl;
    double *x;        /* n */
    double *w;        /* n + 2: (x, F_m, 1) */
    double *coef;     /* SP_TAYLOR_MAX x n series coefficients of the state */
    double *ycoef;    /* SP_TAYLOR_MAX series coefficients of y_p */
    double *tmp;      /* n */
    int side;
    double t;
    size_t steps;
    size_t events, onsets;
    hdd_servo_pivot_event *ev; /* max_events_per_step */
    size_t nev, nev_step;      /* stored this step, found this step */
    hdd_allocator alloc;       /* of the context that created it: every member comes from it */
};

#endif
