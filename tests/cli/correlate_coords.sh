# correlate_coords.sh: hddyn correlate with DOFs matched by nearest coordinates
# (correlate.match = coordinates). Test-like modes of the thesis arm on sensors numbered 101..108
# of their own, each placed 0.5 mm from an FE node (uz, one sensor mounted the other way round,
# 2% noise): with the sensors' coordinates (correlate.a_nodes) and the FE nodes.csv every sensor
# maps to its node (matched.csv, distances 0.5 mm), every mode pairs with its own FE mode at
# MAC > 0.99, and the MAC matrix equals that of matching the same modes by the FE node numbers.
# A sensor farther than correlate.max_distance from every node, a sensor without coordinates and
# a missing coordinate table exit 2 naming the file. Skips without numpy.
source "$(dirname "$0")/lib/common.bash"
need_numpy
arm_modes "$T/fe"
$PY - "$T" <<'PYEOF' || { fail "could not make the mode sets"; finish; }
import sys, numpy as np
T = sys.argv[1]
rng = np.random.default_rng(7)
d = np.genfromtxt(f"{T}/fe/mode_shapes.csv", delimiter=",", names=True)
xyz = np.genfromtxt(f"{T}/fe/nodes.csv", delimiter=",", names=True)
nodes = sorted(set(d["node"].astype(int)))
pick = [n for n in nodes if n % 3 == 2][:8]
modes = sorted(set(d["mode"].astype(int)))[:6]
F, S = [], []
for m in modes:
    rows = d[d["mode"] == m]
    F.append(rows["freq_hz"][0])
    v = np.array([rows["uz"][rows["node"] == n][0] for n in pick])
    v = v + 0.02 * np.abs(v).max() * rng.standard_normal(len(v))
    v[1] *= -1
    S.append(v)
def write(path, labels):
    with open(path, "w") as fh:
        fh.write("mode,freq_hz," + ",".join(labels) + "\n")
        for k in range(len(F)):
            fh.write(f"{k+1},{F[k]!r}," + ",".join(repr(x) for x in S[k]) + "\n")
sensors = [101 + i for i in range(len(pick))]
write(f"{T}/test.csv", [f"{s}{'-z' if i == 1 else 'z'}" for i, s in enumerate(sensors)])
write(f"{T}/test_fe_numbers.csv", [f"{n}{'-z' if i == 1 else 'z'}" for i, n in enumerate(pick)])
with open(f"{T}/sensors.csv", "w") as fh:
    fh.write("node,x_m,y_m,z_m\n")
    for s, n in zip(sensors, pick):
        r = xyz[xyz["node"] == n][0]
        u = rng.standard_normal(3); u *= 0.0005 / np.linalg.norm(u)
        fh.write(f"{s},{r['x_m'] + u[0]!r},{r['y_m'] + u[1]!r},{r['z_m'] + u[2]!r}\n")
open(f"{T}/pick.txt", "w").write(" ".join(map(str, pick)))
PYEOF
"$HDDYN" correlate "$T/test.csv" "$T/fe" --set correlate.match=coordinates --set "correlate.a_nodes=$T/sensors.csv" \
  --set output.plots=none --out "$T/co" > "$T/co.txt" || { fail "correlate by coordinates"; cat "$T/co.txt"; }
cat "$T/co.txt"
$PY - "$T" <<'PYEOF' && ok "every sensor maps to its FE node 0.5 mm away; 6 pairs, each with its own mode, MAC > 0.99" || fail "coordinate matching"
import sys, numpy as np
T = sys.argv[1]
pick = [int(x) for x in open(f"{T}/pick.txt").read().split()]
m = np.genfromtxt(f"{T}/co/matched.csv", delimiter=",", names=True, dtype=None, encoding=None)
assert list(m["b_node"]) == pick, (list(m["b_node"]), pick)
assert np.all(np.abs(m["distance"] - 0.0005) < 1e-12), m["distance"]
p = np.genfromtxt(f"{T}/co/pairs.csv", delimiter=",", names=True)
assert len(p) == 6 and np.all(p["a_mode"] == p["b_mode"]) and np.all(p["mac"] > 0.99), p
PYEOF
"$HDDYN" correlate "$T/test_fe_numbers.csv" "$T/fe" --set output.plots=none --out "$T/cn" --quiet || fail "correlate by node numbers"
$PY -c "
import numpy as np, sys
a = np.genfromtxt('$T/co/mac.csv', delimiter=',', names=True); b = np.genfromtxt('$T/cn/mac.csv', delimiter=',', names=True)
sys.exit(0 if np.max(np.abs(a['mac'] - b['mac'])) < 1e-15 else 1)" && ok "the MAC matrix equals that of matching by the FE node numbers" \
  || fail "coordinates and node numbers disagree"
expect_bad "too far" "sensors.csv: node 101 of A lies" -- "$HDDYN" correlate "$T/test.csv" "$T/fe" \
  --set correlate.match=coordinates --set "correlate.a_nodes=$T/sensors.csv" --set correlate.max_distance=0.0001 --out "$T/out_bad"
head -3 "$T/sensors.csv" > "$T/few.csv"
expect_bad "sensor without coordinates" "few.csv: node 103 of A's DOFs has no coordinates" -- "$HDDYN" correlate "$T/test.csv" "$T/fe" \
  --set correlate.match=coordinates --set "correlate.a_nodes=$T/few.csv" --out "$T/out_bad"
expect_bad "no coordinate table" "a_nodes: match = coordinates: give the coordinates of A's nodes" -- "$HDDYN" correlate "$T/test.csv" "$T/fe" \
  --set correlate.match=coordinates --out "$T/out_bad"
finish
