/* cvode.c: the `cvode` method: SUNDIALS CVODE (Adams-Moulton, variable order and step,
 * Newton iteration with the dense linear solver; Jacobian = regime matrix A for linear
 * contact, difference quotients for hertz) with root finding on Y_p - R and Y_p + R, and
 * CVodeReInit at every contact transition and seek (the field is discontinuous there).
 * All solver memory is created with the workspace; a run only re-initialises it.
 * Reference: A. C. Hindmarsh et al., "SUNDIALS: Suite of nonlinear and differential/algebraic
 * equation solvers", ACM TOMS 31(3), 2005; CVODE User Guide v6, sections 4.5.2 (root finding)
 * and 4.5.11 (re-initialisation). */
#include <math.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "internal.h"

typedef struct act_cvode {
    SUNContext ctx;
    void *mem;
    N_Vector y;
    SUNMatrix J;
    SUNLinearSolver LS;
    const hdd_actuator_plan *pl;
    int side;
    double S;
    int ready;
    hdd_allocator alloc; /* the workspace's (the creating context's) */
} act_cvode;

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
    const act_cvode *cv = ud;
    const hdd_actuator_params *p = &cv->pl->p;
    const double th = HDD_TWO_PI * t + p->runout_phase_deg * (HDD_TWO_PI / 360.0);
    act_field_s(p, cv->side, cv->S, sin(th), cos(th), N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
    return 0;
}

static int roots(sunrealtype t, N_Vector y, sunrealtype *gout, void *ud)
{
    (void)t;
    const act_cvode *cv = ud;
    const double *z = N_VGetArrayPointer(y);
    const double Yp = z[0] + cv->pl->p.nd.L2 * z[2], R = cv->pl->p.nd.R;
    gout[0] = Yp - R;
    gout[1] = Yp + R;
    return 0;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t, (void)y, (void)fy, (void)t1, (void)t2, (void)t3;
    const act_cvode *cv = ud;
    const act_regime_prop *rp = &cv->pl->prop[cv->side + 1];
    for (sunindextype j = 0; j < 4; j++)
        for (sunindextype i = 0; i < 4; i++) SM_ELEMENT_D(Jm, i, j) = rp->reg.A[i + 4 * j];
    return 0;
}

void act_cvode_free(void *p)
{
    act_cvode *cv = p;
    if (!cv) return;
    if (cv->mem) CVodeFree(&cv->mem);
    if (cv->LS) SUNLinSolFree(cv->LS);
    if (cv->J) SUNMatDestroy(cv->J);
    if (cv->y) N_VDestroy(cv->y);
    if (cv->ctx) SUNContext_Free(&cv->ctx);
    hdd_allocator al = cv->alloc;
    hdd_mem_free(&al, cv);
}

int act_cvode_create(const hdd_actuator_plan *pl, void **out, hdd_error *err)
{
    *out = NULL;
    act_cvode *cv = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *cv);
    if (!cv) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "actuator: out of memory");
    cv->alloc = *hdd_error_allocator(err);
    cv->pl = pl;
    if (SUNContext_Create(NULL, &cv->ctx) != 0) goto fail;
    if (!(cv->y = N_VNew_Serial(4, cv->ctx))) goto fail;
    N_VConst(0.0, cv->y);
    if (!(cv->mem = CVodeCreate(CV_ADAMS, cv->ctx))) goto fail;
    if (CVodeInit(cv->mem, rhs, 0.0, cv->y) != CV_SUCCESS) goto fail;
    if (CVodeSetUserData(cv->mem, cv) != CV_SUCCESS) goto fail;
    if (CVodeSStolerances(cv->mem, pl->o.rtol, pl->o.atol) != CV_SUCCESS) goto fail;
    if (!(cv->J = SUNDenseMatrix(4, 4, cv->ctx))) goto fail;
    if (!(cv->LS = SUNLinSol_Dense(cv->y, cv->J, cv->ctx))) goto fail;
    if (CVodeSetLinearSolver(cv->mem, cv->LS, cv->J) != CV_SUCCESS) goto fail;
    if (pl->p.contact == HDD_ACTUATOR_CONTACT_LINEAR && CVodeSetJacFn(cv->mem, jac) != CV_SUCCESS) goto fail;
    if (CVodeSetMaxNumSteps(cv->mem, 1000000) != CV_SUCCESS) goto fail;
    if (CVodeSetMaxOrd(cv->mem, 12) != CV_SUCCESS) goto fail;
    const int nroots = (pl->p.nd.R > 0 || pl->p.contact == HDD_ACTUATOR_CONTACT_HERTZ) ? 2 : 0;
    if (CVodeRootInit(cv->mem, nroots, nroots ? roots : NULL) != CV_SUCCESS) goto fail;
    *out = cv;
    return HDD_OK;
