# servo_pivot.sh: plant.kind = pivot through `hddyn servo` (the arm on the pivot with clearance).
#  1. the built-in scenario (no FILE) is examples/servo/thesis.ini: the same budget.csv;
#  2. r = 0 is the linear plant: the rigid arm of Table 2.1 on the bearing (k, c) has the damping
#     c/k times the stiffness, so its modes are real and it is exactly the modal table of a rigid
#     body plus the bearing mode, computed here in closed form; `hddyn servo` on that modal table
#     and on plant.kind = pivot with r = 0 give the same PES sample by sample to round-off;
#  3. the head error grows with the clearance (the built-in thesis scenario): NRPE 3 sigma
#     increases strictly over r = 0, 1e-9, 1e-8, 3e-8, 1e-7 m, the total PES 3 sigma from 1e-9 on
#     (below, the runout's periodic error dominates it and the clearance moves it by < 0.2 %TP
#     either way);
#  4. bad [pivot] input: file:line, exit 2, nothing written.
# The loop's regimes: with r = 0 the crossovers equal the modal table's; with clearance the free
# regime (no bearing force) of the rigid arm equals the modal table of its one reachable double
# integrator; the report states both regimes' margins; an unstable loop in contact exits 1.
source "$(dirname "$0")/lib/common.bash"
REV=50
if memcheck; then REV=12; fi
Q=(--set output.plots=none --set output.pes_csv=false)

# 1. built-in default = examples/servo/thesis.ini
"$HDDYN" servo --set servo.revolutions=$REV "${Q[@]}" --out "$T/d0" > /dev/null 2> "$T/d0.err" || fail "default run: $(cat "$T/d0.err")"
"$HDDYN" servo "$SRC/examples/servo/thesis.ini" --set servo.revolutions=$REV "${Q[@]}" --out "$T/d1" > /dev/null 2>&1 \
  || fail "thesis.ini run"
if cmp -s "$T/d0/budget.csv" "$T/d1/budget.csv"; then ok "no FILE runs examples/servo/thesis.ini (same budget.csv)"
else fail "the built-in scenario differs from examples/servo/thesis.ini"; fi
k=$(json_get "$T/d0/summary.json" "j['plant_kind'], j['pivot']['clearance_m'], j['modes']")
[ "$k" = "pivot 1e-08 4" ] && ok "default: pivot plant, r = 1e-8 m, 4 arm modes" || fail "default summary: $k"

# 2. r = 0 against the modal table of the same linear plant
python3 - "$T" <<'PYEOF' || fail "modal table"
import math, sys
M, J, l1, l2, l3, k, c = 0.5, 1e-3, 0.1, 0.005, 0.09, 28.1e6, 370.0
xh, xc = l1 + l2, l2 - l3          # head and coil from the pivot (the pivot plant's coordinates)
Mbb = [[M, M * l2], [M * l2, J + M * l2 * l2]]
def mnorm(v):
    s = sum(v[i] * Mbb[i][j] * v[j] for i in range(2) for j in range(2))
    return [x / math.sqrt(s) for x in v]
rig = mnorm([0.0, 1.0])                              # K phi = 0
lam = k * (J + M * l2 * l2) / (M * J)                # det(K - lam Mbb) = 0
brg = mnorm([1.0, -M * l2 / (J + M * l2 * l2)])
w = math.sqrt(lam)
zeta = c * w / (2 * k)                               # C = (c/k) K: phi^T C phi = (c/k) w^2
gain = lambda p: -(p[0] + xh * p[1]) * (p[0] + xc * p[1])   # phi_out phi_in, y_h = -(y_p + x_h psi)
ini = open(sys.argv[1] + '/modal.ini', 'w')
ini.write('[plant]\nkind = modal\nkp = 1\ndelay_s = 0\n')
ini.write('freq_hz = 0, %.17g\nzeta = 0, %.17g\ngain = %.17g, %.17g\n' % (w / (2 * math.pi), zeta, gain(rig), gain(brg)))
PYEOF
# the modal file: the thesis scenario with [plant] and [pivot] replaced
sed -e '/^\[plant\]/,/^\[pd\]/{/^\[pd\]/!d}' "$SRC/examples/servo/thesis.ini" > "$T/base.ini"
cat "$T/base.ini" "$T/modal.ini" > "$T/lin.ini"
R0=(--set servo.revolutions=$REV --set output.plots=none)
"$HDDYN" servo "$T/lin.ini" "${R0[@]}" --out "$T/lin" > /dev/null 2> "$T/lin.err" || fail "modal run: $(cat "$T/lin.err")"
"$HDDYN" servo --set pivot.arm=rigid --set pivot.r=0 "${R0[@]}" --out "$T/piv" > /dev/null 2> "$T/piv.err" \
  || fail "pivot r = 0 run: $(cat "$T/piv.err")"
