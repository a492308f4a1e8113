/* solve.c: FE model updating by least squares on the modal residuals (Friswell & Mottershead,
 * Finite Element Model Updating in Structural Dynamics, Kluwer 1995, ch. 7-8; docs/theory.md 9.7).
 *
 * With the parameters scaled by their deck values, x_j = p_j / p0_j, the residual vector of the
 * paired modes is
 *     r = [ (f_i(x) - f_t,i) / f_t,i ;  sqrt(w) (1 - MAC_i(x)) ;  sqrt(alpha) (x - 1) ],
 * and the cost sum r^2 is minimised within the bounds by Levenberg-Marquardt: the Gauss-Newton
 * step regularised by a damping term, (J^T J + mu diag(J^T J)) dx = -J^T r, mu adapted from the
 * ratio of actual to predicted decrease (Nielsen's rule; Madsen, Nielsen & Tingleff, Methods for
 * non-linear least squares problems, DTU 2004, sec. 3.2), parameters on a bound whose gradient
 * points outwards held (projected step). J comes from central finite differences of the
 * eigensolution (one-sided next to a bound); the frequency rows give the normalised
 * sensitivities (p_j / f_i) df_i/dp_j reported with the result. Each pair's FE mode is followed
 * by MAC against its shape at the previous iterate, so that modes that cross in frequency keep
 * their pairs. The derivative-free alternative is NLopt's BOBYQA (Powell 2009) on the same cost.
 */
/* fe.h (through update.h) first: <complex.h>, which lapacke.h and ema.h include, defines the macro I,
 * a field name of fe.h */
#include "hddyn/update.h"

#include <lapacke.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/ema.h"
#include "update_internal.h"

void hdd_update_options_default(hdd_update_options *o)
{
    memset(o, 0, sizeof *o);
    hdd_key_defaults(hdd_update_keys, hdd_update_nkeys, update_option_binds, update_noption_binds, o);
    hdd_fe_options_default(&o->fe);
}

static void state_free(const hdd_allocator *a, hdd_update_state *s)
{
    HDD_MEM_FREE_ALL(a, s->p, s->f_fe, s->fe_mode, s->mac, s->sens);
}

void hdd_update_result_free(hdd_update_result *r)
{
    if (!r) return;
    const hdd_allocator a = r->alloc;
    hdd_mem_free(&a, r->target_mode);
    hdd_mem_free(&a, r->f_target);
    state_free(&a, &r->start);
    state_free(&a, &r->final);
    hdd_mem_free(&a, r->history);
    hdd_mem_free(&a, r);
}

typedef struct ctx {
    hdd_fe_model *m;
    const hdd_update_param *par;
    size_t np;
    const hdd_mode_set *t;
    const hdd_update_options *o;
    hdd_fe_options fe;
    size_t npairs, nres, ndof_all;
    const size_t *tmode; /* target mode of each pair */
    const double *ft;    /* target frequency of each pair */
    int shapes;          /* MAC rows used */
    size_t ncommon;      /* target DOFs with an FE row */
    size_t *trow, *frow; /* common DOF q: target DOF index, FE row (6 node + axis) */
    double *tsg;         /* +-1: sense of the target DOF against the FE axis */
    double *ref;         /* npairs x ndof_all: each pair's FE shape at the last accepted point */
    double *x0;          /* deck values p0 */
    double *xl, *xu;     /* scaled bounds */
    size_t nevals;
    hdd_error *err;
    const hdd_allocator *ta; /* err's: the temporaries (the result's arrays come from its own) */
    int rc; /* first failure inside an NLopt callback */
} ctx;

/* One eigensolution at scaled parameters x: the pairs followed by MAC to ctx->ref; fills the
 * residuals r (nres), and when given the FE frequencies, modes, MACs with the target and the
 * paired shapes (npairs x ndof_all). */
