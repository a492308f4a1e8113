/* The part of libhddyn's C API the Python package calls (cffi's cdef: plain declarations;
 * "...;" lets the C compiler fill in the layout from the real headers). */
typedef struct hdd_error { int code; char file[...]; long line; char msg[...]; } hdd_error;
void hdd_error_clear(hdd_error *err);
void hdd_error_format(const hdd_error *err, char *buf, size_t len);
const char *hdd_strerror(int code);
int hdd_status_exit_code(int code);
void hdd_blas_describe(char *buf, size_t len);
int hdd_blas_set_threads(int n);

typedef struct hdd_key_spec hdd_key_spec;
typedef struct hdd_scenario hdd_scenario;
int hdd_scenario_create(const hdd_key_spec *specs, size_t n, hdd_scenario **out, hdd_error *err);
void hdd_scenario_free(hdd_scenario *sc);
int hdd_scenario_load_file(hdd_scenario *sc, const char *path, hdd_error *err);
int hdd_scenario_load_string(hdd_scenario *sc, const char *name, const char *text, hdd_error *err);
int hdd_scenario_set(hdd_scenario *sc, const char *assignment, hdd_error *err);

/* actuator */
typedef enum hdd_actuator_vibration { HDD_ACTUATOR_SINUSOIDAL, ... } hdd_actuator_vibration;
typedef struct hdd_actuator_params { ...; } hdd_actuator_params;
typedef struct hdd_actuator_options { int keep_history; ...; } hdd_actuator_options;
typedef struct hdd_actuator_plan hdd_actuator_plan;
typedef struct hdd_actuator_work hdd_actuator_work;
typedef struct hdd_actuator_summary {
    double max_abs_Yp, max_abs_Eh, impacts_per_rev, contact_fraction, ref_max_abs_Eh, eh_amplification;
    hdd_actuator_vibration vibration_type;
    size_t events, onsets, separations_steady, max_events_in_step, grazings;
    ...;
} hdd_actuator_summary;
typedef struct hdd_actuator_event { double tau; int kind; int side; double impact_velocity; double z[4]; ...; } hdd_actuator_event;
typedef struct hdd_actuator_result {
    hdd_actuator_summary summary;
    const double *history; size_t nhistory;
    const hdd_actuator_event *events; size_t nevents;
    const double *settling_rev; size_t nseeks;
    double tau_final;
    ...;
} hdd_actuator_result;
#define HDD_ACTUATOR_HIST_COLS ...
const hdd_key_spec *hdd_actuator_keys(size_t *n);
int hdd_actuator_params_from_scenario(const hdd_scenario *sc, hdd_actuator_params *p, hdd_actuator_options *o,
                                      int *out_history, hdd_error *err);
int hdd_actuator_plan_create(const hdd_actuator_params *p, const hdd_actuator_options *o, hdd_actuator_plan **out,
                             hdd_error *err);
void hdd_actuator_plan_free(hdd_actuator_plan *plan);
int hdd_actuator_work_create(const hdd_actuator_plan *plan, hdd_actuator_work **out, hdd_error *err);
void hdd_actuator_work_free(hdd_actuator_work *w);
typedef int hdd_cancel_flag; /* sig_atomic_t */
int hdd_actuator_execute(const hdd_actuator_plan *plan, hdd_actuator_work *w, const void *start,
                         const volatile hdd_cancel_flag *cancel, hdd_error *err);
const hdd_actuator_result *hdd_actuator_work_result(const hdd_actuator_work *w);
const char *hdd_actuator_vibration_name(hdd_actuator_vibration v);

/* FE modal */
typedef struct hdd_fe_model hdd_fe_model;
typedef struct hdd_fe_inp_notes hdd_fe_inp_notes;
typedef struct hdd_fe_options { int nmodes; unsigned dof_mask; ...; } hdd_fe_options;
typedef struct hdd_fe_modes {
    size_t nmodes, nnodes, ndof_free;
    double *omega2; double *freq_hz; int *rigid; size_t nrigid;
    double *shape; double *gen_mass; double *residual; double *partic; double *eff_mass;
    double total_mass; double com[3];
    char solver[...];
    ...;
} hdd_fe_modes;
int hdd_fe_inp_read(const char *path, hdd_fe_model **out, hdd_fe_inp_notes *notes, hdd_error *err);
void hdd_fe_model_free(hdd_fe_model *m);
void hdd_fe_options_default(hdd_fe_options *o);
int hdd_fe_dofs_parse(const char *list, unsigned *mask, hdd_error *err);
int hdd_fe_modal(const hdd_fe_model *m, const hdd_fe_options *opt, hdd_fe_modes **out, hdd_error *err);
void hdd_fe_modes_free(hdd_fe_modes *r);
size_t hdd_py_fe_model_nnodes(const hdd_fe_model *m);
long hdd_py_fe_model_node_id(const hdd_fe_model *m, size_t i);
void hdd_py_fe_set_cancel(hdd_fe_options *o, const volatile hdd_cancel_flag *cancel);

