/* write.c: output files of the `hddyn rotor` job: campbell.csv, critical_speeds.csv,
 * unbalance.csv, summary.json and the plots (Campbell diagram with nX lines and critical
 * speeds, damping ratio against speed, unbalance Bode plot), all through the caller's
 * hdd_outset (atomic), and the short printed summary. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "job_internal.h"

#define RPM (M_PI / 30)
#define HZ (1 / (2 * M_PI))

static int write_campbell(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "campbell.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "speed_rpm,mode,branch,wn_hz,wd_hz,damping_ratio,log_dec,whirl\n");
    const hdd_rd_campbell *c = job->camp;
    for (size_t k = 0; k < c->nspeeds; k++) {
        const hdd_rd_modes *md = &c->at[k];
        char s[40], a[40], b[40], z[40], l[40];
        hdd_fmt_real(s, sizeof s, md->omega / RPM);
        for (size_t j = 0; j < md->nmodes; j++) {
            hdd_fmt_real(a, sizeof a, md->wn[j] * HZ);
            hdd_fmt_real(b, sizeof b, md->wd[j] * HZ);
            hdd_fmt_real(z, sizeof z, md->zeta[j]);
            hdd_fmt_real(l, sizeof l, md->logdec[j]);
            fprintf(f, "%s,%zu,%zu,%s,%s,%s,%s,%s\n", s, j + 1, c->branch[k * c->nmodes + j] + 1, a, b, z, l,
                    hdd_rotordyn_whirl_name((hdd_rd_whirl)md->whirl[j]));
        }
    }
    return HDD_OK;
}

static int write_criticals(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "critical_speeds.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "branch,whirl,harmonic,speed_rpm\n");
    for (size_t i = 0; i < job->ncrit; i++) {
        char h[40], s[40];
        hdd_fmt_real(h, sizeof h, job->crit[i].harmonic);
        hdd_fmt_real(s, sizeof s, job->crit[i].omega / RPM);
        fprintf(f, "%zu,%s,%s,%s\n", job->crit[i].branch + 1, hdd_rotordyn_whirl_name((hdd_rd_whirl)job->crit[i].whirl),
                h, s);
    }
    return HDD_OK;
}

static double deg(double re, double im)
{
    return atan2(im, re) * 180 / M_PI;
}

static int write_unbalance(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "unbalance.csv", &f, err);
    if (rc) return rc;
    const hdd_rotordyn_model *m = job->model;
    size_t nf = 4 * m->nnodes;
    fprintf(f, "speed_rpm,node,z_m,amp_x_m,phase_x_deg,amp_y_m,phase_y_deg,major_m,minor_m\n");
    for (size_t k = 0; k < job->nresp; k++) {
        const double *re = job->resp_re + k * nf, *im = job->resp_im + k * nf;
        char b[9][40];
        hdd_fmt_real(b[0], sizeof b[0], job->rspeeds[k] / RPM);
        for (size_t i = 0; i < m->nnodes; i++) {
            double U[2] = {re[4 * i], im[4 * i]}, V[2] = {re[4 * i + 1], im[4 * i + 1]}, maj, mnr;
            hdd_rotordyn_orbit(U[0], U[1], V[0], V[1], &maj, &mnr);
            hdd_fmt_real(b[1], sizeof b[1], m->z[i]);
            hdd_fmt_real(b[2], sizeof b[2], hypot(U[0], U[1]));
            hdd_fmt_real(b[3], sizeof b[3], deg(U[0], U[1]));
            hdd_fmt_real(b[4], sizeof b[4], hypot(V[0], V[1]));
            hdd_fmt_real(b[5], sizeof b[5], deg(V[0], V[1]));
            hdd_fmt_real(b[6], sizeof b[6], maj);
            hdd_fmt_real(b[7], sizeof b[7], mnr);
            /* input node number when the node is one of nodes_z, else the mesh node as i/refine */
            if (i % job->res.refine == 0)
                fprintf(f, "%s,%zu,%s,%s,%s,%s,%s,%s,%s\n", b[0], i / job->res.refine, b[1], b[2], b[3], b[4], b[5],
                        b[6], b[7]);
        }
    }
    return HDD_OK;
}

static int write_chain(const hdd_rotordyn_job *job, int q, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, q ? "axial.csv" : "torsion.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "mode,freq_hz\n");
    for (size_t j = 0; j < job->res.nchain[q]; j++) {
        char b[40];
        hdd_fmt_real(b, sizeof b, job->chain_hz[q][j]);
        fprintf(f, "%zu,%s\n", j + 1, b);
    }
    return HDD_OK;
}

