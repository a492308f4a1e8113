/* pivot_plan.c: the pivot plant's plan. In each contact regime s the plant is linear with the
 * input F_m held over the fast period, so with w = (x, F_m, 1) and the augmented matrix
 * Maug = [[A_s, b, f0_s], [0, 0, 0]] (Van Loan, IEEE TAC 23(3), 1978; docs/theory.md 1.1, 7.3)
 *
 *     x(t + h) = [exp(Maug h)]_{1..n} w(t)
 *
 * is exact. The plan computes, per regime, those rows over the sub-step h = T / m
 * (m = ceil(rho T / rho_h), rho the largest eigenvalue modulus of any regime: as in the
 * actuator's exact method, a bound that keeps y_p(t) within one sub-step a polynomial of
 * modest degree with at most one extremum per boundary crossing) and the Taylor terms
 * T_k = [(Maug h)^k / k!]_{1..n} that the event search evaluates inside a sub-step. With
 * r = 0 there is one regime (the two contact sides coincide, f0 = 0) and one step over T:
 * the linear plant's zero-order-hold discretisation. */
#include <math.h>
#include <string.h>

#include "hddyn/eig.h"
#include "hddyn/expm.h"
#include "pivot_internal.h"

void hdd_servo_pivot_options_default(hdd_servo_pivot_options *o)
{
    memset(o, 0, sizeof *o);
    hdd_key_defaults(sp_keys, sp_nkeys, sp_option_binds, sp_noption_binds, o);
}

void hdd_servo_pivot_plan_free(hdd_servo_pivot_plan *pl)
{
    if (!pl) return;
    const hdd_allocator a = pl->alloc;
    for (int g = 0; g < 2; g++)
        for (int q = 0; q < 3; q++) {
            HDD_MEM_FREE_ALL(&a, pl->seg[g].reg[q].E, pl->seg[g].reg[q].T, pl->seg[g].reg[q].Ty);
        }
    hdd_mem_free(&a, pl);
}

/* Largest eigenvalue modulus of A (n x n; A is copied). */
static int largest_eig(const double *A, size_t n, double *rho, hdd_error *err)
{
    double wr[HDD_EIG_VALUES_STACK], wi[HDD_EIG_VALUES_STACK];
    int rc = hdd_eig_values(n, A, wr, wi, err);
    if (rc) return rc;
    double r = 0.0;
    for (size_t i = 0; i < n; i++) r = fmax(r, hypot(wr[i], wi[i]));
    *rho = r;
    return HDD_OK;
}

/* Taylor terms K with (x)^K / K! <= 1e-22 (x = rho h), plus 2 for the Jordan chains of the
 * rigid drift (free flight: position, velocity, held force), at least 6. */
static int taylor_terms(double x)
{
    double term = 1.0;
    int k = 0;
    while (k < SP_TAYLOR_MAX - 2 && term > 1e-22) term *= x / (double)(++k);
    k += 2;
    return k < 6 ? 6 : k;
}

