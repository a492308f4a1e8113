/* rotor.c: `hddyn bench rotor`, the performance figures of issue 14 in one run.
 *
 * Case A: a 1 m steel shaft of 50 Timoshenko elements with 4 disks on two short-bearing
 * journals (fluid-film, speed-dependent cross-coupled coefficients), 400 speeds from 500 to
 * 20000 rpm, the lowest 10 modes (--quick: 20 speeds). Case B: the same rotor in 500 elements,
 * 100 speeds (--quick: 4).
 *  - hddyn: the Campbell diagram (hdd_rotordyn_campbell: every speed's eigen-solution, its
 *    residual check and the MAC tracking), CPU seconds of this process, by the dense path
 *    (LAPACK dgeev, case A) and by ARPACK on the banded stiffness (cases A and B); the dense
 *    path on case B is not run (about two hours): its time is estimated from case A by n^3;
 *  - the numpy/scipy peer (bench/rotor_peer.py, Debian's /usr/bin/python3, one BLAS thread): the
 *    same matrices (M, G, K0 from hdd_rotordyn_assemble, the bearings' coefficients per speed)
 *    and a dense scipy.linalg.eig of the first-order form per speed with its eigenvectors and
 *    the whirl direction, on case A; its CPU seconds, the ratios, the largest difference of the
 *    eigenvalues relative to |s| and the number of whirl directions that differ.
 * Timings are never asserted: tests/cli/rotor_bench.sh checks the figures are written and that
 * the peer's eigenvalues agree. Results in OUT/rotor/bench_rotor.json. */
#define _DEFAULT_SOURCE
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/rotordyn.h"

#define RPM (M_PI / 30)

/* The benchmark rotor in nel = 10 refine elements: 1 m shaft, 50 mm; disks at 0.2, 0.4, 0.6,
 * 0.8 m; short journals (D 50 mm, L 20 mm, c 50 um, 0.02 Pa s, 600 N) at both ends. */
static int make_job(size_t refine, hdd_rotordyn_job **job, hdd_error *err)
{
    char text[2048];
    int len = snprintf(text, sizeof text,
                       "[rotor]\nnodes_z = 0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0\n"
                       "outer_diameter = 0.05\nrefine = %zu\n"
                       "[disk.a]\nnode = 2\nthickness = 0.04\nouter_diameter = 0.25\ninner_diameter = 0.05\n"
                       "[disk.b]\nnode = 4\nthickness = 0.04\nouter_diameter = 0.30\ninner_diameter = 0.05\n"
                       "[disk.c]\nnode = 6\nthickness = 0.04\nouter_diameter = 0.30\ninner_diameter = 0.05\n"
                       "[disk.d]\nnode = 8\nthickness = 0.04\nouter_diameter = 0.25\ninner_diameter = 0.05\n"
                       "[bearing.a]\nnode = 0\nmodel = short_journal\nviscosity = 0.02\nlength = 0.02\n"
                       "diameter = 0.05\nclearance = 5e-5\nload = 600\n"
                       "[bearing.b]\nnode = 10\nmodel = short_journal\nviscosity = 0.02\nlength = 0.02\n"
                       "diameter = 0.05\nclearance = 5e-5\nload = 600\n"
                       "[analysis]\nspeeds_rpm = 500\nmodes = 10\n",
                       refine);
    if (len < 0 || (size_t)len >= sizeof text) return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "scenario too long");
    hdd_scenario *sc = NULL;
    int rc =
        hdd_scenario_create_families(hdd_rotordyn_keys, hdd_rotordyn_nkeys, "bench rotor", text, NULL, 0, &sc, err);
    if (!rc) rc = hdd_rotordyn_job_create(sc, job, err);
    hdd_scenario_free(sc);
    return rc;
}

static void speeds_of(double *w, size_t n)
{
    for (size_t k = 0; k < n; k++)
        w[k] = (500 + 19500.0 * (double)k / (double)(n > 1 ? n - 1 : 1)) * RPM;
}

