/* reproduce_pending.c: the parts of the report whose analyses have not landed yet. Each is
 * listed as missing with the issue that brings it; the functions move to their own files as
 * the analyses land. */
#include "reproduce_internal.h"

int hdd_repro_chapter3(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    (void)os;
    (void)err;
    hdd_report_section(r, "ch3", "Chapter 3: finite-element model of the swinging arm");
    hdd_report_missing(r, "the arm model drawing, Figs. 3.4-3.7 and Table 3.1 in both DOF cases",
                       "the finite-element modal analysis (issue 5) has not landed in this build");
    return HDD_OK;
}

int hdd_repro_beyond_stability(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    (void)os;
    (void)err;
    hdd_report_missing(r, "the bifurcation diagram against R and the servo stability map",
                       "sweeps and stability (issue 4) have not landed in this build");
    hdd_report_text(r, "The unbalance response against speed is in the Chapter 4 section.");
    return HDD_OK;
}