/* The lowest 1X critical speed of each whirl direction, rad/s (-1 if none). */
static double first_critical(const hdd_rotordyn_job *job, int whirl)
{
    for (size_t i = 0; i < job->ncrit; i++)
        if (job->crit[i].harmonic == 1 && job->crit[i].whirl == whirl) return job->crit[i].omega;
    return -1;
}

static int write_summary(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_rotordyn_model *m = job->model;
    json_t *root = json_object();
    json_object_set_new(root, "hddyn_version", json_string(HDD_VERSION_STRING));
    json_object_set_new(root, "analysis", json_string("rotor"));
    json_object_set_new(root, "source", json_string(job->source));
    json_t *mo = json_object();
    json_object_set_new(mo, "mass_kg", json_real(hdd_rotordyn_model_mass(m)));
    json_object_set_new(mo, "length_m", json_real(m->z[m->nnodes - 1] - m->z[0]));
    json_object_set_new(mo, "nodes", json_integer((json_int_t)m->nnodes));
    json_object_set_new(mo, "elements", json_integer((json_int_t)(m->nnodes - 1)));
    json_object_set_new(mo, "dofs", json_integer((json_int_t)(4 * m->nnodes)));
    json_object_set_new(mo, "free_dofs", json_integer((json_int_t)hdd_rotordyn_plan_nfree(job->plan)));
    json_object_set_new(mo, "disks", json_integer((json_int_t)m->ndisks));
    json_object_set_new(mo, "bearings", json_integer((json_int_t)m->nbearings));
    json_object_set_new(mo, "shaft_element", json_string(m->shear ? "timoshenko" : "euler-bernoulli"));
    json_object_set_new(mo, "eigensolver", json_string(hdd_rotordyn_plan_solver(job->plan)));
    json_object_set_new(root, "model", mo);
    json_t *an = json_object();
    json_object_set_new(an, "speed_min_rpm", json_real(job->speeds[0] / RPM));
    json_object_set_new(an, "speed_max_rpm", json_real(job->speeds[job->nspeeds - 1] / RPM));
    json_object_set_new(an, "speeds", json_integer((json_int_t)job->nspeeds));
    json_object_set_new(an, "modes", json_integer((json_int_t)job->opts.nmodes));
    json_object_set_new(an, "branches", json_integer((json_int_t)job->camp->nbranches));
    json_object_set_new(an, "tracking_mac_min", json_real(job->camp->mac_min));
    /* the tracker's extra solves at bisection midpoints, and the steps it could not resolve: [from, to] rpm */
    json_object_set_new(an, "tracking_refine_solves", json_integer((json_int_t)job->camp->nrefine));
    json_t *und = json_array();
    for (size_t k = 1; k < job->nspeeds; k++)
        if (job->camp->undecided[k]) {
            json_t *st = json_array();
            json_array_append_new(st, json_real(job->speeds[k - 1] / RPM));
            json_array_append_new(st, json_real(job->speeds[k] / RPM));
            json_array_append_new(und, st);
        }
    json_object_set_new(an, "tracking_undecided_rpm", und);
    json_object_set_new(an, "max_residual", json_real(job->res.max_residual));
    /* every mode among the lowest by wd with a damping ratio below this was found (1: the dense path) */
    json_object_set_new(an, "complete_zeta", json_real(job->complete_zeta));
    json_object_set_new(root, "analysis_range", an);
    json_t *cr = json_array();
    for (size_t i = 0; i < job->ncrit; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "branch", json_integer((json_int_t)(job->crit[i].branch + 1)));
        json_object_set_new(o, "whirl", json_string(hdd_rotordyn_whirl_name((hdd_rd_whirl)job->crit[i].whirl)));
        json_object_set_new(o, "harmonic", json_real(job->crit[i].harmonic));
        json_object_set_new(o, "speed_rpm", json_real(job->crit[i].omega / RPM));
        json_array_append_new(cr, o);
    }
    json_object_set_new(root, "critical_speeds", cr);
    double fw = first_critical(job, HDD_RD_FORWARD), bw = first_critical(job, HDD_RD_BACKWARD);
    json_object_set_new(root, "first_forward_critical_rpm", fw > 0 ? json_real(fw / RPM) : json_null());
    json_object_set_new(root, "first_backward_critical_rpm", bw > 0 ? json_real(bw / RPM) : json_null());
    json_t *st = json_object();
    json_object_set_new(st, "onset_rpm", job->res.unstable ? json_real(job->res.onset / RPM) : json_null());
    if (job->res.unstable) json_object_set_new(st, "branch", json_integer((json_int_t)(job->res.onset_branch + 1)));
    json_object_set_new(st, "zeta_tol", json_real(job->res.zeta_tol));
    json_object_set_new(root, "stability", st);
    static const char *const chain_key[2] = {"torsion_hz", "axial_hz"};
    for (int q = 0; q < 2; q++) {
        if (!job->res.torsion) {
            json_object_set_new(root, chain_key[q], json_null());
            continue;
        }
        json_t *a = json_array();
        for (size_t j = 0; j < job->res.nchain[q]; j++)
            json_array_append_new(a, json_real(job->chain_hz[q][j]));
        json_object_set_new(root, chain_key[q], a);
    }
    if (job->res.operating > 0) {
        json_t *op = json_object();
        json_object_set_new(op, "operating_rpm", json_real(job->res.operating / RPM));
        /* the nearest 1X critical speed (either direction), as a signed separation */
        double best = -1;
        for (size_t i = 0; i < job->ncrit; i++)
            if (job->crit[i].harmonic == 1 &&
                (best < 0 || fabs(job->crit[i].omega - job->res.operating) < fabs(best - job->res.operating)))
                best = job->crit[i].omega;
        json_object_set_new(op, "nearest_critical_rpm", best > 0 ? json_real(best / RPM) : json_null());
        json_object_set_new(op, "critical_margin_pct",
                            best > 0 ? json_real(100 * (best - job->res.operating) / job->res.operating) : json_null());
        json_object_set_new(op, "stability_margin_pct",
                            job->res.unstable
                                ? json_real(100 * (job->res.onset - job->res.operating) / job->res.operating)
                                : json_null());
        json_object_set_new(root, "operating", op);
    }
    int rc = hdd_outset_write_json(os, "summary.json", root, err);
    json_decref(root);
    return rc;
}