typedef struct rotor_case {
    size_t nel, nspeeds, dofs;
    int solver;
    double cpu, max_residual;
    hdd_rd_campbell *camp;
} rotor_case;

static int run_case(const hdd_rotordyn_model *m, const double *w, rotor_case *rc, hdd_error *err)
{
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = 10;
    o.solver = rc->solver;
    hdd_rotordyn_plan *p = NULL;
    double t0 = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    int r = hdd_rotordyn_plan_create(m, &o, &p, err);
    if (!r) r = hdd_rotordyn_campbell(p, w, rc->nspeeds, NULL, &rc->camp, err);
    rc->cpu = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - t0;
    rc->dofs = p ? hdd_rotordyn_plan_nfree(p) : 0;
    rc->max_residual = 0;
    if (!r)
        for (size_t k = 0; k < rc->nspeeds; k++)
            rc->max_residual = fmax(rc->max_residual, rc->camp->at[k].residual);
    hdd_rotordyn_plan_free(p);
    return r;
}

/* The peer's inputs: mats (M, G, K0 from hdd_rotordyn_assemble, then the bearings'
 * coefficients per speed, raw doubles) and spec (sizes, speeds, bearing nodes, fixed DOFs). */
static int peer_inputs(const hdd_rotordyn_model *m, const double *w, size_t ns, size_t nm, const char *spec,
                       const char *mats)
{
    const size_t nf = 4 * m->nnodes, nb = m->nbearings, len = 3 * nf * nf + ns * nb * 8;
    double *buf = malloc(len * sizeof(double));
    int rc = buf ? 0 : -1;
    if (!rc) hdd_rotordyn_assemble(m, buf, buf + nf * nf, buf + 2 * nf * nf);
    for (size_t k = 0; k < ns && !rc; k++)
        for (size_t b = 0; b < nb && !rc; b++) {
            double *q = buf + 3 * nf * nf + (k * nb + b) * 8;
            rc = hdd_rotordyn_bearing_at(&m->bearings[b], w[k], q, q + 4) ? -1 : 0;
        }
    if (!rc) rc = hdd_bench_write_raw(mats, buf, len);
    free(buf);
    FILE *f = rc ? NULL : fopen(spec, "w");
    if (!f) return -1;
    fprintf(f, "{\"ndof\": %zu, \"modes\": %zu, \"speeds\": [", nf, nm);
    for (size_t k = 0; k < ns; k++)
        fprintf(f, "%s%.17g", k ? ", " : "", w[k]);
    fprintf(f, "], \"bearing_nodes\": [");
    for (size_t b = 0; b < nb; b++)
        fprintf(f, "%s%zu", b ? ", " : "", m->bearings[b].node);
    fprintf(f, "], \"fixed\": [");
    for (size_t i = 0; i < nf; i++)
        fprintf(f, "%s%d", i ? ", " : "", m->fixed[i] ? 1 : 0);
    fprintf(f, "]}\n");
    return fclose(f) ? -1 : 0;
}

/* The peer's eigenvalues s (re, im, whirl per speed and mode) against hddyn's: the largest
 * |s_peer - s| / |s| (INFINITY when the peer found a mode hddyn did not) and the number of
 * modes whose whirl direction differs. */
static void peer_compare(const hdd_rd_campbell *c, const double *s, size_t ns, size_t nm, double *rel,
                         size_t *whirl_diff)
{
    double worst = 0;
    *whirl_diff = 0;
    for (size_t k = 0; k < ns; k++) {
        const hdd_rd_modes *md = &c->at[k];
        for (size_t j = 0; j < nm; j++) {
            double pr = s[(k * nm + j) * 3], pi = s[(k * nm + j) * 3 + 1], pw = s[(k * nm + j) * 3 + 2];
            if (j >= md->nmodes) {
                if (!isnan(pr)) worst = INFINITY;
                continue;
            }
            worst = fmax(worst, hypot(pr - md->s_re[j], pi - md->s_im[j]) / md->wn[j]);
            int wh = md->whirl[j] == HDD_RD_FORWARD ? 1 : md->whirl[j] == HDD_RD_BACKWARD ? -1 : 0;
            *whirl_diff += pw != (double)wh;
        }
    }
    *rel = worst;
}

