# install_tree.sh: `cmake --install` into a temporary prefix gives a tree a user can build
# against: the C examples (examples/c: actuator_run, spindle_modes, sweep_run) built by pkg-config (shared and --static) and by
# CMake's find_package(hddyn) (hddyn::hddyn and hddyn::hddyn_static) run and print the
# thesis's numbers; sweep_mpi_run, built by pkg-config hddyn-mpi and by CMake's component mpi
# (hddyn::hddyn_mpi), gives sweep_run's table alone and under mpirun -n 2 (when MPI is there); the installed program and man page work; the shared library exports only
# hdd_* names and carries its SONAME.
# hardening: no-valgrind (it builds programs against the installed library; hddyn itself is memchecked by the other tests)
source "$(dirname "$0")/lib/common.bash"
if sanitized; then echo "skip: the installed tree is linked into programs built without the sanitizer runtime; the plain tree's suite runs this"; exit 77; fi
B=$(dirname "$HDDYN")
[ -f "$B/CMakeCache.txt" ] || { echo "no build tree beside $HDDYN"; exit 77; }
P="$T/prefix"
cmake --install "$B" --prefix "$P" >"$T/install.log" 2>&1 && ok "cmake --install" || { cat "$T/install.log"; fail "install"; finish; }
libdir=$(ls -d "$P"/lib*/ "$P"/lib/*-linux-gnu 2>/dev/null | while read -r d; do [ -f "$d/pkgconfig/hddyn.pc" ] && echo "$d"; done | head -1)
[ -n "$libdir" ] && ok "hddyn.pc installed" || { fail "no hddyn.pc under $P"; finish; }
for f in include/hddyn/actuator.h include/hddyn/core.h bin/hddyn share/man/man1/hddyn.1; do
  [ -s "$P/$f" ] && ok "$f" || fail "missing $f"
done
so=$(ls "$libdir"/libhddyn.so.* 2>/dev/null | head -1)
[ -n "$so" ] && [ -f "$libdir/libhddyn.a" ] && ok "shared and static libraries" || fail "libraries"
objdump -p "$so" | grep -q "SONAME *libhddyn.so.0$" && ok "SONAME libhddyn.so.0" || fail "SONAME"
bad=$(nm -D --defined-only "$so" | awk '{print $3}' | grep -v '^hdd_' | head -5)
[ -z "$bad" ] && ok "only hdd_* exported" || fail "exported non-API symbols: $bad"
"$P/bin/hddyn" --version >/dev/null && ok "installed hddyn runs" || fail "installed hddyn"
if command -v groff >/dev/null; then
  groff -man -Tutf8 "$P/share/man/man1/hddyn.1" 2>"$T/groff.err" | grep -q "spindle" && [ ! -s "$T/groff.err" ] \
    && ok "man page renders" || fail "man page: $(head -3 "$T/groff.err")"
fi

export PKG_CONFIG_PATH="$libdir/pkgconfig"
[ "$(pkg-config --modversion hddyn)" = "$("$P/bin/hddyn" --version | head -1 | awk '{print $2}')" ] && ok "pc version = program version" \
  || fail "pc version $(pkg-config --modversion hddyn) vs $("$P/bin/hddyn" --version)"
ex="$SRC/examples/c"
check_actuator() { # output
  python3 - "$1" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1]).read().splitlines()[1:]]
assert len(rows) == 3, rows
# R = 0: bearing always in contact; R = 0.1: high-frequency impacts with a larger error
assert rows[0][-1] == "sinusoidal" and float(rows[0][3]) == 0, rows[0]
assert rows[2][-1] == "high_frequency_impact" and float(rows[2][2]) > float(rows[0][2]), rows[2]
PY
}
check_spindle() {
  python3 - "$1" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1]).read().splitlines()[1:]]
w = [float(r[1]) for r in rows]; t = [float(r[2]) for r in rows]
assert len(rows) == 8 and abs(w[0] / 19310 - 1) < 1e-3 and abs(t[0] / 1921 - 1) < 1e-3, rows
PY
}
cc "$ex/actuator_run.c" $(pkg-config --cflags --libs hddyn) -Wl,-rpath,"$libdir" -o "$T/act_pc" 2>"$T/cc.log" \
  && "$T/act_pc" >"$T/act_pc.out" && check_actuator "$T/act_pc.out" && ok "pkg-config, shared: actuator_run" \
  || { cat "$T/cc.log"; fail "pkg-config shared build/run"; }
readelf -d "$T/act_pc" | grep -q "NEEDED.*libhddyn.so.0" && ok "linked to the shared library" || fail "not linked shared"
cc "$ex/spindle_modes.c" -static-libgcc $(pkg-config --cflags hddyn) -o "$T/sp_static" \
  "$libdir/libhddyn.a" $(pkg-config --static --libs-only-other --libs-only-l hddyn | sed 's/-lhddyn//') 2>"$T/cc2.log" \
  && "$T/sp_static" >"$T/sp_static.out" && check_spindle "$T/sp_static.out" && ok "pkg-config --static: spindle_modes" \
  || { cat "$T/cc2.log"; fail "pkg-config static build/run"; }
check_sweep() { # output: the sweep job gives the actuator example's clearances their types
  python3 - "$1" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1]).read().splitlines()[1:]]
assert len(rows) == 3, rows
assert rows[0][0] == "0" and rows[0][-1] == "sinusoidal", rows[0]
assert rows[2][-1] == "high_frequency_impact" and float(rows[2][1]) > float(rows[0][1]), rows[2]
PY
}
cc "$ex/sweep_run.c" $(pkg-config --cflags --libs hddyn) -Wl,-rpath,"$libdir" -o "$T/sw_pc" 2>"$T/cc3.log" \
  && "$T/sw_pc" "$T/sw_out" >"$T/sw_pc.out" 2>/dev/null && check_sweep "$T/sw_pc.out" && [ -s "$T/sw_out/results.csv" ] \
  && [ -s "$T/sw_out/sweep.json" ] && ok "pkg-config, shared: sweep_run (job, results.csv, manifest)" \
  || { cat "$T/cc3.log" "$T/sw_pc.out"; fail "pkg-config sweep_run build/run"; }
cmake -S "$ex" -B "$T/exb" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_RPATH="$libdir" >"$T/cm.log" 2>&1 \
  && cmake --build "$T/exb" >>"$T/cm.log" 2>&1 && ok "CMake find_package(hddyn) build" || { tail -30 "$T/cm.log"; fail "cmake build"; finish; }
"$T/exb/actuator_run" >"$T/a1.out" && check_actuator "$T/a1.out" && ok "CMake hddyn::hddyn: actuator_run" || fail "cmake shared run"
"$T/exb/actuator_run_static" >"$T/a2.out" && check_actuator "$T/a2.out" && ok "CMake hddyn::hddyn_static: actuator_run" || fail "cmake static run"
"$T/exb/spindle_modes" >"$T/s1.out" && check_spindle "$T/s1.out" && ok "CMake: spindle_modes" || fail "cmake spindle"
"$T/exb/own_allocator" >"$T/oa.out" && grep -Eq "^first whirl mode: 193[0-9]{2}(\.[0-9]+)? Hz" "$T/oa.out" \
  && grep -q "^after the frees: 0 blocks, 0 bytes live" "$T/oa.out" \
  && [ "$(sed -n 's/^library memory: \([0-9]*\) blocks.*/\1/p' "$T/oa.out")" -gt 20 ] \
  && ok "CMake: own_allocator (the library's memory from the caller's allocator, every block back)" \
  || fail "own_allocator: $(cat "$T/oa.out")"
"$T/exb/sweep_run" >"$T/sw1.out" 2>/dev/null && check_sweep "$T/sw1.out" && cmp -s "$T/sw1.out" "$T/sw_pc.out" \
  && ok "CMake: sweep_run, in memory, as by pkg-config" || fail "cmake sweep_run"
cmp -s "$T/a1.out" "$T/a2.out" && ok "shared and static give the same numbers" || fail "shared/static differ"
# libhddyn_mpi: by pkg-config (hddyn-mpi) and by CMake (find_package(hddyn COMPONENTS mpi)),
# one process and mpirun -n 2 give sweep_run's table
[ -f "$libdir/pkgconfig/hddyn-mpi.pc" ] && ok "hddyn-mpi.pc installed" || fail "no hddyn-mpi.pc"
[ -f "$libdir/cmake/hddyn/hddynMpiTargets.cmake" ] && ok "CMake component mpi installed" || fail "no hddynMpiTargets.cmake"
if command -v mpirun >/dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  cc "$ex/sweep_mpi_run.c" $(pkg-config --cflags --libs hddyn-mpi) -Wl,-rpath,"$libdir" -o "$T/swm_pc" 2>"$T/cc4.log" \
    && ok "pkg-config hddyn-mpi: sweep_mpi_run builds" || { cat "$T/cc4.log"; fail "pkg-config hddyn-mpi build"; }
  readelf -d "$T/swm_pc" 2>/dev/null | grep -q "NEEDED.*libhddyn.so.0" && readelf -d "$T/swm_pc" | grep -q "NEEDED.*libmpi" \
    && ok "sweep_mpi_run: libhddyn_mpi.a over the shared libhddyn and MPI" || fail "sweep_mpi_run's libraries"
  "$T/swm_pc" >"$T/swm1.out" 2>"$T/swm1.err" && cmp -s "$T/swm1.out" "$T/sw1.out" && grep -q "1 rank" "$T/swm1.err" \
    && ok "sweep_mpi_run without mpirun: one process, sweep_run's table" || fail "sweep_mpi_run alone: $(cat "$T/swm1.err")"
  mpirun -n 2 "$T/swm_pc" >"$T/swm2.out" 2>"$T/swm2.err" && cmp -s "$T/swm2.out" "$T/sw1.out" && grep -q "2 rank" "$T/swm2.err" \
    && ok "mpirun -n 2 sweep_mpi_run (pkg-config): sweep_run's table" || fail "mpirun pkg-config build: $(tail -5 "$T/swm2.err")"
  if [ -x "$T/exb/sweep_mpi_run" ]; then
    mpirun -n 2 "$T/exb/sweep_mpi_run" >"$T/swm3.out" 2>"$T/swm3.err" && cmp -s "$T/swm3.out" "$T/sw1.out" \
      && ok "mpirun -n 2 sweep_mpi_run (CMake hddyn::hddyn_mpi): sweep_run's table" || fail "mpirun CMake build: $(tail -5 "$T/swm3.err")"
  else
    fail "CMake did not build sweep_mpi_run (find_package(hddyn COMPONENTS mpi)): $(grep -i mpi "$T/cm.log" | head -3)"
  fi
else
  echo "note: mpirun not installed: the MPI example is not run"
fi
"$T/exb/spindle_modes" /nonexistent.ini 2>"$T/e.err"; rc=$?
[ $rc -eq 2 ] && grep -q nonexistent "$T/e.err" && ok "example reports a bad file (exit 2)" || fail "bad file rc=$rc"

# the Python package from the installed tree
site="$P/lib/python3/dist-packages"
if [ -n "$(ls "$B"/python/hddyn/_hddyn*.so 2>/dev/null)" ]; then
  ls "$site"/hddyn/_hddyn*.so >/dev/null 2>&1 && ok "Python package installed" || fail "Python package not installed under $site"
  (cd "$T" && PYTHONPATH="$site" HDD_SOURCE_DIR="$SRC" /usr/bin/python3 -m pytest -q -p no:cacheprovider "$SRC/python/tests" \
     >"$T/pytest.log" 2>&1) && ok "pytest on the installed package: $(tail -1 "$T/pytest.log")" || { cat "$T/pytest.log"; fail "installed pytest"; }
  (cd "$T" && PYTHONPATH="$site" /usr/bin/python3 -c "import hddyn, sys; sys.exit(0 if '$site' in hddyn.__file__ else 1)") \
    && ok "the installed package is the one imported" || fail "imported another hddyn"
fi
finish
