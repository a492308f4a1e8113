/* fe_write.h: output files of a finite-element modal analysis (fe.h): frequency table with
 * generalised and effective masses, summary JSON, mode shapes as VTK XML and CSV, and PNG
 * plots of mode shapes. docs/modal.md describes every column and key.
 *
 * The FILE-level writers take an open stream and write one file; hdd_fe_write_results()
 * writes the whole set through an hdd_outset, so that nothing is half-written. Results with
 * a non-finite number are refused (HDD_ENUMERIC) rather than printed. The writers read the
 * model's plain arrays only (nodes, elems, heading), never its private index. Their
 * temporaries come from err's allocator and are freed before they return (PLplot's and
 * jansson's own memory excepted: those libraries have process-wide allocators). */
#ifndef HDDYN_FE_WRITE_H
#define HDDYN_FE_WRITE_H

#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/fe.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The unit system of a deck. A deck has none of its own: its numbers are in whatever
 * consistent set the analyst chose (m-kg-s, mm-t-s, ...), and the frequencies are in Hz when
 * its time unit is the second (as in every system here). CONSISTENT (the default) labels
 * values "consistent units"; a named system labels them with its units. Labels only: no
 * value is converted. */
typedef enum hdd_fe_units {
    HDD_FE_UNITS_CONSISTENT = 0, /* "consistent": the deck's own consistent set, unnamed */
    HDD_FE_UNITS_SI = 1,         /* "SI": m, kg, s, N, Pa */
    HDD_FE_UNITS_MM_T_S = 2,     /* "mm-t-s": mm, tonne, s, N, MPa */
    HDD_FE_UNITS_IN_LBF_S = 3    /* "in-lbf-s": in, lbf s^2/in, s, lbf, psi */
} hdd_fe_units;

/* The labels of a unit system; every field is a short text ("kg", "mm", ...) or, for
 * CONSISTENT, "" (the caller then says "consistent units" once). */
typedef struct hdd_fe_unit_labels {
    const char *name;    /* "consistent", "SI", "mm-t-s", "in-lbf-s" */
    const char *length;  /* "m" */
    const char *mass;    /* "kg" */
    const char *inertia; /* "kg m^2" */
    const char *density; /* "kg/m^3" */
    const char *stress;  /* "Pa" */
} hdd_fe_unit_labels;

const hdd_fe_unit_labels *hdd_fe_units_labels(hdd_fe_units u);
/* Parses a system name (case-insensitive; "si", "mm-t-s", "in-lbf-s", "consistent"): 0, or
 * HDD_EINVAL with the accepted names in err. */
int hdd_fe_units_parse(const char *name, hdd_fe_units *u, hdd_error *err);

typedef struct hdd_fe_write_opts {
    const char *deck;     /* deck path, recorded in summary.json (may be NULL) */
    unsigned dof_mask;    /* DOFs kept (recorded; 0 = all) */
    size_t nplots;        /* plots of the first nplots modes (default 6; 0: none) */
    double plot_scale;    /* largest drawn displacement as a fraction of the model's size
                             (default 0.1) */
    int plot_width, plot_height; /* pixels (default 1200 x 600) */
    hdd_fe_units units;          /* labels of summary.json's "units" and the plot axes
                                    (default HDD_FE_UNITS_CONSISTENT) */
} hdd_fe_write_opts;

void hdd_fe_write_opts_default(hdd_fe_write_opts *o);

/* frequencies.csv: mode,freq_hz,rigid,gen_mass,partic_*,eff_mass_*,cum_frac_*,residual
 * (directions ux uy uz rx ry rz). A cumulative fraction whose total effective mass is zero
 * (a direction removed by --dofs or fully constrained) is left empty. */
int hdd_fe_write_frequencies_csv(FILE *f, const hdd_fe_modes *r, hdd_error *err);
/* mode_shapes.csv: mode,freq_hz,node,ux,uy,uz,rx,ry,rz, one row per mode and node. */
int hdd_fe_write_shapes_csv(FILE *f, const hdd_fe_model *m, const hdd_fe_modes *r, hdd_error *err);
/* nodes.csv: node,x_m,y_m,z_m, the node coordinates in the deck's length unit (m for an SI
 * deck), exact to the last bit (the positions of the servo's input and output DOFs). */
int hdd_fe_write_nodes_csv(FILE *f, const hdd_fe_model *m, hdd_error *err);
/* modes.vtu: VTK XML UnstructuredGrid (ASCII): the nodes, the elements as lines (B31,
 * SPRING2), triangles (S3), quads (S4, S4R) and vertices (MASS, ROTARYI, SPRING1); point
 * data node_id and one 3-vector of translations per mode; cell data element_id and
 * element_type (the hdd_fe_elem_type code); field data freq_hz. HDD_EINVAL when an element
 * names a node the model lacks. */
int hdd_fe_write_vtu(FILE *f, const hdd_fe_model *m, const hdd_fe_modes *r, hdd_error *err);
/* summary.json (jansson): model counts, total mass, centre of mass, reference point,
 * inertia about it, rigid-body mass matrix, solver, and the frequency table. */
int hdd_fe_write_summary_json(FILE *f, const hdd_fe_model *m, const hdd_fe_modes *r, const hdd_fe_write_opts *o,
                              hdd_error *err);
/* A PNG (or SVG, by extension of `format_hint`: NULL means PNG) of mode k (0-based):
 * deformed over undeformed mesh, in an oblique 3D view and projected on the model's main
 * plane. path may be a temporary name (hdd_outset_path). Not reentrant with other PLplot
 * users; calls are serialised by a mutex of this module. */
int hdd_fe_plot_mode(const char *path, const char *format_hint, const hdd_fe_model *m, const hdd_fe_modes *r,
                     size_t k, const hdd_fe_write_opts *o, hdd_error *err);

/* Writes frequencies.csv, mode_shapes.csv, nodes.csv, modes.vtu, summary.json and mode_K.png
 * (K = 1 .. min(nplots, nmodes)) into os; commit is left to the caller. */
int hdd_fe_write_results(hdd_outset *os, const hdd_fe_model *m, const hdd_fe_modes *r, const hdd_fe_write_opts *o,
                         hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