static int evaluate(ctx *c, const double *x, double *r, double *f_fe, size_t *fe_mode, double *mac, double *shapes)
{
    for (size_t j = 0; j < c->np; j++)
        hdd_update_param_set(c->m, &c->par[j], x[j] * c->x0[j]);
    hdd_fe_modes *md = NULL;
    if (c->fe.cancel && *c->fe.cancel) /* per eigensolution (a dense one polls nothing itself) */
        return hdd_error_set(c->err, HDD_EINTR, NULL, 0, "interrupted after %zu eigensolutions", c->nevals);
    int rc = hdd_fe_modal(c->m, &c->fe, &md, c->err);
    c->nevals++;
    if (rc) return rc;
    size_t nm = md->nmodes, nd = c->ndof_all;
    unsigned char used[4096];
    if (nm > sizeof used) nm = sizeof used;
    memset(used, 0, nm);
    for (size_t i = 0; i < c->npairs; i++) {
        /* the FE mode nearest (by MAC) to the pair's previous shape, each mode once */
        const double *a = c->ref + nd * i;
        double aa = 0, best = -1;
        size_t bk = 0;
        for (size_t q = 0; q < nd; q++)
            aa += a[q] * a[q];
        for (size_t k = 0; k < nm; k++) {
            if (used[k] || md->rigid[k]) continue;
            const double *b = md->shape + nd * k;
            double ab = 0, bb = 0;
            for (size_t q = 0; q < nd; q++) {
                ab += a[q] * b[q];
                bb += b[q] * b[q];
            }
            double v = aa > 0 && bb > 0 ? ab * ab / (aa * bb) : 0;
            if (v > best) {
                best = v;
                bk = k;
            }
        }
        if (best < 0) {
            hdd_fe_modes_free(md);
            return hdd_error_set(c->err, HDD_ENOCONV, NULL, 0,
                                 "the eigensolution has too few elastic modes (%zu) for %zu pairs; raise "
                                 "update.fe_modes",
                                 nm, c->npairs);
        }
        used[bk] = 1;
        const double *b = md->shape + nd * bk;
        double fi = md->freq_hz[bk];
        double mi = NAN;
        if (c->shapes) {
            double complex s = 0;
            double tt = 0, bb = 0;
            for (size_t q = 0; q < c->ncommon; q++) {
                double complex tv = c->t->shape[c->trow[q] + c->t->ndof * c->tmode[i]];
                double y = c->tsg[q] * b[c->frow[q]];
                s += conj(tv) * y;
                tt += creal(tv * conj(tv));
                bb += y * y;
            }
            mi = tt > 0 && bb > 0 ? creal(s * conj(s)) / (tt * bb) : 0;
        }
        r[i] = (fi - c->ft[i]) / c->ft[i];
        if (c->shapes) r[c->npairs + i] = sqrt(c->o->mac_weight) * (1 - mi);
        if (f_fe) f_fe[i] = fi;
        if (fe_mode) fe_mode[i] = bk;
        if (mac) mac[i] = mi;
        if (shapes) memcpy(shapes + nd * i, b, nd * sizeof(double));
    }
    size_t off = c->npairs * (c->shapes ? 2 : 1);
    if (c->o->regularisation > 0)
        for (size_t j = 0; j < c->np; j++)
            r[off + j] = sqrt(c->o->regularisation) * (x[j] - 1);
    hdd_fe_modes_free(md);
    for (size_t i = 0; i < c->nres; i++)
        if (!isfinite(r[i])) return hdd_error_set(c->err, HDD_ENUMERIC, NULL, 0, "a residual is not finite");
    return 0;
}

static double sumsq(const double *r, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += r[i] * r[i];
    return s;
}

/* Central differences (one-sided at a bound) of the residuals: J (nres x np, column-major). */
static int jacobian(ctx *c, const double *x, double *J, double *xt, double *r1, double *r2)
{
    for (size_t j = 0; j < c->np; j++) {
        double h = c->o->fd_step * fmax(fabs(x[j]), 1e-3);
        double a = x[j] - h, b = x[j] + h;
        if (b > c->xu[j]) b = x[j];
        if (a < c->xl[j]) a = x[j];
        if (!(b > a))
            return hdd_error_set(c->err, HDD_EINVAL, NULL, 0, "parameter %s: bounds too close for a step",
                                 c->par[j].name);
        memcpy(xt, x, c->np * sizeof(double));
        xt[j] = a;
        int rc = evaluate(c, xt, r1, NULL, NULL, NULL, NULL);
        if (rc) return rc;
        xt[j] = b;
        if ((rc = evaluate(c, xt, r2, NULL, NULL, NULL, NULL))) return rc;
        for (size_t i = 0; i < c->nres; i++)
            J[i + c->nres * j] = (r2[i] - r1[i]) / (b - a);
    }
    return 0;
}

