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
finish
