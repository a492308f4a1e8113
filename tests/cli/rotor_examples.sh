# rotor_examples.sh: the examples of Friswell, Penny, Garvey and Lees, Dynamics of Rotating
# Machines (2010), section 5.9, that ship as examples/rotor/friswell_5_9_*.ini, each run through
# `hddyn rotor` and checked against mathematics rather than against printed digits (the book's
# tables for these examples are not reproduced here; 5.9.1's are, in test_rotordyn.c):
#  5.9.2 anisotropic bearings (1, 0.8 MN/m): at 0 rpm the x and y planes decouple, so the
#        frequencies are those of the same rotor on 1 MN/m and on 0.8 MN/m isotropic bearings
#        solved separately; undamped with M, K symmetric and G skew, every eigenvalue stays on
#        the imaginary axis at every speed.
#  5.9.3 strongly anisotropic (1, 0.2 MN/m): the planar identity again, and at 4000 rpm modes
#        whose nodes whirl both ways: the sense of every node's orbit computed here from the
#        mode shapes in modes.vtu (sign of Im(U conj V)) agrees with the whirl hddyn reports.
#  5.9.4 symmetric cross-coupling (kxy = kyx = 0.5 MN/m): the bearing's principal stiffnesses
#        1.5 and 0.5 MN/m at 45 degrees, so at 0 rpm the frequencies are those of the rotor on
#        1.5 and on 0.5 MN/m isotropic bearings; conservative: undamped at every speed.
#  5.9.5 damped bearings (3 kN s/m): log decrement = 2 pi zeta / sqrt(1 - zeta^2) and
#        wd = wn sqrt(1 - zeta^2) in every row; every mode damped (zeta > 0); at 0 rpm every
#        eigenvalue double (x and y planes alike).
#  5.9.6 short-bearing journals: the onset of instability hddyn interpolates is bracketed by
#        two direct solves 1% below (every mode damped) and 1% above (a mode with zeta < 0),
#        and the unstable mode whirls forward near half the running speed (oil whirl).
#  5.9.9 the overhung rotor made a massless Euler-Bernoulli shaft on pinned supports: the FE
#        frequencies at 0 and 4000 rpm equal the roots of the Stodola-Green equation of the disk
#        on the overhang's flexibility (closed form), forward and backward.
source "$(dirname "$0")/lib/common.bash"
PY=/usr/bin/python3 # Debian's: the checks use its standard library only
ex="$SRC/examples/rotor"
np=(--set output.plots=none)
run() { # name example [--set ...]: runs hddyn rotor into $T/name
  local name=$1 file=$2
  shift 2
  "$HDDYN" rotor "$ex/$file" --out "$T/$name" --quiet "${np[@]}" "$@" > "$T/$name.txt" 2>&1 ||
    { fail "$name: hddyn rotor exit $?: $(tail -3 "$T/$name.txt")"; return 1; }
}

