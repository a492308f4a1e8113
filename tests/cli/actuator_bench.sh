# actuator_bench.sh: `hddyn bench actuator --quick` runs and writes its results (a smoke test:
# benchmarks report timings, tests never assert them). Checks the accuracy columns only:
# exact is within 1e-10 of the reference, the fixed-step methods are not.
source "$(dirname "$0")/lib/common.bash"
"$HDDYN" bench actuator --quick --out "$T/b" > "$T/log" || { cat "$T/log"; fail "bench run"; finish; }
for f in work_precision.png work_precision.csv bench_actuator.json; do
  [ -s "$T/b/actuator/$f" ] && ok "wrote $f" || fail "missing $f"
done
awk -F, '$1=="exact" && ($4+0 > 1e-10 || $4=="nan") {bad=1} END {exit bad}' "$T/b/actuator/work_precision.csv" \
  && ok "exact errors <= 1e-10" || fail "exact error column"
awk -F, '$1=="thesis" && $4+0 < 1e-6 {bad=1} END {exit bad}' "$T/b/actuator/work_precision.csv" \
  && ok "thesis method errors are O(dt)" || fail "thesis error column"
[ "$(json_get "$T/b/actuator/bench_actuator.json" "j['exact_steps_per_s_history'] > 0 and j['quick']")" = True ] \
  && ok "bench_actuator.json" || fail "bench json"
expect_bad "unknown bench" "unknown benchmark 'nope'" -- "$HDDYN" bench nope --out "$T/out_bad"
# several names: an unknown one among known ones is refused before any benchmark runs
expect_bad "unknown among known" "unknown benchmark 'nope'" -- "$HDDYN" bench actuator nope --quick --out "$T/out_bad2"
[ ! -e "$T/out_bad2" ] && ok "nothing ran" || fail "a benchmark ran before the unknown name was refused"
finish
