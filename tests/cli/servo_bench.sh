# servo_bench.sh: `hddyn bench servo --quick` runs and writes its figures (a smoke test: the
# timings are reported, never asserted). The numpy peer is an independent implementation of the
# same loop (whole-plant expm, scipy tf2ss): its PES must equal hddyn's to round-off. The whole
# `hddyn servo --models all` analysis and the frequency domain alone are timed too, and the pivot
# plant's runs behind the cost-per-transition fit are listed.
source "$(dirname "$0")/lib/common.bash"
"$HDDYN" bench servo --quick --out "$T/b" > "$T/log" 2>&1 || { cat "$T/log"; fail "bench run"; finish; }
J="$T/b/servo/bench_servo.json"
[ -s "$J" ] && ok "wrote bench_servo.json" || { fail "missing bench_servo.json"; finish; }
[ "$(json_get "$J" "j['quick'] and j['cases'] == 30 and j['cpu_s_per_case'] > 0 and j['cases_2_threads_wall_s']['best'] > 0")" = True ] \
  && ok "timings present" || fail "timings in bench_servo.json"
if [ "$(json_get "$J" "j['peer']")" = True ]; then
  [ "$(json_get "$J" "j['peer_pes_rel_diff'] is not None and j['peer_pes_rel_diff'] < 1e-10 and j['peer_ratio_per_case'] > 0")" = True ] \
    && ok "numpy peer PES equals hddyn's ($(json_get "$J" "j['peer_pes_rel_diff']"))" || fail "peer: $(cat "$J")"
fi
[ "$(json_get "$J" "j['pivot']['linear_ns_per_sample'] > 0 and 'ns_per_sample' in j['pivot'] and 'ns_per_transition' in j['pivot']")" = True ] \
  && ok "pivot plant's cost per sample and per transition reported" || fail "pivot figures: $(json_get "$J" "j.get('pivot')")"
[ "$(json_get "$J" "j['servo_models_all_2_threads']['wall_s']['best'] > 0 and j['servo_models_all_2_threads']['cpu_s'] > 0 and j['frequency_domain_ms_per_case']['with_spectral'] > 0 and j['frequency_domain_ms_per_case']['without_spectral'] > 0")" = True ] \
  && ok "the whole --models all analysis and the frequency domain alone are timed" || fail "full-analysis figures: $(cat "$J")"
# the pivot runs behind the fit: r = 0 has no transition, the runs with clearance have some
[ "$(json_get "$J" "len(j['pivot']['runs']) >= 3 and j['pivot']['runs'][0]['r_m'] == 0 and j['pivot']['runs'][0]['transitions'] == 0 and all(r['transitions'] > 0 and r['samples'] > 0 for r in j['pivot']['runs'][1:])")" = True ] \
  && ok "pivot runs: transitions per clearance listed" || fail "pivot runs: $(json_get "$J" "j['pivot']")"
bad=$(json_no_sentinel "$J") && ok "no sentinel" || fail "sentinels: $bad"
finish
