/* test_modal_job.c: the `hddyn modal` job (fe_job.h hdd_modal_job) driven from C as a program
 * would: create / run / write / print / free.
 * - a bad option is refused at create, before the deck is read, by a message that names it
 *   (the hdd_error's file is the option) and says what is wrong;
 * - on a two-mass, two-spring chain the job's frequencies are those of hdd_fe_modal called
 *   directly (bit for bit) and of the closed form det(K - w^2 M) = 0 (to 1e-12), its FRFs those
 *   of hdd_fe_frf_synthesise on the same modes, and its output set holds the command's files;
 * - a set cancel flag gives HDD_EINTR, no result, and a write that writes nothing; cleared, the
 *   same job runs;
 * - the deck reader's notes, the plots note and the limit sentence (more modes asked than the
 *   model has) come back as sentences. */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "hddyn/fe.h" /* before fe_frf.h's <complex.h> */
#include "hddyn/fe_frf.h"
#include "hddyn/fe_inp.h"
#include "hddyn/fe_job.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double K1 = 4000, K2 = 2500, M1 = 1.5, M2 = 0.8;

static const char *scratch(const char *name)
{
    static char dir[512];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hddyn_test_modal_job_%s_%ld", base ? base : "/tmp", name, (long)getpid());
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(mkdir(dir, 0755), 0);
    return dir;
}

/* The chain deck (x motion of two nodes; node 1 on K1 to ground, K2 between them) at dir/chain.inp,
 * with an output request that the reader notes and ignores. */
static const char *chain_deck(const char *dir)
{
    static char path[600];
    snprintf(path, sizeof path, "%s/chain.inp", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n"
            "*ELEMENT, TYPE=SPRING1, ELSET=K1\n1, 1\n*ELEMENT, TYPE=SPRING2, ELSET=K2\n2, 1, 2\n"
            "*ELEMENT, TYPE=MASS, ELSET=M1\n3, 1\n*ELEMENT, TYPE=MASS, ELSET=M2\n4, 2\n"
            "*SPRING, ELSET=K1\n1\n%.17g\n*SPRING, ELSET=K2\n1, 1\n%.17g\n"
            "*MASS, ELSET=M1\n%.17g\n*MASS, ELSET=M2\n%.17g\n*BOUNDARY\n1, 2, 6\n2, 2, 6\n"
            "*STEP\n*FREQUENCY\n2\n*NODE FILE\nU\n*END STEP\n",
            K1, K2, M1, M2);
    assert_int_equal(fclose(f), 0);
    return path;
}

