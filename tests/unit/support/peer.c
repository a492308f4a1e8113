/* peer.c: running the peer programs of tests/peer (peer.h). */
#include "peer.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>

static int have_octave(void)
{
    return system("octave --no-gui --norc -q --eval 'pkg load control' >/dev/null 2>&1") == 0;
}

void peer_octave(const char *script, char *dir, size_t len)
{
    if (!have_octave()) {
        print_message("octave with the control package not found: skipped\n");
        skip();
    }
    const char *src = getenv("HDD_SOURCE_DIR");
    if (!src) src = HDD_SOURCE_DIR;
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, len, "%s/hdd_peerXXXXXX", tmp ? tmp : "/tmp");
    assert_non_null(mkdtemp(dir));
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "octave --no-gui --norc -q '%s/tests/peer/%s' '%s' >'%s/octave.log' 2>&1", src, script,
             dir, dir);
    int rc = system(cmd);
    if (rc != 0) print_error("%s failed: see %s/octave.log\n", script, dir);
    assert_int_equal(rc, 0);
}
