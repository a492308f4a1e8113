# identify_chain.sh: a simulated impact test end to end: a 3-DOF system (exact zero-order-hold
# simulation by scipy.signal, Debian's python3), four hammer hits with noise on the responses,
# hddyn frf (impact records, force and exponential windows) -> frf.uff -> hddyn identify (the
# window's time constant read from frf.uff and corrected): frequencies within 0.1% and damping
# ratios within 5% of the system's eigenvalues, MAC > 0.99 and mass-normalised shapes within 2%
# of its modes (after removing the phase that the sampling's half-sample lag puts on the residues). Then identify's bad inputs (exit 2, nothing written). Skips without numpy/scipy.
source "$(dirname "$0")/lib/common.bash"
need_numpy scipy.signal
$PY - "$T" <<'PYEOF' || { fail "could not simulate the test"; finish; }
import sys, json, numpy as np, scipy.signal as ss, scipy.linalg as sl
T = sys.argv[1]
m = np.array([1.0, 1.5, 0.8]); k = [4e4, 3e4, 2e4]
K = np.array([[k[0] + k[1], -k[1], 0], [-k[1], k[1] + k[2], -k[2]], [0, -k[2], k[2]]])
M = np.diag(m); C = 2.0 * M + 1e-4 * K
A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
B = np.vstack([np.zeros((3, 1)), np.linalg.solve(M, np.array([[1.0], [0], [0]]))])
Cm = np.hstack([np.eye(3), np.zeros((3, 3))])
fs = 512.0; dt = 1 / fs
Ad, Bd, Cd, Dd, _ = ss.cont2discrete((A, B, Cm, np.zeros((3, 1))), dt, method="zoh")
N = 8192; n = 700 + 4 * (N + 700)
u = np.zeros(n)
for h, a in enumerate([90, 120, 70, 100]):
    at = 500 + h * (N + 700)
    u[at:at + 4] = a * np.sin(np.pi * np.arange(1, 5) / 5)
_, y, _ = ss.dlsim((Ad, Bd, Cd, np.zeros((3, 1)), dt), u)
rng = np.random.default_rng(3)
y = y + 1e-3 * np.std(y, axis=0) * rng.standard_normal(y.shape)
t = np.arange(n) * dt
np.savetxt(f"{T}/impact.csv", np.column_stack([t, u, y]), delimiter=",", header="time_s,hammer,1z,2z,3z", comments="", fmt="%.17g")
lam = np.linalg.eigvals(A); lam = lam[lam.imag > 0]; lam = lam[np.argsort(np.abs(lam))]
w, V = sl.eigh(K, M)  # mass-normalised (proportional damping: the same shapes)
json.dump({"freq_hz": list(np.abs(lam) / (2 * np.pi)), "zeta": list(-lam.real / np.abs(lam)),
           "phi": [list(V[:, i]) for i in range(3)]}, open(f"{T}/truth.json", "w"))
PYEOF
"$HDDYN" frf "$T/impact.csv" --ref hammer@1z --set impact.enable=true --set spectra.nfft=8192 \
  --set impact.pretrigger_s=0.01 --set impact.force_window_s=0.05 --set impact.exp_tau_s=4 \
  --set output.plots=none --out "$T/frf" --quiet || fail "frf"
