#!/usr/bin/env bash
# run-cli-test.sh SCRIPT: how ctest runs one tests/cli/*.sh (see tests/CMakeLists.txt).
# ctest sets HDDYN (the binary), SRC and TMPDIR_BASE. With HDD_MEMCHECK=1 in the environment
# (scripts/test's valgrind stage) HDDYN becomes tests/memcheck-hddyn, a one-word wrapper that
# runs the binary under valgrind memcheck and logs each process's errors to a file; the test
# fails when any log is non-empty, whatever the script itself concluded. A script that holds
# the marker line
#     # hardening: no-valgrind (reason)
# is skipped (exit 77) under memcheck; no test carries it now (tests shrink their runs under
# memcheck instead: docs/hardening.md).
set -u
script=$1
: "${HDDYN:?HDDYN not set}" "${SRC:?SRC not set}" "${TMPDIR_BASE:?TMPDIR_BASE not set}"
if [ "${HDD_MEMCHECK:-0}" != 1 ]; then exec bash "$script"; fi

if marker=$(grep -m1 '^# hardening: no-valgrind' "$script"); then
  echo "skipped under valgrind: ${marker#\# hardening: no-valgrind}"
  exit 77
fi
mkdir -p "$TMPDIR_BASE"
logs=$(mktemp -d "$TMPDIR_BASE/memcheck.XXXXXX")
export HDD_MEMCHECK_BIN="$HDDYN" HDD_MEMCHECK_LOGS="$logs"
export HDDYN="$SRC/tests/memcheck-hddyn"
bash "$script"
rc=$?
bad=0
for f in "$logs"/*.log; do
  [ -s "$f" ] || continue
  bad=$((bad + 1))
  echo "==== valgrind: $(basename "$f")" >&2
  cat "$f" >&2
done
n=$(find "$logs" -name '*.log' | wc -l)
if [ "$bad" -ne 0 ]; then
  echo "memcheck: $bad of $n hddyn processes reported errors or leaks" >&2
  rc=1
else
  echo "memcheck: $n hddyn processes, no errors, no leaks"
  rm -rf "$logs"
fi
exit $rc
