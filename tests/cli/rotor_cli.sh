# rotor_cli.sh: `hddyn rotor` on Friswell example 5.9.1 (the book's whirl frequencies), on
# the built-in thesis spindle, and bad inputs (exit 2, file:line, nothing written).
source "$(dirname "$0")/lib/common.bash"
ex="$SRC/examples/rotor"
if "$HDDYN" rotor "$ex/friswell_5_9_1.ini" --out "$T/fr" --set output.plots=none > "$T/fr.txt" 2>&1; then
  head -1 "$T/fr/campbell.csv" | grep -qx 'speed_rpm,mode,branch,wn_hz,wd_hz,damping_ratio,log_dec,whirl' \
    && ok "campbell.csv header" || fail "campbell.csv header: $(head -1 "$T/fr/campbell.csv")"
  head -1 "$T/fr/critical_speeds.csv" | grep -qx 'branch,whirl,harmonic,speed_rpm' && ok "critical_speeds.csv header" \
    || fail "critical_speeds.csv header"
  head -1 "$T/fr/unbalance.csv" | grep -qx 'speed_rpm,node,z_m,amp_x_m,phase_x_deg,amp_y_m,phase_y_deg,major_m,minor_m' \
    && ok "unbalance.csv header" || fail "unbalance.csv header"
  # the book's whirl frequencies (rad/s) at 4000 rpm, with the whirl directions
  python3 - "$T/fr/campbell.csv" <<'PYEOF' && ok "Friswell 5.9.1 at 4000 rpm" || fail "Friswell 5.9.1 at 4000 rpm"
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if float(r['speed_rpm']) == 4000]
book = [(85.39, 'backward'), (87.80, 'forward'), (251.78, 'backward'), (294.71, 'forward'),
        (600.18, 'backward'), (827.08, 'forward')]
assert len(rows) == 6, rows
for r, (w, d) in zip(rows, book):
    got = 2 * math.pi * float(r['wd_hz'])
    assert abs(got - w) <= 0.005 and r['whirl'] == d, (got, w, r['whirl'], d)
PYEOF
  [ "$(json_get "$T/fr/summary.json" 'j["stability"]["onset_rpm"]')" = "None" ] && ok "undamped rotor: onset null" \
    || fail "onset not null"
else
  fail "friswell_5_9_1.ini: $(cat "$T/fr.txt")"
fi

# the same example by ARPACK on the banded stiffness: the dense path's frequencies
if "$HDDYN" rotor "$ex/friswell_5_9_1.ini" --out "$T/fra" --set output.plots=none --set analysis.solver=arpack \
     --set analysis.speed_range_rpm=0,4000,5 > "$T/fra.txt" 2>&1; then
  python3 - "$T/fr/campbell.csv" "$T/fra/campbell.csv" "$T/fra/summary.json" <<'PYEOF' && ok "Friswell 5.9.1 by ARPACK = dense" \
    || fail "Friswell 5.9.1 by ARPACK"
import csv, json, sys
d = {(float(r['speed_rpm']), r['mode']): r for r in csv.DictReader(open(sys.argv[1]))}
a = list(csv.DictReader(open(sys.argv[2])))
assert json.load(open(sys.argv[3]))['model']['eigensolver'] == 'arpack'
assert len(a) == 30, len(a)
for r in a:
    q = d[(float(r['speed_rpm']), r['mode'])]
    # at 0 rpm the pairs are degenerate (any mix of the two whirls is a mode): no direction to compare
    assert abs(float(r['wd_hz']) / float(q['wd_hz']) - 1) < 1e-9, (r, q)
    assert float(r['speed_rpm']) == 0 or r['whirl'] == q['whirl'], (r, q)
PYEOF
else
  fail "friswell arpack: $(cat "$T/fra.txt")"
fi