/* The peer (one BLAS thread) on a model and its speeds, in tmpdir: its CPU seconds and how its
 * eigenvalues compare with hddyn's (peer_compare). 0, or -1 when it failed. */
static int run_peer(const char *script, const char *tmpdir, const hdd_rotordyn_model *m, const double *w, size_t ns,
                    const hdd_rd_campbell *c, double *cpu, double *rel, size_t *whirl_diff)
{
    char spec[4200], mats[4200], sout[4200], res[4200];
    snprintf(spec, sizeof spec, "%s/spec.json", tmpdir);
    snprintf(mats, sizeof mats, "%s/mats.bin", tmpdir);
    snprintf(sout, sizeof sout, "%s/s.bin", tmpdir);
    snprintf(res, sizeof res, "%s/result.json", tmpdir);
    const size_t nm = c->nmodes;
    const char *const args[] = {spec, mats, sout, res};
    double *s = malloc(ns * nm * 3 * sizeof(double));
    int rc = s ? peer_inputs(m, w, ns, nm, spec, mats) : -1;
    if (!rc) rc = hdd_bench_python("OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1", script, args, 4, res, cpu);
    if (!rc) rc = hdd_bench_read_raw(sout, s, ns * nm * 3);
    if (!rc) peer_compare(c, s, ns, nm, rel, whirl_diff);
    remove(spec), remove(mats), remove(sout), remove(res);
    free(s);
    return rc;
}

/* the largest |s_a - s_b| / |s_b| over speeds and modes (INFINITY when the mode counts differ) */
static double max_rel_diff(const hdd_rd_campbell *a, const hdd_rd_campbell *b)
{
    double worst = 0;
    for (size_t k = 0; k < b->nspeeds; k++) {
        const hdd_rd_modes *x = &a->at[k], *y = &b->at[k];
        if (x->nmodes != y->nmodes) return INFINITY;
        for (size_t j = 0; j < y->nmodes; j++)
            worst = fmax(worst, hypot(x->s_re[j] - y->s_re[j], x->s_im[j] - y->s_im[j]) / y->wn[j]);
    }
    return worst;
}

/* The state of one `bench rotor` run, shared by its steps below. */
typedef struct rotor_bench {
    int quick;
    hdd_error *err;
    hdd_rotordyn_job *ja, *jb; /* the rotor in 50 and in 500 elements */
    double *wa, *wb;           /* their speeds */
    rotor_case A, Aa, B;       /* case A dense and ARPACK, case B ARPACK */
    double arpack_rel;         /* case A: ARPACK's eigenvalues against the dense ones */
    int have_peer;
    char script[4200];
    double peer_cpu, peer_rel; /* NAN: not measured */
    size_t whirl_diff;
    double dense_b; /* the dense path's estimated time on case B */
} rotor_bench;

/* case A by the dense path and by ARPACK */
static int rb_case_a(rotor_bench *b)
{
    speeds_of(b->wa, b->A.nspeeds);
    int rc = make_job(5, &b->ja, b->err);
    if (!rc) rc = run_case(hdd_rotordyn_job_model(b->ja), b->wa, &b->A, b->err);
    if (!rc) rc = run_case(hdd_rotordyn_job_model(b->ja), b->wa, &b->Aa, b->err);
    if (rc) return rc;
    b->arpack_rel = max_rel_diff(b->Aa.camp, b->A.camp);
    printf("  case A: %zu elements, %zu free DOFs, %zu speeds\n", b->A.nel, b->A.dofs, b->A.nspeeds);
    printf("    hddyn dense (dgeev)            %10.4f s CPU (residual %.2g)\n", b->A.cpu, b->A.max_residual);
    printf("    hddyn arpack (banded LU)       %10.4f s CPU (residual %.2g; eigenvalues = dense to %.2g of |s|)\n",
           b->Aa.cpu, b->Aa.max_residual, b->arpack_rel);
    return HDD_OK;
}

