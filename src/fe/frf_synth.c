/* frf_synth.c: receptance FRFs from the modes of a finite-element model with modal damping
 * (Ewins, Modal Testing: Theory, Practice and Application, 2nd ed. 2000, sec. 2.6; docs/theory.md 9.8):
 *     H_oj(w) = sum_k phi_ok phi_jk / (w_k^2 - w^2 + 2 i zeta_k w_k w),
 * phi_k = shape_k / sqrt(gen_mass_k) (mass-normalised), a DOF measured in the opposite sense
 * flipping its component; rigid modes (w_k = 0) give phi phi^T / (-w^2). Only the computed modes
 * contribute (no residual terms for the modes above them). */
#include "hddyn/fe_frf.h" /* fe.h before frf.h's <complex.h>: its macro I is a field name of fe.h */

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe/fe_internal.h"

#define NLINES_MAX 10000000UL

void hdd_fe_frf_options_default(hdd_fe_frf_options *o)
{
    memset(o, 0, sizeof *o);
    o->nlines = 2000;
}

int hdd_fe_frf_dofs_parse(const char *list, hdd_dof **dofs, size_t *n, hdd_error *err)
{
    *dofs = NULL;
    *n = 0;
    size_t cap = 1;
    for (const char *p = list; *p; p++)
        cap += *p == ',';
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_dof *d = hdd_mem_malloc(a, cap * sizeof *d);
    if (!d) return hdd_error_nomem(err);
    const char *s = list;
    for (;;) {
        const char *e = strchr(s, ',');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        char buf[64];
        while (len && (*s == ' ' || *s == '\t')) {
            s++;
            len--;
        }
        while (len && (s[len - 1] == ' ' || s[len - 1] == '\t'))
            len--;
        if (len == 0 || len >= sizeof buf) {
            hdd_mem_free(a, d);
            return hdd_error_set(err, HDD_EUSAGE, NULL, 0, "'%s': an empty or overlong DOF label in the list", list);
        }
        memcpy(buf, s, len);
        buf[len] = '\0';
        if (hdd_dof_parse(buf, &d[*n])) {
            hdd_mem_free(a, d);
            return hdd_error_set(err, HDD_EUSAGE, NULL, 0,
                                 "'%s' is not a DOF label (node number, optional '-', then x, y, z, rx, ry or rz: "
                                 "11y, 7-x)",
                                 buf);
        }
        (*n)++;
        if (!e) break;
        s = e + 1;
    }
    *dofs = d;
    return 0;
}

/* Row of DOF d in the 6-per-node shapes, and its sense; HDD_EPARSE when the node is not in m. */
static int dof_row(const hdd_fe_model *m, const hdd_dof *d, size_t *row, double *sign, hdd_error *err)
{
    long ni = hdd_fe_model_node_index(m, d->node);
    char lab[32];
    hdd_dof_format(d, lab, sizeof lab);
    if (ni < 0) return hdd_error_set(err, HDD_EPARSE, NULL, 0, "DOF %s: node %ld is not in the deck", lab, d->node);
    int a = d->dir < 0 ? -d->dir : d->dir;
    *row = 6 * (size_t)ni + (size_t)a - 1;
    *sign = d->dir < 0 ? -1 : 1;
    return 0;
}

int hdd_fe_frf_synthesise(const hdd_fe_model *m, const hdd_fe_modes *r, const hdd_fe_frf_options *o, hdd_frf_set **out,
                          hdd_error *err)
{
    return hdd_fe_frf_synthesise_into(m, r, o, NULL, out, err);
}

