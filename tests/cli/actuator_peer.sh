# actuator_peer.sh: `exact` against an independent high-accuracy solution (scipy solve_ivp
# DOP853, rtol 1e-13, terminal events and restarts; bench/actuator_peer.py writes its own
# field from the nondimensional equations): Y_p and E_h within 1e-9 over 10 revolutions at
# R = 1e-2 (issue 3's target). Skips when Debian's python3 lacks numpy/scipy.
source "$(dirname "$0")/lib/common.bash"
need_numpy scipy
"$HDDYN" actuator --out "$T/o" --quiet --set output.plots=false || fail "run"
$PY "$SRC/bench/actuator_peer.py" "$T/o/summary.json" "$T/peer.csv" > "$T/peer.out" || fail "peer"
d=$($PY -c "
import numpy as np
a = np.loadtxt('$T/o/history.csv', delimiter=',', skiprows=1)
b = np.loadtxt('$T/peer.csv', delimiter=',', skiprows=1)
assert a.shape[0] == b.shape[0] and abs(a[:, 0] - b[:, 0]).max() < 1e-12
print('%.3g' % max(abs(a[:, 1] - b[:, 1]).max(), abs(a[:, 2] - b[:, 2]).max()))")
ne=$(awk '{print $2}' "$T/peer.out")
[ "$ne" = "$(json_get "$T/o/summary.json" "j['events']")" ] && ok "peer finds the same $ne transitions" || fail "peer events $ne"
$PY -c "import sys; sys.exit(0 if float('$d') <= 1e-9 else 1)" && ok "exact vs DOP853: max |dYp|, |dEh| = $d <= 1e-9" \
  || fail "exact vs DOP853: $d > 1e-9"
finish
