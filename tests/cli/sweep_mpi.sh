# sweep_mpi.sh: mpirun -n 2 splits the points across two ranks and gathers one results.csv
# identical to the serial run; a sweep killed under one process is finished under MPI.
# Under memcheck every rank runs under valgrind (mpirun itself does not); Open MPI's runtime is
# not memcheck-clean, so its own allocations and messages are suppressed (tests/valgrind-mpi.supp
# and Debian's openmpi-valgrind.supp), never hddyn's.
source "$(dirname "$0")/lib/common.bash"
command -v mpirun >/dev/null || { echo "mpirun not installed"; exit 77; }
if memcheck; then
  HDD_MEMCHECK_SUPP="$SRC/tests/valgrind-mpi.supp"
  [ -f /usr/share/openmpi/openmpi-valgrind.supp ] && HDD_MEMCHECK_SUPP+=" /usr/share/openmpi/openmpi-valgrind.supp"
  export HDD_MEMCHECK_SUPP
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# Open MPI keeps allocations until exit that LeakSanitizer reports from unknown modules; the
# sweep's own memory handling is leak-checked by the serial tests.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
P=(--param bearing.R=log:1e-4:1e-1:7 --param servo.Omega2=lin:9:15:3 --set solver.revolutions=5 --set metrics.steady_revs=2 --quiet)
"$HDDYN" sweep "${P[@]}" -j 1 --out "$T/serial" || fail "serial"
mpirun --oversubscribe -n 2 "$HDDYN" sweep "${P[@]}" -j 1 --out "$T/mpi" || fail "mpirun -n 2"
cmp -s "$T/serial/results.csv" "$T/mpi/results.csv" && ok "mpirun -n 2: results.csv identical to serial" || fail "MPI results differ"
ls "$T/mpi" | grep -q '^journal.1$' && ok "rank 1 journaled its points" || fail "no journal.1"
# resume under MPI from a partial serial journal: cut the serial journal to 5 points
mkdir -p "$T/part" && cp "$T/serial/sweep.json" "$T/part/"
rec=$(( 24 + 8 * ( $(head -1 "$T/serial/results.csv" | tr ',' '\n' | wc -l) - 4 ) ))
head -c $(( 32 + 5 * rec )) "$T/serial/journal.0" >"$T/part/journal.0"
mpirun --oversubscribe -n 2 "$HDDYN" sweep "${P[@]}" -j 1 --out "$T/part" --resume || fail "MPI resume"
cmp -s "$T/serial/results.csv" "$T/part/results.csv" && ok "MPI resume of a serial sweep: identical" || fail "MPI resume differs"
total=$(( ( $(cat "$T"/part/journal.* | wc -c) - 64 ) / rec ))
[ "$total" -eq 21 ] && ok "21 points in the journals, none repeated" || fail "journals hold $total points"
# a rank that fails alone before the run (here a --set value only rank 1 gets; in practice a
# file or directory one host lacks) stops every rank at once instead of leaving rank 0 waiting
# in the run's first collective: both exit 2, rank 1 names itself, rank 0 says nothing ran
rc=0
timeout 300 mpirun --oversubscribe -n 2 sh -c 'r=1e-3; [ "${OMPI_COMM_WORLD_RANK:-0}" = 1 ] && r=-1
  exec "$0" sweep --param bearing.R=$r,2e-3 --set solver.revolutions=5 --set metrics.steady_revs=2 --quiet -j 1 --out "$1"' \
  "$HDDYN" "$T/alone" >"$T/alone.out" 2>&1 || rc=$?
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] && ok "one rank's bad input: mpirun exits $rc, no hang" \
  || fail "one rank's bad input: exit $rc ($(cat "$T/alone.out"))"
grep -q "hddyn sweep (rank 1 of 2): .*bearing.R" "$T/alone.out" && ok "rank 1 names itself and the bad value" \
  || fail "rank 1's message missing: $(cat "$T/alone.out")"
grep -q "another rank could not start (its message above); no point was run" "$T/alone.out" \
  && ok "rank 0 says that no point was run" || fail "rank 0's note missing: $(cat "$T/alone.out")"
[ ! -e "$T/alone/results.csv" ] && ok "no results.csv" || fail "results.csv written"
finish
