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
