/* job_view.c: the `hddyn rotor` job's results beyond the Campbell diagram and the critical
 * speeds (stability onset, unbalance response, torsional and axial chains) as one view, for
 * programs (the Python package) that read results without the files. */
#include "job_internal.h"

int hdd_rotordyn_job_results(const hdd_rotordyn_job *job, hdd_rd_results *out)
{
    if (!job->camp) return HDD_EINVAL;
    *out = job->res;
    return HDD_OK;
}
