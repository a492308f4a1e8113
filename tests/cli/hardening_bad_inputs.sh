# hardening_bad_inputs.sh: the bad-input catalogue (tests/bad/catalogue.txt; docs/hardening.md).
# Nothing may appear on stdout for exit 2 or exit 1 (no number printed for a failed analysis).
# Every case runs against an output directory that already holds earlier results (files and a
# subdirectory, byte contents recorded beforehand): bad input must exit 2 with exactly one
# message line that names file:line where there is one, and leave the directory byte-identical;
# a numerical fault must exit 1 with its reason. Absurd sizes run under a 1 GiB address-space
# limit, so they pass only if they are refused before any large allocation.
source "$(dirname "$0")/lib/common.bash"
cat="$SRC/tests/bad/catalogue.txt"
out="$T/earlier"
touch "$T/afile"

populate() {
  rm -rf "$out"
  mkdir -p "$out/ch4"
  local f
  for f in frequencies.csv summary.json history.csv events.csv results.csv sweep.json journal.0 \
           modes.vtu mode_shapes.csv index.html Yp.png ch4/table.csv; do
    printf 'earlier result %s\n' "$f" > "$out/$f"
  done
  touch -d '2020-01-01 00:00:00' "$out"/* "$out"/ch4/*
}
# Everything in the directory, hidden files too: names, types, sizes, modes, times, inodes and
# the bytes of every file (one find and one cat: the test runs ~80 cases on a loaded machine).
snapshot() { (cd "$out" && find . -printf '%p %y %s %m %T@ %i\n' -type f -exec cat {} +); }
trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; REPLY=${s%"${s##*[![:space:]]}"}; }

# a 1 GiB address-space limit works only on an uninstrumented binary (ASan and valgrind reserve more)
memlimit=0
# (the probe's own ASan start-up failure must not land in the asan stage's report directory:
# a later log_path in ASAN_OPTIONS wins)
if (ulimit -v 1048576 && ASAN_OPTIONS="${ASAN_OPTIONS:-}:log_path=stderr" "$HDDYN" --version) >/dev/null 2>&1; then
  memlimit=1
fi
limit_s=${HDD_BAD_TIMEOUT:-120}
[ -n "${HDD_MEMCHECK_BIN:-}" ] && limit_s=900

populate
before=$(snapshot)
ncase=0
while IFS='|' read -r name want limit needle args; do
  trim "$name"; name=$REPLY
  case "$name" in ''|'#'*) continue;; esac
  trim "$want"; want=$REPLY; trim "$limit"; limit=$REPLY; trim "$needle"; needle=$REPLY
  ncase=$((ncase + 1))
  argv=()
  has_out=0
  for w in $args; do
    case "$w" in
      @*) w="$SRC/tests/bad/${w#@}";;
      %FILE*) w="$T/afile${w#%FILE}";;
      --out) has_out=1;;
    esac
    argv+=("$w")
  done
  [ $has_out -eq 1 ] || argv+=(--out "$out")
  if [ "$limit" = mem ] && [ $memlimit -eq 1 ]; then
    (ulimit -v 1048576; exec timeout "$limit_s" "$HDDYN" "${argv[@]}") >"$T/stdout" 2>"$T/stderr"
  else
    timeout "$limit_s" "$HDDYN" "${argv[@]}" >"$T/stdout" 2>"$T/stderr"
  fi
  rc=$?
  mapfile -t lines < "$T/stderr"
  nlines=${#lines[@]}
  printf -v err '%s ' "${lines[@]}"
  bad=""
  [ "$rc" -eq "${want%w}" ] || bad="exit $rc, want ${want%w}"
  case "$err" in *"$needle"*) ;; *) bad="${bad:+$bad; }message lacks '$needle'";; esac
  case "$err" in "hddyn "*) ;; *) bad="${bad:+$bad; }message does not start with 'hddyn <command>:'";; esac
  if [ "$want" = 2 ] && [ "$nlines" -ne 1 ]; then bad="${bad:+$bad; }$nlines lines on stderr, want exactly one"; fi
  # a refused input or a failed analysis prints no result (no number) on stdout
  if [ "$want" != 1w ] && [ -s "$T/stdout" ]; then bad="${bad:+$bad; }printed on stdout: $(head -c 200 "$T/stdout")"; fi
  if [ "$want" = 1w ]; then
    # the directory may hold new results, but no temporaries and no empty (half-written) file
    tmp=$(cd "$out" && find . -name '*.tmp.*' -o -type f -empty)
    [ -z "$tmp" ] || bad="${bad:+$bad; }temporaries or empty files left: $tmp"
    populate
    before=$(snapshot)
  elif [ "$(snapshot)" != "$before" ]; then
    bad="${bad:+$bad; }the output directory changed: $(diff <(echo "$before") <(snapshot) | head -5 | tr '\n' ' ')"
    populate
    before=$(snapshot)
  fi
  [ -e "$T/afile/sub" ] && bad="${bad:+$bad; }created a directory under a file"
  if [ -n "$bad" ]; then fail "$name: $bad [$err]"; else ok "$name -> $err"; fi
done < "$cat"
# the comparison can fail: a good run into the same directory is seen as a change
"$HDDYN" spindle --set output.plots=none --quiet --out "$out" >/dev/null 2>&1 && [ "$(snapshot)" != "$before" ] \
  && ok "a good run into the directory is detected as a change" || fail "the snapshot does not see a good run"
[ $ncase -ge 40 ] && ok "$ncase cases in the catalogue" || fail "only $ncase cases in the catalogue"
[ $memlimit -eq 1 ] && ok "absurd sizes ran under a 1 GiB address-space limit" || echo "note: no address-space limit (instrumented binary)"
finish