# modes.vtu: sizes, the orbits drawn from the shapes, and each orbit's sense against the whirl
python3 - "$T/fr/modes.vtu" <<'PYEOF' && ok "modes.vtu: orbits match the shapes and the whirl" || fail "modes.vtu"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
g = root.find('UnstructuredGrid')
arr = lambda parent, name: [float(v) for v in next(a for a in parent.iter('DataArray') if a.get('Name') == name).text.split()]
fd = g.find('FieldData')
assert arr(fd, 'speed_rpm') == [4000.0]
whirl = arr(fd, 'whirl'); nm = len(whirl)
piece = g.find('Piece'); npts = int(piece.get('NumberOfPoints'))
pts = [float(v) for v in piece.find('Points').find('DataArray').text.split()]
nn = 7; P = 36
assert nm == 6 and npts == nn + nm * nn * P and len(pts) == 3 * npts, (nm, npts)
assert int(piece.get('NumberOfCells')) == 1 + nm * nn
pd = piece.find('PointData')
for k in range(nm):
    re, im = arr(pd, 'mode_%d_re' % (k + 1)), arr(pd, 'mode_%d_im' % (k + 1))
    assert len(re) == 3 * npts and not any(re[3 * nn:]) and not any(im[3 * nn:])
    big = max((re[3 * i] ** 2 + re[3 * i + 1] ** 2 + im[3 * i] ** 2 + im[3 * i + 1] ** 2) ** 0.5 for i in range(nn))
    for i in range(nn):
        o = 3 * (nn + (k * nn + i) * P)
        x0, y0 = pts[o], pts[o + 1]
        if abs(re[3 * i]) + abs(re[3 * i + 1]) > 1e-3 * big:
            sc = x0 / re[3 * i] if abs(re[3 * i]) > abs(re[3 * i + 1]) else y0 / re[3 * i + 1]
            assert sc > 0 and abs(x0 - sc * re[3 * i]) <= 1e-9 * sc * big and abs(y0 - sc * re[3 * i + 1]) <= 1e-9 * sc * big
        # signed area of the orbit: > 0 turns with the spin (forward)
        area = sum(pts[o + 3 * q] * pts[o + 3 * ((q + 1) % P) + 1] - pts[o + 3 * ((q + 1) % P)] * pts[o + 3 * q + 1]
                   for q in range(P))
        amp = (re[3 * i] ** 2 + re[3 * i + 1] ** 2 + im[3 * i] ** 2 + im[3 * i + 1] ** 2) ** 0.5
        if amp > 1e-2 * big and whirl[k] != 2:
            assert (area > 0) == (whirl[k] == 0), (k, i, area, whirl[k])
PYEOF

# torsion and axial chains of a uniform steel shaft clamped at z = 0 (40 elements): the first
# torsional mode against (1/4L) sqrt(G/rho), the first axial against (1/4L) sqrt(E/rho); linear
# elements overestimate by about (pi h / 2L)^2 / 12
printf '[rotor]\nnodes_z = 0, 1\nouter_diameter = 0.05\nrefine = 40\ntorsion = true\n[support.base]\nnode = 0\n[analysis]\nspeeds_rpm = 0, 1000\nmodes = 3\n' > "$T/tor.ini"
if "$HDDYN" rotor "$T/tor.ini" --out "$T/tor" --set output.plots=none > "$T/tor.txt" 2>&1; then
  python3 - "$T/tor" <<'PYEOF' && ok "torsion.csv, axial.csv: clamped-free shaft = closed form" || fail "torsion/axial chains"
import csv, json, math, sys
d = sys.argv[1]
for name, mod in (('torsion', 81.2e9), ('axial', 211e9)):
    rows = list(csv.DictReader(open('%s/%s.csv' % (d, name))))
    assert list(rows[0].keys()) == ['mode', 'freq_hz'] and len(rows) == 3
    for k, r in enumerate(rows):
        exact = (2 * k + 1) / 4 * math.sqrt(mod / 7810)
        err = float(r['freq_hz']) / exact - 1
        assert 0 < err < 1.5 * ((2 * k + 1) * math.pi / 80) ** 2 / 12, (name, k, err)
j = json.load(open(d + '/summary.json'))
assert len(j['torsion_hz']) == 3 and len(j['axial_hz']) == 3
PYEOF
else
  fail "torsion: $(cat "$T/tor.txt")"
fi
[ "$(json_get "$T/fr/summary.json" 'j["torsion_hz"]')" = "None" ] && [ ! -e "$T/fr/torsion.csv" ] \
  && ok "torsion off: no torsion.csv, torsion_hz null" || fail "torsion off"

# the thesis spindle, built in (a coarse speed grid)
if "$HDDYN" rotor --out "$T/th" --set analysis.speed_range_rpm=0,60000,13 --set response.speed_range_rpm=300,60000,20 \
     > "$T/th.txt" 2>&1; then
  python3 - "$T/th/summary.json" "$T/th/campbell.csv" <<'PYEOF' && ok "thesis spindle FE: first mode ~700 Hz, criticals far above 3000 rpm" \
    || fail "thesis spindle summary"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = [r for r in csv.DictReader(open(sys.argv[2])) if float(r['speed_rpm']) == 0]