static int plot_both(const hdd_rotordyn_job *job, hdd_outset *os, const char *stem, const hdd_plot_spec *spec,
                     const hdd_series *s, size_t ns, hdd_error *err)
{
    return hdd_plot_lines_formats(os, stem, job->plot_png, job->plot_svg, spec, s, ns, err);
}

#define MAX_LINES 8

static int write_plots(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->plot_png && !job->plot_svg) return HDD_OK;
    const hdd_rd_campbell *c = job->camp;
    size_t np = 0;
    for (size_t k = 0; k < c->nspeeds; k++)
        np += c->at[k].nmodes;
    /* x: speed (rpm), y: frequency (Hz) or damping ratio; forward / backward / mixed */
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    double *buf = hdd_mem_malloc(ta, (6 * np + 4 * MAX_LINES + 2 * job->ncrit + 8) * sizeof(double));
    if (!buf) return hdd_error_nomem(err);
    double *xs[3], *ys[3], *zs[3];
    size_t cnt[3] = {0, 0, 0};
    for (int w = 0; w < 3; w++) {
        xs[w] = buf + 2 * np * (size_t)w;
        ys[w] = xs[w] + np;
    }
    double *zb = hdd_mem_malloc(ta, (3 * np + 1) * sizeof(double));
    if (!zb) {
        hdd_mem_free(ta, buf);
        return hdd_error_nomem(err);
    }
    for (int w = 0; w < 3; w++)
        zs[w] = zb + np * (size_t)w;
    double fmax_hz = 0;
    for (size_t k = 0; k < c->nspeeds; k++)
        for (size_t j = 0; j < c->at[k].nmodes; j++) {
            int w = c->at[k].whirl[j];
            xs[w][cnt[w]] = c->at[k].omega / RPM;
            ys[w][cnt[w]] = c->at[k].wd[j] * HZ;
            zs[w][cnt[w]] = c->at[k].zeta[j];
            cnt[w]++;
            fmax_hz = fmax(fmax_hz, c->at[k].wd[j] * HZ);
        }
    static const char *wl[3] = {"forward", "backward", "mixed"};
    hdd_series s[3 + MAX_LINES + 1];
    size_t ns = 0;
    for (int w = 0; w < 3; w++)
        if (cnt[w]) s[ns++] = (hdd_series){xs[w], ys[w], cnt[w], wl[w], 1};
    double *lines = buf + 6 * np;
    double smax = job->speeds[job->nspeeds - 1] / RPM, smin = job->speeds[0] / RPM;
    char labels[MAX_LINES][16];
    for (size_t q = 0; q < job->nh && q < MAX_LINES; q++) {
        double *lx = lines + 4 * q, *ly = lx + 2;
        lx[0] = smin;
        lx[1] = smax;
        double h = job->harmonics[q];
        ly[0] = h * smin / 60;
        ly[1] = h * smax / 60;
        /* clip the line to the frequency range of the diagram */
        if (ly[1] > 1.05 * fmax_hz && h > 0) {
            ly[1] = 1.05 * fmax_hz;
            lx[1] = ly[1] * 60 / h;
        }
        snprintf(labels[q], sizeof labels[q], "%gX", h);
        s[ns++] = (hdd_series){lx, ly, 2, labels[q], 0};
    }
    double *cx = lines + 4 * MAX_LINES, *cy = cx + job->ncrit;
    for (size_t i = 0; i < job->ncrit; i++) {
        cx[i] = job->crit[i].omega / RPM;
        cy[i] = job->crit[i].harmonic * cx[i] / 60;
    }
    if (job->ncrit) s[ns++] = (hdd_series){cx, cy, job->ncrit, "critical speeds", 3};
    char title[200];
    snprintf(title, sizeof title, "Campbell diagram: damped natural frequencies (%zu branches, %zu critical speeds)",
             c->nbranches, job->ncrit);
    hdd_plot_spec spec = {title, "speed (rpm)", "whirl frequency (Hz)", 0, 0, 900, 600};
    int rc = plot_both(job, os, "campbell", &spec, s, ns, err);
    if (!rc) {
        ns = 0;
        for (int w = 0; w < 3; w++)
            if (cnt[w]) s[ns++] = (hdd_series){xs[w], zs[w], cnt[w], wl[w], 1};
        hdd_plot_spec sd = {
            "Damping ratio of the modes (below 0: unstable)", "speed (rpm)", "damping ratio", 0, 0, 900, 600};
        rc = plot_both(job, os, "damping", &sd, s, ns, err);
    }
    hdd_mem_free(ta, zb);
    hdd_mem_free(ta, buf);
    if (rc || job->nresp == 0) return rc;
    /* unbalance Bode plot: orbit major semi-axis at the disks' and unbalances' nodes */
    const hdd_rotordyn_model *m = job->model;
    size_t nf = 4 * m->nnodes, nsel = 0, sel[MAX_LINES];
    for (size_t i = 0; i < job->nunb + m->ndisks && nsel < MAX_LINES; i++) {
        size_t node = i < job->nunb ? job->unb[i].node : m->disks[i - job->nunb].node, dup = 0;
        for (size_t q = 0; q < nsel; q++)
            dup |= sel[q] == node;
        if (!dup) sel[nsel++] = node;
    }
    double *bx = hdd_mem_malloc(ta, job->nresp * (1 + 2 * nsel) * sizeof(double));
    if (!bx) return hdd_error_nomem(err);
    char lab[MAX_LINES][32];
    hdd_series bs[MAX_LINES], ps[MAX_LINES];
    for (size_t k = 0; k < job->nresp; k++)
        bx[k] = job->rspeeds[k] / RPM;
    for (size_t q = 0; q < nsel; q++) {
        double *a = bx + job->nresp * (1 + 2 * q), *ph = a + job->nresp;
        for (size_t k = 0; k < job->nresp; k++) {
            const double *re = job->resp_re + k * nf, *im = job->resp_im + k * nf;
            size_t i = sel[q];
            hdd_rotordyn_orbit(re[4 * i], im[4 * i], re[4 * i + 1], im[4 * i + 1], &a[k], NULL);
            a[k] = fmax(a[k], 1e-300);
            ph[k] = deg(re[4 * i], im[4 * i]);
        }
        snprintf(lab[q], sizeof lab[q], "node %zu", sel[q] / job->res.refine);
        bs[q] = (hdd_series){bx, a, job->nresp, lab[q], 0};
        ps[q] = (hdd_series){bx, ph, job->nresp, lab[q], 0};
    }
    hdd_plot_spec sb = {"Unbalance response: orbit major semi-axis", "speed (rpm)", "amplitude (m)", 0, 1, 900, 600};
    rc = plot_both(job, os, "unbalance_amplitude", &sb, bs, nsel, err);
    hdd_plot_spec sp = {
        "Unbalance response: phase of x against the unbalance", "speed (rpm)", "phase (deg)", 0, 0, 900, 600};
    if (!rc) rc = plot_both(job, os, "unbalance_phase", &sp, ps, nsel, err);
    hdd_mem_free(ta, bx);
    return rc;
}

