# basics.sh: --version, help, unknown commands and options.
source "$(dirname "$0")/lib/common.bash"
v=$("$HDDYN" --version) && [[ "$(head -1 <<<"$v")" =~ ^hddyn\ [0-9]+\.[0-9]+\.[0-9]+$ ]] && ok "--version: $(head -1 <<<"$v")" || fail "--version: '$v'"
# the second line names the BLAS library file that provides dgemm_ (an existing file)
b=$(sed -n 's/^BLAS: //p' <<<"$v"); f=$(grep -o '/[^ ()]*\.so[.0-9]*' <<<"$b" | tail -1)
[ -n "$f" ] && [ -e "$f" ] && ok "--version names the BLAS: $b" || fail "--version BLAS line: '$b'"
"$HDDYN" help | grep -q "spindle" && ok "help lists spindle" || fail "help"
"$HDDYN" help spindle | grep -q "rpm_min" && ok "help spindle lists keys" || fail "help spindle"
expect_bad "no command" "usage" -- "$HDDYN"
expect_bad "unknown command" "unknown command 'frobnicate'" -- "$HDDYN" frobnicate
expect_bad "help unknown" "unknown command" -- "$HDDYN" help frobnicate
expect_bad "unknown option" "unknown option '--bogus'" -- "$HDDYN" spindle --bogus --out "$T/out_bad"
expect_bad "two files" "unexpected argument" -- "$HDDYN" spindle a.ini b.ini --out "$T/out_bad"
expect_bad "--set without value" "--set needs" -- "$HDDYN" spindle --set
finish
