# servo_bad_input.sh: bad servo scenarios exit 2 with file:line and write nothing; an unstable
# closed loop exits 1 naming the case and its pole, and writes nothing.
source "$(dirname "$0")/lib/common.bash"
PLANT="[plant]\nfreq_hz = 90, 4100\nzeta = 0.5, 0.02\ngain = 1, -1\n"
PID="[tf1]\nrate = slow\nnum = 0.043243243243243246, -0.08525525525525525, 0.042042042042042045\nden = 1, -1, 0\n"
bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" servo "$T/bad.ini" --out "$T/out_bad" --set servo.revolutions=5; } # name, needle, ini text
bad "missing column" "bad.ini:2: [plant] freq_hz: the modal table has no column gain" \
  "[plant]\nfreq_hz = 90, 4100\nzeta = 0.5, 0.02\n$PID"
bad "column lengths" "bad.ini:4: [plant] gain: the modal table's columns differ in length" \
  "[plant]\nfreq_hz = 90, 4100\nzeta = 0.5, 0.02\ngain = 1\n$PID"
bad "no modal table" "[plant] freq_hz: the modal table is missing" "$PID"
bad "undamped resonance" "bad.ini:3: [plant] zeta: mode 2 at 4100 Hz has damping 0" \
  "[plant]\nfreq_hz = 90, 4100\nzeta = 0.5, 0\ngain = 1, -1\n$PID"
bad "perturbation rows" "bad.ini:5: [plant] dF_pct: has 3 values: give whole rows of 2 values" \
  "${PLANT}dF_pct = 0, 0, 5\n$PID"
bad "unstable controller" "bad.ini:6: [tf1] rate: controller block tf1 is unstable: pole 1.2" \
  "$PLANT[tf1]\nrate = slow\nnum = 1\nden = 1, -1.2\n"
bad "notch above Nyquist" "bad.ini:11: [notch] freq_hz: notch at 30000 Hz must lie above 0 and below the Nyquist frequency 26400 Hz" \
  "$PLANT$PID[notch]\nrate = fast\nfreq_hz = 4100, 30000\ndepth_db = -10\nwidth = 0.2\n"
bad "slow notch above Nyquist" "below the Nyquist frequency 13200 Hz" \
  "$PLANT$PID[notch]\nrate = slow\nfreq_hz = 14000\ndepth_db = -10\nwidth = 0.2\n"
bad "delay too long" "bad.ini:5: [plant] delay_s: 0.001 s is 52.8 input periods" "${PLANT}delay_s = 1e-3\n$PID"
bad "slow after fast" "every slow block must come before every fast one" \
  "$PLANT[tf1]\nrate = fast\nnum = 0.01\nden = 1\n[tf2]\nrate = slow\nnum = 1\nden = 1\n"
bad "no controller" "no controller block is switched on" "$PLANT"
bad "tf without den" "[tf2] has a num but no den" "$PLANT$PID[tf2]\nrate = fast\nnum = 1\n"
bad "ss shape" "[ss1] A: has 3 values; B has 2, so A needs 4" \
  "$PLANT$PID[ss1]\nrate = fast\nA = 0.5, 0, 0\nB = 1, 0\nC = 1, 1\n"
bad "rro lists" "[rro] amp: rro.amp has 1 values, rro.order 2" "$PLANT$PID[rro]\norder = 1, 2\namp = 0.1\nphase_rad = 0, 0\n"
bad "rro sequence length" "[rro] sequence: has 3 values; servo.sectors is 220" "$PLANT$PID[rro]\nsequence = 1, 2, 3\n"
bad "rro csv missing" "[rro] sequence_csv: cannot open" "$PLANT$PID[rro]\nsequence_csv = nothere.csv\n"
printf 'sector,rro_track\n0,0.1\n1,x\n' > "$T/seq.csv"
bad "rro csv bad row" "seq.csv:3: expected 'sector,value'" "$PLANT$PID[rro]\nsequence_csv = seq.csv\n"
bad "unknown key" "bad.ini:2: unknown key 'freq' in [plant]" "[plant]\nfreq = 1\n"
bad "pes case" "[servo] pes_case: case 4 is not run with --models nominal" \
  "[servo]\npes_case = 4\n${PLANT}loopgain = 1, 1.1, 0.9, 1.2\n$PID"
bad "skip too long" "[servo] skip_ms: dropping 1000 ms leaves fewer than 2 whole revolutions" \
  "[servo]\nskip_ms = 1000\n$PLANT$PID"
printf "[plant]\nfreq_hz = 90\nzeta = 0.5\ngain = 1\n$PID" > "$T/ok.ini"
expect_bad "--models" "--models: 'some' is not nominal or all" -- "$HDDYN" servo "$T/ok.ini" --models some --out "$T/out_bad"

# an unstable closed loop: loop gain 40 puts the rigid-body loop past its gain margin
rm -rf "$T/out_bad"
err=$("$HDDYN" servo "$T/ok.ini" --set servo.revolutions=5 --set plant.loopgain=1,40 --models all --out "$T/out_bad" 2>&1 >/dev/null); rc=$?
if [ $rc -ne 1 ]; then fail "unstable loop: exit $rc, want 1 ($err)"
elif [ -e "$T/out_bad" ]; then fail "unstable loop wrote $T/out_bad"
else case "$err" in *"case 2 (model 1, loop gain 40): the closed loop is unstable: pole z = "*) ok "unstable -> $err";;
  *) fail "unstable loop message: $err";; esac
fi
finish
