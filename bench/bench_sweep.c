/* bench_sweep.c: the sweep benchmark as a program of its own: runs `hddyn bench sweep`
 * (bench/harness/sweep.c: points/s per core for an R and a zeta sweep of 3000 points, the
 * 2-thread speed-up and efficiency, the 2-rank MPI speed-up; median of 3) with the results
 * in a temporary directory, and prints its table.
 * usage: bench_sweep [HDDYN] [--quick]   (HDDYN: argv, $HDDYN, or hddyn beside this program;
 * --points N of earlier versions is accepted and ignored: the size is the issue's, 3000) */
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

int main(int argc, char **argv)
{
    const char *hddyn = getenv("HDDYN");
    int quick = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--points") == 0 && i + 1 < argc)
            i++;
        else if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else
            hddyn = argv[i];
    }
    char beside[4096], self[4096];
    if (!hddyn) {
        snprintf(self, sizeof self, "%s", argv[0]);
        snprintf(beside, sizeof beside, "%s/hddyn", dirname(self));
        if (access(beside, X_OK) == 0) hddyn = beside;
    }
    if (!hddyn) {
        fprintf(stderr, "bench_sweep: hddyn not found (give its path or set HDDYN)\n");
        return 2;
    }
    char dir[] = "/tmp/bench_sweep.XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char cmd[12288];
    snprintf(cmd, sizeof cmd, "'%s' bench sweep %s--out '%s'", hddyn, quick ? "--quick " : "", dir);
    int st = system(cmd);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) return 1;
    return st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : 1;
}
