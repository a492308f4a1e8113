# servo_ctrl_csv.sh: a user's controller block from a CSV file (tfN.csv, ssN.csv) is the same
# block as from the INI lists: the same budget.csv byte for byte; a state space realising the
# same transfer function (its controllable canonical form) gives the same budget to round-off;
# bad CSV files: the CSV's file:line, exit 2, nothing written.
source "$(dirname "$0")/lib/common.bash"
PLANT="[plant]\nfreq_hz = 90\nzeta = 0.5\ngain = 1\n[servo]\nrevolutions = 20\n[output]\nplots = none\npes_csv = false\n"
PLANT="$PLANT[force]\nasd = 0.01\n[rro]\norder = 1, 2\namp = 0.05, 0.02\nphase_rad = 0, 1\n"
NUM="0.043243243243243246, -0.08525525525525525, 0.042042042042042045"
DEN="1, -1, 0"
run() { # name, ini text -> $T/name
  printf '%b' "$2" > "$T/$1.ini"
  "$HDDYN" servo "$T/$1.ini" --out "$T/$1" > /dev/null 2> "$T/$1.err" || fail "$1: $(cat "$T/$1.err")"
}
run lists "$PLANT[tf1]\nrate = slow\nnum = $NUM\nden = $DEN\n"
printf 'num,den\n0.043243243243243246,1\n-0.08525525525525525,-1\n0.042042042042042045,\n' > "$T/pid.csv"
run tfcsv "$PLANT[tf1]\nrate = slow\ncsv = pid.csv\n"
cmp -s "$T/lists/budget.csv" "$T/tfcsv/budget.csv" && ok "tf1.csv = tf1.num/den (budget.csv identical)" \
  || fail "tf1.csv differs from the lists"
# the same PID as a state space: H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 - z^-1), i.e. b0 plus the
# strictly proper part (c1 z^-1 + c2 z^-2) / (1 - z^-1): controllable canonical form of order 2
python3 - "$T" <<'PYEOF' || fail "ss realisation"
import sys
b = [0.043243243243243246, -0.08525525525525525, 0.042042042042042045]
a = [1.0, -1.0, 0.0]
D = b[0]
c = [b[k] - D * a[k] for k in (1, 2)]          # numerator of the strictly proper part
A = [[-a[1], -a[2]], [1.0, 0.0]]
B = [1.0, 0.0]
rows = [A[0] + [B[0]], A[1] + [B[1]], c + [D]]
with open(sys.argv[1] + '/pid_ss.csv', 'w') as f:
    f.write('A|B over C|D\n')
    for r in rows: f.write(','.join('%.17g' % v for v in r) + '\n')
with open(sys.argv[1] + '/ss_lists.txt', 'w') as f:
    f.write('A = %s\nB = %s\nC = %s\nD = %.17g\n' % (', '.join('%.17g' % v for v in A[0] + A[1]),
            ', '.join('%.17g' % v for v in B), ', '.join('%.17g' % v for v in c), D))
PYEOF
run sscsv "$PLANT[ss1]\nrate = slow\ncsv = pid_ss.csv\n"
run sslists "$PLANT[ss1]\nrate = slow\n$(cat "$T/ss_lists.txt")\n"
cmp -s "$T/sscsv/budget.csv" "$T/sslists/budget.csv" && ok "ss1.csv = ss1.A/B/C/D (budget.csv identical)" \
  || fail "ss1.csv differs from the lists"
python3 - "$T/lists/budget.csv" "$T/sscsv/budget.csv" > "$T/d.txt" <<'PYEOF' && ok "the ss realisation = the tf: $(cat "$T/d.txt")" || fail "ss vs tf: $(cat "$T/d.txt")"
import csv, sys
a = next(csv.DictReader(open(sys.argv[1]))); b = next(csv.DictReader(open(sys.argv[2])))
d = max(abs(float(a[k]) - float(b[k])) / max(abs(float(a[k])), 1e-30) for k in a if k.endswith('_pct') and float(a[k]) != 0)
print('largest relative difference of the budget figures %.2g' % d)
assert d < 1e-9, d
PYEOF

bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" servo "$T/bad.ini" --out "$T/out_bad"; } # name, needle, ini text
printf 'num,den\n0.1,1\nx,-0.5\n' > "$T/badnum.csv"
bad "tf csv bad number" "badnum.csv:3: 'x' is not a finite number" "$PLANT[tf1]\nrate = slow\ncsv = badnum.csv\n"
printf 'num,den\n0.1,1\n,-0.5\n0.2,\n' > "$T/gap.csv"
bad "tf csv gap" "gap.csv:4: num coefficient after an empty cell" "$PLANT[tf1]\nrate = slow\ncsv = gap.csv\n"
printf 'num,den\n0.1,1,3\n' > "$T/three.csv"
bad "tf csv columns" "three.csv:2: expected 'num,den' (two cells, one may be empty), got 3" "$PLANT[tf1]\nrate = slow\ncsv = three.csv\n"
bad "tf csv missing" "nothere.csv: cannot open" "$PLANT[tf1]\nrate = slow\ncsv = nothere.csv\n"
bad "tf csv and lists" "[tf1] csv: give [tf1] csv or num and den, not both" "$PLANT[tf1]\nrate = slow\nnum = 1\ncsv = pid.csv\n"
printf 'A|B\n0.5,0,1\n0,0.2\n' > "$T/ragged.csv"
bad "ss csv ragged" "ragged.csv:3: 2 columns; the first row has 3" "$PLANT[ss1]\nrate = slow\ncsv = ragged.csv\n"
printf 'A|B\n0.5,0,1\n0,0.2,0\n' > "$T/short.csv"
bad "ss csv rows" "short.csv:3: 2 rows after the header; an order-2 block needs 3" "$PLANT[ss1]\nrate = slow\ncsv = short.csv\n"
printf 'A|B\n1.5,1\n1,0\n' > "$T/unst.csv"
bad "ss csv unstable" "[ss1] rate: controller block ss1 is unstable" "$PLANT[ss1]\nrate = slow\ncsv = unst.csv\n"
finish