static void cleanup(const char *dir)
{
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* Files in dir (not . and ..). */
static size_t nfiles(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

static int exists(const char *dir, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

/* create with one option set to a bad value: the code, the option named as the error's file, the message. */
static void expect_bad(const char *deck, const hdd_modal_job_opts *o, int code, const char *opt, const char *msg)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_modal_job *job = (hdd_modal_job *)&err; /* must be reset to NULL */
    assert_int_equal(hdd_modal_job_create(deck, o, &job, &err), code);
    assert_null(job);
    assert_string_equal(err.file, opt);
    assert_int_equal(err.line, 0);
    if (!strstr(err.msg, msg)) fail_msg("%s: message '%s' lacks '%s'", opt, err.msg, msg);
    char buf[2048];
    hdd_error_format(&err, buf, sizeof buf);
    if (!strstr(buf, opt)) fail_msg("formatted '%s' does not name %s", buf, opt);
}

static void test_bad_options_name_the_option(void **state)
{
    (void)state;
    /* a deck that does not exist: every option is checked before the deck is read */
    const char *deck = "/nonexistent/deck.inp";
    hdd_modal_job_opts o;
    hdd_modal_job_opts_default(&o);
    o.modes = "0";
    expect_bad(deck, &o, HDD_EUSAGE, "--modes", "--modes wants an integer in [1, 100000], got '0'");
    o.modes = "3x";
    expect_bad(deck, &o, HDD_EUSAGE, "--modes", "got '3x'");
    hdd_modal_job_opts_default(&o);
    o.plots = "1001";
    expect_bad(deck, &o, HDD_EUSAGE, "--plots", "--plots wants an integer in [0, 1000], got '1001'");
    hdd_modal_job_opts_default(&o);
    o.maxiter = "0";
    expect_bad(deck, &o, HDD_EUSAGE, "--maxiter", "--maxiter wants an integer in [1, 1000000]");
    hdd_modal_job_opts_default(&o);
    o.dofs = "ux,uq";
    expect_bad(deck, &o, HDD_EUSAGE, "--dofs", "'uq'");
    hdd_modal_job_opts_default(&o);
    o.units = "furlong";
    expect_bad(deck, &o, HDD_EINVAL, "--units", "unknown unit system 'furlong'");
    hdd_modal_job_opts_default(&o);
    o.solver = "magic";
    expect_bad(deck, &o, HDD_EUSAGE, "--solver", "--solver wants auto, dense or sparse, got 'magic'");
    hdd_modal_job_opts_default(&o);
    o.damping = "0.02";
    expect_bad(deck, &o, HDD_EUSAGE, "--damping", "--damping needs --frf IN (the force DOFs)");
    hdd_modal_job_opts_default(&o);
    o.frf_out = "2x";
    expect_bad(deck, &o, HDD_EUSAGE, "--frf-out", "--frf-out needs --frf IN");
    o.frf = "2q";
    expect_bad(deck, &o, HDD_EUSAGE, "--frf", "'2q' is not a DOF label");
    o.frf = "2x";
    o.frf_out = "1x,";
    expect_bad(deck, &o, HDD_EUSAGE, "--frf-out", "an empty or overlong DOF label");
    o.frf_out = NULL;
    o.damping = "0.1,1";
    expect_bad(deck, &o, HDD_EUSAGE, "--damping", "--damping wants up to 256 ratios in [0, 1), got '0.1,1'");
    o.damping = "-0.1";
    expect_bad(deck, &o, HDD_EUSAGE, "--damping", "got '-0.1'");
    o.damping = NULL;
    o.frf_band = "300:100";
    expect_bad(deck, &o, HDD_EUSAGE, "--frf-band", "--frf-band wants LO:HI in Hz with 0 <= LO < HI, got '300:100'");
    o.frf_band = "5";
    expect_bad(deck, &o, HDD_EUSAGE, "--frf-band", "got '5'");
    o.frf_band = NULL;
    o.frf_lines = "0";
    expect_bad(deck, &o, HDD_EUSAGE, "--frf-lines", "--frf-lines wants an integer in [1, 10000000], got '0'");
    /* good options: now the deck is read, and its fault is the deck's */
    hdd_modal_job_opts_default(&o);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_modal_job *job = NULL;
    assert_int_equal(hdd_modal_job_create(deck, &o, &job, &err), HDD_EPARSE);
    assert_null(job);
    assert_string_equal(err.file, deck);
}

static void test_chain_as_hdd_fe_modal(void **state)
{
    (void)state;
    const char *dir = scratch("chain");
    const char *deck = chain_deck(dir);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_modal_job_opts o;
    hdd_modal_job_opts_default(&o);
    o.plots = "1";
    o.frf = "1x,2x";
    o.frf_out = "2x";
    o.damping = "0.02,0.05";
    o.frf_lines = "400";
    hdd_modal_job *job = NULL;
    assert_int_equal(hdd_modal_job_create(deck, &o, &job, &err), 0);
    assert_non_null(hdd_modal_job_model(job));
    assert_null(hdd_modal_job_modes(job));
    assert_int_equal(hdd_modal_job_write(job, NULL, &err), HDD_EINVAL); /* before a run */
    hdd_error_clear(&err);
    const char *const *notes;
    assert_int_equal(hdd_modal_job_notes(job, &notes), 1); /* *NODE FILE */
    assert_non_null(strstr(notes[0], "*NODE FILE"));
    assert_int_equal(hdd_modal_job_run(job, NULL, &err), 0);
    assert_null(hdd_modal_job_limit(job));
    assert_int_equal(hdd_modal_job_notes(job, &notes), 1); /* 1 plot of 2 modes: nothing to say */

    /* the same analysis through the lower-level API */
    hdd_fe_model *m = NULL;
    assert_int_equal(hdd_fe_inp_read(deck, &m, NULL, &err), 0);
    hdd_fe_options fo;
    hdd_fe_options_default(&fo);
    hdd_fe_modes *r = NULL;
    assert_int_equal(hdd_fe_modal(m, &fo, &r, &err), 0);
    const hdd_fe_modes *jr = hdd_modal_job_modes(job);
    assert_non_null(jr);
    assert_int_equal(jr->nmodes, 2);
    assert_int_equal(r->nmodes, 2);
    /* det(K - w^2 M) = 0: M1 M2 l^2 - (M1 K2 + M2 (K1 + K2)) l + K1 K2 = 0, l = w^2 */
    double b = M1 * K2 + M2 * (K1 + K2), disc = sqrt(b * b - 4 * M1 * M2 * K1 * K2);
    double lam[2] = {2 * K1 * K2 / (b + disc), (b + disc) / (2 * M1 * M2)};
    for (size_t k = 0; k < 2; k++) {
        assert_true(jr->freq_hz[k] == r->freq_hz[k]); /* bit for bit */
        assert_true(jr->omega2[k] == r->omega2[k]);
        double f = sqrt(lam[k]) / (2 * M_PI);
        if (fabs(jr->freq_hz[k] - f) > 1e-12 * f)
            fail_msg("mode %zu: %.17g Hz, closed form %.17g", k + 1, jr->freq_hz[k], f);
    }
    for (size_t i = 0; i < 6 * r->nnodes * r->nmodes; i++)
        assert_true(jr->shape[i] == r->shape[i]);

    /* the FRFs: those of hdd_fe_frf_synthesise on the same modes and options */
    hdd_dof in[2], out[1];
    assert_int_equal(hdd_dof_parse("1x", &in[0]), 0);
    assert_int_equal(hdd_dof_parse("2x", &in[1]), 0);
    assert_int_equal(hdd_dof_parse("2x", &out[0]), 0);
    double zeta[2] = {0.02, 0.05};
    hdd_fe_frf_options ro;
    hdd_fe_frf_options_default(&ro);
    ro.in = in;
    ro.nin = 2;
    ro.out = out;
    ro.nout = 1;
    ro.zeta = zeta;
    ro.nzeta = 2;
    ro.nlines = 400;
    hdd_frf_set *set = NULL;
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &ro, &set, &err), 0);
    const hdd_frf_set *js = hdd_modal_job_frf(job);
    assert_non_null(js);
    assert_int_equal(js->nf, set->nf);
    assert_int_equal(js->nref, 2);
    assert_int_equal(js->nresp, 1);
    for (size_t i = 0; i < set->nf * 2; i++) {
        assert_true(creal(js->H[i]) == creal(set->H[i]));
        assert_true(cimag(js->H[i]) == cimag(set->H[i]));
    }
    hdd_frf_set_free(set);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);

    /* the command's files */
    char odir[700];
    snprintf(odir, sizeof odir, "%s/out", dir);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(odir, &os, &err), 0);
    assert_int_equal(hdd_modal_job_write(job, os, &err), 0);
    assert_int_equal(hdd_outset_commit(os, &err), 0);
    hdd_outset_free(os);
    const char *files[] = {"frequencies.csv", "mode_shapes.csv", "nodes.csv", "modes.vtu",
                           "summary.json",    "frf.csv",         "frf.uff"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        if (!exists(odir, files[i])) fail_msg("%s not written", files[i]);

    /* the summary names the deck and lists both modes */
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    hdd_modal_job_print(job, f);
    assert_int_equal(fclose(f), 0);
    assert_non_null(strstr(text, deck));
    assert_non_null(strstr(text, "FRFs: 1 responses x 2 references on 400 lines"));
    free(text);
    hdd_modal_job_free(job);
    cleanup(dir);
}