/* the numpy/scipy peer on case A (skipped without the script or numpy/scipy) */
static int rb_peer(rotor_bench *b)
{
    if (b->have_peer) {
        char tmpdir[4096];
        int rc = hdd_bench_tmpdir(tmpdir, sizeof tmpdir, b->err);
        if (rc) return rc;
        if (run_peer(b->script, tmpdir, hdd_rotordyn_job_model(b->ja), b->wa, b->A.nspeeds, b->A.camp, &b->peer_cpu,
                     &b->peer_rel, &b->whirl_diff)) {
            printf("  numpy peer failed\n");
            b->peer_cpu = b->peer_rel = NAN;
        }
        rmdir(tmpdir);
    } else {
        printf("  numpy peer skipped (no bench/rotor_peer.py beside the binary, or no numpy/scipy)\n");
    }
    char fig[4][32];
    printf("    numpy/scipy peer (scipy eig)   %s s CPU: %sx hddyn dense, %sx hddyn arpack; eigenvalues = dense to "
           "%s of |s|\n",
           hdd_bench_figure(fig[0], sizeof fig[0], "%10.4f", b->peer_cpu, 0),
           hdd_bench_figure(fig[1], sizeof fig[1], "%.1f", b->peer_cpu / b->A.cpu, 0),
           hdd_bench_figure(fig[3], sizeof fig[3], "%.0f", b->peer_cpu / b->Aa.cpu, 0),
           hdd_bench_figure(fig[2], sizeof fig[2], "%.2g", b->peer_rel, 0));
    if (isfinite(b->peer_cpu)) printf("    whirl directions that differ   %10zu\n", b->whirl_diff);
    return HDD_OK;
}

/* case B by ARPACK; the dense path is not run: O(n^3) per speed from case A's time */
static int rb_case_b(rotor_bench *b)
{
    speeds_of(b->wb, b->B.nspeeds);
    int rc = make_job(50, &b->jb, b->err);
    if (!rc) rc = run_case(hdd_rotordyn_job_model(b->jb), b->wb, &b->B, b->err);
    if (rc) return rc;
    const rotor_case *A = &b->A, *B = &b->B;
    b->dense_b = A->cpu / (double)A->nspeeds * pow((double)B->dofs / (double)A->dofs, 3) * (double)B->nspeeds;
    printf("  case B: %zu elements, %zu free DOFs, %zu speeds\n", B->nel, B->dofs, B->nspeeds);
    printf("    hddyn arpack (banded LU)       %10.4f s CPU (residual %.2g); dense would take about %.0f s\n", B->cpu,
           B->max_residual, b->dense_b);
    return HDD_OK;
}