f1 = float(rows[0]['wd_hz'])
assert 600 < f1 < 800, f1
assert j['first_backward_critical_rpm'] > 1.2 * 3000 and j['first_forward_critical_rpm'] > 1.2 * 3000, j
assert j['model']['disks'] == 8 and j['stability']['onset_rpm'] is None
PYEOF
  for f in campbell.png damping.png unbalance_amplitude.png unbalance_phase.png whirl_modes.png whirl_modes_3d.png unbalance_orbits.png modes.vtu; do
    [ -s "$T/th/$f" ] || fail "no $f"
  done
else
  fail "thesis spindle: $(cat "$T/th.txt")"
fi

# the FDB spindle on short-bearing journals: oil whirl above an onset speed. The model's own
# run (coarse grid under valgrind) has its onset above the operating 7200 rpm, as a forward
# half-frequency whirl; made rigid (tilts locked, E 1e14) its onset is Lund's closed-form
# threshold of a rigid rotor on two short bearings, computed here independently.
fdbgrid=1200,60000,99; memcheck && fdbgrid=1200,60000,12
if "$HDDYN" rotor "$ex/fdb_spindle.ini" --out "$T/fdb" --set analysis.speed_range_rpm=$fdbgrid \
     --set response.speed_range_rpm=1200,12000,4 --set output.plots=none > "$T/fdb.txt" 2>&1; then
  python3 - "$T/fdb/summary.json" "$T/fdb/campbell.csv" <<'PYEOF' && ok "fdb spindle: onset above 7200 rpm, half-frequency forward whirl" \
    || fail "fdb spindle summary"
import csv, json, sys
j = json.load(open(sys.argv[1]))
on = j['stability']['onset_rpm']
assert on is not None and 7200 < on < 60000 and j['operating']['stability_margin_pct'] > 0, j['stability']
b = j['stability']['branch']
rows = [r for r in csv.DictReader(open(sys.argv[2])) if int(r['branch']) == b and float(r['speed_rpm']) > on]
assert rows and all(r['whirl'] == 'forward' and float(r['damping_ratio']) < 0 for r in rows), rows
for r in rows:
    assert abs(float(r['wd_hz']) * 60 / float(r['speed_rpm']) - 0.5) < 0.02, r
PYEOF
else
  fail "fdb_spindle.ini: $(cat "$T/fdb.txt")"
