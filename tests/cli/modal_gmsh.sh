# modal_gmsh.sh: a plate meshed by Gmsh and exported as .inp (CPS4 quads, T3D2 edges, node
# sets with trailing commas), included unchanged in a deck that adds material, section and
# supports, reads and solves; the simply supported plate's frequencies match Kirchhoff's
# closed form f_mn = (pi/2) ((m/a)^2 + (n/b)^2) sqrt(D / (rho h)) (Navier's solution; Leissa,
# Vibration of Plates, 1969) within 2% for the first four modes: on a 24 x 16 mesh a 4-node
# shell's discretisation error stays under 1% for these modes, and h/a = 1/150 makes shear
# negligible (measured: within 0.35%).
source "$(dirname "$0")/lib/common.bash"
command -v gmsh >/dev/null || { echo "gmsh not installed (scripts/install-deps --test)"; exit 77; }
cat > "$T/plate.geo" <<'GEO'
a = 0.3; b = 0.2;
Point(1) = {0, 0, 0}; Point(2) = {a, 0, 0}; Point(3) = {a, b, 0}; Point(4) = {0, b, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Transfinite Curve{1, 3} = 25; Transfinite Curve{2, 4} = 17;
Transfinite Surface{1}; Recombine Surface{1};
Physical Surface("PLATE") = {1};
Physical Curve("EDGES") = {1, 2, 3, 4};
GEO
gmsh -2 "$T/plate.geo" -format inp -setnumber Mesh.SaveGroupsOfNodes 1 -o "$T/plate_mesh.inp" >"$T/gmsh.log" 2>&1 \
  || { fail "gmsh: $(tail -3 "$T/gmsh.log")"; finish; }
grep -qi "type=CPS4" "$T/plate_mesh.inp" && ok "gmsh wrote CPS4 quads" || fail "gmsh output has no CPS4"
cat > "$T/plate.inp" <<'INP'
*HEADING
Simply supported aluminium plate 300 x 200 x 2 mm meshed by Gmsh
*INCLUDE, INPUT=plate_mesh.inp
*MATERIAL, NAME=AL
*ELASTIC
7.0E10, 0.3
*DENSITY
2700.
*SHELL SECTION, ELSET=PLATE, MATERIAL=AL
0.002
** simple support: edges held in all three translations, rotations free
*BOUNDARY
EDGES, 1, 3
*STEP
*FREQUENCY
6
*END STEP
INP
"$HDDYN" modal "$T/plate.inp" --plots 1 --out "$T/out" >"$T/out.txt" 2>"$T/err.txt" && ok "gmsh deck solves" \
  || { fail "gmsh deck: $(cat "$T/err.txt")"; finish; }
grep -q "T3D2" "$T/err.txt" && ok "T3D2 edges noted as skipped" || fail "no note on T3D2"
python3 - "$T/out/frequencies.csv" <<'PY' && ok "SS plate within 2% of Kirchhoff" || fail "SS plate against Kirchhoff"
import csv, math, sys
f = [float(r["freq_hz"]) for r in csv.DictReader(open(sys.argv[1]))]
E, nu, rho, h, a, b = 7.0e10, 0.3, 2700.0, 0.002, 0.3, 0.2
D = E * h ** 3 / (12 * (1 - nu ** 2))
ex = sorted(math.pi / 2 * ((m / a) ** 2 + (n / b) ** 2) * math.sqrt(D / (rho * h)) for m in range(1, 6) for n in range(1, 6))
worst = 0.0
print("  mode  hddyn_hz  kirchhoff_hz")
for k in range(4):
    worst = max(worst, abs(f[k] - ex[k]) / ex[k])
    print("   %d %10.3f %10.3f  %+.3f%%" % (k + 1, f[k], ex[k], 100 * (f[k] - ex[k]) / ex[k]))
sys.exit(0 if worst <= 0.02 else 1)
PY
finish
