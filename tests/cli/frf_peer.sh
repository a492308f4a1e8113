# frf_peer.sh: hddyn frf's spectra and FRFs against scipy.signal on the same data: Welch
# cross spectra (scipy.signal.csd, Hann, 50% overlap, density scaling), the SISO H1 and
# ordinary coherence (scipy.signal.coherence), the MIMO H1 = (Gxx^-1 Gxy)^T and multiple
# coherence from scipy's spectra; and the same FRFs from the data written as UFF 58 time
# records (ASCII, as the standard lays them out) instead of CSV. Skips without numpy/scipy.
source "$(dirname "$0")/lib/common.bash"
need_numpy scipy.signal
$PY - "$T" <<'PYEOF' || { fail "could not generate the data"; finish; }
import sys, numpy as np, scipy.signal as ss
T = sys.argv[1]
rng = np.random.default_rng(7)
fs, n = 1024.0, 16384
a = rng.standard_normal(n); b = rng.standard_normal(n)
# three responses: IIR filters of both inputs plus a little noise
def res(f0, z):
    w = 2 * np.pi * f0 / fs
    return [1.0], [1, -2 * np.exp(-z * w) * np.cos(w), np.exp(-2 * z * w)]
y = []
for k, (f0, z, g) in enumerate([(60, 0.02, 0.7), (150, 0.05, 1.3), (300, 0.01, 0.4)]):
    num, den = res(f0, z)
    y.append(ss.lfilter(num, den, a) + g * ss.lfilter(num, den, b) + 0.05 * rng.standard_normal(n))
t = np.arange(n) / fs
cols = [t, a, b] + y
np.savetxt(f"{T}/d.csv", np.column_stack(cols), delimiter=",", header="time_s,A,B,3z,7-x,12y", comments="", fmt="%.17g")
# the same channels as UFF 58 time records (function type 1), ASCII real double 4E20.12
with open(f"{T}/d.uff", "w") as f:
    for name, node, d, x in [("A", 1, 3, a), ("B", 2, 3, b), ("3z", 3, 3, y[0]), ("7-x", 7, -1, y[1]), ("12y", 12, 2, y[2])]:
        f.write("%6d\n%6d\n" % (-1, 58))
        for s in [name, "NONE", "NONE", "NONE", "NONE"]: f.write("%-80s\n" % s)
        f.write("%5d%10d%5d%10d %-10s%10d%4d %-10s%10d%4d\n" % (1, 0, 0, 0, "NONE", node, d, "NONE", 0, 0))
        f.write("%10d%10d%10d%13.5E%13.5E%13.5E\n" % (4, n, 1, 0.0, 1 / fs, 0.0))
        for k in range(4): f.write("%10d%5d%5d%5d %-20s %-20s\n" % (17 if k == 0 else 0, 0, 0, 0, "NONE", "NONE"))
        for i in range(0, n, 4): f.write("".join("%20.12E" % v for v in x[i:i + 4]) + "\n")
        f.write("%6d\n" % -1)
PYEOF
run() { "$HDDYN" frf "$@" --set spectra.nfft=256 --set output.spectra=true --set output.plots=none --quiet; }
run "$T/d.csv" --ref A@1z --out "$T/siso" || fail "siso run"
run "$T/d.csv" --ref A@1z,B@2z --out "$T/mimo" || fail "mimo run"
run "$T/d.uff" --ref 1z,2z --out "$T/uff" || fail "uff input run"
$PY - "$T" <<'PYEOF' && ok "spectra, SISO/MIMO H1 and coherence match scipy; UFF input matches CSV input" || fail "peer comparison"
import sys, numpy as np, scipy.signal as ss
T = sys.argv[1]
d = np.genfromtxt(f"{T}/d.csv", delimiter=",", names=True)
fs = 1.0 / (d["time_s"][1] - d["time_s"][0])
ch = {"A": d["A"], "B": d["B"], "3z": d["3z"], "7-x": d["7x"], "12y": d["12y"]}
kw = dict(fs=fs, window="hann", nperseg=256, noverlap=128, detrend=False)
def G(x, y): f, g = ss.csd(ch[x], ch[y], **kw); return f, g
def load(p):
    with open(p) as fh: head = fh.readline().strip().split(",")
    return head, np.loadtxt(p, delimiter=",", skiprows=1)
worst = 0.0
def cmp(a, b, what, tol):
    global worst
    e = np.max(np.abs(a - b)) / np.max(np.abs(b))
    worst = max(worst, e)
    if e > tol: print(f"{what}: relative difference {e:.3g}"); sys.exit(1)
# SISO: spectra and H1, coherence
h, S = load(f"{T}/siso/spectra.csv")
f, gaa = G("A", "A")
sel = slice(1, 129)  # hddyn leaves 0 Hz out
assert np.allclose(S[:, 0], f[sel], rtol=0, atol=1e-9)
col = {n: i for i, n in enumerate(h)}
cmp(S[:, col["G_1z_1z_re"]] + 1j * S[:, col["G_1z_1z_im"]], gaa[sel], "Gaa", 1e-12)
for r in ["3z", "7-x", "12y"]:
    _, gay = G("A", r)
    cmp(S[:, col[f"G_1z_{r}_re"]] + 1j * S[:, col[f"G_1z_{r}_im"]], gay[sel], f"G_A_{r}", 1e-12)
    _, gyy = ss.welch(ch[r], **kw)
    cmp(S[:, col[f"G_{r}_{r}"]], gyy[sel], f"G_{r}{r}", 1e-12)
hf, F = load(f"{T}/siso/frf.csv")
cf = {n: i for i, n in enumerate(hf)}
for r in ["3z", "7-x", "12y"]:
    _, gay = G("A", r)
    cmp(F[:, cf[f"H_{r}_1z_re"]] + 1j * F[:, cf[f"H_{r}_1z_im"]], (gay / gaa)[sel], f"H1 {r}", 1e-12)
    _, coh = ss.coherence(ch["A"], ch[r], **kw)
    cmp(F[:, cf[f"coh_{r}_1z"]], coh[sel], f"coherence {r}", 1e-11)
# MIMO
hf, F = load(f"{T}/mimo/frf.csv")
cf = {n: i for i, n in enumerate(hf)}
refs = ["A", "B"]
Gxx = np.array([[G(i, j)[1] for j in refs] for i in refs])  # [i, j, f]
for r in ["3z", "7-x", "12y"]:
    Gxy = np.array([G(i, r)[1] for i in refs])
    _, gyy = ss.welch(ch[r], **kw)
    Hm = np.array([np.linalg.solve(Gxx[:, :, k], Gxy[:, k]) for k in range(len(f))])
    mc = np.real(np.einsum("ki,ik->k", Hm, np.conj(Gxy))) / gyy
    for i, lab in enumerate(["1z", "2z"]):
        cmp(F[:, cf[f"H_{r}_{lab}_re"]] + 1j * F[:, cf[f"H_{r}_{lab}_im"]], Hm[sel, i], f"MIMO H1 {r}/{lab}", 1e-10)
        cmp(F[:, cf[f"coh_{r}_{lab}"]], mc[sel], f"multiple coherence {r}", 1e-10)
# UFF time records in: the same FRFs (the UFF holds 13 digits, the abscissa increment 6)
hu, U = load(f"{T}/uff/frf.csv")
assert hu == hf, (hu, hf)
cmp(U[:, 1:], F[:, 1:], "UFF vs CSV input", 1e-8)
print(f"largest relative difference {worst:.3g}")
PYEOF
finish