python3 - "$T/lin/pes.csv" "$T/piv/pes.csv" > "$T/r0.txt" <<'PYEOF' && ok "r = 0 equals the modal linear plant: $(cat "$T/r0.txt")" || fail "r = 0 vs linear: $(cat "$T/r0.txt")"
import csv, sys
a = [float(r['pes_m']) for r in csv.DictReader(open(sys.argv[1]))]
b = [float(r['pes_m']) for r in csv.DictReader(open(sys.argv[2]))]
assert len(a) == len(b) and len(a) > 400, (len(a), len(b))
scale = max(abs(x) for x in a)
d = max(abs(x - y) for x, y in zip(a, b)) / scale
print('max |pes difference| / max |pes| = %.2g over %d samples (pes.csv holds 9 digits)' % (d, len(a)))
assert d < 1e-8, d
PYEOF
for f in lin piv; do [ -s "$T/$f/margins.csv" ] || fail "$f: no margins.csv"; done
p1=$(python3 -c "import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))['closed_loop_pole_modulus'])" "$T/lin/margins.csv")
p2=$(python3 -c "import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))['closed_loop_pole_modulus'])" "$T/piv/margins.csv")
python3 -c "import sys; a,b=float(sys.argv[1]),float(sys.argv[2]); assert abs(a-b) < 1e-10, (a,b)" "$p1" "$p2" \
  && ok "closed-loop pole modulus modal $p1, pivot r = 0 $p2" || fail "pole modulus modal $p1 vs pivot $p2"

# the loop in contact (r = 0) through the pivot's linear plant equals the modal table's loop
python3 - "$T/lin/crossovers.csv" "$T/piv/crossovers.csv" > "$T/xo.txt" <<'PYEOF' && ok "r = 0: crossovers equal the modal table's: $(cat "$T/xo.txt")" || fail "r = 0 crossovers: $(cat "$T/xo.txt")"
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) and len(a) >= 2, (len(a), len(b))
d = 0.0
for x, y in zip(a, b):
    assert x['kind'] == y['kind']
    for k in ('freq_hz', 'margin'):
        d = max(d, abs(float(x[k]) - float(y[k])) / max(1.0, abs(float(x[k]))))
print('%d crossovers, largest difference %.2g' % (len(a), d))
assert d < 1e-8, d
PYEOF

