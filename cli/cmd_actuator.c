/* cmd_actuator.c: `hddyn actuator [FILE] [--set ...] [--method M] [--out DIR]`: the rotary
 * actuator with pivot clearance of thesis Chapter 2 (include/hddyn/actuator.h). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/actuator.h"

void hdd_cmd_actuator_help(void)
{
    printf("usage: hddyn actuator [FILE] [--set section.key=value ...] [--method exact|thesis|rkgill|cvode]\n"
           "                      [--out DIR] [--quiet]\n\n"
           "Bearing displacement Y_p = y_p/a and head positioning error E_h = (y_tr - y_h)/a of the rotary\n"
           "actuator with pivot-bearing clearance under servo control (thesis eqs. 2.1-2.35), after a seek\n"
           "step (or successive seeks) with sinusoidal track runout. With no FILE: Table 2.1 (R = 1e-2).\n"
           "Methods: exact (default; per-regime matrix exponential, transitions located to roundoff),\n"
           "thesis (eqs. 2.30-2.33, fixed step), rkgill (Runge-Kutta-Gill), cvode (SUNDIALS, adaptive;\n"
           "the only one for bearing.contact = hertz). --method overrides solver.method.\n\n"
           "outputs in DIR (default out/actuator): history.csv (tau,Yp,Eh,z1,z2,z3,z4,contact),\n"
           "events.csv, summary.json, Yp.png, Eh.png\n\n"
           "scenario keys (INI sections and keys; --set section.key=value overrides):\n");
    hdd_scenario_write_doc(hdd_actuator_key_table, hdd_actuator_nkeys, stdout, 0);
}

int hdd_cmd_actuator(int argc, char **argv)
{
    static const char *const valued[] = {"--method", NULL};
    hdd_cli_opts o;
    int code = hdd_cli_parse(argc, argv, valued, NULL, &o);
    if (code) {
        hdd_cli_opts_free(&o);
        return code;
    }
    hdd_error err;
    hdd_error_clear(&err);
    hdd_scenario *sc = NULL;
    hdd_actuator_plan *plan = NULL;
    hdd_actuator_work *work = NULL;
    hdd_outset *os = NULL;
    if (hdd_scenario_create(hdd_actuator_key_table, hdd_actuator_nkeys, &sc, &err)) {
        code = hdd_cli_report("actuator", &err);
        goto done;
    }
    const char *method = hdd_cli_opt(&o, "--method");
    if (method) {
        char set[64];
        snprintf(set, sizeof set, "solver.method=%s", method);
        hdd_actuator_method m;
        if (hdd_actuator_method_parse(method, &m)) {
            fprintf(stderr, "hddyn actuator: --method %s: unknown method (exact, thesis, rkgill, cvode)\n", method);
            code = 2;
            goto done;
        }
        if ((code = hdd_cli_load_scenario(sc, &o, "actuator"))) goto done;
        if (hdd_scenario_set(sc, set, &err)) {
            code = hdd_cli_report("actuator", &err);
            goto done;
        }
    } else if ((code = hdd_cli_load_scenario(sc, &o, "actuator"))) {
        goto done;
    }
    hdd_actuator_params p;
    hdd_actuator_options opt;
    int history = 1;
    if (hdd_actuator_params_from_scenario(sc, &p, &opt, &history, &err)) {
        code = hdd_cli_report("actuator", &err);
        goto done;
    }
    const int plots = hdd_scenario_bool(sc, "output", "plots") == 1;
    opt.keep_history = history || plots;
    if (hdd_actuator_plan_create(&p, &opt, &plan, &err) == HDD_ELIMIT) { /* a size the run's keys asked for */
        hdd_error e2;
        hdd_error_clear(&e2);
        hdd_scenario_fail(sc, "solver", "revolutions", &e2, "%s", err.msg);
        code = hdd_cli_report("actuator", &e2);
        goto done;
    }
    if (err.code || hdd_actuator_work_create(plan, &work, &err) ||
        hdd_actuator_execute(plan, work, NULL, (const volatile int *)&hdd_cli_interrupted, &err)) {
        code = hdd_cli_report("actuator", &err);
        goto done;
    }
    const hdd_actuator_result *r = hdd_actuator_work_result(work);
    const char *dir = o.out_dir ? o.out_dir : "out/actuator";
    if (hdd_outset_create(dir, &os, &err) || hdd_actuator_write_outputs(os, plan, r, history, plots, &err) ||
        (hdd_cli_interrupted ? hdd_error_set(&err, HDD_EINTR, NULL, 0, "interrupted; nothing written") : 0) ||
        hdd_outset_commit(os, &err)) {
        code = hdd_cli_report("actuator", &err);
        goto done;
    }
    if (!o.quiet) {
        const hdd_actuator_summary *s = &r->summary;
        printf("hddyn actuator (%s): R = %g, Omega1 = %.5g, Omega2 = %.4g, zeta = %.3g, eta2 = %.3g\n",
               hdd_actuator_method_name(opt.method), p.nd.R, p.nd.Omega1, p.nd.Omega2, p.nd.zeta, p.nd.eta2);
        printf("  steady window (last %g rev): max|Yp| = %.6g, max|Eh| = %.6g, impacts/rev = %.4g, contact "
               "fraction = %.4f\n",
               opt.steady_revs < opt.revolutions ? opt.steady_revs : opt.revolutions, s->max_abs_Yp, s->max_abs_Eh,
               s->impacts_per_rev, s->contact_fraction);
        printf("  eh_amplification = %.6g -> %s; %zu transitions (%zu grazing pairs)\n", s->eh_amplification,
               hdd_actuator_vibration_name(s->vibration_type), s->events, s->grazings);
        printf("  results in %s/\n", dir);
    }
    code = 0;
done:
    hdd_outset_free(os);
    hdd_actuator_work_free(work);
    hdd_actuator_plan_free(plan);
    hdd_scenario_free(sc);
    hdd_cli_opts_free(&o);
    return code;
}