grep -q "exp_window_tau_s=4" "$T/frf/frf.uff" && ok "frf.uff records the exponential window" || fail "no tau in frf.uff"
"$HDDYN" identify "$T/frf/frf.uff" --set identify.fmax_hz=100 --out "$T/id" > "$T/id.txt" || fail "identify"
cat "$T/id.txt"
$PY - "$T" <<'PYEOF' && ok "impact test: frequencies, damping, MAC and mass-normalised shapes" || fail "identified modes"
import sys, json, numpy as np
T = sys.argv[1]
tr = json.load(open(f"{T}/truth.json"))
d = np.genfromtxt(f"{T}/id/modes.csv", delimiter=",", names=True)
d = np.atleast_1d(d)
assert len(d) == 3, f"{len(d)} modes"
for i in range(3):
    f, z = d["freq_hz"][i], d["damping_ratio"][i]
    df = abs(f / tr["freq_hz"][i] - 1); dz = abs(z / tr["zeta"][i] - 1)
    psi = np.array([d[f"{j}z_re"][i] + 1j * d[f"{j}z_im"][i] for j in (1, 2, 3)])
    phi = np.array(tr["phi"][i])
    mac = abs(np.vdot(psi, phi)) ** 2 / (np.vdot(psi, psi).real * phi @ phi)
    c = np.vdot(psi, phi); al = psi * c / abs(c)  # phase aligned: the sampled (zero-order-hold) FRF lags
    dm = np.linalg.norm(al - phi) / np.linalg.norm(phi)  # the continuous one by w dt / 2, which rotates the residues
    print(f"mode {i+1}: {f:.5f} Hz (true {tr['freq_hz'][i]:.5f}, {df:.1e}), zeta {z:.5f} (true {tr['zeta'][i]:.5f}, {dz:.1e}), MAC {mac:.6f}, |dphi| {dm:.1e}")
    assert df < 1e-3 and dz < 0.05 and mac > 0.99 and dm < 0.02
j = json.load(open(f"{T}/id/summary.json"))
assert j["mass_normalised"] and j["exp_window_tau_s"] == 4
assert min(e["frac"] for e in j["synthesis"]) > 0.99, j["synthesis"]
PYEOF
for f in modes.csv stabilisation.csv stabilisation.png synthesis.png summary.json; do
  [ -s "$T/id/$f" ] || fail "identify wrote no $f"
done
# bad input
expect_bad "order exceeds the data" "identify.order_max: model order 400 exceeds the data" -- \
  "$HDDYN" identify "$T/frf/frf.uff" --set identify.fmax_hz=20 --set identify.order_max=400 --out "$T/out_bad"
expect_bad "missing FRF file" "nofile.csv: cannot open" -- "$HDDYN" identify "$T/nofile.csv" --out "$T/out_bad"
printf 'freq_hz,H_1z_F_re,H_1z_F_im\n1,2\n' > "$T/short.csv"
expect_bad "short FRF row" "short.csv:2: 2 fields; the header has 3" -- "$HDDYN" identify "$T/short.csv" --out "$T/out_bad"
printf 'freq_hz,H_1z_F_re\n1,2\n' > "$T/noim.csv"
expect_bad "missing imaginary part" "H_1z_F_im is missing" -- "$HDDYN" identify "$T/noim.csv" --out "$T/out_bad"
printf 'freq_hz,H_hammer_F_re,H_hammer_F_im\n1,2,3\n' > "$T/nodof.csv"
expect_bad "response without DOF" "the response 'hammer' is not a DOF label" -- "$HDDYN" identify "$T/nodof.csv" --out "$T/out_bad"
expect_bad "odd band list" "selection.bands_hz: has 3 values" -- "$HDDYN" identify "$T/frf/frf.uff" --set selection.bands_hz=1,2,3 --out "$T/out_bad"
expect_bad "no FRF" "no FRF file given" -- "$HDDYN" identify --out "$T/out_bad"
head -n 20 "$T/frf/frf.uff" > "$T/trunc.uff"
expect_bad "truncated UFF" "trunc.uff:20: UFF record 1 (dataset 58): truncated" -- "$HDDYN" identify "$T/trunc.uff" --out "$T/out_bad"
{ cat "$T/frf/frf.uff"; printf '    -1\n  9999\nfoo\n    -1\n'; } > "$T/unknown.uff"
n=$(wc -l < "$T/frf/frf.uff")
expect_bad "unknown dataset" "unknown.uff:$((n + 2)): UFF record 4: unknown dataset 9999" -- "$HDDYN" identify "$T/unknown.uff" --out "$T/out_bad"
finish