# the free regime (r > 0, |y_p| < r): the rigid arm is a free body, and the coil force reaches
# one double integrator of it, y_h'' = g F with g = -(1, x_h) M_bb^-1 (1, x_c)^T (the drift it
# cannot reach is removed); its loop equals the modal table of that one rigid mode
g=$(python3 -c "
M, J, l1, l2, l3 = 0.5, 1e-3, 0.1, 0.005, 0.09
xh, xc = l1 + l2, l2 - l3
a, b, d = J + M * l2 * l2, -M * l2, M           # M_bb^-1 times det = M J
print('%.17g' % (-(a + b * xc + b * xh + d * xh * xc) / (M * J)))")
printf '[plant]\nkind = modal\nkp = 1\ndelay_s = 0\nfreq_hz = 0\nzeta = 0\ngain = %s\n' "$g" > "$T/free.ini"
cat "$T/base.ini" "$T/free.ini" > "$T/freel.ini"
"$HDDYN" servo "$T/freel.ini" "${R0[@]}" --out "$T/fl" > /dev/null 2> "$T/fl.err" || fail "free modal run: $(cat "$T/fl.err")"
"$HDDYN" servo --set pivot.arm=rigid "${R0[@]}" --out "$T/pf" > "$T/pf.txt" 2> "$T/pf.err" || fail "rigid r = 1e-8 run: $(cat "$T/pf.err")"
python3 - "$T/fl" "$T/pf" > "$T/fr.txt" <<'PYEOF' && ok "free regime: $(cat "$T/fr.txt")" || fail "free regime: $(cat "$T/fr.txt")"
import csv, json, sys
# a phase crossover at Nyquist where |L| is round-off (below -200 dB: the double integrator's
# hold has its zero at z = -1) is a numerical zero's sign, not a margin: left out of both
rd = lambda f: [r for r in csv.DictReader(open(f)) if float(r['mag_db']) > -200]
a = rd(sys.argv[1] + '/crossovers.csv'); b = rd(sys.argv[2] + '/crossovers_free.csv')
assert len(a) == len(b) and len(a) >= 2, (len(a), len(b))
d = max(abs(float(x[k]) - float(y[k])) / max(1.0, abs(float(x[k]))) for x, y in zip(a, b) for k in ('freq_hz', 'margin'))
ja, jb = json.load(open(sys.argv[1] + '/summary.json')), json.load(open(sys.argv[2] + '/summary.json'))
pa, pb = ja['margins']['closed_loop_pole_modulus'], jb['margins_free']['closed_loop_pole_modulus']
assert jb['margins']['stable'] and jb['margins_free']['stable']
print('crossovers_free.csv = the double integrator\'s (%d, largest difference %.2g), pole modulus %.12g vs %.12g' % (len(a), d, pa, pb))
assert d < 1e-8 and abs(pa - pb) < 1e-10, (d, pa, pb)
PYEOF
grep -q "loop in contact (the bearing's linear regime, the plant of r = 0): phase margin" "$T/pf.txt" \
  && grep -q "loop in free flight (|y_p| < r, no bearing force): phase margin" "$T/pf.txt" \
  && ok "the report states the margins of both regimes" || fail "report lines: $(cat "$T/pf.txt")"

# an unstable loop in contact: the thesis's PD law without its notch on the flexible arm (the
# coupled 939 Hz mode, docs/theory.md 7.5): exit 1 naming the regime and the pole, nothing written
for r in 1e-8 0; do
  rm -rf "$T/out_bad"
  err=$("$HDDYN" servo --set notch.rate=off --set pivot.r=$r --out "$T/out_bad" 2>&1 >/dev/null); rc=$?
  want="the closed loop in contact (the bearing's linear regime) is unstable: pole z = "
  [ "$r" = 0 ] && want="the closed loop is unstable: pole z = "
  if [ $rc -ne 1 ]; then fail "unstable r = $r: exit $rc, want 1 ($err)"
  elif [ -e "$T/out_bad" ]; then fail "unstable r = $r wrote its output"
  else case "$err" in *"$want"*"Hz)"*) ok "unstable r = $r -> $err";; *) fail "unstable r = $r: message '$err'";; esac
  fi
done

# 3. the budget against the clearance
prev=""
for r in 0 1e-9 1e-8 3e-8 1e-7; do
  "$HDDYN" servo --set pivot.r=$r --set servo.revolutions=$REV "${Q[@]}" --out "$T/r_$r" > /dev/null 2> "$T/r.err" \
    || fail "r = $r: $(cat "$T/r.err")"
  cur=$(json_get "$T/r_$r/summary.json" "j['pes_case']['nrpe_3sigma_nm'], j['pes_3sigma_pct']['mean']")
  echo "r = $r m: NRPE 3 sigma nm, PES 3 sigma %TP = $cur"
  if [ -n "$prev" ]; then
    python3 -c "import sys; a=list(map(float,sys.argv[1].split())); b=list(map(float,sys.argv[2].split())); assert b[0] > a[0] and (sys.argv[3] == '1e-9' or b[1] > a[1])" \
      "$prev" "$cur" "$r" || fail "budget not increasing at r = $r ($prev -> $cur)"
  fi
  prev=$cur
done
ok "NRPE 3 sigma increases with r, PES 3 sigma from r = 1e-9 m on"
# no random disturbance in the thesis scenario: the predicted NRPE is 0 and the summary says what
# the simulated NRPE is instead (the clearance's contacts; at r = 0 the transient's remainder),
# the printed report too; the same run with sensor noise on is "random" and predicted
python3 - "$T" <<'PYEOF' || fail "NRPE origin in summary.json"
import json, sys
d = sys.argv[1]
for r, want in (('0', 'none'), ('1e-8', 'clearance'), ('1e-7', 'clearance')):
    j = json.load(open('%s/r_%s/summary.json' % (d, r)))
    pc, pred = j['pes_case'], j['margins']['nrpe_3sigma_pred_pct']
    assert pc['nrpe_origin'] == want and 'predicted NRPE is 0' in pc['nrpe_note'], (r, pc)
    assert pred['random_inputs'] is False and pred['lyapunov'] == 0, (r, pred)