/* whirl_modes.png: each mode's orbit major semi-axis along the shaft (scaled to 1) at the
 * speed of modes.vtu; whirl_modes_3d.png: the first output.mode_plots modes' orbits in 3D
 * (plot_orbits.c) at that speed; unbalance_orbits.png: the steady orbits (x, y) at the disks' and
 * unbalances' nodes at the response speed nearest the operating speed (else the last). */
static int write_orbit_plots(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->plot_png && !job->plot_svg) return HDD_OK;
    const hdd_rotordyn_model *m = job->model;
    const hdd_rd_modes *md = &job->camp->at[rd_vtu_speed(job)];
    size_t nn = m->nnodes, nf = 4 * nn, nm = md->nmodes < MAX_LINES ? md->nmodes : MAX_LINES;
    const hdd_allocator *ta = hdd_error_allocator(err);
    double *buf = hdd_mem_malloc(ta, (nn * (1 + nm) + 2 * MAX_LINES * 73) * sizeof(double));
    if (!buf) return hdd_error_nomem(err);
    hdd_series s[MAX_LINES];
    char lab[MAX_LINES][48];
    double *z = buf;
    for (size_t i = 0; i < nn; i++)
        z[i] = m->z[i];
    for (size_t k = 0; k < nm; k++) {
        double *a = buf + nn * (1 + k), amax = 0;
        const double *re = md->shape_re + k * nf, *im = md->shape_im + k * nf;
        for (size_t i = 0; i < nn; i++) {
            hdd_rotordyn_orbit(re[4 * i], im[4 * i], re[4 * i + 1], im[4 * i + 1], &a[i], NULL);
            amax = fmax(amax, a[i]);
        }
        for (size_t i = 0; i < nn; i++)
            a[i] = amax > 0 ? a[i] / amax : 0;
        snprintf(lab[k], sizeof lab[k], "%zu: %.4g Hz %c", k + 1, md->wd[k] * HZ,
                 md->whirl[k] == HDD_RD_FORWARD    ? 'F'
                 : md->whirl[k] == HDD_RD_BACKWARD ? 'B'
                                                   : 'M');
        s[k] = (hdd_series){z, a, nn, lab[k], 2};
    }
    char title[120];
    snprintf(title, sizeof title, "Whirl modes at %.6g rpm: orbit size along the shaft", md->omega / RPM);
    hdd_plot_spec sp = {title, "z (m)", "orbit major semi-axis (largest = 1)", 0, 0, 900, 600};
    int rc = plot_both(job, os, "whirl_modes", &sp, s, nm, err);
    for (int fmt = 0; fmt < 2 && !rc && job->mode_plots > 0 && md->nmodes > 0; fmt++) {
        if (!(fmt ? job->plot_svg : job->plot_png)) continue;
        const char *name = fmt ? "whirl_modes_3d.svg" : "whirl_modes_3d.png", *tmp;
        rc = hdd_outset_path(os, name, &tmp, err);
        if (!rc) rc = hdd_rotordyn_plot_orbits(tmp, name, m, md, job->mode_plots, err);
    }
    if (!rc && job->nresp) {
        size_t kr = job->nresp - 1;
        if (job->res.operating > 0)
            for (size_t k = 0; k < job->nresp; k++)
                if (fabs(job->rspeeds[k] - job->res.operating) < fabs(job->rspeeds[kr] - job->res.operating)) kr = k;
        size_t nsel = 0, sel[MAX_LINES];
        for (size_t i = 0; i < job->nunb + m->ndisks && nsel < MAX_LINES; i++) {
            size_t node = i < job->nunb ? job->unb[i].node : m->disks[i - job->nunb].node, dup = 0;
            for (size_t q = 0; q < nsel; q++)
                dup |= sel[q] == node;
            if (!dup) sel[nsel++] = node;
        }
        const double *re = job->resp_re + kr * nf, *im = job->resp_im + kr * nf;
        double *ob = buf + nn * (1 + nm);
        for (size_t q = 0; q < nsel; q++) {
            double *x = ob + 146 * q, *y = x + 73;
            size_t i = sel[q];
            for (int t = 0; t <= 72; t++) {
                double c = cos(2 * M_PI * t / 72), sn = sin(2 * M_PI * t / 72);
                x[t] = re[4 * i] * c - im[4 * i] * sn;
                y[t] = re[4 * i + 1] * c - im[4 * i + 1] * sn;
            }
            snprintf(lab[q], sizeof lab[q], "node %zu", i / job->res.refine);
            s[q] = (hdd_series){x, y, 73, lab[q], 0};
        }
        snprintf(title, sizeof title, "Unbalance response orbits at %.6g rpm", job->rspeeds[kr] / RPM);
        hdd_plot_spec so = {title, "x (m)", "y (m)", 0, 0, 700, 700};
        rc = plot_both(job, os, "unbalance_orbits", &so, s, nsel, err);
    }
    hdd_mem_free(ta, buf);
    return rc;
}