/* A state (its arrays from a, the result's allocator) from an evaluation at x and the Jacobian J there. */
static int fill_state(ctx *c, const hdd_allocator *a, hdd_update_state *s, const double *x, const double *r,
                      const double *J)
{
    s->p = hdd_mem_malloc(a, c->np * sizeof(double));
    s->f_fe = hdd_mem_malloc(a, c->npairs * sizeof(double));
    s->fe_mode = hdd_mem_malloc(a, c->npairs * sizeof(size_t));
    s->mac = hdd_mem_malloc(a, c->npairs * sizeof(double));
    s->sens = hdd_mem_malloc(a, c->npairs * c->np * sizeof(double));
    if (!s->p || !s->f_fe || !s->fe_mode || !s->mac || !s->sens)
        return hdd_error_nomem(c->err);
    for (size_t j = 0; j < c->np; j++)
        s->p[j] = x[j] * c->x0[j];
    double *rr = hdd_mem_malloc(c->ta, c->nres * sizeof(double));
    if (!rr) return hdd_error_nomem(c->err);
    int rc = evaluate(c, x, rr, s->f_fe, s->fe_mode, s->mac, NULL);
    if (!rc) {
        s->cost = sumsq(r, c->nres);
        s->freq_rms = sqrt(sumsq(r, c->npairs) / (double)c->npairs);
        for (size_t j = 0; j < c->np; j++)
            for (size_t i = 0; i < c->npairs; i++)
                s->sens[i + c->npairs * j] = x[j] / (1 + r[i]) * J[i + c->nres * j]; /* f / f_t = 1 + r */
    }
    hdd_mem_free(c->ta, rr);
    return rc;
}

/* ---- NLopt's BOBYQA ---- */
typedef struct nl_data {
    ctx *c;
    double *r, *shapes, best;
} nl_data;

static double nl_cost(unsigned n, const double *x, double *grad, void *ud)
{
    (void)n;
    (void)grad;
    nl_data *d = ud;
    if (d->c->rc) return HUGE_VAL;
    int rc = evaluate(d->c, x, d->r, NULL, NULL, NULL, d->shapes);
    if (rc) {
        d->c->rc = rc;
        return HUGE_VAL;
    }
    double f = sumsq(d->r, d->c->nres);
    if (f < d->best) { /* follow the modes from the best point so far */
        d->best = f;
        memcpy(d->c->ref, d->shapes, d->c->npairs * d->c->ndof_all * sizeof(double));
    }
    return f;
}

static int run_bobyqa(ctx *c, double *x, hdd_update_result *res)
{
    nl_data d = {c, hdd_mem_malloc(c->ta, c->nres * sizeof(double)),
                 hdd_mem_malloc(c->ta, c->npairs * c->ndof_all * sizeof(double)), HUGE_VAL};
    if (!d.r || !d.shapes) {
        hdd_mem_free(c->ta, d.r);
        hdd_mem_free(c->ta, d.shapes);
        return hdd_error_nomem(c->err);
    }
    /* BOBYQA needs two variables or more; one is searched by COBYLA, also bounded and derivative-free */
    nlopt_algorithm alg = c->np >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA;
    nlopt_opt opt = nlopt_create(alg, (unsigned)c->np);
    int rc = 0;
    if (!opt) {
        rc = hdd_error_set(c->err, HDD_ENOMEM, NULL, 0, "nlopt_create failed");
        goto done;
    }
    double step[HDD_UPDATE_MAX_PARAMS];
    for (size_t j = 0; j < c->np; j++)
        step[j] = 0.25 * fmin(c->xu[j] - x[j], x[j] - c->xl[j]) > 0 ? 0.25 * fmin(c->xu[j] - x[j], x[j] - c->xl[j])
                                                                    : 0.1 * (c->xu[j] - c->xl[j]);
    nlopt_result nr;
    double fmin_ = 0;
    if (nlopt_set_lower_bounds(opt, c->xl) < 0 || nlopt_set_upper_bounds(opt, c->xu) < 0 ||
        nlopt_set_min_objective(opt, nl_cost, &d) < 0 || nlopt_set_xtol_rel(opt, c->o->xtol) < 0 ||
        nlopt_set_ftol_rel(opt, c->o->ftol) < 0 || nlopt_set_stopval(opt, 1e-30) < 0 ||
        nlopt_set_maxeval(opt, (int)(c->o->max_iter * 20 * (c->np + 1))) < 0 || nlopt_set_initial_step(opt, step) < 0) {
        rc = hdd_error_set(c->err, HDD_ESOLVER, NULL, 0, "NLopt refused the options: %s", nlopt_get_errmsg(opt));
        goto done;
    }
    nr = nlopt_optimize(opt, x, &fmin_);
    if (c->rc) {
        rc = c->rc;
        goto done;
    }
    snprintf(res->method, sizeof res->method, "NLopt %s", alg == NLOPT_LN_BOBYQA ? "BOBYQA" : "COBYLA");
    /* the successful stops, worded for the user */
    static const struct {
        nlopt_result code;
        const char *text;
    } stops[] = {{NLOPT_STOPVAL_REACHED, "cost below 1e-30"},
                 {NLOPT_FTOL_REACHED, "relative cost change below update.ftol"},
                 {NLOPT_XTOL_REACHED, "relative step below update.xtol"},
                 {NLOPT_ROUNDOFF_LIMITED, "round-off limited"}};
    const char *stop = NULL;
    for (size_t k = 0; k < sizeof stops / sizeof stops[0]; k++)
        if (stops[k].code == nr) stop = stops[k].text;
    if (stop)
        snprintf(res->stop, sizeof res->stop, "%s", stop);
    else if (nr == NLOPT_MAXEVAL_REACHED)
        rc = hdd_error_set(c->err, HDD_ENOCONV, NULL, 0,
                           "%s did not converge within %d evaluations (cost %.3g); raise update.max_iter", res->method,
                           nlopt_get_maxeval(opt), fmin_);
    else if (nr < 0)
        rc = hdd_error_set(c->err, HDD_ESOLVER, NULL, 0, "NLopt failed (code %d): %s", (int)nr,
                           nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : nlopt_result_to_string(nr));
    else
        snprintf(res->stop, sizeof res->stop, "%s", nlopt_result_to_string(nr));
done:
    nlopt_destroy(opt);
    hdd_mem_free(c->ta, d.r);
    hdd_mem_free(c->ta, d.shapes);
    return rc;
}