fi
lund=$(python3 - "$ex/fdb_spindle.ini" <<'PYEOF'
# Lund: a rigid rotor of mass m on two equal short bearings; at the onset s = i g w with
# keq = (kxx cyy + kyy cxx - kxy cyx - kyx cxy) / (cxx + cyy),
# g^2 = ((keq - kxx)(keq - kyy) - kxy kyx) / (cxx cyy - cxy cyx), (m / 2) c w^2 / W = keq / g^2,
# the coefficients (K c / W, C c w / W) of the short bearing at eccentricity e (Ocvirk).
import configparser, math, sys
cp = configparser.ConfigParser(inline_comment_prefixes=(';',))
cp.read(sys.argv[1])
b = cp['bearing.lower']
eta, L, D, c, W = (float(b[k]) for k in ('viscosity', 'length', 'diameter', 'clearance', 'load'))
r = cp['rotor']
z = [float(v) for v in r['nodes_z'].split(',')]
m = float(cp['disk.pack']['mass']) + float(r['rho']) * math.pi * float(r['outer_diameter']) ** 2 / 4 * (z[-1] - z[0])
pi = math.pi
def coef(e):
    h0 = 1 / (pi**2 * (1 - e*e) + 16 * e*e) ** 1.5; s = math.sqrt(1 - e*e)
    k = [4 * h0 * (pi**2 * (2 - e*e) + 16 * e*e), h0 * pi * (pi**2 * (1 - e*e)**2 - 16 * e**4) / (e * s),
         -h0 * pi * (pi**2 * (1 - e*e) * (1 + 2*e*e) + 32 * e*e * (1 + e*e)) / (e * s),
         4 * h0 * (pi**2 * (1 + 2*e*e) + 32 * e*e * (1 + e*e) / (1 - e*e))]
    cxy = -8 * h0 * (pi**2 * (1 + 2*e*e) - 16 * e*e)
    cc = [2 * pi * h0 * s * (pi**2 * (1 + 2*e*e) - 16 * e*e) / e, cxy, cxy,
          2 * pi * h0 * (pi**2 * (1 - e*e)**2 + 48 * e*e) / (e * s)]
    return k, cc
def speed(e):  # Sommerfeld number of the short bearing
    S = (1 - e*e)**2 / (e * math.sqrt(pi**2 * (1 - e*e) + 16 * e*e))
    return 8 * W * c * c * S / (D * eta * L**3)
def gap(e):
    (kxx, kxy, kyx, kyy), (cxx, cxy, cyx, cyy) = coef(e)
    keq = (kxx * cyy + kyy * cxx - kxy * cyx - kyx * cxy) / (cxx + cyy)
    g2 = ((keq - kxx) * (keq - kyy) - kxy * kyx) / (cxx * cyy - cxy * cyx)
    return m / 2 * c * speed(e)**2 / W - keq / g2
lo, hi = 1e-5, 0.75  # gap > 0 at lo (fast), < 0 just below e* = 0.7566 (where g^2 = 0)
for _ in range(200):
    mid = 0.5 * (lo + hi)
    if gap(mid) > 0: lo = mid
    else: hi = mid
print(speed(0.5 * (lo + hi)) * 30 / pi)
PYEOF
)
rng=$(python3 -c "w=$lund; print('%r,%r,21' % (0.98 * w, 1.02 * w))")
if "$HDDYN" rotor "$ex/fdb_spindle.ini" --out "$T/fdbr" --set rotor.tilts=locked --set rotor.E=1e14 \
     --set analysis.speed_range_rpm=$rng --set response.speed_range_rpm=1200,2400,2 --set output.plots=none \
     > "$T/fdbr.txt" 2>&1; then
  on=$(json_get "$T/fdbr/summary.json" 'j["stability"]["onset_rpm"]')
  python3 -c "import sys; sys.exit(0 if abs($on / $lund - 1) < 2e-4 else 1)" \
    && ok "fdb spindle made rigid: onset $on rpm = Lund's threshold $lund rpm" \
    || fail "rigid fdb onset $on rpm, Lund $lund rpm"
else
  fail "rigid fdb spindle: $(cat "$T/fdbr.txt")"
fi

# output.modes_rpm picks the speed of the mode-shape outputs; output.mode_plots = 0 drops the 3D picture
if "$HDDYN" rotor "$ex/friswell_5_9_1.ini" --out "$T/ms" --quiet --set output.modes_rpm=2100 --set output.mode_plots=0 \
     --set response.speeds_rpm=1000 > "$T/ms.txt" 2>&1; then
  sp=$(grep -A1 'Name="speed_rpm"' "$T/ms/modes.vtu" | tail -1 | tr -d ' ')
  [ "$sp" = 2100 ] && ok "output.modes_rpm = 2100: modes.vtu at the Campbell speed nearest it ($sp rpm)" || fail "modes.vtu at $sp rpm"
  [ -s "$T/ms/whirl_modes.png" ] && [ ! -e "$T/ms/whirl_modes_3d.png" ] && ok "output.mode_plots = 0: no whirl_modes_3d.png" \
    || fail "output.mode_plots = 0"
else
  fail "modes_rpm run: $(cat "$T/ms.txt")"
fi

# a heavily damped rotor (10 kN s/m bearings, 42 elements) at 4000 rpm on the ARPACK path: asked for a
# guarantee it cannot reach (arpack_zeta = 1 with every root a mode, zeta_max = 1), it widens to its
# limit, says how far it got and warns; the dense path finds every root (complete_zeta 1) and does not
# warn
hd=(--set rotor.refine=7 --set bearing.a.cxx=1e4 --set bearing.a.cyy=1e4 --set bearing.b.cxx=1e4 --set bearing.b.cyy=1e4
    --set analysis.speeds_rpm=4000 --set response.speeds_rpm=1000 --set output.plots=none)