/* spindle (thesis chapter 4) */
typedef enum hdd_rotor_chain { HDD_ROTOR_WHIRL = 0, HDD_ROTOR_TORSION = 1 } hdd_rotor_chain;
typedef struct hdd_rotor_modes { size_t n; double *omega; double *freq_hz; double *shapes; double residual; ...; } hdd_rotor_modes;
typedef struct hdd_spindle_job hdd_spindle_job;
const hdd_key_spec *hdd_py_spindle_keys(size_t *n);
int hdd_spindle_job_create(const hdd_scenario *sc, hdd_spindle_job **out, hdd_error *err);
int hdd_spindle_job_run(hdd_spindle_job *job, hdd_error *err);
const hdd_rotor_modes *hdd_spindle_job_modes(const hdd_spindle_job *job, hdd_rotor_chain chain);
void hdd_spindle_job_free(hdd_spindle_job *job);

/* key tables of the commands (the layout comes from the real header) */
struct hdd_key_spec { const char *section; const char *key; ...; };

/* ---- servo (servo.h, servo_loop.h, dlti.h) ---- */
extern const hdd_key_spec hdd_servo_keys[];
extern const size_t hdd_servo_nkeys;
typedef enum hdd_servo_pos_unit { HDD_SERVO_UNIT_TRACK = 0, HDD_SERVO_UNIT_M = 1 } hdd_servo_pos_unit;
typedef enum hdd_servo_source { HDD_SERVO_SRC_RRO = 0, HDD_SERVO_SRC_FORCE, HDD_SERVO_SRC_FLUTTER,
                                HDD_SERVO_SRC_NOISE, HDD_SERVO_NSRC } hdd_servo_source;
typedef enum hdd_servo_models { HDD_SERVO_MODELS_NOMINAL = 0, HDD_SERVO_MODELS_ALL = 1 } hdd_servo_models;
typedef struct hdd_servo_modal { size_t nmodes; double kp; double delay_s; ...; } hdd_servo_modal;
typedef struct hdd_servo_plant_ops { const char *name; ...; } hdd_servo_plant_ops;
typedef struct hdd_servo_plant { const hdd_servo_plant_ops *ops; hdd_servo_modal modal; hdd_servo_pos_unit unit;
                                 int linear; ...; } hdd_servo_plant;
typedef struct hdd_servo_case { size_t index; size_t iF, iZ, iG, igain; size_t model; double loopgain; } hdd_servo_case;
typedef struct hdd_servo_timing { double rpm; size_t sectors; unsigned multirate; size_t revolutions; double skip_s; } hdd_servo_timing;
typedef struct hdd_servo_budget { double rpe_pp, nrpe_3sigma, tpe_pp, pes_3sigma; size_t revolutions; } hdd_servo_budget;
typedef struct hdd_crossover { double w; double mag_db; double phase_deg; double margin; int rising; ...; } hdd_crossover;
typedef struct hdd_margins { size_t ngain, nphase; hdd_crossover *gain; hdd_crossover *phase;
                             double gm_db, pm_deg, peak_s_db, peak_s_w; ...; } hdd_margins;
typedef struct hdd_servo_loop {
    double ts, tu; unsigned m; double loopgain;
    hdd_margins *margins; int stable; double pole_radius; double pole_re, pole_im;
    double nrpe3_lyap[...]; double nrpe3_spec[...]; double nrpe3_lyap_total, nrpe3_spec_total;
    ...;
} hdd_servo_loop;
typedef struct hdd_servo_loop_fr { size_t n; double *freq_hz;
    double _Complex *plant, *controller, *open_loop, *sens, *comp; ...; } hdd_servo_loop_fr;