/* ---- Levenberg-Marquardt ---- */
/* *hist (*hcap rows) is the result's: grown through res->alloc */
static int run_lm(ctx *c, double *x, double *r, double *J, hdd_update_result *res, double **hist, size_t *hcap)
{
    size_t np = c->np, nr = c->nres, nd = c->ndof_all;
    double *A = hdd_mem_malloc(c->ta, np * np * sizeof(double)), *g = hdd_mem_malloc(c->ta, np * sizeof(double)),
           *dx = hdd_mem_malloc(c->ta, np * sizeof(double)), *xn = hdd_mem_malloc(c->ta, np * sizeof(double)),
           *rn = hdd_mem_malloc(c->ta, nr * sizeof(double)), *t1 = hdd_mem_malloc(c->ta, nr * sizeof(double)),
           *t2 = hdd_mem_malloc(c->ta, nr * sizeof(double)), *xt = hdd_mem_malloc(c->ta, np * sizeof(double)),
           *sh = hdd_mem_malloc(c->ta, c->npairs * nd * sizeof(double)),
           *JJ = hdd_mem_malloc(c->ta, np * np * sizeof(double)), *d = hdd_mem_malloc(c->ta, np * sizeof(double));
    size_t *fr = hdd_mem_malloc(c->ta, np * sizeof(size_t)), *ff = hdd_mem_malloc(c->ta, np * sizeof(size_t));
    int rc = 0;
    if (!A || !g || !dx || !xn || !rn || !t1 || !t2 || !xt || !sh || !fr || !JJ || !d || !ff) {
        rc = hdd_error_nomem(c->err);
        goto done;
    }
    snprintf(res->method, sizeof res->method, "Levenberg-Marquardt");
    double cost = sumsq(r, nr), mu = -1, nu = 2;
    size_t it = 0;
    for (;;) {
        if (cost < 1e-30) {
            snprintf(res->stop, sizeof res->stop, "cost below 1e-30 (the target is matched)");
            break;
        }
        /* normal equations on the free parameters */
        size_t nf = 0;
        double gmax = 0;
        for (size_t j = 0; j < np; j++) {
            double s = 0;
            for (size_t i = 0; i < nr; i++)
                s += J[i + nr * j] * r[i];
            g[j] = s;
            int held = (x[j] <= c->xl[j] && s > 0) || (x[j] >= c->xu[j] && s < 0);
            if (!held) {
                fr[nf++] = j;
                if (fabs(s) > gmax) gmax = fabs(s);
            }
        }
        if (gmax <= 1e-15 * fmax(cost, 1e-300) || nf == 0) {
            snprintf(res->stop, sizeof res->stop,
                     nf ? "projected gradient zero" : "every parameter is held on a bound");
            break;
        }
        double dmax = 0;
        for (size_t a = 0; a < nf; a++) {
            double s = 0;
            for (size_t i = 0; i < nr; i++)
                s += J[i + nr * fr[a]] * J[i + nr * fr[a]];
            if (s > dmax) dmax = s;
        }
        if (mu < 0) mu = 1e-3 * dmax;
        for (size_t q = 0; q < np; q++) /* J^T J, once per Jacobian */
            for (size_t p2 = 0; p2 <= q; p2++) {
                double s = 0;
                for (size_t i = 0; i < nr; i++)
                    s += J[i + nr * p2] * J[i + nr * q];
                JJ[p2 + np * q] = JJ[q + np * p2] = s;
            }
        int accepted = 0;
        while (!accepted) {
            /* the damped step on the free parameters; one that would leave the box stops on its bound and the
               others are solved again with it held there (an active-set step), until none leaves */
            size_t nf2 = nf;
            memcpy(ff, fr, nf * sizeof(size_t));
            memset(d, 0, np * sizeof(double));
            lapack_int info = 0;
            for (;;) {
                for (size_t bb = 0; bb < nf2; bb++)
                    for (size_t aa = 0; aa < nf2; aa++)
                        A[aa + nf2 * bb] = JJ[ff[aa] + np * ff[bb]];
                for (size_t aa = 0; aa < nf2; aa++) {
                    A[aa + nf2 * aa] += mu * fmax(A[aa + nf2 * aa], 1e-12 * dmax) + 1e-300;
                    double rhs = -g[ff[aa]];
                    for (size_t j = 0; j < np; j++)
                        rhs -= JJ[ff[aa] + np * j] * d[j]; /* d is non-zero only on the parameters stopped at a bound */
                    dx[aa] = rhs;
                }
                info =
                    LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (lapack_int)nf2, 1, A, (lapack_int)nf2, dx, (lapack_int)nf2);
                if (info != 0) break;
                size_t keep = 0;
                for (size_t aa = 0; aa < nf2; aa++) {
                    size_t j = ff[aa];
                    double t = x[j] + dx[aa];
                    if (t > c->xu[j])
                        d[j] = c->xu[j] - x[j];
                    else if (t < c->xl[j])
                        d[j] = c->xl[j] - x[j];
                    else
                        ff[keep++] = j;
                }
                if (keep == nf2) {
                    for (size_t aa = 0; aa < nf2; aa++)
                        d[ff[aa]] = dx[aa];
                    break;
                }
                nf2 = keep;
                if (!nf2) break;
            }
            if (info != 0) {
                mu *= nu;
                nu *= 2;
                if (mu > 1e30 * fmax(dmax, 1e-300)) {
                    rc = hdd_error_set(c->err, HDD_ESINGULAR, NULL, 0,
                                       "the damped normal equations stay singular (LAPACK dposv info %d)", (int)info);
                    goto done;
                }
                continue;
            }
            memcpy(xn, x, np * sizeof(double));
            double step = 0;
            for (size_t j = 0; j < np; j++) {
                xn[j] = fmin(c->xu[j], fmax(c->xl[j], x[j] + d[j]));
                double sj = fabs(xn[j] - x[j]) / fmax(fabs(x[j]), 1e-12);
                if (sj > step) step = sj;
            }
            if (step <= c->o->xtol) {
                snprintf(res->stop, sizeof res->stop, "relative step below update.xtol = %g", c->o->xtol);
                goto converged;
            }
            /* predicted decrease of the linear model for the step taken (after the bounds) */
            double pred = 0;
            for (size_t i = 0; i < nr; i++) {
                double s = r[i];
                for (size_t j = 0; j < np; j++)
                    s += J[i + nr * j] * (xn[j] - x[j]);
                pred += s * s;
            }
            pred = cost - pred;
            if ((rc = evaluate(c, xn, rn, NULL, NULL, NULL, sh))) goto done;
            double cn = sumsq(rn, nr);
            if (cn < cost) {
                double rho = pred > 0 ? (cost - cn) / pred : 0, rel = (cost - cn) / cost;
                double f = 1 - pow(2 * rho - 1, 3);
                mu *= f > 1.0 / 3 ? f : 1.0 / 3;
                nu = 2;
                memcpy(x, xn, np * sizeof(double));
                memcpy(r, rn, nr * sizeof(double));
                memcpy(c->ref, sh, c->npairs * nd * sizeof(double));
                cost = cn;
                accepted = 1;
                it++;
                res->iterations = it;
                if (it + 1 > *hcap) {
                    size_t ncap = 2 * *hcap;
                    double *h = hdd_mem_realloc(&res->alloc, *hist, ncap * (1 + np) * sizeof(double));
                    if (!h) {
                        rc = hdd_error_nomem(c->err);
                        goto done;
                    }
                    *hist = h;
                    *hcap = ncap;
                }
                (*hist)[(1 + np) * it] = cost;
                for (size_t j = 0; j < np; j++)
                    (*hist)[(1 + np) * it + 1 + j] = x[j] * c->x0[j];
                if ((rc = jacobian(c, x, J, xt, t1, t2))) goto done;
                if (rel < c->o->ftol) {
                    snprintf(res->stop, sizeof res->stop, "relative cost decrease below update.ftol = %g", c->o->ftol);
                    goto converged;
                }
            } else {
                mu *= nu;
                nu *= 2;
                if (mu > 1e30 * fmax(dmax, 1e-300)) {
                    snprintf(res->stop, sizeof res->stop, "no decrease in any direction (a local minimum)");
                    goto converged;
                }
            }
        }
        if (it >= c->o->max_iter) {
            rc = hdd_error_set(c->err, HDD_ENOCONV, NULL, 0,
                               "Levenberg-Marquardt did not converge in update.max_iter = %zu iterations (cost %.3g, "
                               "from %.3g)",
                               c->o->max_iter, cost, (*hist)[0]);
            goto done;
        }
    }
