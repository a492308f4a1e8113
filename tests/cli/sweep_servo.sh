# sweep_servo.sh: `hddyn sweep` over a servo scenario (a FILE with a [plant] section: the servo
# model, src/servo/sweep_model.c) on examples/servo/thesis.ini: the pivot clearance x the notch
# frequency. Every ok row of results.csv equals the single `hddyn servo FILE --set ...` run of the
# same point (budget.csv: the same numbers, both in shortest round-trip form; the margins to the
# digits margins.csv and summary.json print); the notch moved off the coupled 939 Hz mode leaves the loop in contact unstable: those
# points fail (status "unstable", no numbers, exit 1), as the single run exits 1; a list-valued key
# (notch.freq_hz) takes one value per point; a point the servo refuses (a notch above the Nyquist
# frequency) stops the sweep before anything runs (exit 2, nothing written).
source "$(dirname "$0")/lib/common.bash"
INI="$SRC/examples/servo/thesis.ini"
REV=12
memcheck && REV=6
"$HDDYN" sweep "$INI" --set servo.revolutions=$REV --param pivot.r=0,1e-8 --param notch.freq_hz=939,2500 -j 2 \
  --plot nrpe_3sigma_nm,gain_margin_db --out "$T/sw" > "$T/sw.txt" 2> "$T/sw.err"
rc=$?
[ $rc -eq 1 ] && ok "a failed point: exit 1" || fail "sweep exit $rc, want 1 ($(cat "$T/sw.err"))"
grep -q "2 of 4 points failed" "$T/sw.err" && ok "failures reported: $(head -c 200 "$T/sw.err")" || fail "stderr: $(cat "$T/sw.err")"
[ -s "$T/sw/nrpe_3sigma_nm.png" ] && [ -s "$T/sw/gain_margin_db.png" ] && ok "plots" || fail "no plots"
for r in 0 1e-8; do
  "$HDDYN" servo "$INI" --set servo.revolutions=$REV --set pivot.r=$r --set notch.freq_hz=939 \
    --set output.plots=none --set output.pes_csv=false --out "$T/s_$r" > /dev/null 2>&1 || fail "single run r=$r"
done
"$HDDYN" servo "$INI" --set servo.revolutions=$REV --set notch.freq_hz=2500 --set output.plots=none \
  --out "$T/s_bad" > /dev/null 2> "$T/s_bad.err"
rc=$?
[ $rc -eq 1 ] && grep -q "unstable" "$T/s_bad.err" && ok "the single run of the failed point: exit 1, unstable" \
  || fail "single unstable run: exit $rc $(cat "$T/s_bad.err")"
python3 - "$T" <<'PYEOF' || fail "results.csv against the single runs"
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + '/sw/results.csv')))
assert len(rows) == 4, len(rows)
want = ['point', 'pivot.r', 'notch.freq_hz', 'rpe_pp_nm', 'nrpe_3sigma_nm', 'total_3sigma_nm', 'rpe_pp_pct',
        'nrpe_3sigma_pct', 'total_3sigma_pct', 'nrpe_3sigma_pred_nm', 'gain_margin_db', 'phase_margin_deg',
        'crossover_hz', 'peak_sensitivity_db', 'stable', 'status']
assert list(rows[0].keys()) == want, list(rows[0].keys())
for row in rows:
    if row['notch.freq_hz'] == '2500':
        assert row['status'] == 'unstable', row
        assert all(row[k] == '' for k in want[3:-1]), row
        continue
    assert row['status'] == 'ok' and row['stable'] == '1', row
    s = d + '/s_' + ('0' if float(row['pivot.r']) == 0 else '1e-8')
    b = next(csv.DictReader(open(s + '/budget.csv')))
    m = next(csv.DictReader(open(s + '/margins.csv')))
    for k, v in (('rpe_pp_nm', b['rpe_pp_nm']), ('nrpe_3sigma_nm', b['nrpe_3sigma_nm']),
                 ('total_3sigma_nm', b['pes_3sigma_nm']), ('rpe_pp_pct', b['rpe_pp_pct']),
                 ('nrpe_3sigma_pct', b['nrpe_3sigma_pct']), ('total_3sigma_pct', b['pes_3sigma_pct'])):
        a, c = float(row[k]), float(v)
        assert abs(a - c) <= 4e-16 * abs(c), (row['pivot.r'], k, a, c)
    # margins.csv prints 6 significant digits
    for k in ('gain_margin_db', 'phase_margin_deg', 'crossover_hz', 'peak_sensitivity_db'):
        a, c = float(row[k]), float(m[k])
        assert abs(a - c) <= 5e-6 * abs(c), (row['pivot.r'], k, a, c)
    # summary.json's margins (9 digits): the PES case's loop
    j = json.load(open(s + '/summary.json'))['margins']
    assert abs(float(row['peak_sensitivity_db']) / j['peak_sensitivity_db'] - 1) < 1e-8
    assert abs(float(row['crossover_hz']) / j['gain_crossovers_hz'][0] - 1) < 1e-8
    assert abs(float(row['nrpe_3sigma_pred_nm']) - 254 * j['nrpe_3sigma_pred_pct']['lyapunov']) <= \
        1e-8 * max(1e-9, float(row['nrpe_3sigma_pred_nm']))
    print('ok: r = %s: NRPE 3 sigma %s nm, RPE p-p %s nm, PM %s deg, equal to hddyn servo --set' %
          (row['pivot.r'], row['nrpe_3sigma_nm'], row['rpe_pp_nm'], row['phase_margin_deg']))
PYEOF
expect_bad "a notch above the Nyquist frequency" "point 1 (notch.freq_hz=12000)" -- \
  "$HDDYN" sweep "$INI" --set servo.revolutions=$REV --param notch.freq_hz=939,12000 --out "$T/out_bad"
expect_bad "an actuator key on a servo scenario" "unknown scenario key 'bearing.R'" -- \
  "$HDDYN" sweep "$INI" --param bearing.R=0.01,0.02 --out "$T/out_bad"
finish