# the contacts, not the transient: the NRPE with clearance is far above the r = 0 remainder
n0 = json.load(open(d + '/r_0/summary.json'))['pes_case']['nrpe_3sigma_nm']
n8 = json.load(open(d + '/r_1e-8/summary.json'))['pes_case']['nrpe_3sigma_nm']
assert n8 > 20 * n0, (n0, n8)
print('ok: no random disturbance: nrpe_origin none (r = 0, %.3g nm) / clearance (r = 1e-8, %.3g nm), prediction 0' % (n0, n8))
PYEOF
"$HDDYN" servo --set servo.revolutions=$REV "${Q[@]}" --out "$T/pr" > "$T/pr.txt" 2>&1 || fail "default run, printed"
grep -q "predicted from the disturbance spectra: 0 (no random disturbance" "$T/pr.txt" \
  && grep -q "the motion of the pivot in its clearance" "$T/pr.txt" && ok "the printed summary says why the prediction is 0" \
  || fail "printed summary: $(tail -3 "$T/pr.txt")"
"$HDDYN" servo --set servo.revolutions=$REV --set noise.sigma=1e-9 "${Q[@]}" --out "$T/pn" > /dev/null 2>&1 || fail "noise run"
[ "$(json_get "$T/pn/summary.json" "j['pes_case']['nrpe_origin'] == 'random' and j['margins']['nrpe_3sigma_pred_pct']['random_inputs'] and j['margins']['nrpe_3sigma_pred_pct']['lyapunov'] > 0")" = True ] \
  && ok "with sensor noise on: nrpe_origin random, a prediction > 0" || fail "noise run origin: $(json_get "$T/pn/summary.json" "j['pes_case']")"

# 4. bad [pivot] input
bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" servo "$T/bad.ini" --out "$T/out_bad" --set servo.revolutions=5; } # name, needle, ini text
PIV="[servo]\nunit = m\n[plant]\nkind = pivot\ndelay_s = 0\n"
PD="[pd]\nrate = slow\nk1 = 177e3\nk2 = 141\n"
bad "rigid key on the FE arm" "bad.ini:7: [pivot] M: pivot.M applies to arm = rigid only" "$PIV[pivot]\nM = 0.4\n$PD"
bad "fe key on the thesis arm" "bad.ini:7: [pivot] fe_dir: pivot.fe_dir applies to arm = fe only" "$PIV[pivot]\nfe_dir = x\n$PD"
bad "fe without dir" "bad.ini:7: [pivot] arm: arm = fe needs pivot.fe_dir" "$PIV[pivot]\narm = fe\n$PD"
bad "fe dir missing" "bad.ini:8: [pivot] fe_dir:" "$PIV[pivot]\narm = fe\nfe_dir = nothere\n$PD"
bad "negative clearance" "bad.ini:7: [pivot] r:" "$PIV[pivot]\nr = -1e-9\n$PD"
bad "unknown pivot key" "bad.ini:7: unknown key 'clearance' in [pivot]" "$PIV[pivot]\nclearance = 1e-9\n$PD"
bad "bad arm" "bad.ini:7: [pivot] arm:" "$PIV[pivot]\narm = flexible\n$PD"
bad "track unit" "bad.ini:2: [servo] unit: plant.kind = pivot gives the head position in metres" \
  "[servo]\nunit = track\n[plant]\nkind = pivot\n$PD"
bad "modal key on the pivot" "bad.ini:6: [plant] freq_hz: plant.freq_hz belongs to the modal plant" \
  "$PIV""freq_hz = 100\n$PD"
bad "rigid arm inconsistent" "bad.ini:8: [pivot] J:" "$PIV[pivot]\narm = rigid\nJ = 0\n$PD"
bad "delay too long" "bad.ini:7: [plant] delay_s: 0.01 s is 400 input periods of Tu = 2.5e-05 s; the pivot plant" \
  "[servo]\nunit = m\nsectors = 400\nrpm = 3000\n[plant]\nkind = pivot\ndelay_s = 0.01\n$PD"
finish
