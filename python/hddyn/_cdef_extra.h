/* _cdef_extra.h: the only hand-written declarations of the cffi module (everything of libhddyn
 * comes from include/hddyn/*.h through _build.py). No hdd_ name but the package's own hdd_py_*
 * may be declared here (tests/python checks it). */

/* accessors defined in _build.py's PREAMBLE */
size_t hdd_py_fe_model_nnodes(const hdd_fe_model *m);
long hdd_py_fe_model_node_id(const hdd_fe_model *m, size_t i);
const hdd_key_spec *hdd_py_spindle_keys(size_t *n);

/* libc, for the text of the updated deck */
FILE *open_memstream(char **ptr, size_t *sizeloc);
int fclose(FILE *f);
void free(void *p);

/* the progress callbacks of the sweep and stability jobs (hdd_sweep_progress_fn) */
extern "Python" void hdd_py_sweep_progress(void *ud, size_t done, size_t total);
extern "Python" void hdd_py_stability_progress(void *ud, size_t done, size_t total);
