# modal_blas_builds.sh: `hddyn modal` gives the same frequencies with every OpenBLAS build Debian
# ships, not only the system's (install-deps selects the pthread build; test_pkgs installs the
# sequential and OpenMP builds beside it, and alternatives keep pthread). The OpenMP build's
# threaded kernels wait for every thread of their team; the sparse solver used to turn on
# OpenMP's dynamic adjustment, which cut the team short, and this plate then hung forever
# (reproduced: the old binary still spun after 5 minutes, the fixed one takes 0.2 s). The
# timeout below only detects such a hang, with a margin of hundreds (valgrind included): it
# is no timing assertion. Frequencies must agree with the system BLAS's to 1e-9 relative
# (roundoff of the sparse solve; observed 5e-14).
source "$(dirname "$0")/lib/common.bash"
python3 - "$T/plate.inp" <<'PY'
import sys
n = 20
with open(sys.argv[1], "w") as f:
    f.write("*HEADING\ncantilever plate %d x %d S4\n*NODE, NSET=ALL\n" % (n, n))
    for j in range(n + 1):
        for i in range(n + 1):
            f.write("%d, %.12g, %.12g, 0\n" % (1 + i + j * (n + 1), i / n, j / n))
    f.write("*ELEMENT, TYPE=S4, ELSET=PLATE\n")
    for j in range(n):
        for i in range(n):
            a = 1 + i + j * (n + 1)
            f.write("%d, %d, %d, %d, %d\n" % (1 + i + j * n, a, a + 1, a + n + 2, a + n + 1))
    f.write("*NSET, NSET=FIX\n" + "".join("%d\n" % (1 + j * (n + 1)) for j in range(n + 1)))
    f.write("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7800\n")
    f.write("*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.01\n")
    f.write("*BOUNDARY\nFIX, 1, 6\n*STEP\n*FREQUENCY\n10\n*END STEP\n")
PY
"$HDDYN" modal "$T/plate.inp" --solver sparse --plots 0 --quiet --out "$T/system" || fail "system BLAS run"
ran=0
for build in openblas-serial openblas-openmp; do
  dir=/usr/lib/x86_64-linux-gnu/$build
  if [ ! -e "$dir/libblas.so.3" ]; then echo "skip: $dir not installed (scripts/install-deps --test)"; continue; fi
  ran=1
  # OMP_NUM_THREADS=2: the OpenMP build threads its kernels (one core would hide the hang)
  LD_LIBRARY_PATH=$dir OMP_NUM_THREADS=2 timeout -k 10 600 "$HDDYN" modal "$T/plate.inp" --solver sparse --plots 0 \
    --quiet --out "$T/$build"
  rc=$?
  [ $rc -eq 0 ] && ok "$build: runs (exit 0)" || { fail "$build: exit $rc (124/137: hung)"; continue; }
  json_get "$T/$build/summary.json" "j['solver']['blas']" | grep -q "$build" \
    && ok "$build: summary.json names it" || fail "$build: summary.json names another BLAS"
  python3 - "$T/system/frequencies.csv" "$T/$build/frequencies.csv" <<'PY' && ok "$build: frequencies as the system BLAS's" || fail "$build: frequencies differ"
import csv, sys
a, b = ([float(r["freq_hz"]) for r in csv.DictReader(open(f))] for f in sys.argv[1:3])
d = max(abs(x - y) / y for x, y in zip(a, b)) if len(a) == len(b) == 10 else float("inf")
print("largest relative difference", d)
sys.exit(0 if d <= 1e-9 else 1)
PY
done
[ $ran -eq 1 ] || echo "skip: no other OpenBLAS build installed"
finish
