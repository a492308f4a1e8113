# sweep_resume.sh: SIGKILL in the middle of a sweep, then --resume: no point lost or
# repeated, and results.csv byte-identical to an uninterrupted run. --resume on another
# sweep: exit 2 and nothing touched. A fresh start over an unfinished sweep is refused.
# Under memcheck (400 points x 40 revolutions five times would take tens of minutes) the sweep
# is 24 points x 6 revolutions and the kills come after 4 and 2 points: a point then takes
# about a second under valgrind, so the kill still lands midway; no plots (PLplot under valgrind
# costs more than the points; sweep_threads.sh memchecks the sweep's plots).
source "$(dirname "$0")/lib/common.bash"
NR=40 NE=10 REVS=40 KILL_AT=40 INT_AT=20 TTY_N=30 WAIT=400
PLOT=()
if memcheck; then NR=6 NE=4 REVS=6 KILL_AT=4 INT_AT=2 TTY_N=4 WAIT=12000 PLOT=(--plot none); fi
NP=$((NR * NE))
P=(--param bearing.R=log:1e-4:1e-1:$NR --param servo.eta2=lin:4:7:$NE --set solver.revolutions=$REVS "${PLOT[@]}" --quiet)
"$HDDYN" sweep "${P[@]}" -j 2 --out "$T/full" || fail "uninterrupted sweep"
rec=$(( 24 + 8 * ( $(head -1 "$T/full/results.csv" | tr ',' '\n' | wc -l) - 4 ) ))
"$HDDYN" sweep "${P[@]}" -j 2 --out "$T/k" --sync-interval 0 &
pid=$!
# wait until some but not all points are in the journal, then kill without warning
for _ in $(seq 1 $WAIT); do
  n=$(cat "$T"/k/journal.* 2>/dev/null | wc -c)
  [ "$n" -gt $(( 32 + KILL_AT * rec )) ] && break
  sleep 0.01
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
done_before=$(( ( $(cat "$T"/k/journal.* | wc -c) - 32 ) / rec ))
if [ -e "$T/k/results.csv" ]; then fail "killed sweep finished before the kill (make it longer)"; fi
[ "$done_before" -gt 0 ] && [ "$done_before" -lt $NP ] && ok "killed after $done_before of $NP points" || fail "kill at $done_before"
"$HDDYN" sweep "${P[@]}" -j 2 --out "$T/k" 2>"$T/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "unfinished sweep" "$T/err"; then ok "fresh start over an unfinished sweep refused"
else fail "fresh start over an unfinished sweep: exit $rc, $(cat "$T/err")"; fi
"$HDDYN" sweep "${P[@]}" -j 1 --out "$T/k" --resume || fail "resume"
cmp -s "$T/full/results.csv" "$T/k/results.csv" && ok "resumed results.csv == uninterrupted" || fail "resumed results differ"
total=$(( ( $(cat "$T"/k/journal.* | wc -c) - 32 ) / rec ))
[ "$total" -eq $NP ] && ok "journal holds each of the $NP points once" || fail "journal holds $total records"
# --resume with different settings: refused, nothing touched
sum_before=$(cd "$T/k" && cat sweep.json results.csv journal.* | md5sum)
err=$("$HDDYN" sweep --param bearing.R=log:1e-4:1e-1:$((NR + 1)) --param servo.eta2=lin:4:7:$NE --set solver.revolutions=$REVS \
  --out "$T/k" --resume 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] && ok "resume of another sweep: exit 2 ($err)" || fail "resume of another sweep: exit $rc"
case "$err" in *"different sweep"*) ok "message names it";; *) fail "message: $err";; esac
sum_after=$(cd "$T/k" && cat sweep.json results.csv journal.* | md5sum)
[ "$sum_before" = "$sum_after" ] && ok "nothing touched" || fail "the directory changed"
# Ctrl-C (SIGINT): the points in flight finish, exit 1 with a hint, and --resume completes
"$HDDYN" sweep "${P[@]}" -j 2 --out "$T/int" 2>"$T/int.err" &
pid=$!
for _ in $(seq 1 $WAIT); do
  n=$(cat "$T"/int/journal.* 2>/dev/null | wc -c)
  [ "$n" -gt $(( 32 + INT_AT * rec )) ] && break
  sleep 0.01
done
kill -INT $pid; wait $pid; rc=$?
[ $rc -eq 1 ] && grep -q "interrupted.*--resume" "$T/int.err" && ok "SIGINT: exit 1 with a hint to resume" \
  || fail "SIGINT: exit $rc, $(cat "$T/int.err")"
[ ! -e "$T/int/results.csv" ] && ok "no results.csv from an interrupted sweep" || fail "interrupted sweep wrote results.csv"
"$HDDYN" sweep "${P[@]}" -j 2 --out "$T/int" --resume && cmp -s "$T/full/results.csv" "$T/int/results.csv" \
  && ok "resumed after SIGINT == uninterrupted" || fail "resume after SIGINT"
# progress on a terminal (script(1) provides one): points done of the total, rate, time left
if command -v script >/dev/null; then
  script -qec "$HDDYN sweep --param bearing.R=log:1e-4:1e-1:$TTY_N --set solver.revolutions=$REVS ${PLOT[*]} -j 1 --out $T/tty" /dev/null >"$T/tty.out" 2>&1
  grep -q "of $TTY_N points.*points/s.*left" "$T/tty.out" && ok "progress shown on a terminal" || fail "no progress on a terminal: $(cat "$T/tty.out")"
  "$HDDYN" sweep --param bearing.R=log:1e-4:1e-1:$TTY_N --set solver.revolutions=$REVS "${PLOT[@]}" -j 1 --out "$T/notty" 2>"$T/notty.err" >/dev/null
  [ ! -s "$T/notty.err" ] && ok "silent when stderr is not a terminal" || fail "stderr not empty: $(cat "$T/notty.err")"
fi
finish
