/* job_modes.c: the stability job's linear part and its orbit: the eigenvalues of the contact
 * and free-flight regimes (natural frequency, damped frequency, damping ratio; the least
 * damping ratio of each, docs/theory.md 4.1), and the periodic orbit under runout with its
 * Floquet multipliers (hdd_stability_floquet, theory 4.3). No periodic orbit is an outcome
 * that summary.json reports, not a failure of the job. */
#include <math.h>
#include <string.h>

#include "job_internal.h"

static json_t *modes_json(const hdd_stability_mode *m)
{
    json_t *arr = json_array();
    for (int i = 0; i < 4; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "re_per_rev", json_real(m[i].re));
        json_object_set_new(o, "im_per_rev", json_real(m[i].im));
        json_object_set_new(o, "freq_hz", json_real(m[i].freq_hz));
        json_object_set_new(o, "damped_freq_hz", json_real(m[i].damped_freq_hz));
        json_object_set_new(o, "damping_ratio",
                            isnan(m[i].damping_ratio) ? json_null() : json_real(m[i].damping_ratio));
        json_array_append_new(arr, o);
    }
    return arr;
}

int stj_modes_run(hdd_stability_job *job, hdd_error *err)
{
    int rc = hdd_stability_modes(&job->p, 1, job->mc, err);
    if (!rc) rc = hdd_stability_modes(&job->p, 0, job->mf, err);
    if (rc) return rc;
    json_t *sum = job->sum;
    json_object_set_new(sum, "contact_modes", modes_json(job->mc));
    json_object_set_new(sum, "free_flight_modes", modes_json(job->mf));
    /* least damping ratio of each regime; the free regime's double zero eigenvalue (the rigid
     * drift inside the clearance) is neutral and has none (hdd_stability_modes) */
    double lz = hdd_stability_least_damping(job->mc), lf = hdd_stability_least_damping(job->mf);
    json_object_set_new(sum, "contact_least_damping_ratio", isnan(lz) ? json_null() : json_real(lz));
    json_object_set_new(sum, "contact_stable", isnan(lz) ? json_null() : json_boolean(lz > 0));
    json_object_set_new(sum, "free_flight_least_damping_ratio", isnan(lf) ? json_null() : json_real(lf));
    json_object_set_new(sum, "free_flight_stable", isnan(lf) ? json_null() : json_boolean(lf > 0));
    return HDD_OK;
}

int stj_modes_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "modes.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "regime,re_per_rev,im_per_rev,freq_hz,damped_freq_hz,damping_ratio\n");
    for (int r = 0; r < 2; r++)
        for (int i = 0; i < 4; i++) {
            const hdd_stability_mode *m = r ? &job->mf[i] : &job->mc[i];
            fprintf(f, "%s,", r ? "free_flight" : "contact");
            stj_csv_real(f, m->re, ",");
            stj_csv_real(f, m->im, ",");
            stj_csv_real(f, m->freq_hz, ",");
            stj_csv_real(f, m->damped_freq_hz, ",");
            stj_csv_real(f, m->damping_ratio, "\n");
        }
    return HDD_OK;
}

/* summary.json's entries of an orbit that was found */
static void orbit_json(json_t *sum, const hdd_floquet_result *fr)
{
    json_object_set_new(sum, "orbit_found", json_true());
    json_t *mult = json_array(), *mods = json_array(), *z0 = json_array(), *mono = json_array();
    for (int i = 0; i < 4; i++) {
        json_array_append_new(mult, json_pack("[f,f]", fr->mult_re[i], fr->mult_im[i]));
        json_array_append_new(mods, json_real(hypot(fr->mult_re[i], fr->mult_im[i])));
        json_array_append_new(z0, json_real(fr->z0[i]));
    }
    for (int i = 0; i < 4; i++) {
        json_t *row = json_array();
        for (int j = 0; j < 4; j++)
            json_array_append_new(row, json_real(fr->monodromy[i + 4 * j]));
        json_array_append_new(mono, row);
    }
    json_object_set_new(sum, "floquet_multipliers", mult);
    json_object_set_new(sum, "floquet_moduli", mods);
    json_object_set_new(sum, "orbit_period_rev", json_integer((json_int_t)fr->period_rev));
    json_object_set_new(sum, "stable", json_boolean(fr->stable));
    json_object_set_new(sum, "orbit_period_detected", json_boolean(fr->detected));
    json_object_set_new(sum, "orbit_tau0_rev", json_real(fr->tau0));
    json_object_set_new(sum, "orbit_z0", z0);
    json_object_set_new(sum, "orbit_transitions_per_period", json_integer((json_int_t)fr->transitions));
    json_object_set_new(sum, "orbit_newton_iterations", json_integer(fr->iterations));
    json_object_set_new(sum, "orbit_residual", json_real(fr->residual));
    json_object_set_new(sum, "monodromy", mono);
}

int stj_orbit_run(hdd_stability_job *job, hdd_error *err)
{
    hdd_floquet_opts fo;
    hdd_floquet_opts_default(&fo);
    fo.transient_revs = job->opt.orbit_transient_revs;
    fo.max_period = job->opt.orbit_max_period;
    hdd_error e;
    hdd_error_init(&e, hdd_error_allocator(err));
    int rc = hdd_stability_floquet(&job->p, &job->o, &fo, &job->fr, &e);
    if (rc == HDD_ENOCONV || rc == HDD_ENUMERIC || rc == HDD_ESINGULAR || rc == HDD_EUNSTABLE) {
        /* no periodic orbit: an analysis outcome, reported; the other parts still run. Whether
         * the motion is stable is then unknown (null), unless it was seen to grow without
         * bound (HDD_EUNSTABLE: the run before the search failed the actuator's growth test),
         * which is an answer: unstable */
        char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
        hdd_error_format(&e, buf, sizeof buf);
        json_t *sum = job->sum;
        json_object_set_new(sum, "orbit_found", json_false());
        json_object_set_new(sum, "orbit_error", json_string(buf));
        json_object_set_new(sum, "floquet_multipliers", json_null());
        json_object_set_new(sum, "orbit_period_rev", json_null());
        json_object_set_new(sum, "stable", rc == HDD_EUNSTABLE ? json_false() : json_null());
        job->orbit = 0;
        memset(&job->fr, 0, sizeof job->fr);
        return stj_note(job, err, "orbit: %s", buf);
    }
    if (rc) return hdd_error_set(err, rc, e.file, e.line, "%s", e.msg);
    job->orbit = 1;
    orbit_json(job->sum, &job->fr);
    return HDD_OK;
}