static void test_cancel_writes_nothing(void **state)
{
    (void)state;
    const char *dir = scratch("cancel");
    const char *deck = chain_deck(dir);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_modal_job_opts o;
    hdd_modal_job_opts_default(&o);
    o.frf = "2x";
    hdd_modal_job *job = NULL;
    assert_int_equal(hdd_modal_job_create(deck, &o, &job, &err), 0);
    volatile hdd_cancel_flag cancel = 1;
    assert_int_equal(hdd_modal_job_run(job, &cancel, &err), HDD_EINTR);
    assert_int_equal(err.code, HDD_EINTR);
    assert_null(hdd_modal_job_modes(job));
    assert_null(hdd_modal_job_frf(job));
    char odir[700];
    snprintf(odir, sizeof odir, "%s/out", dir);
    hdd_outset *os = NULL;
    hdd_error_clear(&err);
    assert_int_equal(hdd_outset_create(odir, &os, &err), 0);
    assert_int_equal(hdd_modal_job_write(job, os, &err), HDD_EINVAL);
    hdd_outset_free(os); /* not committed */
    assert_int_equal(nfiles(odir), 0);
    /* the flag cleared, the same job runs */
    cancel = 0;
    hdd_error_clear(&err);
    assert_int_equal(hdd_modal_job_run(job, &cancel, &err), 0);
    assert_int_equal(hdd_modal_job_modes(job)->nmodes, 2);
    assert_non_null(hdd_modal_job_frf(job));
    hdd_modal_job_free(job);
    cleanup(dir);
}

static void test_limit_and_plots_notes(void **state)
{
    (void)state;
    const char *dir = scratch("limit");
    const char *deck = chain_deck(dir);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_modal_job_opts o;
    hdd_modal_job_opts_default(&o);
    o.modes = "5";
    o.dofs = "ux";
    hdd_modal_job *job = NULL;
    assert_int_equal(hdd_modal_job_create(deck, &o, &job, &err), 0);
    assert_int_equal(hdd_modal_job_run(job, NULL, &err), 0);
    const char *limit = hdd_modal_job_limit(job);
    assert_non_null(limit);
    assert_string_equal(limit, "5 modes requested, but the model has only 2 finite modes (2 free DOFs, 2 of them with "
                               "mass): 2 computed");
    const char *const *notes;
    assert_int_equal(hdd_modal_job_notes(job, &notes), 2);
    assert_string_equal(notes[1], "6 plots asked, 2 written (one per mode found)");
    /* a second run does not repeat the run's note */
    assert_int_equal(hdd_modal_job_run(job, NULL, &err), 0);
    assert_int_equal(hdd_modal_job_notes(job, &notes), 2);
    hdd_modal_job_free(job);
    hdd_modal_job_free(NULL);
    cleanup(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_options_name_the_option),
        cmocka_unit_test(test_chain_as_hdd_fe_modal),
        cmocka_unit_test(test_cancel_writes_nothing),
        cmocka_unit_test(test_limit_and_plots_notes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