int hdd_rotordyn_job_write(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err)
{
    int rc = write_campbell(job, os, err);
    if (!rc) rc = write_criticals(job, os, err);
    if (!rc && job->nresp) rc = write_unbalance(job, os, err);
    for (int q = 0; q < 2 && !rc && job->res.torsion; q++)
        rc = write_chain(job, q, os, err);
    if (!rc) rc = write_summary(job, os, err);
    if (!rc) rc = write_plots(job, os, err);
    if (!rc) rc = write_orbit_plots(job, os, err);
    if (!rc) {
        FILE *f;
        rc = hdd_outset_fopen(os, "modes.vtu", &f, err);
        if (!rc) rc = rd_write_vtu(job, f, err);
    }
    return rc;
}

void hdd_rotordyn_job_print(const hdd_rotordyn_job *job, FILE *f)
{
    const hdd_rotordyn_model *m = job->model;
    fprintf(f, "rotor: %zu nodes, %zu disks, %zu bearings, %.4g kg, %s elements; %zu speeds %g..%g rpm\n", m->nnodes,
            m->ndisks, m->nbearings, hdd_rotordyn_model_mass(m), m->shear ? "Timoshenko" : "Euler-Bernoulli",
            job->nspeeds, job->speeds[0] / RPM, job->speeds[job->nspeeds - 1] / RPM);
    const hdd_rd_modes *a = &job->camp->at[0], *b = &job->camp->at[job->nspeeds - 1];
    fprintf(f, "  whirl frequencies at %g rpm (Hz):", a->omega / RPM);
    for (size_t j = 0; j < a->nmodes && j < 8; j++)
        fprintf(f, " %.5g", a->wd[j] * HZ);
    fprintf(f, "\n  at %g rpm (Hz):", b->omega / RPM);
    for (size_t j = 0; j < b->nmodes && j < 8; j++)
        fprintf(f, " %.5g%c", b->wd[j] * HZ, "FBM"[b->whirl[j]]);
    fprintf(f, "\n  critical speeds (1X): ");
    int any = 0;
    for (size_t i = 0; i < job->ncrit && any < 6; i++)
        if (job->crit[i].harmonic == 1) {
            fprintf(f, "%s%.5g rpm %s", any ? ", " : "", job->crit[i].omega / RPM,
                    hdd_rotordyn_whirl_name((hdd_rd_whirl)job->crit[i].whirl));
            any++;
        }
    fprintf(f, "%s\n", any ? "" : "none in the range");
    if (job->complete_zeta < fmin(job->opts.arpack_zeta, job->opts.zeta_max))
        fprintf(f,
                "  warning: at %.5g rpm ARPACK could only make sure of the modes with a damping ratio below %.4g "
                "(analysis.arpack_zeta = %g): a more heavily damped mode with a lower wd may be missing; "
                "analysis.solver = dense finds every one\n",
                job->complete_zeta_rpm, job->complete_zeta, job->opts.arpack_zeta);
    for (size_t k = 1, shown = 0; k < job->nspeeds; k++)
        if (job->camp->undecided[k] && shown++ < 3)
            fprintf(f,
                    "  warning: between %.6g and %.6g rpm the mode tracking could not decide which modes continue "
                    "which branches (%zu bisections did not resolve the step): the branch numbers "
                    "there are a best guess; give more speeds in that range\n",
                    job->speeds[k - 1] / RPM, job->speeds[k] / RPM, job->opts.track_refine);
    if (job->camp->nundecided > 3) fprintf(f, "  (%zu such steps in all)\n", job->camp->nundecided);
    if (job->res.unstable)
        fprintf(f, "  unstable above %.5g rpm (branch %zu)\n", job->res.onset / RPM, job->res.onset_branch + 1);
    else
        fprintf(f, "  stable over the range\n");
}