# planar identity at 0 rpm: the anisotropic rotor's frequencies = the two isotropic rotors'
planar() { # name example kx ky
  local name=$1 file=$2 kx=$3 ky=$4
  run "${name}_0" "$file" --set analysis.speeds_rpm=0 --set analysis.modes=6 || return
  for k in $kx $ky; do
    run "${name}_iso_$k" friswell_5_9_1.ini --set analysis.speeds_rpm=0 --set analysis.modes=8 \
      --set bearing.a.kxx=$k --set bearing.a.kyy=$k --set bearing.b.kxx=$k --set bearing.b.kyy=$k || return
  done
  "$PY" - "$T/${name}_0/campbell.csv" "$T/${name}_iso_$kx/campbell.csv" "$T/${name}_iso_$ky/campbell.csv" <<'PY' \
    && ok "$name: 0 rpm frequencies = the planes on $kx and $ky N/m solved apart" || fail "$name: planar identity"
import csv, sys
wd = lambda f: [float(r["wd_hz"]) for r in csv.DictReader(open(f))]
a = wd(sys.argv[1])
# each isotropic frequency comes as an x, y pair: one of each pair belongs to each plane
planes = sorted(wd(sys.argv[2])[::2] + wd(sys.argv[3])[::2])
for p in (wd(sys.argv[2]), wd(sys.argv[3])):
    assert all(abs(p[2 * i] / p[2 * i + 1] - 1) < 1e-10 for i in range(len(p) // 2)), p
worst = max(abs(x / y - 1) for x, y in zip(a, planes[:len(a)]))
print("  anisotropic:", " ".join("%.6g" % x for x in a), "; planes:", " ".join("%.6g" % x for x in planes[:6]),
      "; worst %.1e" % worst)
sys.exit(0 if len(a) == 6 and worst < 1e-10 else 1)
PY
}

undamped() { # name: every mode at every speed has |zeta| at round-off
  "$PY" - "$T/$1/campbell.csv" <<'PY' && ok "$1: undamped at every speed (|zeta| < 1e-10)" || fail "$1: eigenvalues off the imaginary axis"
import csv, sys
z = [abs(float(r["damping_ratio"])) for r in csv.DictReader(open(sys.argv[1]))]
print("  %d modes, largest |zeta| %.1e" % (len(z), max(z)))
sys.exit(0 if z and max(z) < 1e-10 else 1)
PY
}

# 5.9.2
planar fr592 friswell_5_9_2.ini 1e6 0.8e6
run fr592 friswell_5_9_2.ini && undamped fr592

# 5.9.3: the whirl of every node from the shapes at 4000 rpm
planar fr593 friswell_5_9_3.ini 1e6 0.2e6
if run fr593 friswell_5_9_3.ini; then
  undamped fr593
  "$PY" - "$T/fr593/modes.vtu" "$T/fr593/campbell.csv" <<'PY' && ok "fr593: per-node whirl from the shapes agrees with the reported whirl; mixed modes at 4000 rpm" || fail "fr593: whirl directions"
import csv, re, sys
vtu = open(sys.argv[1]).read()
speed = float(re.search(r'Name="speed_rpm"[^>]*>\s*([^<\s]+)', vtu).group(1))
assert abs(speed - 4000) < 1e-9, speed
rows = [r for r in csv.DictReader(open(sys.argv[2])) if abs(float(r["speed_rpm"]) - 4000) < 1e-9]
nn = 7
mixed = 0
for r in rows:
    k = int(r["mode"])
    arr = lambda part: [float(x) for x in re.search(r'Name="mode_%d_%s"[^>]*>(.*?)</DataArray>' % (k, part), vtu, re.S).group(1).split()]
    re_, im_ = arr("re"), arr("im")
    dets, amps = [], []
    for i in range(nn):
        U = complex(re_[3 * i], im_[3 * i]); V = complex(re_[3 * i + 1], im_[3 * i + 1])
        dets.append((U * V.conjugate()).imag)  # > 0: forward (counter-clockwise about +z)
        amps.append((abs(U + 1j * V) + abs(U - 1j * V)) / 2)
    big = [d for d, a in zip(dets, amps) if a > 1e-3 * max(amps) and abs(d) > 1e-9 * max(amps) ** 2]
    sense = "forward" if all(d > 0 for d in big) else "backward" if all(d < 0 for d in big) else "mixed"
    print("  mode %d %.5g Hz: reported %s, from the shapes %s (%d nodes forward, %d backward)"
          % (k, float(r["wd_hz"]), r["whirl"], sense, sum(d > 0 for d in big), sum(d < 0 for d in big)))
    assert sense == r["whirl"], (k, sense, r["whirl"])
    mixed += sense == "mixed"
sys.exit(0 if len(rows) == 6 and mixed >= 2 else 1)
PY
fi

# 5.9.4: symmetric cross-coupling = principal stiffnesses 1.5 and 0.5 MN/m
planar fr594 friswell_5_9_4.ini 1.5e6 0.5e6
run fr594 friswell_5_9_4.ini && undamped fr594

# 5.9.5: damping identities
if run fr595 friswell_5_9_5.ini; then
  "$PY" - "$T/fr595/campbell.csv" <<'PY' && ok "fr595: log decrement and wd from zeta in every row, every mode damped, double roots at 0 rpm" || fail "fr595: damping"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
worst = 0
for r in rows:
    z, wn, wd, ld = (float(r[c]) for c in ("damping_ratio", "wn_hz", "wd_hz", "log_dec"))
    assert 0 < z < 1, r
    worst = max(worst, abs(ld / (2 * math.pi * z / math.sqrt(1 - z * z)) - 1), abs(wd / (wn * math.sqrt(1 - z * z)) - 1))
z0 = [(float(r["wd_hz"]), float(r["damping_ratio"])) for r in rows if float(r["speed_rpm"]) == 0]
pairs = max(max(abs(z0[2 * i][0] / z0[2 * i + 1][0] - 1), abs(z0[2 * i][1] / z0[2 * i + 1][1] - 1)) for i in range(3))
zs = sorted(set(round(float(r["damping_ratio"]), 6) for r in rows))
print("  %d rows, worst identity error %.1e, 0 rpm pairs equal to %.1e; zeta %.4g .. %.4g" % (len(rows), worst, pairs, zs[0], zs[-1]))
sys.exit(0 if worst < 1e-12 and pairs < 1e-9 else 1)
PY
fi

# 5.9.6: the onset of oil whirl, bracketed by direct solves
if run fr596 friswell_5_9_6.ini; then
  on=$(json_get "$T/fr596/summary.json" "j['stability']['onset_rpm']")
  if [ "$on" = None ]; then fail "fr596: no onset in 100-4000 rpm"; else
    lo=$("$PY" -c "print($on * 0.99)"); hi=$("$PY" -c "print($on * 1.01)")
    run fr596_b friswell_5_9_6.ini --set analysis.speeds_rpm="$lo, $hi" &&
    "$PY" - "$T/fr596_b/campbell.csv" "$on" <<'PY' && ok "fr596: onset $on rpm: damped 1% below, a negatively damped forward half-speed whirl 1% above" || fail "fr596: onset not bracketed"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sp = sorted(set(float(r["speed_rpm"]) for r in rows))
below = [r for r in rows if float(r["speed_rpm"]) == sp[0]]
above = [r for r in rows if float(r["speed_rpm"]) == sp[1]]
zb = min(float(r["damping_ratio"]) for r in below)
un = min(above, key=lambda r: float(r["damping_ratio"]))
ratio = float(un["wd_hz"]) * 60 / sp[1]
print("  onset %s rpm; 1%% below: least zeta %.3g; 1%% above: mode %s zeta %.3g, %s, wd / Omega = %.3f"
      % (sys.argv[2], zb, un["mode"], float(un["damping_ratio"]), un["whirl"], ratio))
sys.exit(0 if zb > 0 and float(un["damping_ratio"]) < 0 and un["whirl"] == "forward" and 0.4 < ratio < 0.55 else 1)
PY
  fi
fi

# 5.9.9: massless Euler-Bernoulli shaft on pinned supports at 0 and 1 m, disk 0.5 m beyond
if run fr599 friswell_5_9_9.ini --set rotor.rho=0 --set disk.end.rho=7810 --set rotor.shear=false --set analysis.speeds_rpm="0, 4000" \
     --set analysis.modes=4 --set bearing.a.kxx=0 --set bearing.a.kyy=0 --set bearing.b.kxx=0 --set bearing.b.kyy=0 \
     --set support.pa.node=0 --set support.pa.fixed=translations --set support.pb.node=4 --set support.pb.fixed=translations; then
  "$PY" - "$T/fr599/campbell.csv" <<'PY' && ok "fr599: overhung disk on the massless shaft = Stodola-Green closed form at 0 and 4000 rpm" || fail "fr599: overhung closed form"
import csv, math, sys
E, d, l, a = 211e9, 0.05, 1.0, 0.5
I = math.pi * d ** 4 / 64
ro, ri, t, rho = 0.175, 0.025, 0.07, 7810
m = rho * math.pi * (ro ** 2 - ri ** 2) * t
Ip = m * (ro ** 2 + ri ** 2) / 2
Id = Ip / 2 + m * t ** 2 / 12
# flexibility of the overhang tip (force, moment) -> (deflection, slope), Euler-Bernoulli
f11, f12, f22 = a * a * (l + a) / (3 * E * I), a * (2 * l + 3 * a) / (6 * E * I), (l + 3 * a) / (3 * E * I)
det = f11 * f22 - f12 * f12
k11, k12, k22 = f22 / det, -f12 / det, f11 / det  # the stiffness: inverse of the flexibility
def bisect(g, lo, hi):
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (g(lo) > 0) == (g(mid) > 0): lo = mid
        else: hi = mid
    return 0.5 * (lo + hi)
rows = list(csv.DictReader(open(sys.argv[1])))
worst = 0
for rpm in (0.0, 4000.0):
    W = rpm * math.pi / 30
    roots = []
    for sgn in (1, -1):  # forward: + Ip W w
        # (k11 - m w^2)(k22 - Id w^2 + sgn Ip W w) - k12^2 = 0: its positive roots, by bracketing and bisection
        g = lambda w: (k11 - m * w * w) * (k22 - Id * w * w + sgn * Ip * W * w) - k12 * k12
        grid = [2000.0 * i / 20000 for i in range(1, 20001)]
        roots += [(bisect(g, u, v), "forward" if sgn > 0 else "backward") for u, v in zip(grid, grid[1:]) if (g(u) > 0) != (g(v) > 0)]
    roots.sort()
    got = [(float(r["wd_hz"]) * 2 * math.pi, r["whirl"]) for r in rows if float(r["speed_rpm"]) == rpm]
    print("  %g rpm: closed form" % rpm, " ".join("%.6g %s" % (w, s[0].upper()) for w, s in roots),
          "; hddyn", " ".join("%.6g %s" % (w, s[0].upper()) for w, s in got))
    assert len(got) == 4 and len(roots) == 4
    for (w1, s1), (w2, s2) in zip(roots, got):
        worst = max(worst, abs(w2 / w1 - 1))
        assert rpm == 0 or s1 == s2, (rpm, s1, s2)
print("  worst relative difference %.1e" % worst)
sys.exit(0 if worst < 1e-9 else 1)
PY
fi
finish
