# modal_bench.sh: `hddyn bench modal --quick` runs and writes its results (a smoke test:
# benchmarks report timings, tests never assert them). Checks the accuracy column only:
# on the 20 x 20 plate hddyn's first ten frequencies lie within 2 % of the Richardson limit
# of its 20 x 20 and 10 x 10 meshes (measured: 1.4 %), and ccx's (when installed) within 5 % (1.9 %).
# Under memcheck only the bench process itself runs under valgrind (its hddyn and ccx children do not).
source "$(dirname "$0")/lib/common.bash"
# a relative --out (ccx runs in the output directory; its log path once resolved from there)
(cd "$T" && "$HDDYN" bench modal --quick --out b > "$T/log" 2>&1) || { cat "$T/log"; fail "bench run"; finish; }
for f in plate.inp bench_modal.csv bench_modal.json hddyn/frequencies.csv; do
  [ -s "$T/b/modal/$f" ] && ok "wrote $f" || fail "missing $f"
done
awk -F, 'NR > 1 && ($4 + 0 > 2 || $4 + 0 < -2) {bad = 1} END {exit bad}' "$T/b/modal/bench_modal.csv" \
  && ok "hddyn within 2% of the converged values" || fail "hddyn error column"
if command -v ccx >/dev/null; then
  awk -F, 'NR > 1 && ($6 == "" || $6 + 0 > 5 || $6 + 0 < -5) {bad = 1} END {exit bad}' "$T/b/modal/bench_modal.csv" \
    && ok "ccx within 5% of the converged values" || fail "ccx error column"
fi
[ "$(json_get "$T/b/modal/bench_modal.json" "j['hddyn']['peak_rss_mb'] > 0 and j['quick']")" = True ] \
  && ok "bench_modal.json" || fail "bench json"
finish
