/* write.c: the output set of `hddyn update`: the updated deck, the parameter table, the
 * sensitivities, the pairs before and after, the iteration history, a plot and summary.json. */
#include <jansson.h>
#include <math.h>
#include <string.h>

#include "hddyn/plot.h"
#include "job_internal.h"
#include "hddyn/ema.h"

/* A number for CSV: shortest digits, or an empty field when it does not exist (NAN: no MAC). */
static const char *num(char *buf, size_t len, double v)
{
    if (!isfinite(v)) {
        buf[0] = '\0';
        return buf;
    }
    hdd_fmt_real(buf, len, v);
    return buf;
}

static json_t *state_json(const hdd_update_job *job, const hdd_update_state *s)
{
    const hdd_update_result *r = job->res;
    json_t *o = json_object(), *par = json_object(), *pr = json_array();
    for (size_t j = 0; j < r->nparam; j++)
        json_object_set_new(par, job->p[j].name, json_real(s->p[j]));
    for (size_t i = 0; i < r->npairs; i++) {
        json_t *e = json_object();
        json_object_set_new(e, "target_mode", json_integer((json_int_t)(r->target_mode[i] + 1)));
        json_object_set_new(e, "fe_mode", json_integer((json_int_t)(s->fe_mode[i] + 1)));
        json_object_set_new(e, "fe_freq_hz", json_real(s->f_fe[i]));
        json_object_set_new(e, "freq_diff_pct", json_real(100 * (s->f_fe[i] - r->f_target[i]) / r->f_target[i]));
        json_object_set_new(e, "mac", isfinite(s->mac[i]) ? json_real(s->mac[i]) : json_null());
        json_array_append_new(pr, e);
    }
    json_object_set_new(o, "cost", json_real(s->cost));
    json_object_set_new(o, "freq_rms_pct", json_real(100 * s->freq_rms));
    json_object_set_new(o, "parameters", par);
    json_object_set_new(o, "pairs", pr);
    return o;
}

