/* fe_inp.h: reader of Abaqus/CalculiX input decks (.inp) into an hdd_fe_model (fe.h).
 *
 * The subset read is documented keyword by keyword in docs/modal.md: *HEADING, *NODE,
 * *ELEMENT (B31, S3, S4, S4R, MASS, ROTARYI, SPRING1, SPRING2; Gmsh's CPS3/CPS4 read as
 * S3/S4 and its T3D2 edge elements skipped), *NSET (GENERATE, ELSET=), *ELSET (GENERATE), *MATERIAL, *ELASTIC,
 * *DENSITY, *BEAM SECTION (RECT, CIRC, PIPE, BOX, orientation line), *SHELL SECTION, *MASS,
 * *ROTARY INERTIA, *SPRING, *BOUNDARY (node or set, DOF range, ENCASTRE, PINNED, XSYMM...),
 * *STEP, *FREQUENCY, *END STEP, *INCLUDE. Output requests (*NODE FILE, *EL FILE, *NODE PRINT,
 * *EL PRINT, *NODE OUTPUT, *ELEMENT OUTPUT, *OUTPUT) are accepted and ignored with a note.
 * Any other keyword, and any parameter a keyword does not know, is an error at its line.
 */
#ifndef HDDYN_FE_INP_H
#define HDDYN_FE_INP_H

#include <stddef.h>

#include "hddyn/core.h"
#include "hddyn/fe.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Remarks the reader makes about a deck that it read successfully ("arm.inp:40: *NODE FILE
 * (an output request) ignored"). At most HDD_FE_INP_NOTES_MAX are kept; `dropped` counts
 * the rest. */
#define HDD_FE_INP_NOTES_MAX 32
typedef struct hdd_fe_inp_notes {
    char *text[HDD_FE_INP_NOTES_MAX];
    size_t n;
    size_t dropped;
    hdd_allocator alloc; /* the allocator its texts came from (set by the library; read-only) */
} hdd_fe_inp_notes;

/* Reads the deck at path (and everything it includes), builds a model and validates it
 * (hdd_fe_model_validate). *out receives the model, from err's allocator as the reading's
 * temporaries (the caller frees it with hdd_fe_model_free); notes may be NULL, else it is
 * filled, its texts from err's allocator too (free with hdd_fe_inp_notes_free). Codes: HDD_EPARSE for every fault of the deck (syntax, unknown
 * keyword or parameter, malformed number, id out of range, duplicate id, missing node /
 * material / section / set / include, non-positive thickness, area, density, length...)
 * with file:line in err; HDD_ELIMIT for too many items; HDD_ENOMEM. On failure *out is NULL. */
int hdd_fe_inp_read(const char *path, hdd_fe_model **out, hdd_fe_inp_notes *notes, hdd_error *err);
/* The same on text in memory; `name` stands for the file name (and its directory is the
 * base of relative *INCLUDE paths). */
int hdd_fe_inp_read_string(const char *name, const char *text, hdd_fe_model **out, hdd_fe_inp_notes *notes,
                           hdd_error *err);
void hdd_fe_inp_notes_free(hdd_fe_inp_notes *notes);

#ifdef __cplusplus
}
#endif
#endif