/* bench_rotor.json: a figure that was not measured is null */
static int rb_json(const rotor_bench *b, hdd_outset *os)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "bench_rotor.json", &f, b->err);
    if (rc) return rc;
    char fig[4][32];
    const double peer_cpu = b->peer_cpu;
    fprintf(f, "{\n  \"quick\": %s,\n  \"modes\": 10,\n", b->quick ? "true" : "false");
    const rotor_case *cs[3] = {&b->A, &b->Aa, &b->B};
    static const char *const nm[3] = {"case_a_dense", "case_a_arpack", "case_b_arpack"};
    for (int i = 0; i < 3; i++)
        fprintf(f,
                "  \"%s\": {\"elements\": %zu, \"free_dofs\": %zu, \"speeds\": %zu, \"cpu_s\": %.6g, "
                "\"max_residual\": %.3g},\n",
                nm[i], cs[i]->nel, cs[i]->dofs, cs[i]->nspeeds, cs[i]->cpu, cs[i]->max_residual);
    fprintf(f, "  \"case_b_dense_estimate_s\": %.6g,\n", b->dense_b);
    fprintf(f, "  \"arpack_vs_dense_rel_diff_case_a\": %s,\n",
            hdd_bench_figure(fig[3], sizeof fig[3], "%.3g", b->arpack_rel, 1));
    fprintf(f,
            "  \"peer\": %s,\n  \"peer_cpu_s_case_a\": %s,\n  \"peer_ratio_to_dense_case_a\": %s,\n"
            "  \"peer_ratio_to_arpack_case_a\": %s,\n",
            b->have_peer ? "true" : "false", hdd_bench_figure(fig[0], sizeof fig[0], "%.6g", peer_cpu, 1),
            hdd_bench_figure(fig[1], sizeof fig[1], "%.6g", peer_cpu / b->A.cpu, 1),
            hdd_bench_figure(fig[3], sizeof fig[3], "%.6g", peer_cpu / b->Aa.cpu, 1));
    fprintf(f, "  \"peer_whirl_mismatches\": %s,\n",
            hdd_bench_figure(fig[1], sizeof fig[1], "%.0f", isfinite(peer_cpu) ? (double)b->whirl_diff : NAN, 1));
    fprintf(f, "  \"peer_eigenvalue_rel_diff\": %s\n}\n",
            hdd_bench_figure(fig[2], sizeof fig[2], "%.3g", b->peer_rel, 1));
    return HDD_OK;
}

int hdd_bench_rotor(const hdd_bench_opts *o, hdd_error *err)
{
    const int quick = o->quick;
    rotor_bench b = {.quick = quick,
                     .err = err,
                     .A = {50, quick ? 20 : 400, 0, HDD_RD_SOLVER_DENSE, 0, 0, NULL},
                     .Aa = {50, quick ? 20 : 400, 0, HDD_RD_SOLVER_ARPACK, 0, 0, NULL},
                     .B = {500, quick ? 4 : 100, 0, HDD_RD_SOLVER_ARPACK, 0, 0, NULL},
                     .peer_cpu = NAN,
                     .peer_rel = NAN};
    b.have_peer = hdd_bench_beside_exe("bench/rotor_peer.py", b.script, sizeof b.script) == 0 && hdd_bench_have_scipy();
    printf("hddyn bench rotor: 4 disks on two short-bearing journals, 10 modes%s\n",
           quick ? " (--quick: reduced sizes)" : "");
    char dir[4200];
    hdd_outset *os = NULL;
    int rc = hdd_bench_outset(o, "rotor", dir, sizeof dir, &os, err);
    const hdd_allocator *ta = hdd_error_allocator(err); /* the speed lists: this call's temporaries */
    b.wa = hdd_mem_malloc(ta, b.A.nspeeds * sizeof(double));
    b.wb = hdd_mem_malloc(ta, b.B.nspeeds * sizeof(double));
    if (!rc && (!b.wa || !b.wb)) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    if (!rc) rc = rb_case_a(&b);
    if (!rc) rc = rb_peer(&b);
    if (!rc) rc = rb_case_b(&b);
    if (!rc) rc = rb_json(&b, os);
    if (!rc) rc = hdd_bench_commit(os, NULL, err);
    hdd_outset_free(os);
    hdd_rd_campbell_free(b.A.camp);
    hdd_rd_campbell_free(b.Aa.camp);
    hdd_rd_campbell_free(b.B.camp);
    hdd_rotordyn_job_free(b.ja);
    hdd_rotordyn_job_free(b.jb);
    hdd_mem_free(ta, b.wa);
    hdd_mem_free(ta, b.wb);
    return rc;
}