fail:
    act_cvode_free(cv);
    return hdd_error_set(err, HDD_ESOLVER, NULL, 0, "actuator: CVODE could not be set up");
}

int act_run_cvode(const hdd_actuator_plan *pl, void *p, act_recorder *r, size_t i0, double tau0, const double z0[4],
                  size_t nsteps, const volatile hdd_cancel_flag *cancel, double zf[4], hdd_error *err)
{
    act_cvode *cv = p;
    const double dt = pl->o.dt, L2 = pl->p.nd.L2, R = pl->p.nd.R;
    const double phi = pl->p.runout_phase_deg * (HDD_TWO_PI / 360.0);
    double *y = N_VGetArrayPointer(cv->y);
    memcpy(y, z0, 4 * sizeof *y);
    cv->side = hdd_actuator_side_of(&pl->p, y);
    cv->S = act_seek_level(pl, i0);
    sunrealtype t = tau0;
    if (CVodeReInit(cv->mem, t, cv->y) != CV_SUCCESS) goto fail;
    act_rec_step(r, 0, tau0, y, cv->side, cv->S, sin(HDD_TWO_PI * tau0 + phi));
    for (size_t i = 1; i <= nsteps; i++) {
        const size_t g = i0 + i - 1;
        const double tout = tau0 + (double)i * dt;
        if (pl->seek_steps && g % pl->seek_steps == 0 && g > i0) {
            cv->S = act_seek_level(pl, g);
            if (CVodeReInit(cv->mem, t, cv->y) != CV_SUCCESS) goto fail;
        }
        if (pl->seek_steps) {
            size_t gn = (g / pl->seek_steps + 1) * pl->seek_steps;
            if (CVodeSetStopTime(cv->mem, (double)gn * dt) != CV_SUCCESS) goto fail;
        }
        while (t < tout) {
            int flag = CVode(cv->mem, tout, cv->y, &t, CV_NORMAL);
            if (flag < 0) {
                return hdd_error_set(err, flag == CV_TOO_MUCH_WORK ? HDD_ENOCONV : HDD_ESOLVER, NULL, 0,
                                     "actuator: CVODE failed at tau = %.9g: %s", (double)t, CVodeGetReturnFlagName(flag));
            }
            if (flag == CV_ROOT_RETURN) {
                int info[2] = {0, 0};
                CVodeGetRootInfo(cv->mem, info);
                const double v = y[1] + L2 * y[3];
                if (R <= 0) {
                    cv->side = v >= 0 ? 1 : -1;
                } else {
                    int sd = info[0] ? 1 : -1;
                    hdd_actuator_event_kind kind = cv->side == 0 ? HDD_ACTUATOR_ONSET : HDD_ACTUATOR_SEPARATION;
                    int rc = act_rec_event(r, (double)t, kind, sd, v, y, err);
                    if (rc) return rc;
                    cv->side = cv->side == 0 ? sd : 0;
                }
                if (CVodeReInit(cv->mem, t, cv->y) != CV_SUCCESS) goto fail;
            } else if (flag == CV_TSTOP_RETURN && t < tout) {
                /* a seek falls at the stop time: the caller re-initialises at the next step */
                break;
            }
        }
        act_rec_step(r, i, tout, y, cv->side, act_seek_level(pl, g + 1), sin(HDD_TWO_PI * tout + phi));
        if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "actuator: interrupted");
    }
    if (!hdd_all_finite(y, 4))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: state not finite at the end of the run");
    memcpy(zf, y, 4 * sizeof *zf);
    return HDD_OK;
fail:
    return hdd_error_set(err, HDD_ESOLVER, NULL, 0, "actuator: CVODE re-initialisation failed");
}