if "$HDDYN" rotor "$ex/friswell_5_9_1.ini" --out "$T/hda" "${hd[@]}" --set analysis.solver=arpack --set analysis.arpack_zeta=1 \
     --set analysis.zeta_max=1 \
     > "$T/hda.txt" 2>&1 &&
   "$HDDYN" rotor "$ex/friswell_5_9_1.ini" --out "$T/hdd" "${hd[@]}" --set analysis.solver=dense > "$T/hdd.txt" 2>&1; then
  cza=$(json_get "$T/hda/summary.json" "j['analysis_range']['complete_zeta']")
  czd=$(json_get "$T/hdd/summary.json" "j['analysis_range']['complete_zeta']")
  grep -q "warning: at 4000 rpm ARPACK could only make sure of the modes with a damping ratio below" "$T/hda.txt" &&
    python3 -c "assert 0.99 < $cza < 1 and $czd == 1" && ! grep -q warning "$T/hdd.txt" &&
    ok "heavily damped rotor: ARPACK guarantees zeta < $cza and warns; dense: complete_zeta $czd, no warning" ||
    fail "heavily damped rotor: complete_zeta $cza / $czd: $(cat "$T/hda.txt")"
else
  fail "heavily damped rotor: $(cat "$T/hda.txt" "$T/hdd.txt")"
fi

# mode tracking on a coarse grid (Friswell 5.9.6 on plain journals, 100 to 500 rpm in 5 speeds): steps
# the MAC of two speeds does not resolve are bisected (tracking_refine_solves > 0) and nothing is left
# undecided; with bisection off they are listed in summary.json and warned about, not guessed silently
tr=(--set analysis.speeds_rpm=100,200,300,400,500 --set output.plots=none)
if "$HDDYN" rotor "$ex/friswell_5_9_6.ini" --out "$T/tr1" "${tr[@]}" > "$T/tr1.txt" 2>&1 &&
   "$HDDYN" rotor "$ex/friswell_5_9_6.ini" --out "$T/tr0" "${tr[@]}" --set analysis.track_refine=0 > "$T/tr0.txt" 2>&1; then
  [ "$(json_get "$T/tr1/summary.json" "j['analysis_range']['tracking_refine_solves'] > 0 and j['analysis_range']['tracking_undecided_rpm'] == []")" = True ] &&
    ! grep -q "could not decide" "$T/tr1.txt" && ok "tracking: coarse steps bisected, none undecided" ||
    fail "tracking with bisection: $(cat "$T/tr1.txt" "$T/tr1/summary.json")"
  [ "$(json_get "$T/tr0/summary.json" "j['analysis_range']['tracking_refine_solves'] == 0 and [100.0, 200.0] in j['analysis_range']['tracking_undecided_rpm']")" = True ] &&
    grep -q "warning: between 100 and 200 rpm the mode tracking could not decide" "$T/tr0.txt" &&
    ok "tracking: without bisection the unresolved steps are listed and warned about" ||
    fail "tracking without bisection: $(cat "$T/tr0.txt" "$T/tr0/summary.json")"
else
  fail "tracking runs: $(cat "$T/tr1.txt" "$T/tr0.txt")"
fi

# bad input
base='[rotor]\nnodes_z = 0, 0.5, 1\nouter_diameter = 0.05\n[bearing.a]\nnode = 0\nkxx = 1e6\nkyy = 1e6\n[bearing.b]\nnode = 2\nkxx = 1e6\nkyy = 1e6\n[analysis]\nspeed_range_rpm = 0, 3000, 4\n'
bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" rotor "$T/bad.ini" --out "$T/out_bad"; } # name, needle, ini text
bad "disk on a missing node" "bad.ini:15: [disk.d] node: node 7 does not exist: the rotor has nodes 0..2" \
  "$base[disk.d]\nnode = 7\nmass = 1\n"
bad "unknown disk key" "bad.ini:16: unknown key 'massa' in [disk.d]" "$base[disk.d]\nnode = 1\nmassa = 1\n"
bad "disk with both forms" "bad.ini:16: [disk.d] mass: give either mass" \
  "$base[disk.d]\nnode = 1\nmass = 1\nthickness = 0.01\nouter_diameter = 0.2\n"
bad "disk geometry without diameter" "[disk.d] thickness: needs outer_diameter" "$base[disk.d]\nnode = 1\nthickness = 0.01\n"
bad "bearing table short of the range" "bad.ini:16: [bearing.c] speeds_rpm: the table covers 1000 to 2000 rpm but the analysis runs from 0 to 3000 rpm" \
  "$base[bearing.c]\nnode = 1\nspeeds_rpm = 1000, 2000\nkxx = 1e5, 2e5\n"
