# servo_nrpe_pred.sh: the NRPE spectrum predicted from the disturbance spectra and the closed loop
# (spectrum.csv's nrpe_psd_pred_pct2_per_hz, the second curve of pes_spectrum.png) on the benchmark's
# nominal loop: present and positive on every Welch bin, its trapezoid integral equal to the reported
# spectral prediction (the same grid: k / (16384 Ts) is theta = pi k / 8192) to round-off and to the
# independent Lyapunov prediction to 1e-9, the simulated Welch PSD's integral near it; the key
# servo.nrpe_spectral_points (0 skips the spectral cross-check: spectral null, Lyapunov and the
# curve unchanged; 1..15 refused with file:line, exit 2); no random source: an empty column.
source "$(dirname "$0")/lib/common.bash"
INI="$SRC/examples/servo/ieej_v1.ini"
# 80 revolutions keep 78 whole ones after the 10 ms skip: 17160 samples, one more than a Welch segment
REV=120
memcheck && REV=80
run() { "$HDDYN" servo "$INI" --set servo.revolutions=$REV --set output.pes_csv=false "$@"; }
run --out "$T/a" > "$T/a.txt" 2> "$T/a.err" || fail "nominal run: $(cat "$T/a.err")"
run --set output.plots=none --set servo.nrpe_spectral_points=0 --out "$T/b" > "$T/b.txt" 2>&1 || fail "N = 0 run"
run --set output.plots=none --set force.asd=0 --set noise.sigma=0 --set flutter.asd=0,0,0,0,0,0,0,0,0 \
  --out "$T/c" > /dev/null 2>&1 || fail "run without random sources"
[ -s "$T/a/pes_spectrum.png" ] && ok "pes_spectrum.png" || fail "no pes_spectrum.png"
grep -q "NRPE 3 sigma predicted from the disturbance spectra" "$T/a.txt" && ok "prediction printed" \
  || fail "no printed prediction"
python3 - "$T" <<'PYEOF' || fail "predicted spectrum checks"
import csv, json, math, sys
d = sys.argv[1]
def spec(x):
    rows = list(csv.DictReader(open('%s/%s/spectrum.csv' % (d, x))))
    return rows
a = spec('a')
assert 'nrpe_psd_pred_pct2_per_hz' in a[0], a[0].keys()
f = [float(r['freq_hz']) for r in a]
p = [float(r['nrpe_psd_pred_pct2_per_hz']) for r in a]
w = [float(r['nrpe_psd_pct2_per_hz']) for r in a]
assert len(f) == 8192 and all(math.isfinite(v) and v > 0 for v in p)
s = json.load(open(d + '/a/summary.json'))
ts = s['ts_s']
assert abs(f[-1] - 0.5 / ts) < 1e-9 * f[-1] and abs(f[0] - 1 / (16384 * ts)) < 1e-12 * f[0]
# trapezoid over the bins; the DC bin (not written) carries |S(1)|^2 = 0: the loop has integrators
integ = 0.5 * f[0] * p[0] + sum(0.5 * (p[i] + p[i + 1]) * (f[i + 1] - f[i]) for i in range(len(f) - 1))
pred = s['margins']['nrpe_3sigma_pred_pct']
three = 3 * math.sqrt(integ)
# the half-bin at DC estimated by bin 1: the bound on what it can add
dc = 0.5 * f[0] * p[0]
assert abs(three / pred['spectral'] - 1) < 1e-8, (three, pred)
assert abs(three / pred['lyapunov'] - 1) < 1e-8, (three, pred)
assert dc / integ < 1e-6, dc / integ
sim = 3 * math.sqrt(sum(w) * (f[1] - f[0]))
assert abs(sim / pred['lyapunov'] - 1) < 0.05, (sim, pred)
print('ok: predicted PSD integrates to %.9f %%TP (spectral %.9f, Lyapunov %.9f); Welch of the run %.4f' %
      (three, pred['spectral'], pred['lyapunov'], sim))
# N = 0: no spectral value, the same Lyapunov prediction and curve
sb = json.load(open(d + '/b/summary.json'))['margins']['nrpe_3sigma_pred_pct']
assert sb['spectral'] is None and sb['lyapunov'] == pred['lyapunov'], sb
b = spec('b')
assert [r['nrpe_psd_pred_pct2_per_hz'] for r in b] == [r['nrpe_psd_pred_pct2_per_hz'] for r in a]
print('ok: nrpe_spectral_points = 0: spectral null, Lyapunov and the predicted curve unchanged')
c = spec('c')
assert all(r['nrpe_psd_pred_pct2_per_hz'] == '' for r in c)
print('ok: no random source: the predicted column is empty')
PYEOF
grep -q "(spectral)" "$T/b.txt" && fail "N = 0 still prints a spectral value" || ok "N = 0 prints the Lyapunov value only"
expect_bad "nrpe_spectral_points 5" "servo.nrpe_spectral_points: 5 intervals" -- \
  "$HDDYN" servo "$INI" --set servo.nrpe_spectral_points=5 --out "$T/out_bad"
cp "$SRC/examples/servo/ieej_rro_sequence.csv" "$T/"
{ cat "$INI"; printf '\n[servo]\nnrpe_spectral_points = 15\n'; } > "$T/bad.ini"
line=$(grep -n "nrpe_spectral_points" "$T/bad.ini" | cut -d: -f1)
expect_bad "nrpe_spectral_points 15 in a file" "bad.ini:$line" -- "$HDDYN" servo "$T/bad.ini" --out "$T/out_bad"
finish
