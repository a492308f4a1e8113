# actuator_bad_input.sh: bad scenarios and options exit 2, name file:line, write nothing.
source "$(dirname "$0")/lib/common.bash"
bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" actuator "$T/bad.ini" --out "$T/out_bad"; } # name, needle, ini text
bad "two forms of k" "bad.ini:3: [bearing] Omega1 conflicts with k" "[bearing]\nk = 1e7\nOmega1 = 100\n"
bad "three forms of damping" "bad.ini:3: [bearing] eta1 conflicts with zeta" "[bearing]\nzeta = 0.1\neta1 = 3\n"
bad "two forms of clearance" "bad.ini:3: [bearing] r conflicts with R" "[bearing]\nR = 1e-3\nr = 1e-9\n"
bad "servo forms" "bad.ini:3: [servo] eta2 conflicts with K2" "[servo]\nK2 = 100\neta2 = 5\n"
bad "negative mass" "bad.ini:2: [actuator] M" "[actuator]\nM = -0.5\n"
bad "zero rpm" "bad.ini:2: [track] rpm" "[track]\nrpm = 0\n"
bad "nan" "bad.ini:2: [bearing] R: 'nan' is not a finite number" "[bearing]\nR = nan\n"
bad "dt not dividing a revolution" "bad.ini:3: [solver] dt: 1/dt" "[solver]\n\ndt = 0.3\n"
bad "revolutions not whole steps" "bad.ini:2: [solver] revolutions" "[solver]\nrevolutions = 1.00005\n"
bad "seek interval not whole steps" "bad.ini:2: [track] seek_interval" "[track]\nseek_interval = 0.00015\n"
bad "unknown key" "bad.ini:2: unknown key 'mass' in [actuator]" "[actuator]\nmass = 1\n"
bad "unknown method" "bad.ini:2: [solver] method" "[solver]\nmethod = euler\n"
bad "hertz without kh" "bad.ini:2: [bearing] contact: contact = hertz needs bearing.kh" "[bearing]\ncontact = hertz\n"
bad "hertz with exact" "only solver.method = cvode" "[bearing]\ncontact = hertz\nkh = 1e10\n"
bad "degenerate l3 = l2" "bad.ini:3: [actuator] l3" "[actuator]\nl2 = 0.01\nl3 = 0.01\n"
bad "zeta without stiffness" "bad.ini:3: [bearing] zeta" "[bearing]\nk = 0\nzeta = 0.1\n"
# a steady window longer than the run (issue 12 item 3): refused at the key, not shortened
bad "steady window > run" "bad.ini:2: [metrics] steady_revs: the steady window of 20 revolutions is longer than the run" "[metrics]\nsteady_revs = 20\n"
bad "run < default window" "bad.ini:2: [solver] revolutions: a run of 2 revolutions is shorter than the steady window" "[solver]\nrevolutions = 2\n"
expect_bad "--set steady_revs" "--set metrics.steady_revs: the steady window" -- "$HDDYN" actuator --set metrics.steady_revs=20 --out "$T/out_bad"
expect_bad "sweep point: window > run" "is not a valid actuator run" -- "$HDDYN" sweep --param metrics.steady_revs=2,20 --out "$T/out_bad"
expect_bad "stability: window > run" "--set metrics.steady_revs" -- "$HDDYN" stability --set metrics.steady_revs=20 --out "$T/out_bad"
expect_bad "--method" "--method foo: unknown method" -- "$HDDYN" actuator --method foo --out "$T/out_bad"
expect_bad "--set dt" "--set solver.dt" -- "$HDDYN" actuator --set solver.dt=0.3 --out "$T/out_bad"
expect_bad "missing file" "cannot open" -- "$HDDYN" actuator "$T/none.ini" --out "$T/out_bad"
# chattering bound: a failure of the analysis (exit 1), nothing written
rm -rf "$T/out_bad"
"$HDDYN" actuator --set bearing.R=1e-2 --set solver.dt=0.1 --set solver.max_events_per_step=1 --out "$T/out_bad" 2>"$T/err"
rc=$?
[ $rc -eq 1 ] && grep -q chattering "$T/err" && [ ! -e "$T/out_bad" ] && ok "chattering bound -> exit 1: $(cat "$T/err")" \
  || fail "chattering: rc $rc $(cat "$T/err")"
finish
