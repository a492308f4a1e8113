# public_headers.sh: the rules of docs/api.md that a machine can check on include/hddyn/*.h:
# every header compiles on its own as C11 (-pedantic, warnings as errors) and as C++ (extern
# "C", no C-only types such as `double complex` in a prototype); every hdd_X_create has its
# hdd_X_free in the same header; no struct field is marked private (a trailing underscore),
# since what is private belongs behind an opaque type; and the rest of api_rules.py (names,
# objects handed out through hdd_T ** have hdd_T_free, the shape of _free, one cancel-flag
# type, every long job's _run takes the flag). The rules also run on planted bad headers,
# one violation per rule, which must each be reported, so a check that stopped seeing
# anything fails here.
# hardening: no-valgrind (it builds programs against the installed library; hddyn itself is memchecked by the other tests)
source "$(dirname "$0")/lib/common.bash"
inc="$SRC/include"
CXX=${CXX:-g++}
command -v "$CXX" >/dev/null || CXX=clang++
for h in "$inc"/hddyn/*.h; do
  n=hddyn/$(basename "$h")
  printf '#include "%s"\n#include "%s"\nint main(void) { return 0; }\n' "$n" "$n" >"$T/h.c"
  gcc -std=c11 -Wall -Wextra -pedantic -Werror -I"$inc" -c "$T/h.c" -o "$T/h.o" 2>"$T/c.err" \
    && ok "$n: C11, alone and twice" || fail "$n does not compile on its own as C11: $(head -3 "$T/c.err")"
  if command -v "$CXX" >/dev/null; then
    cp "$T/h.c" "$T/h.cpp"
    "$CXX" -std=c++11 -Wall -Werror -I"$inc" -c "$T/h.cpp" -o "$T/h.o" 2>"$T/cxx.err" \
      && ok "$n: C++" || fail "$n does not compile as C++: $(head -3 "$T/cxx.err")"
  fi
  for c in $(grep -oE '\bhdd_[a-z0-9_]+_create\b' "$h" | sort -u); do
    grep -qE "\b${c%_create}_free\b" "$h" || fail "$n: $c has no ${c%_create}_free"
  done
  priv=$(grep -nE '^\s+[A-Za-z_][A-Za-z0-9_ \*]*\b[a-z0-9_]+_(\[[^]]*\])?;' "$h" | head -3)
  [ -z "$priv" ] || fail "$n: private field(s) in a public struct: $priv"
done
out=$(python3 "$SRC/tests/cli/api_rules.py" "$inc" 2>&1) && ok "api_rules.py: every header follows the rules" \
  || fail "api_rules.py: $out"

# planted violations, one per rule: each must be reported (and a clean header must pass)
mkdir -p "$T/bad/hddyn" "$T/good/hddyn"
cat >"$T/bad/hddyn/bad.h" <<'EOF'
#ifndef HDDYN_BAD_H
#define HDDYN_BAD_H
#include <stddef.h>
#include <jansson.h>
#include "hddyn/core.h"
#define BAD_MACRO 1
typedef struct foo_t foo_t;
typedef struct hdd_a hdd_a;
int hdd_a_create(hdd_a **out, hdd_error *err);
typedef struct hdd_b hdd_b;
int hdd_b_make(const char *name, hdd_b **out, hdd_error *err);
typedef struct hdd_c hdd_c;
int hdd_c_free(hdd_c *c);
typedef struct hdd_d { int n; double secret_; } hdd_d;
typedef struct hdd_d_opts { int n; volatile int *cancel; } hdd_d_opts;
int hdd_d_step(hdd_d *d, const int *cancel, hdd_error *err);
typedef struct hdd_e_job hdd_e_job;
int hdd_e_job_create(hdd_e_job **out, hdd_error *err);
void hdd_e_job_free(hdd_e_job *job);
void hdd_e_job_set_cancel(hdd_e_job *job, const volatile hdd_cancel_flag *cancel);
int hdd_e_job_run(hdd_e_job *job, hdd_error *err);
typedef struct hdd_f hdd_f;
double hdd_f_create(hdd_f **out);
void hdd_f_free(hdd_f *f);
void bare_function(void);
#endif
EOF
cat >"$T/good/hddyn/good.h" <<'EOF'
#ifndef HDDYN_GOOD_H
#define HDDYN_GOOD_H
#include <stddef.h>
#include "hddyn/core.h"
#define HDD_GOOD_N 4
typedef struct hdd_g hdd_g;
int hdd_g_create(size_t n, hdd_g **out, hdd_error *err);
int hdd_g_create_like(const hdd_g *like, hdd_g **out, hdd_error *err);
void hdd_g_free(hdd_g *g);
typedef struct hdd_g_item { double x, y; } hdd_g_item;
int hdd_g_items(const hdd_g *g, hdd_g_item **out, size_t *n, hdd_error *err);
typedef struct hdd_g_job hdd_g_job;
int hdd_g_job_create(hdd_g_job **out, hdd_error *err);
int hdd_g_job_run(hdd_g_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
void hdd_g_job_free(hdd_g_job *job);
#endif
EOF
cp "$inc/hddyn/core.h" "$T/bad/hddyn/"; cp "$inc/hddyn/core.h" "$T/good/hddyn/"
python3 "$SRC/tests/cli/api_rules.py" "$T/good" >"$T/good.out" 2>&1 && ok "api_rules.py passes a header that follows the rules" \
  || fail "api_rules.py rejects a good header: $(cat "$T/good.out")"
python3 "$SRC/tests/cli/api_rules.py" "$T/bad" >"$T/bad.out" 2>&1 && fail "api_rules.py passed the planted bad header"
for want in "includes jansson.h" "macro BAD_MACRO" "type foo_t" "hdd_a_create has no hdd_a_free" \
            "hdd_b_make hands out a hdd_b" "hdd_c_free must be void" "field secret_ of hdd_d" \
            "field 'volatile int \*cancel' of hdd_d_opts" "hdd_d_step: parameter 'const int \*cancel'" \
            "hdd_e_job_run takes no cancel flag" "hdd_e_job_set_cancel: a job's cancel flag is a parameter" \
            "hdd_f_create must return int" "function bare_function"; do
  grep -q "$want" "$T/bad.out" && ok "planted violation reported: $want" || fail "planted violation not reported: $want ($(cat "$T/bad.out"))"
done
[ "$(grep -c . "$T/bad.out")" -eq 14 ] && ok "exactly the planted violations (14: hdd_a_create breaks two rules)" || fail "other reports: $(cat "$T/bad.out")"
finish
