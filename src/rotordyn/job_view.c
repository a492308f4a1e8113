/* job_view.c: the `hddyn rotor` job's results beyond the Campbell diagram and the critical
 * speeds (stability onset, unbalance response, torsional and axial chains) as one view, for
 * programs (the Python package) that read results without the files. */
#include "job_internal.h"

int hdd_rotordyn_job_results(const hdd_rotordyn_job *job, hdd_rd_results *out)
{
    if (!job->camp) return HDD_EINVAL;
    out->refine = job->refine;
    out->operating = job->operating;
    out->zeta_tol = job->zeta_tol;
    out->unstable = job->unstable;
    out->onset = job->onset;
    out->onset_branch = job->onset_branch;
    out->max_residual = job->max_residual;
    out->nresp = job->resp_re ? job->nresp : 0;
    out->ndof = HDD_RD_NDOF_NODE * job->model->nnodes;
    out->resp_speeds = job->rspeeds;
    out->resp_re = job->resp_re;
    out->resp_im = job->resp_im;
    out->torsion = job->torsion;
    for (int q = 0; q < 2; q++) {
        out->chain_hz[q] = job->torsion ? job->chain_hz[q] : NULL;
        out->nchain[q] = job->torsion ? job->nchain[q] : 0;
    }
    return HDD_OK;
}