int hdd_servo_pivot_plan_create(const hdd_servo_pivot_params *p, double T, double tau,
                                const hdd_servo_pivot_options *o, hdd_servo_pivot_plan **out, hdd_error *err)
{
    *out = NULL;
    int rc = hdd_servo_pivot_params_check(p, err);
    if (rc) return rc;
    if (!(T > 0) || !isfinite(T))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: fast period %g s must be positive", T);
    if (!(tau >= 0 && tau < T))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: input split %g s must be in [0, %g) s", tau, T);
    hdd_servo_pivot_options def;
    hdd_servo_pivot_options_default(&def);
    if (!o) o = &def;
    if (!(o->rho_h > 0 && o->rho_h <= 1.0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: rho_h = %g must be in (0, 1]", o->rho_h);
    if (o->max_events_per_step < 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: max_events_per_step must be at least 1");
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_pivot_plan *pl = hdd_mem_calloc(a, 1, sizeof *pl);
    hdd_expm_work *ew = NULL;
    double *Maug = NULL, *E = NULL, *Ms = NULL;
    if (!pl) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    pl->alloc = *a;
    pl->p = *p;
    pl->o = *o;
    pl->d = 2 + p->nmodes;
    pl->n = 2 * pl->d;
    pl->T = T;
    pl->tau = tau;
    pl->seg[0].len = tau;
    pl->seg[1].len = T - tau;
    pl->linear = p->r == 0.0;
    const size_t n = pl->n, na = n + 2;
    sp_output_row(p, pl->out);
    Maug = hdd_mem_calloc(a, 3 * na * na, sizeof *Maug);
    E = hdd_mem_calloc(a, na * na, sizeof *E);
    if (!Maug || !E) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
        goto fail;
    }
    if ((rc = hdd_expm_work_create(na, &ew, err))) goto fail;
    /* regimes: index side + 1; the linear plant uses side +1 (contact) only */
    pl->rho = 0.0;
    for (int q = pl->linear ? 2 : 0; q < 3; q++) {
        double *Mq = Maug + (size_t)q * na * na;
        double A[52 * 52], b[52], f0[52];
        if ((rc = hdd_servo_pivot_regime(p, q - 1, A, b, f0, err))) goto fail;
        for (size_t j = 0; j < n; j++) memcpy(Mq + j * na, A + j * n, n * sizeof *A);
        memcpy(Mq + n * na, b, n * sizeof *b);
        memcpy(Mq + (n + 1) * na, f0, n * sizeof *f0);
        double rq = 0.0;
        if ((rc = largest_eig(A, n, &rq, err))) goto fail;
        pl->rho = fmax(pl->rho, rq);
    }
    double hmax = 0.0;
    for (int g = 0; g < 2; g++) {
        sp_segment *sg_ = &pl->seg[g];
        if (sg_->len <= 0) continue;
        const double mm = pl->linear ? 1.0 : fmax(1.0, ceil(pl->rho * sg_->len / o->rho_h));
        if (!(mm < 1e7)) {
            rc = hdd_error_set(err, HDD_EINVAL, NULL, 0,
                               "pivot plant: %g sub-steps per fast period (rho = %g 1/s, T = %g s): the fast period is "
                               "far longer than the plant's fastest mode",
                               mm, pl->rho, T);
            goto fail;
        }
        sg_->m = (size_t)mm;
        sg_->h = sg_->len / mm;
        hmax = fmax(hmax, sg_->h);
    }
    const int K = taylor_terms(pl->rho * hmax);
    const double sg = pl->rho > 0 ? ldexp(1.0, (int)lround(log2(pl->rho))) : 1.0;
    Ms = hdd_mem_calloc(a, na * na, sizeof *Ms);
    if (!Ms) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
        goto fail;
    }
    for (int g = 0; g < 2; g++) {
        if (pl->seg[g].len <= 0) continue;
        for (int q = pl->linear ? 2 : 0; q < 3; q++) {
            const double *Mq = Maug + (size_t)q * na * na;
            sp_regime *rg = &pl->seg[g].reg[q];
            rg->E = hdd_mem_malloc(a, n * na * sizeof *rg->E);
            if (!rg->E) {
                rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
                goto fail;
            }
            /* the exponential of the balanced matrix D^-1 Maug D, D = diag(1 (positions), sg
             * (velocities), 1, 1) with sg the power of 2 nearest rho: in SI units the velocity rows
             * are w^2 times the position rows, and scaling and squaring on the unbalanced matrix
             * loses 5 digits in the small entries; powers of 2 make the scaling exact */
            for (size_t j = 0; j < na; j++)
                for (size_t i = 0; i < na; i++) {
                    const double di = i >= pl->d && i < n ? sg : 1.0, dj = j >= pl->d && j < n ? sg : 1.0;
                    Ms[i + j * na] = Mq[i + j * na] * (dj / di);
                }
            if ((rc = hdd_expm(ew, na, Ms, na, pl->seg[g].h, E, na, err))) goto fail;
            for (size_t j = 0; j < na; j++)
                for (size_t i = 0; i < n; i++) {
                    const double di = i >= pl->d ? sg : 1.0, dj = j >= pl->d && j < n ? sg : 1.0;
                    rg->E[i + j * n] = E[i + j * na] * (di / dj);
                }
            if (!hdd_all_finite(rg->E, n * na)) {
                rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "pivot plant: propagator not finite");
                goto fail;
            }
            if (pl->linear) break;
            /* Taylor terms: T_0 = [I 0], T_k = T_{k-1} [Maug h]_{1..n} / k (the rows of Maug below n
             * are zero) */
            rg->nterms = K;
            rg->T = hdd_mem_calloc(a, (size_t)K * n * na, sizeof *rg->T);
            if (!rg->T) {
                rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
                goto fail;
            }
            for (size_t i = 0; i < n; i++) rg->T[i + i * n] = 1.0;
            for (int k = 1; k < K; k++) {
                const double *Tp = rg->T + (size_t)(k - 1) * n * na;
                double *Tk = rg->T + (size_t)k * n * na;
                const double f = pl->seg[g].h / (double)k;
                for (size_t j = 0; j < na; j++)
                    for (size_t l = 0; l < n; l++) {
                        const double mlj = Mq[l + j * na] * f;
                        if (mlj == 0.0) continue;
                        for (size_t i = 0; i < n; i++) Tk[i + j * n] += Tp[i + l * n] * mlj;
                    }
            }
            rg->Ty = hdd_mem_malloc(a, (size_t)K * na * sizeof *rg->Ty);
            if (!rg->Ty) {
                rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
                goto fail;
            }
            for (int k = 0; k < K; k++)
                for (size_t j = 0; j < na; j++) rg->Ty[(size_t)k * na + j] = rg->T[(size_t)k * n * na + j * n];
        }
    }
    hdd_expm_work_free(ew);
    HDD_MEM_FREE_ALL(a, Maug, E, Ms);
    *out = pl;
    return HDD_OK;
fail:
    hdd_expm_work_free(ew);
    HDD_MEM_FREE_ALL(a, Maug, E, Ms);
    hdd_servo_pivot_plan_free(pl);
    return rc;
}

const hdd_servo_pivot_params *hdd_servo_pivot_plan_params(const hdd_servo_pivot_plan *pl) { return &pl->p; }
size_t hdd_servo_pivot_plan_nstate(const hdd_servo_pivot_plan *pl) { return pl->n; }
size_t hdd_servo_pivot_plan_substeps(const hdd_servo_pivot_plan *pl) { return pl->seg[0].m + pl->seg[1].m; }
double hdd_servo_pivot_plan_period(const hdd_servo_pivot_plan *pl) { return pl->T; }