converged:
done:
    HDD_MEM_FREE_ALL(c->ta, A, g, dx, xn, rn, t1, t2, xt, sh, fr, JJ, d, ff);
    return rc;
}

/* The FE modes as a mode set on every node DOF (elastic modes only), for the first pairing; its
 * arrays from s->alloc. */
static int fe_mode_set(const hdd_fe_model *m, const hdd_fe_modes *md, hdd_mode_set *s, size_t *index)
{
    size_t nd = 6 * m->nnodes, ne = 0;
    for (size_t k = 0; k < md->nmodes; k++)
        ne += !md->rigid[k];
    s->nmodes = ne;
    s->ndof = nd;
    s->freq_hz = hdd_mem_malloc(&s->alloc, (ne + 1) * sizeof(double));
    s->dof = hdd_mem_malloc(&s->alloc, nd * sizeof(hdd_dof));
    s->shape = hdd_mem_malloc(&s->alloc, (ne * nd + 1) * sizeof(double complex));
    if (!s->freq_hz || !s->dof || !s->shape) return HDD_ENOMEM;
    for (size_t i = 0; i < m->nnodes; i++)
        for (int d = 0; d < 6; d++) {
            s->dof[6 * i + (size_t)d].node = m->nodes[i].id;
            s->dof[6 * i + (size_t)d].dir = d + 1;
        }
    size_t e = 0;
    for (size_t k = 0; k < md->nmodes; k++) {
        if (md->rigid[k]) continue;
        index[e] = k;
        s->freq_hz[e] = md->freq_hz[k];
        for (size_t q = 0; q < nd; q++)
            s->shape[q + nd * e] = md->shape[q + nd * k];
        e++;
    }
    return 0;
}