int hdd_update_job_write(const hdd_update_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_update_result *r = job->res;
    if (!r) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: job was not run");
    FILE *f;
    char a[40], b[40], c[40], d[40], e[40], g[40], h[40];
    int rc = hdd_outset_fopen(os, "updated.inp", &f, err);
    if (rc) return rc;
    if ((rc = hdd_update_job_write_deck(job, f, err))) return rc;
    if ((rc = hdd_outset_fopen(os, "parameters.csv", &f, err))) return rc;
    fprintf(f, "parameter,lower,upper,start,final,change_pct,at_bound\n");
    for (size_t j = 0; j < r->nparam; j++) {
        const hdd_update_param *p = &job->p[j];
        double s = r->start.p[j], t = r->final.p[j];
        fprintf(f, "%s,%s,%s,%s,%s,%s,%s\n", p->name, num(a, sizeof a, p->lo), num(b, sizeof b, p->hi),
                num(c, sizeof c, s), num(d, sizeof d, t), num(e, sizeof e, 100 * (t - s) / s),
                t <= p->lo   ? "lower"
                : t >= p->hi ? "upper"
                             : "");
    }
    if ((rc = hdd_outset_fopen(os, "sensitivity.csv", &f, err))) return rc;
    fprintf(f, "target_mode,parameter,sens_start,sens_final\n");
    for (size_t i = 0; i < r->npairs; i++)
        for (size_t j = 0; j < r->nparam; j++)
            fprintf(f, "%zu,%s,%s,%s\n", r->target_mode[i] + 1, job->p[j].name,
                    num(a, sizeof a, r->start.sens[i + r->npairs * j]),
                    num(b, sizeof b, r->final.sens[i + r->npairs * j]));
    if ((rc = hdd_outset_fopen(os, "pairs.csv", &f, err))) return rc;
    fprintf(f, "target_mode,target_freq_hz,fe_mode_start,fe_freq_start_hz,diff_start_pct,mac_start,fe_mode_final,"
               "fe_freq_final_hz,diff_final_pct,mac_final\n");
    for (size_t i = 0; i < r->npairs; i++) {
        double ft = r->f_target[i];
        fprintf(f, "%zu,%s,%zu,%s,%s,%s,%zu,%s,%s,%s\n", r->target_mode[i] + 1, num(a, sizeof a, ft),
                r->start.fe_mode[i] + 1, num(b, sizeof b, r->start.f_fe[i]),
                num(c, sizeof c, 100 * (r->start.f_fe[i] - ft) / ft), num(d, sizeof d, r->start.mac[i]),
                r->final.fe_mode[i] + 1, num(e, sizeof e, r->final.f_fe[i]),
                num(g, sizeof g, 100 * (r->final.f_fe[i] - ft) / ft), num(h, sizeof h, r->final.mac[i]));
    }
    if ((rc = hdd_outset_fopen(os, "history.csv", &f, err))) return rc;
    fprintf(f, "iteration,cost");
    for (size_t j = 0; j < r->nparam; j++)
        fprintf(f, ",%s", job->p[j].name);
    fputc('\n', f);
    for (size_t k = 0; k <= r->iterations; k++) {
        fprintf(f, "%zu", k);
        for (size_t j = 0; j <= r->nparam; j++)
            fprintf(f, ",%s", num(a, sizeof a, r->history[(1 + r->nparam) * k + j]));
        fputc('\n', f);
    }
    json_t *root = json_object();
    json_object_set_new(root, "deck", json_string(job->deck));
    json_object_set_new(root, "target", json_string(job->target_path));
    json_object_set_new(root, "target_modes", json_integer((json_int_t)job->t->nmodes));
    json_object_set_new(root, "pairs", json_integer((json_int_t)r->npairs));
    json_object_set_new(root, "pairing", json_string(r->ncommon >= 2 ? "MAC" : "order"));
    json_object_set_new(root, "common_dofs", json_integer((json_int_t)r->ncommon));
    json_object_set_new(root, "method", json_string(r->method));
    json_object_set_new(root, "stop", json_string(r->stop));
    json_object_set_new(root, "iterations", json_integer((json_int_t)r->iterations));
    json_object_set_new(root, "eigensolutions", json_integer((json_int_t)r->evaluations));
    json_object_set_new(root, "mac_weight", json_real(job->opt.mac_weight));
    json_object_set_new(root, "regularisation", json_real(job->opt.regularisation));
    json_t *bounds = json_object();
    for (size_t j = 0; j < r->nparam; j++)
        json_object_set_new(bounds, job->p[j].name, json_pack("[f,f]", job->p[j].lo, job->p[j].hi));
    json_object_set_new(root, "bounds", bounds);
    json_object_set_new(root, "parameters_at_bound", json_integer(r->at_bound));
    json_object_set_new(root, "start", state_json(job, &r->start));
    json_object_set_new(root, "final", state_json(job, &r->final));
    rc = hdd_outset_write_json(os, "summary.json", root, err);
    json_decref(root);
    if (rc) return rc;
    if (!job->plot_png && !job->plot_svg) return 0;
    /* the frequency differences per pair, before and after */
    double *buf = hdd_mem_malloc(hdd_error_allocator(err), 3 * r->npairs * sizeof(double) + 1);
    if (!buf) return hdd_error_nomem(err);
    double *x = buf, *y0 = buf + r->npairs, *y1 = buf + 2 * r->npairs;
    for (size_t i = 0; i < r->npairs; i++) {
        x[i] = (double)(r->target_mode[i] + 1);
        y0[i] = 100 * (r->start.f_fe[i] - r->f_target[i]) / r->f_target[i];
        y1[i] = 100 * (r->final.f_fe[i] - r->f_target[i]) / r->f_target[i];
    }
    hdd_series s[2] = {{x, y0, r->npairs, "start", 2}, {x, y1, r->npairs, "updated", 2}};
    hdd_plot_spec spec = {"FE against target frequencies, before and after updating",
                          "target mode",
                          "(f_FE - f_target) / f_target (%)",
                          0,
                          0,
                          900,
                          550};
    rc = hdd_plot_lines_formats(os, "frequencies", job->plot_png, job->plot_svg, &spec, s, 2, err);
    hdd_mem_free(hdd_error_allocator(err), buf);
    return rc;
}