bad "bearing table length" "bad.ini:17: [bearing.c] kxx: has 3 values" \
  "$base[bearing.c]\nnode = 1\nspeeds_rpm = 0, 3000\nkxx = 1e5, 2e5, 3e5\n"
bad "unsupported rotor" "the rotor is not supported" \
  "[rotor]\nnodes_z = 0, 0.5, 1\nouter_diameter = 0.05\n[analysis]\nspeeds_rpm = 0, 1000\n"
bad "nodes out of order" "bad.ini:2: [rotor] nodes_z: positions must increase" "[rotor]\nnodes_z = 0, 1, 0.5\nouter_diameter = 0.05\n"
bad "no nodes" "[rotor] nodes_z: is required" "[rotor]\nouter_diameter = 0.05\n"
bad "diameter list length" "bad.ini:3: [rotor] outer_diameter: has 3 values; give one, or one per element (2)" \
  "[rotor]\nnodes_z = 0, 0.5, 1\nouter_diameter = 0.05, 0.05, 0.05\n"
bad "bore too large" "[rotor] inner_diameter: element 0: bore" "[rotor]\nnodes_z = 0, 1\nouter_diameter = 0.05\ninner_diameter = 0.06\n"
bad "speeds decreasing" "bad.ini:5: [analysis] speeds_rpm: speeds must increase" "[rotor]\nnodes_z = 0, 1\nouter_diameter = 0.05\n[analysis]\nspeeds_rpm = 100, 50\n"
bad "G and nu" "two forms of one parameter" "[rotor]\nG = 80e9\nnu = 0.3\n"
bad "unknown section" "bad.ini:1: unknown section [disc.d]" "[disc.d]\nnode = 1\n"
bad "support enum" "not one of all|translations|tilts" "$base[support.s]\nnode = 0\nfixed = some\n"
bad "unbalance without me" "[unbalance.u] node: the unbalance needs me" "$base[unbalance.u]\nnode = 1\n"
bad "arpack_zeta above 1" "bad.ini:14: [analysis] arpack_zeta: 2 is out of range" "$base""arpack_zeta = 2\n"
bad "too many mode plots" "bad.ini:15: [output] mode_plots: 7 is out of range" "$base[output]\nmode_plots = 7\n"
bad "negative modes_rpm" "bad.ini:15: [output] modes_rpm: -5 is out of range" "$base[output]\nmodes_rpm = -5\n"
jb='[bearing.j]\nnode = 1\nmodel = short_journal\nviscosity = 0.01\nlength = 0.01\ndiameter = 0.05\nclearance = 5e-5\nload = 100\n'
bad "journal at 0 rpm" "[bearing.j] model: a fluid-film bearing has no film at 0 rpm" "$base$jb"
bad "journal with coefficients" "bad.ini:22: [bearing.j] kxx: a short_journal bearing computes its coefficients" \
  "${base/0, 3000, 4/300, 3000, 4}${jb}kxx = 1e6\n"
bad "journal without clearance" "[bearing.j] model: short_journal needs clearance" \
  "${base/0, 3000, 4/300, 3000, 4}[bearing.j]\nnode = 1\nmodel = short_journal\nviscosity = 0.01\nlength = 0.01\ndiameter = 0.05\nload = 100\n"
bad "journal key on a linear bearing" "bad.ini:17: [bearing.c] viscosity: belongs to model = short_journal" \
  "$base[bearing.c]\nnode = 1\nkxx = 1e6\nviscosity = 0.01\n"
printf '%b' "$base" > "$T/ok.ini"
expect_bad "--set on a family" "--set disk.x.node: node 9 does not exist" -- "$HDDYN" rotor "$T/ok.ini" --set disk.x.node=9 \
  --set disk.x.mass=1 --out "$T/out_bad"
expect_bad "--set unknown family key" "--set disk.x.weight: unknown key" -- "$HDDYN" rotor "$T/ok.ini" --set disk.x.weight=1 \
  --out "$T/out_bad"
expect_bad "missing file" "nofile.ini: cannot open" -- "$HDDYN" rotor "$T/nofile.ini" --out "$T/out_bad"
# a --set family instance works
"$HDDYN" rotor "$T/ok.ini" --set disk.x.node=1 --set disk.x.mass=10 --set output.plots=none --out "$T/okset" > /dev/null 2>&1 \
  && [ "$(json_get "$T/okset/summary.json" 'j["model"]["disks"]')" = "1" ] && ok "--set disk.x.*" || fail "--set disk.x.*"
finish
