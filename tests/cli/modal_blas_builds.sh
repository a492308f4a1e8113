# modal_blas_builds.sh: `hddyn modal` gives the same frequencies with every OpenBLAS build Debian
# ships, not only the system's (install-deps selects the pthread build; test_pkgs installs the
# sequential and OpenMP builds beside it, and alternatives keep pthread). The OpenMP build's
# threaded kernels wait for every thread of their team; the sparse solver used to turn on
# OpenMP's dynamic adjustment, which cut the team short, and this plate then hung forever
# (reproduced: a build without the fix was killed after 15 s, the fixed one takes 0.06 s). The
# timeout below only detects such a hang, with a margin of hundreds (valgrind included): it
# is no timing assertion. Frequencies must agree with the system BLAS's to 1e-9 relative
# (roundoff of the sparse solve; observed 1.5e-12).
source "$(dirname "$0")/lib/common.bash"
# the 20 x 10 S4 plate of modal_ccx.sh (examples/modal), 8 modes: it hung on the OpenMP build
deck=$SRC/examples/modal/plate_cantilever_s4.inp
"$HDDYN" modal "$deck" --solver sparse --plots 0 --quiet --out "$T/system" || fail "system BLAS run"
ran=0
for build in openblas-serial openblas-openmp; do
  dir=/usr/lib/x86_64-linux-gnu/$build
  if [ ! -e "$dir/libblas.so.3" ]; then echo "skip: $dir not installed (scripts/install-deps --test)"; continue; fi
  ran=1
  # OMP_NUM_THREADS=2: the OpenMP build threads its kernels (one core would hide the hang)
  LD_LIBRARY_PATH=$dir OMP_NUM_THREADS=2 timeout -k 10 600 "$HDDYN" modal "$deck" --solver sparse --plots 0 \
    --quiet --out "$T/$build"
  rc=$?
  [ $rc -eq 0 ] && ok "$build: runs (exit 0)" || { fail "$build: exit $rc (124/137: hung)"; continue; }
  json_get "$T/$build/summary.json" "j['solver']['blas']" | grep -q "$build" \
    && ok "$build: summary.json names it" || fail "$build: summary.json names another BLAS"
  python3 - "$T/system/frequencies.csv" "$T/$build/frequencies.csv" <<'PY' && ok "$build: frequencies as the system BLAS's" || fail "$build: frequencies differ"
import csv, sys
a, b = ([float(r["freq_hz"]) for r in csv.DictReader(open(f))] for f in sys.argv[1:3])
d = max(abs(x - y) / y for x, y in zip(a, b)) if len(a) == len(b) == 8 else float("inf")
print("largest relative difference", d)
sys.exit(0 if d <= 1e-9 else 1)
PY
done
[ $ran -eq 1 ] || echo "skip: no other OpenBLAS build installed"
finish
