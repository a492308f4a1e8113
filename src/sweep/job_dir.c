/* job_dir.c: the resume policy of a sweep's output directory (docs/sweep.md). DIR/sweep.json
 * records the sweep's identity and DIR/journal.<rank> every finished point. The decision
 * between a fresh start and a resume is made before anything in DIR is touched: a resume
 * needs the same identity (HDD_EPARSE otherwise), and a fresh start into a directory that
 * holds an unfinished sweep (a manifest without results.csv) is refused (HDD_EUSAGE), so that
 * a forgotten --resume cannot throw hours of work away. Under several ranks every rank
 * decides on what it sees and the ranks agree (a fresh start only when every rank sees
 * one); rank 0 writes the manifest first, and a rank on a host that does not share DIR writes
 * its own. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "job_internal.h"

static int file_exists(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, F_OK) == 0;
}

/* Fresh start or resume, on what this rank sees; touches nothing. */
static int decide(const char *dir, const char *identity, int resume, int *fresh, hdd_error *err)
{
    int present = 0;
    *fresh = 1;
    int rc = hdd_sweep_manifest_check(dir, identity, &present, err);
    if (resume) {
        if (rc) return rc; /* a different sweep, or not a manifest: touch nothing */
        *fresh = !present;
        return HDD_OK;
    }
    if ((rc == HDD_OK || rc == HDD_EPARSE) && present && !file_exists(dir, "results.csv")) {
        int same = rc == HDD_OK;
        hdd_error_dismiss(err);
        return hdd_error_set(err, HDD_EUSAGE, dir, 0,
                             "holds an unfinished sweep%s: %s, or remove %s/sweep.json and %s/journal.* to start over",
                             same ? "" : " with other settings",
                             same ? "continue it with --resume" : "choose another --out", dir, dir);
    }
    hdd_error_dismiss(err);
    return HDD_OK;
}

/* A fresh start: the old journals and (rank 0) the old results go. */
static int clear_old(const hdd_sweep_job *job, hdd_error *err)
{
    int rc = hdd_sweep_journal_remove_all(job->dir, err);
    if (!rc && job->comm.rank == 0) {
        char path[4096];
        snprintf(path, sizeof path, "%s/results.csv", job->dir);
        if (unlink(path) != 0 && errno != ENOENT)
            rc = hdd_error_set(err, HDD_EIO, path, 0, "cannot remove the old results: %s", strerror(errno));
    }
    return rc;
}

/* Rank 0 writes the manifest first; a rank on a host that does not share DIR writes its own. */
static int write_manifest(const hdd_sweep_job *job, int rc, hdd_error *err)
{
    size_t npoints = hdd_sweep_plan_npoints(job->plan);
    int lead = job->comm.rank == 0;
    if (!rc && lead) rc = hdd_sweep_manifest_write(job->dir, job->identity, npoints, err);
    if (job->comm.size > 1) job->comm.barrier(job->comm.ctx);
    if (!rc && !lead && !file_exists(job->dir, "sweep.json"))
        rc = hdd_sweep_manifest_write(job->dir, job->identity, npoints, err);
    return rc;
}

int sj_dir_prepare(hdd_sweep_job *job, hdd_error *err)
{
    int fresh = 1;
    int rc = decide(job->dir, job->identity, job->resume, &fresh, err);
    int any = sj_all_status(job, rc);
    if (any) return any;
    int f = fresh; /* every rank must agree whether this is a fresh start */
    if (job->comm.size > 1 && (rc = job->comm.min_int(job->comm.ctx, &f, 1)))
        return hdd_error_set(err, rc, NULL, 0, "sweep: the ranks could not agree on a fresh start");
    fresh = f ? 1 : 0;
    rc = hdd_io_mkdir_p(job->dir, NULL, err);
    if (!rc && fresh) rc = clear_old(job, err);
    rc = write_manifest(job, rc, err);
    size_t loaded = 0;
    if (!rc && !fresh) rc = hdd_sweep_journal_load_dir(job->dir, job->fingerprint, job->res, &loaded, err);
    return sj_all_status(job, rc);
}