int hdd_update_run(hdd_fe_model *m, const hdd_mode_set *target, const char *target_name, const hdd_update_param *p,
                   size_t np, const hdd_update_options *o, hdd_update_result **out, hdd_error *err)
{
    return update_run(m, target, target_name, p, np, o, hdd_error_allocator(err), out, err);
}

int update_run(hdd_fe_model *m, const hdd_mode_set *target, const char *target_name, const hdd_update_param *p,
               size_t np, const hdd_update_options *o, const hdd_allocator *ra, hdd_update_result **out, hdd_error *err)
{
    *out = NULL;
    if (np == 0 || np > HDD_UPDATE_MAX_PARAMS)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "%zu parameters: 1 to %d can be updated", np,
                             HDD_UPDATE_MAX_PARAMS);
    if (!(o->mac_weight >= 0) || !(o->min_mac >= 0 && o->min_mac <= 1) || !(o->regularisation >= 0) ||
        o->max_iter < 1 || !(o->xtol > 0) || !(o->ftol > 0) || !(o->fd_step > 0 && o->fd_step < 0.1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "invalid update options");
    ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.par = p;
    c.np = np;
    c.t = target;
    c.o = o;
    c.err = err;
    const hdd_allocator *ta = c.ta = hdd_error_allocator(err);
    c.fe = o->fe;
    size_t want = o->fe_modes ? o->fe_modes : target->nmodes + 6;
    if (want < 10 && !o->fe_modes) want = 10;
    c.fe.nmodes = (int)want;
    c.ndof_all = 6 * m->nnodes;
    hdd_update_result *res = hdd_mem_calloc(ra, 1, sizeof *res);
    hdd_fe_modes *md = NULL;
    hdd_mode_set fs; /* the FE modes, a temporary */
    memset(&fs, 0, sizeof fs);
    fs.alloc = *ta;
    hdd_correlation *cor = NULL;
    size_t *index = NULL, *tmode = NULL;
    double *ft = NULL, *x = NULL, *r = NULL, *J = NULL, *xt = NULL, *t1 = NULL, *t2 = NULL, *hist = NULL;
    size_t hcap = 16;
    int rc = 0;
    if (!res) return hdd_error_nomem(err);
    res->alloc = *ra;
    ra = &res->alloc; /* the result's arrays: target_mode, f_target, history, the states */
    res->nparam = np;
    c.x0 = hdd_mem_malloc(ta, np * sizeof(double));
    c.xl = hdd_mem_malloc(ta, np * sizeof(double));
    c.xu = hdd_mem_malloc(ta, np * sizeof(double));
    c.trow = hdd_mem_malloc(ta, (target->ndof + 1) * sizeof(size_t));
    c.frow = hdd_mem_malloc(ta, (target->ndof + 1) * sizeof(size_t));
    c.tsg = hdd_mem_malloc(ta, (target->ndof + 1) * sizeof(double));
    x = hdd_mem_malloc(ta, np * sizeof(double));
    hist = hdd_mem_malloc(ra, hcap * (1 + np) * sizeof(double));
    if (!c.x0 || !c.xl || !c.xu || !c.trow || !c.frow || !c.tsg || !x || !hist) goto nomem;
    for (size_t j = 0; j < np; j++) {
        c.x0[j] = p[j].start;
        x[j] = 1;
        double a = p[j].lo / p[j].start, b = p[j].hi / p[j].start;
        c.xl[j] = fmin(a, b);
        c.xu[j] = fmax(a, b);
        hdd_update_param_set(m, &p[j], p[j].start);
    }
    /* the target's DOFs on the model's node DOFs */
    for (size_t d = 0; d < target->ndof; d++) {
        long ni = hdd_fe_model_node_index(m, target->dof[d].node);
        int dir = target->dof[d].dir;
        if (ni < 0 || dir == 0) continue;
        c.trow[c.ncommon] = d;
        c.frow[c.ncommon] = 6 * (size_t)ni + (size_t)(dir < 0 ? -dir : dir) - 1;
        c.tsg[c.ncommon] = dir < 0 ? -1 : 1;
        c.ncommon++;
    }
    if (target->ndof > 0 && c.ncommon < 2) {
        rc = hdd_error_set(err, HDD_EPARSE, target_name, 1,
                           "%zu of the target's %zu DOFs name a node of the deck; at least 2 are needed to pair modes "
                           "by MAC (or give the target without shape columns: mode,freq_hz)",
                           c.ncommon, target->ndof);
        goto fail;
    }
    c.shapes = c.ncommon >= 2;
    res->shapes = c.shapes && o->mac_weight > 0;
    res->ncommon = c.ncommon;
    /* the start: eigensolution at the deck's values and the pairs */
    if ((rc = hdd_fe_modal(m, &c.fe, &md, err))) goto fail;
    c.nevals++;
    if (!(index = hdd_mem_malloc(ta, (md->nmodes + 1) * sizeof(size_t)))) goto nomem;
    if (fe_mode_set(m, md, &fs, index)) goto nomem;
    size_t npmax = target->nmodes < fs.nmodes ? target->nmodes : fs.nmodes;
    tmode = hdd_mem_malloc(ra, (npmax + 1) * sizeof(size_t)); /* they become the result's */
    ft = hdd_mem_malloc(ra, (npmax + 1) * sizeof(double));
    size_t *fmode = hdd_mem_malloc(ta, (npmax + 1) * sizeof(size_t));
    if (!tmode || !ft || !fmode) {
        hdd_mem_free(ta, fmode);
        goto nomem;
    }
    if (c.shapes) {
        if ((rc = hdd_correlate(target, &fs, o->min_mac, &cor, err))) {
            hdd_mem_free(ta, fmode);
            goto fail;
        }
        for (size_t q = 0; q < cor->npairs; q++) {
            tmode[q] = cor->pa[q];
            fmode[q] = index[cor->pb[q]];
        }
        c.npairs = cor->npairs;
    } else {
        for (size_t q = 0; q < npmax; q++) {
            tmode[q] = q;
            fmode[q] = index[q];
        }
        c.npairs = npmax;
    }
    for (size_t q = 0; q < c.npairs; q++)
        ft[q] = target->freq_hz[tmode[q]];
    for (size_t q = 0; q < c.npairs && !rc; q++)
        if (!(ft[q] > 0))
            rc = hdd_error_set(err, HDD_EPARSE, target_name, 0, "target mode %zu has frequency %g Hz (> 0 needed)",
                               tmode[q] + 1, ft[q]);
    if (!rc && c.npairs == 0)
        rc = hdd_error_set(err, HDD_EPARSE, target_name, 1,
                           "no target mode pairs with an FE mode (every MAC below update.min_mac = %g on the %zu "
                           "common DOFs): nothing to update against",
                           o->min_mac, c.ncommon);
    if (rc) {
        hdd_mem_free(ta, fmode);
        goto fail;
    }
    c.tmode = tmode;
    c.ft = ft;
    /* the MAC rows are there whenever the target has shapes; with update.mac_weight = 0 they are 0 and add
       nothing to the cost, but the MAC is still computed and reported */
    c.nres = c.npairs * (c.shapes ? 2 : 1) + (o->regularisation > 0 ? np : 0);
    c.ref = hdd_mem_malloc(ta, c.npairs * c.ndof_all * sizeof(double));
    if (!c.ref) {
        hdd_mem_free(ta, fmode);
        goto nomem;
    }
    for (size_t q = 0; q < c.npairs; q++)
        memcpy(c.ref + c.ndof_all * q, md->shape + c.ndof_all * fmode[q], c.ndof_all * sizeof(double));
    hdd_mem_free(ta, fmode);
    hdd_fe_modes_free(md);
    md = NULL;
    res->npairs = c.npairs;
    res->target_mode = tmode;
    res->f_target = ft;
    tmode = NULL;
    ft = NULL;
    r = hdd_mem_malloc(ta, c.nres * sizeof(double));
    J = hdd_mem_malloc(ta, c.nres * np * sizeof(double));
    xt = hdd_mem_malloc(ta, np * sizeof(double));
    t1 = hdd_mem_malloc(ta, c.nres * sizeof(double));
    t2 = hdd_mem_malloc(ta, c.nres * sizeof(double));
    if (!r || !J || !xt || !t1 || !t2) goto nomem;
    if ((rc = evaluate(&c, x, r, NULL, NULL, NULL, NULL))) goto fail;
    if ((rc = jacobian(&c, x, J, xt, t1, t2))) goto fail;
    if ((rc = fill_state(&c, ra, &res->start, x, r, J))) goto fail;
    hist[0] = res->start.cost;
    for (size_t j = 0; j < np; j++)
        hist[1 + j] = p[j].start;
    if (o->method == HDD_UPDATE_LM)
        rc = run_lm(&c, x, r, J, res, &hist, &hcap);
    else {
        rc = run_bobyqa(&c, x, res);
        if (!rc) rc = evaluate(&c, x, r, NULL, NULL, NULL, NULL);
        if (!rc) rc = jacobian(&c, x, J, xt, t1, t2);
        if (!rc) {
            res->iterations = 1;
            hist[(1 + np)] = sumsq(r, c.nres);
            for (size_t j = 0; j < np; j++)
                hist[(1 + np) + 1 + j] = x[j] * c.x0[j];
        }
    }
    if (rc) goto fail;
    if ((rc = fill_state(&c, ra, &res->final, x, r, J))) goto fail;
    for (size_t j = 0; j < np; j++) {
        hdd_update_param_set(m, &p[j], x[j] * c.x0[j]);
        res->at_bound += x[j] <= c.xl[j] || x[j] >= c.xu[j];
    }
    res->evaluations = c.nevals;
    res->history = hist;
    hist = NULL;
    *out = res;
    goto done;
nomem:
    rc = hdd_error_nomem(err);
fail:
    for (size_t j = 0; j < np; j++) /* the deck's values back */
        hdd_update_param_set(m, &p[j], p[j].start);
done:
    /* the result's allocator's blocks not handed over (after a failure) */
    hdd_mem_free(ra, tmode);
    hdd_mem_free(ra, ft);
    hdd_mem_free(ra, hist);
    if (rc) hdd_update_result_free(res); /* ra points into res: last */
    hdd_fe_modes_free(md);
    hdd_correlation_free(cor);
    hdd_mem_free(ta, fs.freq_hz);
    hdd_mem_free(ta, fs.dof);
    hdd_mem_free(ta, fs.shape);
    hdd_mem_free(ta, index);
    HDD_MEM_FREE_ALL(ta, x, r, J, xt, t1, t2, c.x0, c.xl, c.xu, c.trow, c.frow, c.tsg, c.ref);
    return rc;
}
