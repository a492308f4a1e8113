# sweep_servo.sh: `hddyn sweep` over a servo scenario (a FILE with a [plant] section: the servo
# model, src/servo/sweep_model.c) on examples/servo/thesis.ini: the pivot clearance x the notch
# frequency. Every ok row of results.csv equals the single `hddyn servo FILE --set ...` run of the
# same point (budget.csv: the same numbers, both in shortest round-trip form; the margins to the
# digits margins.csv and summary.json print); the notch moved off the coupled 939 Hz mode leaves the loop in contact unstable: those
# points fail (status "unstable", no numbers, exit 1), as the single run exits 1; a list-valued key
# (notch.freq_hz) takes one value per point; a point the servo refuses (a notch above the Nyquist
# frequency) stops the sweep before anything runs (exit 2, nothing written). With --models all on
# the IEEJ benchmark (30 cases a point) the mean and worst columns equal the single
# `hddyn servo FILE --models all --set ...` runs.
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
# --models all: every case of the IEEJ benchmark's 30-model family at each point; the mean and
# worst columns equal `hddyn servo FILE --models all --set ...` (summary.json's mean and worst: 9
# digits; margins.csv's 30 rows: the budget to round-off, the smallest margins and the largest
# |S| peak to its 6 digits)
IEEJ="$SRC/examples/servo/ieej_v1.ini"
IREV=10 KPS="3.744882e9,3.3e9" ISETS=""
memcheck && IREV=4 KPS="3.744882e9" ISETS="--set servo.nrpe_spectral_points=0"
"$HDDYN" sweep "$IEEJ" --models all --set servo.revolutions=$IREV $ISETS --param plant.kp=$KPS -j 2 --plot none \
  --out "$T/swa" > "$T/swa.txt" 2> "$T/swa.err" && ok "sweep --models all" || fail "sweep --models all: $(cat "$T/swa.err")"
for kp in ${KPS//,/ }; do
  "$HDDYN" servo "$IEEJ" --models all -j 2 --set servo.revolutions=$IREV $ISETS --set plant.kp=$kp --set output.plots=none \
    --set output.pes_csv=false --out "$T/sa_$kp" > /dev/null 2>&1 || fail "single --models all run kp=$kp"
done
python3 - "$T" "$KPS" <<'PYEOF' || fail "results.csv (--models all) against the single runs"
import csv, json, sys
d, kps = sys.argv[1], sys.argv[2].split(',')
rows = list(csv.DictReader(open(d + '/swa/results.csv')))
assert len(rows) == len(kps), (len(rows), kps)
want = ['point', 'plant.kp'] + [m + s for m in ('rpe_pp_nm', 'nrpe_3sigma_nm', 'total_3sigma_nm', 'rpe_pp_pct',
        'nrpe_3sigma_pct', 'total_3sigma_pct', 'nrpe_3sigma_pred_nm') for s in ('_mean', '_worst')] + \
       ['gain_margin_db_worst', 'phase_margin_deg_worst', 'peak_sensitivity_db_worst', 'stable', 'nrpe_worst_case',
        'cases', 'status']
assert list(rows[0].keys()) == want, list(rows[0].keys())
for row, kp in zip(rows, kps):
    assert row['status'] == 'ok' and row['stable'] == '1' and row['cases'] == '30', row
    assert abs(float(row['plant.kp']) / float(kp) - 1) < 1e-15, (row['plant.kp'], kp)
    s = d + '/sa_' + kp
    j = json.load(open(s + '/summary.json'))
    pitch_nm = 1e9 * j['track_pitch_m']
    for col, key in (('rpe_pp', 'rpe_pp_pct'), ('nrpe_3sigma', 'nrpe_3sigma_pct'), ('total_3sigma', 'pes_3sigma_pct')):
        for stat in ('mean', 'worst'):
            a, c = float(row[col + '_pct_' + stat]), j[key][stat]
            assert abs(a - c) <= 1e-8 * abs(c), (col, stat, a, c)
            a = float(row[col + '_nm_' + stat])
            assert abs(a - c * pitch_nm / 100) <= 1e-8 * abs(a), (col, stat, 'nm', a, c)
    assert int(row['nrpe_worst_case']) == j['nrpe_3sigma_pct']['worst_case'], row
    m = list(csv.DictReader(open(s + '/margins.csv')))
    assert len(m) == 30
    for col, f in (('gain_margin_db_worst', min), ('phase_margin_deg_worst', min), ('peak_sensitivity_db_worst', max)):
        c = f(float(r[col[:-6]]) for r in m)
        assert abs(float(row[col]) - c) <= 5e-6 * abs(c), (col, row[col], c)
    # the budget per case: margins.csv's %TP columns give the mean and worst again
    for col in ('rpe_pp_pct', 'nrpe_3sigma_pct'):
        v = [float(r[col]) for r in m]
        assert abs(float(row[col + '_mean']) - sum(v) / 30) <= 1e-12 * max(v), col
        assert abs(float(row[col + '_worst']) - max(v)) <= 1e-12 * max(v), col
    pred = float(row['nrpe_3sigma_pred_nm_mean'])
    assert pred > 0 and float(row['nrpe_3sigma_pred_nm_worst']) >= pred, row
    print('ok: --models all, kp = %s: NRPE 3 sigma mean %s worst %s %%TP (case %s), RPE p-p worst %s %%TP, '
          'GM worst %s dB: equal to hddyn servo --models all --set' % (row['plant.kp'], row['nrpe_3sigma_pct_mean'],
          row['nrpe_3sigma_pct_worst'], row['nrpe_worst_case'], row['rpe_pp_pct_worst'], row['gain_margin_db_worst']))
PYEOF
expect_bad "--models all on an actuator scenario" "--models: needs a servo FILE" -- \
  "$HDDYN" sweep --models all --param bearing.R=0.01,0.02 --out "$T/out_bad"
expect_bad "--models with a bad word" "--models: 'some' is not nominal or all" -- \
  "$HDDYN" sweep "$IEEJ" --models some --param plant.kp=3e9 --out "$T/out_bad"
expect_bad "a notch above the Nyquist frequency" "point 1 (notch.freq_hz=12000)" -- \
  "$HDDYN" sweep "$INI" --set servo.revolutions=$REV --param notch.freq_hz=939,12000 --out "$T/out_bad"
expect_bad "an actuator key on a servo scenario" "unknown scenario key 'bearing.R'" -- \
  "$HDDYN" sweep "$INI" --param bearing.R=0.01,0.02 --out "$T/out_bad"
finish