int hdd_fe_frf_synthesise_into(const hdd_fe_model *m, const hdd_fe_modes *r, const hdd_fe_frf_options *o,
                               const hdd_allocator *res, hdd_frf_set **out, hdd_error *err)
{
    *out = NULL;
    if (!o->nin || !o->nout || !o->in || !o->out)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "FRF synthesis needs input and output DOFs");
    if (o->nlines < 1 || o->nlines > NLINES_MAX)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "%zu lines: 1 to %lu", o->nlines, NLINES_MAX);
    for (size_t k = 0; k < o->nzeta; k++)
        if (!(o->zeta[k] >= 0 && o->zeta[k] < 1))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "modal damping ratio %g is outside [0, 1)", o->zeta[k]);
    if (r->nmodes == 0) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "no modes to synthesise from");
    double ftop = o->fmax_hz > 0 ? o->fmax_hz : 1.25 * r->freq_hz[r->nmodes - 1];
    if (!(ftop > 0) || !(o->fmin_hz >= 0) || !(o->fmin_hz < ftop))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the band %g-%g Hz is empty", o->fmin_hz, ftop);
    size_t k0 = (size_t)ceil(o->fmin_hz / ftop * (double)o->nlines);
    if (k0 < 1) k0 = 1;
    if (k0 > o->nlines) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "no line in the band");
    size_t nf = o->nlines - k0 + 1, nd = 6 * m->nnodes, nm = r->nmodes;
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t *rin = hdd_mem_malloc(al, o->nin * sizeof(size_t)), *rout = hdd_mem_malloc(al, o->nout * sizeof(size_t));
    double *sin_ = hdd_mem_malloc(al, o->nin * sizeof(double)), *sout = hdd_mem_malloc(al, o->nout * sizeof(double));
    double *scale = hdd_mem_malloc(al, nm * sizeof(double));
    hdd_frf_set *f = NULL;
    int rc = 0;
    if (!rin || !rout || !sin_ || !sout || !scale) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    for (size_t j = 0; j < o->nin && !rc; j++)
        rc = dof_row(m, &o->in[j], &rin[j], &sin_[j], err);
    for (size_t q = 0; q < o->nout && !rc; q++)
        rc = dof_row(m, &o->out[q], &rout[q], &sout[q], err);
    if (rc) goto done;
    const hdd_dof *all[2] = {o->in, o->out};
    const size_t *rows[2] = {rin, rout}, cnt[2] = {o->nin, o->nout};
    for (int s = 0; s < 2; s++)
        for (size_t j = 0; j < cnt[s]; j++) {
            double mx = 0;
            for (size_t k = 0; k < nm; k++)
                mx = fmax(mx, fabs(r->shape[rows[s][j] + nd * k]));
            if (mx == 0) {
                char lab[32];
                hdd_dof_format(&all[s][j], lab, sizeof lab);
                rc =
                    hdd_error_set(err, HDD_EPARSE, NULL, 0,
                                  "DOF %s moves in none of the %zu modes (constrained, or removed by --dofs)", lab, nm);
                goto done;
            }
        }
    for (size_t k = 0; k < nm; k++) {
        if (!(r->gen_mass[k] > 0)) {
            rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "mode %zu has generalised mass %g", k + 1, r->gen_mass[k]);
            goto done;
        }
        scale[k] = 1 / r->gen_mass[k]; /* phi_o phi_j of the mass-normalised shapes */
    }
    /* the set from res: a context of its own, whose error is reported in err */
    hdd_error sub;
    hdd_error_init(&sub, res ? res : al);
    if ((rc = hdd_frf_set_create(nf, o->nout, o->nin, 0, &f, &sub))) {
        hdd_error_set(err, rc, sub.file[0] ? sub.file : NULL, sub.line, "%s", sub.msg);
        goto done;
    }
    for (size_t i = 0; i < nf; i++)
        f->freq_hz[i] = ftop * (double)(k0 + i) / (double)o->nlines;
    for (int s = 0; s < 2 && !rc; s++)
        for (size_t j = 0; j < cnt[s]; j++) {
            char lab[32];
            hdd_dof_format(&all[s][j], lab, sizeof lab);
            /* freed by hdd_frf_set_free, through the set's allocator */
            char *nm_ = hdd_mem_strdup(&f->alloc, lab);
            if (!nm_) {
                rc = hdd_error_nomem(err);
                break;
            }
            if (s == 0) {
                f->ref_name[j] = nm_;
                f->ref_has_dof[j] = 1;
                f->ref_dof[j] = all[s][j];
            } else {
                f->resp_name[j] = nm_;
                f->resp_has_dof[j] = 1;
                f->resp_dof[j] = all[s][j];
            }
        }
    if (rc) goto done;
    for (size_t j = 0; j < o->nin; j++)
        for (size_t q = 0; q < o->nout; q++) {
            double complex *H = f->H + nf * (q + o->nout * j);
            for (size_t k = 0; k < nm; k++) {
                double a = scale[k] * sout[q] * r->shape[rout[q] + nd * k] * sin_[j] * r->shape[rin[j] + nd * k];
                if (a == 0) continue;
                double wk = r->rigid[k] ? 0 : 2 * M_PI * r->freq_hz[k];
                double z = o->nzeta ? o->zeta[k < o->nzeta ? k : o->nzeta - 1] : 0.01;
                for (size_t i = 0; i < nf; i++) {
                    double w = 2 * M_PI * f->freq_hz[i];
                    H[i] += a / (wk * wk - w * w + I * (2 * z * wk * w));
                }
            }
            for (size_t i = 0; i < nf; i++)
                f->coh[i + nf * (q + o->nout * j)] = 1; /* exact, noise-free */
        }
    *out = f;
    f = NULL;
done:
    hdd_frf_set_free(f);
    HDD_MEM_FREE_ALL(al, rin, rout, sin_, sout, scale);
    return rc;
}

int hdd_fe_frf_write(hdd_outset *os, const hdd_frf_set *s, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "frf.csv", &f, err);
    if (!rc && hdd_frf_write_csv(f, s)) rc = hdd_error_set(err, HDD_EIO, "frf.csv", 0, "write error");
    if (!rc) rc = hdd_outset_fopen(os, "frf.uff", &f, err);
    if (!rc) rc = hdd_frf_write_uff(f, s, 0, 0, 0, err);
    return rc;
}