typedef struct hdd_servo_case_view {
    hdd_servo_case cs; int stable; double rho, pole_re, pole_im; hdd_servo_budget total; int have_parts;
    hdd_servo_budget part[...]; const hdd_servo_loop *loop; const hdd_servo_loop *loop_free; ...;
} hdd_servo_case_view;
typedef struct hdd_servo_pes_view {
    size_t index; size_t n, nu; const double *pes; const double *u; const double *y; const double *rpe;
    const double *src[...]; double unit_m; ...;
} hdd_servo_pes_view;
typedef struct hdd_servo_job hdd_servo_job;
const char *hdd_servo_pivot_default_scenario(void);
const char *hdd_servo_source_name(hdd_servo_source s);
double hdd_servo_ts(const hdd_servo_timing *t);
int hdd_servo_job_create(const hdd_scenario *sc, hdd_servo_models models, hdd_servo_job **out, hdd_error *err);
void hdd_servo_job_set_cancel(hdd_servo_job *job, const volatile hdd_cancel_flag *cancel);
int hdd_servo_job_run(hdd_servo_job *job, int threads, hdd_error *err);
void hdd_servo_job_free(hdd_servo_job *job);
const hdd_servo_plant *hdd_servo_job_plant(const hdd_servo_job *job);
const hdd_servo_timing *hdd_servo_job_timing(const hdd_servo_job *job);
double hdd_servo_job_track_pitch(const hdd_servo_job *job);
size_t hdd_servo_job_ncases(const hdd_servo_job *job);
size_t hdd_servo_job_skip(const hdd_servo_job *job);
int hdd_servo_job_case(const hdd_servo_job *job, size_t i, hdd_servo_case_view *out);
int hdd_servo_job_pes(const hdd_servo_job *job, hdd_servo_pes_view *out);
int hdd_servo_job_freqresp(const hdd_servo_job *job, size_t i, int free_regime, hdd_servo_loop_fr **out, hdd_error *err);
void hdd_servo_loop_fr_free(hdd_servo_loop_fr *fr);

/* ---- rotor (rotordyn.h) ---- */
extern const hdd_key_spec hdd_rotordyn_keys[];
extern const size_t hdd_rotordyn_nkeys;
typedef struct hdd_rotordyn_model { size_t nnodes; double *z; ...; } hdd_rotordyn_model;
typedef struct hdd_rd_modes {
    size_t nmodes; size_t ndof; double omega; double *s_re, *s_im; double *wn, *wd; double *zeta; double *logdec;
    int *whirl; double *shape_re, *shape_im; double residual; ...;
} hdd_rd_modes;
typedef struct hdd_rd_campbell { size_t nspeeds; hdd_rd_modes *at; size_t *branch; size_t nmodes; size_t nbranches;
                                 double mac_min; ...; } hdd_rd_campbell;
typedef struct hdd_rd_critical { size_t branch; int whirl; double harmonic; double omega; ...; } hdd_rd_critical;
typedef struct hdd_rd_results {
    size_t refine; double operating; double zeta_tol; int unstable; double onset; size_t onset_branch;
    double max_residual; size_t nresp, ndof; const double *resp_speeds; const double *resp_re, *resp_im;
    int torsion; const double *chain_hz[2]; size_t nchain[2]; ...;
} hdd_rd_results;
typedef struct hdd_rotordyn_job hdd_rotordyn_job;
typedef enum hdd_rd_whirl { HDD_RD_FORWARD = 0, HDD_RD_BACKWARD = 1, HDD_RD_MIXED = 2 } hdd_rd_whirl;
const char *hdd_rotordyn_whirl_name(hdd_rd_whirl w);
int hdd_rotordyn_orbit(double Ure, double Uim, double Vre, double Vim, double *major, double *minor);
int hdd_scenario_create_families(const hdd_key_spec *specs, size_t n, const char *path, const char *text,
                                 const char *const *sets, size_t nsets, hdd_scenario **out, hdd_error *err);
