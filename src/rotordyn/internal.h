/* internal.h: the rotordyn plan's layout, shared by eigen.c (modes) and unbalance.c
 * (forced response), which use the same reduced matrices and workspaces. */
#ifndef HDD_ROTORDYN_INTERNAL_H
#define HDD_ROTORDYN_INTERNAL_H

#include <complex.h>
#include <lapacke.h>

#include "hddyn/io.h"
#include "hddyn/rotordyn.h"

/* The hdd_rotordyn_opts members that [analysis] keys of hdd_rotordyn_keys set (keys.c): their
 * defaults are the table's (hdd_rotordyn_opts_default) and the job reads them in one call. */
extern const hdd_key_bind rd_opts_binds[];
extern const size_t rd_nopts_binds;

typedef struct cand {
    double wd;
    size_t col;
} cand;

struct hdd_rotordyn_plan {
    hdd_allocator alloc; /* of the context it was made with: every array below comes from it */
    const hdd_rotordyn_model *m;
    hdd_rotordyn_opts o;
    size_t nfull, n;    /* full and free DOFs */
    size_t *free_of;    /* n: full index of free DOF r */
    long *red;          /* nfull: reduced index or -1 */
    int ggev;           /* 1: M not positive definite */
    double *M, *G, *K0; /* reduced, n x n */
    double *L;          /* Cholesky factor of M (upper), n x n, when !ggev */
    double Mnorm;
    /* per-solve workspace */
    double *K, *D, *T;  /* n x n */
    double *A, *B, *VR; /* 2n x 2n */
    double *wr, *wi, *beta;
    double *work;
    lapack_int lwork;
    cand *c;
    double complex *x, *r; /* n */
    double complex *Z;     /* n x n dynamic stiffness of the unbalance response */
    lapack_int *ipiv;      /* n */
    /* the banded shift-invert path (eigen_arpack.c; banded = 1): band storage of the reduced
     * matrices with half-bandwidth bw (LAPACK general band, ld 2 bw + 1), the LU of K (ld 3 bw + 1)
     * and ARPACK's workspaces; A, B, VR, T, L and work are then not allocated */
    int banded;
    size_t bw, nev, ncv; /* nev, ncv: the first attempt's; the workspaces hold nev_max, ncv_max */
    size_t nev_max, ncv_max;
    double *Mb, *Gb, *K0b, *Kb, *Db, *LU;
    lapack_int *bpiv;
    double *resid, *V, *workd, *workl, *workev, *Zr, *dr, *di, *tmp;
    double complex *Zb; /* the dynamic stiffness in band storage (ld 3 bw + 1), for unbalance.c */
    int *select;
};

/* Builds the band part of the plan (p->M, p->G, p->K0 reduced and dense already). */
int rd_banded_setup(hdd_rotordyn_plan *p, hdd_error *err);
void rd_banded_free(hdd_rotordyn_plan *p);
/* The band matrices at omega: Kb = K0b + bearings, Db = omega Gb + bearings (HDD_EINVAL
 * outside a bearing table, HDD_ENUMERIC for a non-finite entry). */
int rd_band_speed(hdd_rotordyn_plan *p, double omega, hdd_error *err);
/* Modes at omega by ARPACK on (A - 0 B)^-1 B with the banded LU of K (eigen_arpack.c). */
int rd_solve_arpack(hdd_rotordyn_plan *p, double omega, hdd_rd_modes *md, hdd_error *err);
/* inf-norm of a band matrix of the plan; |(s^2 M + s D + K) x|_inf with the band matrices */
double rd_band_norm(const hdd_rotordyn_plan *p, const double *Ab);
double rd_band_residual(const hdd_rotordyn_plan *p, double complex s, const double complex *x);
/* From N eigenvalues p->wr, p->wi, p->beta and their vectors (columns of VR, leading dimension
 * ldv, dgeev's layout for complex pairs): the modes with wd > 0, lowest first, their residual
 * and whirl, into md (eigen.c). */
int rd_collect(hdd_rotordyn_plan *p, double omega, size_t N, const double *VR, size_t ldv, hdd_rd_modes *md,
               hdd_error *err);

/* The arrays of a modes struct the caller holds (the Campbell diagram's array of them):
 * init allocates them (zeroed) from a, which md records; clear frees them through md->alloc
 * and zeroes md. */
int rd_modes_init(const hdd_allocator *a, size_t nmodes, size_t ndof, hdd_rd_modes *md, hdd_error *err);
void rd_modes_clear(hdd_rd_modes *md);

/* Bearing b's coefficients at omega [rad/s] (hdd_rotordyn_bearing_at); HDD_EINVAL where it has
 * none (a fluid film at rest, a speed outside its table), the message giving speeds in rpm
 * (rpm != 0) or rad/s (assemble.c). */
int rd_bearing_coeffs(const hdd_rotordyn_model *m, size_t b, double omega, int rpm, double k[4], double c[4],
                      hdd_error *err);

/* K = K0 + the bearings' stiffness and D = omega G + their damping at omega (assemble.c), in a
 * storage of len entries that holds entry (i, j) of the reduced matrices at i + off + stride j
 * (dense: off 0, stride n; LAPACK band: off bw, stride 2 bw). HDD_EINVAL where a bearing has no
 * coefficients at omega. */
int rd_speed_fill(const hdd_rotordyn_plan *p, double omega, const double *K0, const double *G, size_t len, size_t off,
                  size_t stride, double *K, double *D, hdd_error *err);

/* Bearings at omega into p->K (= K0 + Kb) and p->D (= Cb + omega G). HDD_EINVAL outside a table. */
int rd_speed_matrices(hdd_rotordyn_plan *p, double omega, hdd_error *err);

#endif
