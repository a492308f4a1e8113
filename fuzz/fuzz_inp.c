/* fuzz_inp.c: the Abaqus/CalculiX .inp reader (lexer, keyword interpreter, model validation).
 * The deck is read from memory under a name in a directory that does not exist, so relative
 * *INCLUDEs fail cleanly. Faults must be well-formed errors with file:line (HDD_EPARSE,
 * HDD_ELIMIT); ids up to 10^12 and huge GENERATE ranges must be refused before allocating. */
#include "fuzz_common.h"
#include "hddyn/fe_inp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536) return 0;
    char *text = fuzz_text(data, size);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_fe_model *m = NULL;
    hdd_fe_inp_notes notes;
    memset(&notes, 0, sizeof notes);
    int rc = hdd_fe_inp_read_string("/nonexistent-hddyn-fuzz/fuzz.inp", text, &m, &notes, &err);
    fuzz_check_error(rc, &err);
    if (rc != HDD_OK && m) abort(); /* on failure *out is NULL */
    if (rc == HDD_OK && !m) abort();
    hdd_fe_model_free(m);
    hdd_fe_inp_notes_free(&notes);
    free(text);
    return 0;
}
