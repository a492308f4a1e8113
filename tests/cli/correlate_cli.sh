# correlate_cli.sh: hddyn correlate against numpy on the same shapes: the MAC matrix, the pairs
# and their frequency differences, COMAC, the auto-MAC; a `hddyn modal` output directory of the
# thesis arm against test-like modes taken from it (a subset of DOFs, one sensor mounted the other
# way round, 2% noise): every FE mode pairs with its own. Bad inputs exit 2. Skips without numpy.
source "$(dirname "$0")/lib/common.bash"
need_numpy
arm_modes "$T/fe"
$PY - "$T" <<'PYEOF' || { fail "could not make the mode sets"; finish; }
import sys, numpy as np
T = sys.argv[1]
rng = np.random.default_rng(5)
# A and B on DOFs 1z..6z; B's mode order permuted, B's DOF 3 measured as 3-z
na, nd = 4, 6
phi = np.array([[np.sin((r + 1) * np.pi * (d + 1) / 7) for d in range(nd)] for r in range(na)])
fa = np.array([10.0, 25.0, 41.0, 63.0])
psi = phi + 0.05 * rng.standard_normal(phi.shape) + 0.02j * rng.standard_normal(phi.shape)
perm = [1, 0, 3, 2]; fb = fa[perm] * np.array([1.01, 0.98, 1.03, 1.0])
B = psi[perm].copy(); B[:, 2] *= -1
def write(p, f, S, labels):
    with open(p, "w") as fh:
        fh.write("mode,freq_hz,damping_ratio," + ",".join(f"{l}_re,{l}_im" for l in labels) + "\n")
        for k in range(len(f)):
            fh.write(f"{k+1},{f[k]!r},0.01," + ",".join(f"{v.real!r},{v.imag!r}" for v in S[k]) + "\n")
write(f"{T}/a.csv", fa, phi.astype(complex), [f"{d+1}z" for d in range(nd)])
write(f"{T}/b.csv", fb, B, ["1z", "2z", "3-z", "4z", "5z", "6z"])
# test-like modes from the FE set: uz at 8 nodes (one sensor reversed), 2% noise
d = np.genfromtxt(f"{T}/fe/mode_shapes.csv", delimiter=",", names=True)
nodes = sorted(set(d["node"].astype(int)))
pick = [n for n in nodes if n % 3 == 2][:8]
modes = sorted(set(d["mode"].astype(int)))[:6]
F = []; S = []
for m in modes:
    rows = d[d["mode"] == m]
    F.append(rows["freq_hz"][0])
    v = np.array([rows["uz"][rows["node"] == n][0] for n in pick])
    v = v + 0.02 * np.abs(v).max() * rng.standard_normal(len(v))
    v[1] *= -1
    S.append(v.astype(complex))
labels = [f"{n}z" for n in pick]; labels[1] = f"{pick[1]}-z"
write(f"{T}/test.csv", np.array(F), np.array(S), labels)
PYEOF
"$HDDYN" correlate "$T/a.csv" "$T/b.csv" --out "$T/ab" > "$T/ab.txt" || fail "correlate a b"
cat "$T/ab.txt"
$PY - "$T" <<'PYEOF' && ok "MAC, pairs, frequency differences and COMAC equal numpy's" || fail "correlation against numpy"
import sys, numpy as np
T = sys.argv[1]
def read(p):
    d = np.genfromtxt(p, delimiter=",", names=True)
    cols = [c for c in d.dtype.names if c.endswith("_re")]
    S = np.array([[d[c][k] + 1j * d[c[:-3] + "_im"][k] for c in cols] for k in range(len(d))])
    return d["freq_hz"], S
fa, A = read(f"{T}/a.csv"); fb, B = read(f"{T}/b.csv"); B[:, 2] *= -1  # 3-z: opposite sense
mac = np.abs(np.conj(A) @ B.T) ** 2 / np.outer(np.sum(np.abs(A) ** 2, 1), np.sum(np.abs(B) ** 2, 1))
m = np.genfromtxt(f"{T}/ab/mac.csv", delimiter=",", names=True)
M = np.zeros_like(mac); M[m["a_mode"].astype(int) - 1, m["b_mode"].astype(int) - 1] = m["mac"]
assert np.max(np.abs(M - mac)) < 1e-14, np.max(np.abs(M - mac))
p = np.genfromtxt(f"{T}/ab/pairs.csv", delimiter=",", names=True)
assert list(p["b_mode"].astype(int)) == [2, 1, 4, 3], p
assert np.allclose(p["freq_diff_pct"], 100 * (fb[p["b_mode"].astype(int) - 1] / fa - 1), atol=1e-12)
c = np.genfromtxt(f"{T}/ab/comac.csv", delimiter=",", names=True, dtype=None, encoding=None)
a = np.abs(A) / np.linalg.norm(A, axis=1)[:, None]; b = np.abs(B[[1, 0, 3, 2]]) / np.linalg.norm(B[[1, 0, 3, 2]], axis=1)[:, None]
com = np.sum(a * b, 0) ** 2 / (np.sum(a * a, 0) * np.sum(b * b, 0))
assert np.max(np.abs(c["comac"] - com)) < 1e-14
PYEOF
"$HDDYN" correlate "$T/a.csv" --out "$T/auto" --quiet || fail "auto-MAC"
$PY -c "
import numpy as np, sys
m = np.genfromtxt('$T/auto/mac.csv', delimiter=',', names=True)
d = m['mac'][m['a_mode'] == m['b_mode']]
sys.exit(0 if np.all(np.abs(d - 1) < 1e-14) else 1)" && ok "auto-MAC diagonal is 1" || fail "auto-MAC diagonal"
"$HDDYN" correlate "$T/test.csv" "$T/fe" --out "$T/tf" > "$T/tf.txt" || fail "correlate with hddyn modal's directory"
cat "$T/tf.txt"
$PY - "$T" <<'PYEOF' && ok "test-like modes pair with their own FE modes (MAC > 0.99, 0 Hz apart)" || fail "FE pairing"
import sys, numpy as np
p = np.genfromtxt(f"{sys.argv[1]}/tf/pairs.csv", delimiter=",", names=True)
assert len(p) == 6 and np.all(p["a_mode"] == p["b_mode"]) and np.all(p["mac"] > 0.99) and np.all(np.abs(p["freq_diff_pct"]) < 1e-9), p
PYEOF
[ -s "$T/tf/mac.png" ] && ok "mac.png" || fail "no mac.png"
printf 'mode,freq_hz,9z_re,9z_im\n1,10,1,0\n' > "$T/one.csv"
expect_bad "no common DOFs" "share 0 DOFs" -- "$HDDYN" correlate "$T/one.csv" "$T/a.csv" --out "$T/out_bad"
printf 'mode,freq_hz,1z_re\n1,10\n' > "$T/short.csv"
expect_bad "short row" "short.csv:2: 2 fields; the header has 3" -- "$HDDYN" correlate "$T/short.csv" --out "$T/out_bad"
printf 'mode,freq_hz,foo\n1,10,1\n' > "$T/nodof.csv"
expect_bad "column not a DOF" "nodof.csv:1: column 3 'foo' is not <dof>" -- "$HDDYN" correlate "$T/nodof.csv" --out "$T/out_bad"
expect_bad "not a modal directory" "mode_shapes.csv: cannot open" -- "$HDDYN" correlate "$T/a.csv" "$T" --out "$T/out_bad"
expect_bad "no input" "no mode set given" -- "$HDDYN" correlate --out "$T/out_bad"
finish
