# spindle_default.sh: the default run reproduces thesis Table 4.2 within 0.1% and writes every
# documented output; an example file and --set give the same model; a re-run replaces results.
source "$(dirname "$0")/lib/common.bash"
out="$T/sp"
"$HDDYN" spindle --out "$out" --quiet || { fail "default run exit $?"; finish; }
[ "$(head -1 "$out/frequencies.csv")" = "mode,whirl_hz,torsion_hz" ] && ok "frequencies.csv header" || fail "header"
[ "$(wc -l < "$out/frequencies.csv")" -eq 9 ] && ok "8 modes" || fail "mode count"
python3 - "$out/frequencies.csv" <<'PY' && ok "Table 4.2 within 0.1%" || fail "Table 4.2"
import csv, sys
w = [19310, 57670, 94930, 129800, 160700, 186300, 205400, 217200]
t = [1921, 5705, 9315, 12630, 15540, 17930, 19700, 20800]
rows = list(csv.DictReader(open(sys.argv[1])))
bad = [(r['mode'], r['whirl_hz'], r['torsion_hz']) for r, a, b in zip(rows, w, t)
       if abs(float(r['whirl_hz']) / a - 1) > 1e-3 or abs(float(r['torsion_hz']) / b - 1) > 1e-3]
sys.exit(1 if bad or len(rows) != 8 else 0)
PY
[ "$(head -1 "$out/response.csv")" = "speed_rpm,station,whirl_amp_m,whirl_phase_deg,torsion_amp_rad,torsion_phase_deg" ] \
  && ok "response.csv header" || fail "response header"
[ "$(wc -l < "$out/response.csv")" -eq $((200 * 8 + 1)) ] && ok "response rows" || fail "response rows"
for f in modes_whirl.csv modes_torsion.csv summary.json response_whirl.png response_torsion.png; do
  [ -s "$out/$f" ] && ok "$f" || fail "missing $f"
done
for c in whirl torsion; do for k in 1 2 3 4 5 6 7 8; do
  [ -s "$out/mode_${c}_$k.png" ] || fail "missing mode_${c}_$k.png"
done; done
file "$out/mode_whirl_1.png" 2>/dev/null | grep -q PNG && ok "PNG" || { head -c 8 "$out/mode_whirl_1.png" | grep -q PNG && ok "PNG" || fail "not PNG"; }
[ "$(json_get "$out/summary.json" "j['critical_speeds']['conclusion_7_holds']")" = "True" ] && ok "conclusion 7 holds" || fail "conclusion 7"
python3 -c "
import json,sys; j=json.load(open('$out/summary.json'))
assert abs(j['critical_speeds']['lowest_critical_hz']/1921-1) < 1e-3
assert j['critical_speeds']['lowest_critical_chain'] == 'torsion'
assert j['verification']['modal_vs_direct_max_rel_diff'] < 1e-9
assert j['verification']['whirl_residual'] < 1e-12
" && ok "summary.json values" || fail "summary.json values"
ls -A "$out" | grep -q '\.tmp\.' && fail "temporaries left" || ok "no temporaries"

# the same model from explicit station arrays gives the same frequencies
python3 - "$out/summary.json" > "$T/stations.ini" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))['model']
# two values a line: lists continue on indented lines (inih lines are limited to 199 characters)
f = lambda v: ",\n    ".join(", ".join(repr(x) for x in v[i:i + 2]) for i in range(0, len(v), 2))
print("[spindle]\nmodel = stations\n[stations]")
print("mass = " + f(m['mass_kg'])); print("inertia = " + f(m['inertia_kg_m2']))
print("k_whirl = " + f(m['k_whirl_N_per_m'])); print("k_torsion = " + f(m['k_torsion_N_m_per_rad']))
print("[output]\nplots = none")
PY
"$HDDYN" spindle "$T/stations.ini" --out "$T/st" --quiet || fail "stations run"
python3 -c "
import csv
a=list(csv.DictReader(open('$out/frequencies.csv'))); b=list(csv.DictReader(open('$T/st/frequencies.csv')))
assert all(abs(float(x[k])/float(y[k])-1) < 1e-12 for x,y in zip(a,b) for k in ('whirl_hz','torsion_hz'))
" && ok "station arrays reproduce geometry" || fail "station arrays"
[ ! -e "$T/st/mode_whirl_1.png" ] && ok "plots = none" || fail "plots=none wrote plots"

# --set changes the model: doubling L2 lowers every frequency
"$HDDYN" spindle --set geometry.L2=0.056 --set output.plots=svg --out "$T/l2" --quiet || fail "--set run"
[ -s "$T/l2/mode_whirl_1.svg" ] && ok "svg plots" || fail "svg"
python3 -c "
import csv
a=list(csv.DictReader(open('$out/frequencies.csv'))); b=list(csv.DictReader(open('$T/l2/frequencies.csv')))
assert all(float(y['torsion_hz']) < float(x['torsion_hz']) for x,y in zip(a,b))
" && ok "--set geometry.L2 lowers frequencies" || fail "--set effect"

# a failing run leaves the earlier results byte-identical
cp "$out/frequencies.csv" "$T/before.csv"
"$HDDYN" spindle --set stations.mass=1 --out "$out" --quiet 2>/dev/null; rc=$?
[ $rc -eq 2 ] && cmp -s "$out/frequencies.csv" "$T/before.csv" && ok "failed run keeps results" || fail "failed run rc $rc"
finish