int hdd_rotordyn_job_create(const hdd_scenario *sc, hdd_rotordyn_job **out, hdd_error *err);
int hdd_rotordyn_job_run(hdd_rotordyn_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
void hdd_rotordyn_job_free(hdd_rotordyn_job *job);
const hdd_rotordyn_model *hdd_rotordyn_job_model(const hdd_rotordyn_job *job);
const hdd_rd_campbell *hdd_rotordyn_job_campbell(const hdd_rotordyn_job *job);
const hdd_rd_critical *hdd_rotordyn_job_criticals(const hdd_rotordyn_job *job, size_t *n);
int hdd_rotordyn_job_results(const hdd_rotordyn_job *job, hdd_rd_results *out);
const char *hdd_rotordyn_default_text(void);
extern const char *const hdd_rotordyn_default_name;
double hdd_rotordyn_model_mass(const hdd_rotordyn_model *m);

/* ---- output sets (io.h): the functions' out= ---- */
typedef struct hdd_outset hdd_outset;
int hdd_outset_create(const char *dir, hdd_outset **out, hdd_error *err);
int hdd_outset_commit(hdd_outset *os, hdd_error *err);
void hdd_outset_free(hdd_outset *os);
int hdd_servo_job_write(const hdd_servo_job *job, hdd_outset *os, hdd_error *err);
int hdd_rotordyn_job_write(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err);

/* ---- experimental modal analysis (frf.h, ema.h) ---- */
typedef struct hdd_dof { long node; int dir; } hdd_dof;
void hdd_dof_format(const hdd_dof *d, char *buf, size_t len);
typedef struct hdd_frf_set {
    size_t nf, nresp, nref; size_t navg; double *freq_hz; char **resp_name, **ref_name;
    int *resp_has_dof, *ref_has_dof; hdd_dof *resp_dof, *ref_dof;
    double _Complex *H; double *coh; double _Complex *Gxx; double _Complex *Gxy; double *Gyy;
    double exp_tau_s; size_t rejected_hits; size_t skipped_hits; ...;
} hdd_frf_set;
void hdd_frf_set_label(const hdd_frf_set *f, int ref, size_t k, char *buf, size_t len);
extern const hdd_key_spec hdd_frf_keys[];
extern const size_t hdd_frf_nkeys;
typedef struct hdd_frf_job hdd_frf_job;
int hdd_frf_job_create(const hdd_scenario *sc, const char *data_path, const char *const *refs, size_t nrefs,
                       hdd_frf_job **out, hdd_error *err);
int hdd_frf_job_run(hdd_frf_job *job, hdd_error *err);
int hdd_frf_job_write(const hdd_frf_job *job, hdd_outset *os, hdd_error *err);
const hdd_frf_set *hdd_frf_job_result(const hdd_frf_job *job);
void hdd_frf_job_free(hdd_frf_job *job);

typedef enum hdd_ema_stab_label { HDD_EMA_NEW = 0, HDD_EMA_FREQ, HDD_EMA_FREQ_DAMP, HDD_EMA_FREQ_VEC, HDD_EMA_STABLE } hdd_ema_stab_label;
typedef struct hdd_ema_pole { size_t order; double freq_hz, damping; hdd_ema_stab_label label; int physical; long cluster; ...; } hdd_ema_pole;
typedef struct hdd_ema_result {
    size_t npoles, nref; hdd_ema_pole *poles; size_t norders; size_t rank_deficient;
    size_t nmodes, ndof; double *freq_hz, *damping; double _Complex *lambda; double _Complex *shape;
    size_t *cluster_size; int mass_normalised; double _Complex *residue; double *lower, *upper;
    size_t nf; double *freq_fit_hz; double _Complex *H_synth; double *frac; double *rel_error; size_t line0;
    ...;
} hdd_ema_result;
extern const hdd_key_spec hdd_identify_keys[];
extern const size_t hdd_identify_nkeys;
typedef struct hdd_identify_job hdd_identify_job;
int hdd_identify_job_create(const hdd_scenario *sc, const char *frf_path, hdd_identify_job **out, hdd_error *err);
int hdd_identify_job_create_set(const hdd_scenario *sc, const hdd_frf_set *frf, const char *name,
                                hdd_identify_job **out, hdd_error *err);
const hdd_frf_set *hdd_identify_job_frf(const hdd_identify_job *job);
int hdd_identify_job_run(hdd_identify_job *job, hdd_error *err);
int hdd_identify_job_write(const hdd_identify_job *job, hdd_outset *os, hdd_error *err);
const hdd_ema_result *hdd_identify_job_result(const hdd_identify_job *job);
void hdd_identify_job_free(hdd_identify_job *job);

typedef struct hdd_mode_set { size_t nmodes, ndof; double *freq_hz; hdd_dof *dof; double _Complex *shape; ...; } hdd_mode_set;
typedef struct hdd_correlation {
    size_t na, nb, ndof; hdd_dof *dof; double *mac; size_t npairs; size_t *pa, *pb;
    double *pair_mac, *freq_diff_pct; double *comac; ...;
} hdd_correlation;
extern const hdd_key_spec hdd_correlate_keys[];
extern const size_t hdd_correlate_nkeys;
typedef struct hdd_correlate_job hdd_correlate_job;
int hdd_correlate_job_create(const hdd_scenario *sc, const char *path_a, const char *path_b, hdd_correlate_job **out,
                             hdd_error *err);
int hdd_correlate_job_run(hdd_correlate_job *job, hdd_error *err);
int hdd_correlate_job_write(const hdd_correlate_job *job, hdd_outset *os, hdd_error *err);
const hdd_correlation *hdd_correlate_job_result(const hdd_correlate_job *job);
const hdd_mode_set *hdd_correlate_job_modes(const hdd_correlate_job *job, int b);
void hdd_correlate_job_free(hdd_correlate_job *job);

/* ---- model updating (update.h) ---- */
typedef struct hdd_update_param { char name[...]; double lo, hi; double start; ...; } hdd_update_param;
typedef struct hdd_update_state { double *p; double *f_fe; size_t *fe_mode; double *mac; double cost; double freq_rms;
                                  double *sens; ...; } hdd_update_state;
typedef struct hdd_update_result {
    size_t nparam, npairs; size_t *target_mode; double *f_target; int shapes; size_t ncommon;
    hdd_update_state start, final; size_t iterations, evaluations; double *history; int at_bound;
    char stop[...]; char method[...]; ...;
} hdd_update_result;
extern const hdd_key_spec hdd_update_keys[];
extern const size_t hdd_update_nkeys;
typedef struct hdd_update_job hdd_update_job;
int hdd_update_job_create(const hdd_scenario *sc, const char *deck, const char *target, const char *const *specs,
                          size_t nspecs, hdd_update_job **out, hdd_error *err);
void hdd_update_job_set_cancel(hdd_update_job *job, const volatile hdd_cancel_flag *cancel);
int hdd_update_job_run(hdd_update_job *job, hdd_error *err);
int hdd_update_job_write(const hdd_update_job *job, hdd_outset *os, hdd_error *err);
const hdd_update_result *hdd_update_job_result(const hdd_update_job *job);
const hdd_update_param *hdd_update_job_params(const hdd_update_job *job, size_t *n);
void hdd_update_job_free(hdd_update_job *job);
int hdd_update_job_write_deck(const hdd_update_job *job, FILE *f, hdd_error *err);
/* libc, for the text of the updated deck */
FILE *open_memstream(char **ptr, size_t *sizeloc);
int fclose(FILE *f);
void free(void *p);

/* ---- sweep (sweep.h) ---- */
typedef enum hdd_sweep_metric_kind { HDD_METRIC_REAL = 0, HDD_METRIC_INT, HDD_METRIC_CATEGORY } hdd_sweep_metric_kind;
typedef struct hdd_sweep_metric { const char *name; hdd_sweep_metric_kind kind; const char *const *categories;
                                  size_t ncategories; ...; } hdd_sweep_metric;
typedef struct hdd_sweep_model { const char *name; const hdd_sweep_metric *metrics; size_t nmetrics; ...; } hdd_sweep_model;
typedef struct hdd_sweep_results { size_t npoints, nmetrics; double *metrics; int *status; unsigned char *done; ...; } hdd_sweep_results;
typedef struct hdd_sweep_plan hdd_sweep_plan;
size_t hdd_sweep_plan_npoints(const hdd_sweep_plan *p);
size_t hdd_sweep_plan_nparams(const hdd_sweep_plan *p);
const char *hdd_sweep_plan_key(const hdd_sweep_plan *p, size_t j);
double hdd_sweep_plan_value(const hdd_sweep_plan *p, size_t index, size_t j);
typedef enum hdd_sweep_kind { HDD_SWEEP_LIST, HDD_SWEEP_LIN, HDD_SWEEP_LOG, ... } hdd_sweep_kind;
hdd_sweep_kind hdd_sweep_plan_kind(const hdd_sweep_plan *p, size_t j);
size_t hdd_sweep_plan_grid_n(const hdd_sweep_plan *p, size_t j);
double hdd_sweep_plan_grid_value(const hdd_sweep_plan *p, size_t j, size_t i);
size_t hdd_sweep_plan_grid_index(const hdd_sweep_plan *p, size_t index, size_t j);
void hdd_sweep_plan_text(const hdd_sweep_plan *p, size_t index, size_t j, char *buf, size_t len);
typedef struct hdd_sweep_comm hdd_sweep_comm;
typedef struct hdd_sweep_job_opts {
    const char *const *params; size_t nparams; size_t samples; uint64_t seed; int threads; const char *plots;
    const char *dir; int resume; double sync_interval; const hdd_sweep_comm *comm; ...;
} hdd_sweep_job_opts;
void hdd_sweep_job_opts_default(hdd_sweep_job_opts *o);
typedef void (*hdd_sweep_progress_fn)(void *ud, size_t done, size_t total);
typedef struct hdd_sweep_job hdd_sweep_job;
int hdd_sweep_job_create(const char *file, const char *const *sets, size_t nsets, const hdd_sweep_job_opts *o,
                         hdd_sweep_job **out, hdd_error *err);
int hdd_sweep_job_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                              const hdd_sweep_job_opts *o, hdd_sweep_job **out, hdd_error *err);
int hdd_sweep_job_run(hdd_sweep_job *job, const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress,
                      void *progress_ud, hdd_error *err);
