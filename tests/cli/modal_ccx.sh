# modal_ccx.sh: hddyn against CalculiX (ccx, a peer code) on the same decks.
# ccx expands each B31 beam and S4 shell into 20-node bricks (C3D20R), which are stiffer on
# coarse meshes and converge to the beam/shell answer under refinement. Checks, with the
# reasons for their tolerances:
#  - cantilever beam (examples/modal/cantilever_b31.inp, 20 B31, and the same beam with 80):
#    ccx's largest difference to hddyn over the first 8 modes shrinks with refinement (by more
#    than 4x; hddyn itself moves < 0.1%), and at 80 elements the two agree within 1% (measured: 0.4%);
#    hddyn's bending modes lie within 0.5% of Euler-Bernoulli (L/h = 50: shear and rotary
#    inertia lower them by < 0.3%);
#  - cantilever plate (examples/modal/plate_cantilever_s4.inp, 20 x 10 S4): within 4% (one
#    brick through the thickness against a Mindlin shell with lumped mass; measured: 3.5%,
#    ccx above, hddyn below the converged values: against the Richardson limit of hddyn's
#    80 x 40 and 160 x 80 meshes hddyn is within 1.7% and ccx within 2.0% on all 8 modes).
# The thesis arm is solved by both and printed side by side, not asserted: its one-element
# members are where the brick expansion stiffens most (docs/modal.md).
source "$(dirname "$0")/lib/common.bash"
command -v ccx >/dev/null || { echo "ccx not installed (scripts/install-deps --test)"; exit 77; }
CHECK="python3 $SRC/tests/cli/modal_check.py"

compare() { # name deck nmodes reltol
  local name=$1 deck=$2 n=$3 tol=$4 base
  base=$(basename "$deck" .inp)
  mkdir -p "$T/ccx_$base" && cp "$deck" "$T/ccx_$base/"
  (cd "$T/ccx_$base" && ccx -i "$base" >ccx.log 2>&1) || { fail "$name: ccx failed"; return; }
  $CHECK ccxfreq "$T/ccx_$base/$base.dat" | head -"$n" > "$T/$base.ccx"
  "$HDDYN" modal "$deck" --modes "$n" --plots 0 --out "$T/h_$base" >/dev/null 2>"$T/$base.err" \
    || { fail "$name: hddyn failed: $(cat "$T/$base.err")"; return; }
  $CHECK col "$T/h_$base/frequencies.csv" freq_hz > "$T/$base.hdd"
  python3 - "$T/$base.hdd" "$T/$base.ccx" "$tol" "$name" <<'PY' && ok "$name: hddyn = ccx within $tol" || fail "$name: hddyn vs ccx"
import sys
h = [float(x) for x in open(sys.argv[1])]
c = [float(x) for x in open(sys.argv[2])]
tol = float(sys.argv[3])
assert len(h) == len(c), (len(h), len(c))
worst = 0.0
print("  %s: mode  hddyn_hz  ccx_hz  diff" % sys.argv[4])
for k, (a, b) in enumerate(zip(h, c), 1):
    d = (a - b) / b
    worst = max(worst, abs(d))
    print("   %2d %10.4f %10.4f %+7.3f%%" % (k, a, b, 100 * d))
sys.exit(0 if worst <= tol else 1)
PY
}

compare "cantilever beam, 20 elements" "$SRC/examples/modal/cantilever_b31.inp" 8 0.05
python3 - "$T/cantilever_b31_80.inp" <<'PY'
import sys
n, L = 80, 1.0
lines = ["*HEADING", "the beam of examples/modal/cantilever_b31.inp with %d elements" % n, "*NODE, NSET=ALL"]
lines += ["%d, %.9g, 0, 0" % (i + 1, L * i / n) for i in range(n + 1)]
lines += ["*NSET, NSET=ROOT", "1", "*ELEMENT, TYPE=B31, ELSET=BEAM"]
lines += ["%d, %d, %d" % (i + 1, i + 1, i + 2) for i in range(n)]
lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", "2.1E11, 0.3", "*DENSITY", "7850.",
          "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT", "0.02, 0.01", "0., 1., 0.",
          "*BOUNDARY", "ROOT, 1, 6", "*STEP", "*FREQUENCY", "8", "*END STEP"]
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
compare "cantilever beam, 80 elements" "$T/cantilever_b31_80.inp" 8 0.01
python3 - "$T" <<'PY' && ok "ccx converges to hddyn under refinement; hddyn converged already" || fail "beam refinement"
import sys
t = sys.argv[1]
r = lambda f: [float(x) for x in open(t + "/" + f)]
h20, c20, h80, c80 = r("cantilever_b31.hdd"), r("cantilever_b31.ccx"), r("cantilever_b31_80.hdd"), r("cantilever_b31_80.ccx")
d20 = max(abs(c - h) / h for c, h in zip(c20, h80))
d80 = max(abs(c - h) / h for c, h in zip(c80, h80))
dh = max(abs(a - b) / b for a, b in zip(h20, h80))
print("  ccx - hddyn(80): %.3f%% at 20 elements, %.3f%% at 80; hddyn 20 vs 80: %.4f%%" % (100 * d20, 100 * d80, 100 * dh))
sys.exit(0 if d80 < d20 / 4 and dh < 1e-3 else 1)
PY
python3 - "$T/cantilever_b31.hdd" <<'PY' && ok "beam bending modes within 0.5% of Euler-Bernoulli" || fail "beam against Euler-Bernoulli"
import math, sys
h = [float(x) for x in open(sys.argv[1])]
E, rho, a, b, L = 2.1e11, 7850.0, 0.02, 0.01, 1.0
A = a * b
eb = sorted((bl ** 2 / (2 * math.pi * L ** 2)) * math.sqrt(E * I / (rho * A))
            for I in (a * b ** 3 / 12, b * a ** 3 / 12) for bl in (1.87510407, 4.69409113, 7.85475744))
# each analytic bending frequency has an hddyn mode within 0.5% (torsion/axial modes interleave)
worst = max(min(abs(x - f) / f for x in h) for f in eb[:5])
print("  worst bending-mode error against Euler-Bernoulli: %.3f%%" % (100 * worst))
sys.exit(0 if worst <= 0.005 else 1)
PY
compare "cantilever plate" "$SRC/examples/modal/plate_cantilever_s4.inp" 8 0.04

# the thesis arm, both codes, printed
mkdir -p "$T/ccx_arm" && cp "$SRC/examples/thesis/arm.inp" "$T/ccx_arm/"
if (cd "$T/ccx_arm" && ccx -i arm >ccx.log 2>&1) && "$HDDYN" modal "$SRC/examples/thesis/arm.inp" --modes 5 --plots 0 --out "$T/h_arm" >/dev/null 2>&1; then
  paste -d' ' <($CHECK col "$T/h_arm/frequencies.csv" freq_hz) <($CHECK ccxfreq "$T/ccx_arm/arm.dat" | head -5) |
    awk 'BEGIN{print "  arm.inp: mode hddyn_hz ccx_hz"} {printf "   %d %10.1f %10.1f\n", NR, $1, $2}'
  ok "thesis arm solved by both"
else
  fail "thesis arm: ccx or hddyn failed"
fi
finish
