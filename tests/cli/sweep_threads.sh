# sweep_threads.sh: results.csv has the same bytes whatever -j; a sweep point gives exactly
# the summary of a single `hddyn actuator` run with the same settings; plots are written.
source "$(dirname "$0")/lib/common.bash"
P=(--param bearing.R=log:1e-4:1e-1:4 --param servo.Omega2=11.9,15.47 --set solver.revolutions=6 --set metrics.steady_revs=2)
"$HDDYN" sweep "${P[@]}" -j 1 --out "$T/j1" --quiet || fail "sweep -j 1"
"$HDDYN" sweep "${P[@]}" -j 2 --out "$T/j2" --quiet || fail "sweep -j 2"
cmp -s "$T/j1/results.csv" "$T/j2/results.csv" && ok "-j 1 and -j 2: identical results.csv" || fail "-j changes results.csv"
[ "$(wc -l <"$T/j1/results.csv")" -eq 9 ] && ok "8 points" || fail "row count $(wc -l <"$T/j1/results.csv")"
head -1 "$T/j1/results.csv" | grep -q '^point,bearing.R,servo.Omega2,max_abs_Yp,max_abs_Eh,impacts_per_rev,.*eh_amplification,vibration_type,.*,status$' \
  && ok "header" || fail "header: $(head -1 "$T/j1/results.csv")"
[ -s "$T/j1/max_abs_Eh.png" ] && ok "colour map written" || fail "no max_abs_Eh.png"
# every point with Omega2 = 15.47 against a single hddyn actuator run with the same settings
# (sinusoidal-like, fundamental and high-frequency impact points): every metric identical
if "$HDDYN" help actuator >/dev/null 2>&1; then
  for R in 0.0001 0.001 0.01 0.1; do
    "$HDDYN" actuator --set solver.revolutions=6 --set metrics.steady_revs=2 --set bearing.R=$R --set servo.Omega2=15.47 \
      --set output.history=false --out "$T/single$R" >/dev/null || fail "hddyn actuator R=$R"
    python3 - "$T/j1/results.csv" "$T/single$R/summary.json" $R <<'PY' && ok "sweep point R=$R == hddyn actuator" || fail "sweep point R=$R differs from hddyn actuator"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
row = [r for r in rows if float(r["bearing.R"]) == float(sys.argv[3]) and float(r["servo.Omega2"]) == 15.47][0]
j = json.load(open(sys.argv[2]))
bad = 0
j["settling_rev"] = j["settling_rev"][0]  # results.csv holds the first seek's
for k in ("max_abs_Yp", "max_abs_Eh", "impacts_per_rev", "contact_fraction", "ref_max_abs_Eh", "eh_amplification",
          "settling_rev", "events", "onsets", "separations_steady", "grazings", "max_events_in_step"):
    a, b = row[k], j[k]
    same = (a == "" and b is None) if (a == "" or b is None) else float(a) == float(b)
    if not same:
        print("differs:", k, a, b); bad = 1
if row["vibration_type"] != j["vibration_type"]:
    print("differs: vibration_type", row["vibration_type"], j["vibration_type"]); bad = 1
sys.exit(bad)
PY
  done
else
  echo "skip: hddyn actuator is not built yet: point equivalence not checked"
fi
# one parameter: a line plot
"$HDDYN" sweep --param bearing.R=log:1e-4:1e-2:3 --set solver.revolutions=4 --set metrics.steady_revs=2 \
  --plot impacts_per_rev --out "$T/one" --quiet && [ -s "$T/one/impacts_per_rev.png" ] && ok "line plot" || fail "line plot"
# Monte Carlo: the same draws whatever -j, and different ones for another seed
M=(--param bearing.zeta=normal:0.05:0.005 --samples 6 --set solver.revolutions=4 --set metrics.steady_revs=2 --quiet)
"$HDDYN" sweep "${M[@]}" --seed 3 -j 1 --out "$T/m1" && "$HDDYN" sweep "${M[@]}" --seed 3 -j 2 --out "$T/m2" \
  && "$HDDYN" sweep "${M[@]}" --seed 4 -j 2 --out "$T/m3" || fail "monte carlo runs"
cmp -s "$T/m1/results.csv" "$T/m2/results.csv" && ok "Monte Carlo: same bytes for -j 1 and -j 2" || fail "Monte Carlo -j"
cmp -s "$T/m1/results.csv" "$T/m3/results.csv" && fail "another seed gave the same draws" || ok "another seed, other draws"
# OpenBLAS's sequential build has no locks (a 2-thread sweep on it once returned NaN): a sweep
# asked for 2 threads runs on 1, says so, and gives the same results.csv as -j 1
SER=/usr/lib/x86_64-linux-gnu/openblas-serial
if [ -e "$SER/libblas.so.3" ] && [ -e "$SER/liblapack.so.3" ]; then
  LD_LIBRARY_PATH=$SER "$HDDYN" sweep "${P[@]}" -j 2 --out "$T/serial" --quiet 2>"$T/serial.err" || fail "sweep on serial OpenBLAS"
  grep -q "not safe to call from several threads.*running on 1 thread" "$T/serial.err" \
    && ok "serial OpenBLAS: note, one thread" || fail "serial OpenBLAS: no note: $(cat "$T/serial.err")"
  cmp -s "$T/j1/results.csv" "$T/serial/results.csv" && ok "serial OpenBLAS: results.csv as -j 1's" \
    || fail "serial OpenBLAS: results differ from -j 1's"
  "$HDDYN" sweep "${P[@]}" -j 2 --out "$T/j2b" --quiet 2>"$T/j2.err"
  grep -q "not safe" "$T/j2.err" && fail "note on a thread-safe BLAS" || ok "no note on the system BLAS"
else
  echo "skip: $SER not installed (scripts/install-deps --test): the serial-BLAS fallback is not checked"
fi
finish