int hdd_sweep_job_write(const hdd_sweep_job *job, hdd_outset *os, hdd_error *err);
const hdd_sweep_plan *hdd_sweep_job_plan(const hdd_sweep_job *job);
const hdd_sweep_model *hdd_sweep_job_model(const hdd_sweep_job *job);
const hdd_sweep_results *hdd_sweep_job_results(const hdd_sweep_job *job);
size_t hdd_sweep_job_npoints(const hdd_sweep_job *job);
size_t hdd_sweep_job_resumed(const hdd_sweep_job *job);
size_t hdd_sweep_job_nfailed(const hdd_sweep_job *job);
const hdd_error *hdd_sweep_job_point_error(const hdd_sweep_job *job);
size_t hdd_sweep_job_notes(const hdd_sweep_job *job, const char *const **notes);
size_t hdd_sweep_job_warnings(const hdd_sweep_job *job, const char *const **w);
void hdd_sweep_job_free(hdd_sweep_job *job);
extern "Python" void hdd_py_sweep_progress(void *ud, size_t done, size_t total);

/* ---- stability (stability.h) ---- */
typedef struct hdd_stability_mode { double re, im; double freq_hz; double damped_freq_hz; double damping_ratio; } hdd_stability_mode;
typedef struct hdd_floquet_result {
    size_t period_rev; int detected; double tau0, z0[4]; double monodromy[16]; double mult_re[4], mult_im[4];
    double max_modulus; int stable; size_t transitions; int iterations; double residual;
} hdd_floquet_result;
#define HDD_STABILITY_ALL ...
typedef struct hdd_stability_job_opts {
    unsigned parts; const char *map_x, *map_y, *bif, *vmap_x, *vmap_y; double bif_transient_revs; size_t bif_samples;
    double orbit_transient_revs; size_t orbit_max_period; int threads;
} hdd_stability_job_opts;
typedef struct hdd_stability_job hdd_stability_job;
void hdd_stability_job_opts_default(hdd_stability_job_opts *o);
int hdd_stability_parts_parse(const char *list, unsigned *parts, hdd_error *err);
int hdd_stability_job_create(const char *file, const char *const *sets, size_t nsets, const hdd_stability_job_opts *o,
                             hdd_stability_job **out, hdd_error *err);
