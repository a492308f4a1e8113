# common.bash: helpers for the CLI tests (sourced; not a test itself).
# Env from ctest: HDDYN (binary), SRC (source dir), TMPDIR_BASE (scratch).
set -u
: "${HDDYN:?HDDYN not set}" "${SRC:?SRC not set}"
mkdir -p "${TMPDIR_BASE:-/tmp}"
T=$(mktemp -d "${TMPDIR_BASE:-/tmp}/cli.XXXXXX")
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
finish() { if [ "$fails" -ne 0 ]; then echo "$fails failure(s)" >&2; exit 1; fi; echo "all passed"; exit 0; }

# expect_bad NAME EXPECTED_SUBSTRING -- command...: exit code 2, one message containing the
# substring, and the output directory $T/out_bad untouched (must not exist afterwards).
expect_bad() {
  local name=$1 needle=$2; shift 3
  rm -rf "$T/out_bad"
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ]; then fail "$name: exit $rc, want 2 ($err)"; return; fi
  case "$err" in *"$needle"*) ;; *) fail "$name: message '$err' lacks '$needle'"; return;; esac
  if [ -e "$T/out_bad" ]; then fail "$name: wrote $T/out_bad"; return; fi
  ok "$name -> $err"
}

# memcheck: true when $HDDYN runs under valgrind memcheck (scripts/test's memcheck stage,
# tests/run-cli-test.sh). A test then runs smaller cases where a full one would take minutes
# under valgrind, still asserting what it checks (docs/hardening.md lists what each reduces).
memcheck() { [ -n "${HDD_MEMCHECK_BIN:-}" ]; }

# sanitized: true when $HDDYN comes from the AddressSanitizer tree (scripts/test's asan
# stage, HDD_SANITIZE=ON). Its libhddyn needs the sanitizer runtime loaded first, so a test
# that loads the library into a foreign process (Python, a C program built against the
# installed tree) skips there: the plain tree's suite runs it.
sanitized() {
  local cache
  cache=$(dirname "$HDDYN")/CMakeCache.txt
  [ -f "$cache" ] && grep -q '^HDD_SANITIZE:BOOL=ON$' "$cache"
}

# json_no_sentinel FILE: every number in the JSON file is a measurement (>= 0): a figure that was
# not measured must be null, never a sentinel such as -1 (issue 12 item 5). Prints the offenders.
json_no_sentinel() {
  python3 - "$1" <<'PYEOF'
import json, sys
bad = []
def walk(v, path):
    if isinstance(v, bool) or v is None: return
    if isinstance(v, (int, float)):
        if not v >= 0: bad.append('%s = %r' % (path, v))
    elif isinstance(v, dict):
        for k, x in v.items(): walk(x, path + '.' + k)
    elif isinstance(v, list):
        for i, x in enumerate(v): walk(x, '%s[%d]' % (path, i))
walk(json.load(open(sys.argv[1])), '')
print('; '.join(bad))
sys.exit(1 if bad else 0)
PYEOF
}

# json_get FILE EXPR: evaluates a python expression on the parsed JSON `j`.
json_get() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print($2)" "$1"; }

# expect_bad_text NAME NEEDLE TEXT FILE -- command...: writes TEXT (printf %b escapes) to FILE,
# then expect_bad NAME NEEDLE -- command... (the command names FILE). Each *_bad_input test's
# bad() is this with its command: bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" CMD "$T/bad.ini" ...; }
expect_bad_text() {
  local name=$1 needle=$2 text=$3 file=$4
  shift 4
  [ "$1" = "--" ] && shift
  printf '%b' "$text" > "$file"
  expect_bad "$name" "$needle" -- "$@"
}

# expect_bad_paths CMD EXT [ARGS...]: a missing input file and a directory given as the file
# exit 2 with "cannot open" and "read error" (the one file reader's messages), writing nothing.
expect_bad_paths() {
  local cmd=$1 ext=$2
  shift 2
  expect_bad "missing file" "nofile.$ext: cannot open" -- "$HDDYN" "$cmd" "$T/nofile.$ext" "$@" --out "$T/out_bad"
  expect_bad "directory as file" "read error" -- "$HDDYN" "$cmd" "$T" "$@" --out "$T/out_bad"
}

# need_numpy [MODULE...]: sets PY to Debian's python3 and exits 77 (skip) when it lacks numpy
# or one of the further modules named ("scipy.signal").
need_numpy() {
  PY=/usr/bin/python3
  local m
  for m in numpy "$@"; do
    $PY -c "import $m" 2>/dev/null || { echo "skip: no $m for $PY"; exit 77; }
  done
}

# arm_modes DIR: the modes of the thesis arm (examples/thesis/arm.inp) by `hddyn modal` into DIR,
# no plots (frequencies.csv, mode_shapes.csv, nodes.csv, ...); a failure is the test's.
arm_modes() {
  "$HDDYN" modal "$SRC/examples/thesis/arm.inp" --plots 0 --out "$1" --quiet || fail "modal of the thesis arm"
}

# tip_mass_decks DIR: DIR/true.inp, the cantilever example with a 0.5 kg tip mass, and
# DIR/wrong.inp, the same with E 19% high (2.5e11) and the tip mass 30% low (0.35 kg): the
# "test article" and the model to be updated of the modal -> identify -> update chain.
tip_mass_decks() {
  python3 - "$SRC/examples/modal/cantilever_b31.inp" "$1" <<'PY'
import sys
s = open(sys.argv[1]).read()
s = s.replace("*MATERIAL, NAME=STEEL", "*ELEMENT, TYPE=MASS, ELSET=TIP\n100, 21\n*MASS, ELSET=TIP\n0.5\n*MATERIAL, NAME=STEEL")
open(sys.argv[2] + "/true.inp", "w").write(s)
open(sys.argv[2] + "/wrong.inp", "w").write(s.replace("2.1E11, 0.3", "2.5E11, 0.3").replace("TIP\n0.5", "TIP\n0.35"))
PY
}