int hdd_stability_job_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                                  const hdd_stability_job_opts *o, hdd_stability_job **out, hdd_error *err);
int hdd_stability_job_run(hdd_stability_job *job, const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress,
                          void *progress_ud, hdd_error *err);
int hdd_stability_job_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err);
double hdd_stability_least_damping(const hdd_stability_mode m[4]);
int hdd_stability_modes(const hdd_actuator_params *p, int side, hdd_stability_mode m[4], hdd_error *err);
const hdd_stability_mode *hdd_stability_job_modes(const hdd_stability_job *job, int side);
const hdd_sweep_plan *hdd_stability_job_map(const hdd_stability_job *job, const double **least);
const hdd_sweep_plan *hdd_stability_job_bifurcation(const hdd_stability_job *job, size_t *nsamples, const double **Yp,
                                                    const double **Eh, const int **status);
const hdd_sweep_plan *hdd_stability_job_vibration_map(const hdd_stability_job *job, const double **type,
                                                      const hdd_sweep_results **res, const hdd_sweep_model **model);
const hdd_floquet_result *hdd_stability_job_orbit(const hdd_stability_job *job);
int hdd_stability_job_orbit_failed(const hdd_stability_job *job);
size_t hdd_stability_job_notes(const hdd_stability_job *job, const char *const **notes);
size_t hdd_stability_job_warnings(const hdd_stability_job *job, const char *const **w);
void hdd_stability_job_free(hdd_stability_job *job);
extern "Python" void hdd_py_stability_progress(void *ud, size_t done, size_t total);
