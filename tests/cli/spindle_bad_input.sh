# spindle_bad_input.sh: bad scenarios exit 2 with file:line and write nothing.
source "$(dirname "$0")/lib/common.bash"
bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.ini" -- "$HDDYN" spindle "$T/bad.ini" --out "$T/out_bad"; } # name, needle, ini text
bad "negative mass" "bad.ini:4: [stations] mass: item 2" "[spindle]\nmodel = stations\n[stations]\nmass = 1, -1\n"
bad "zero mass" "out of range" "[spindle]\nn = 2\n[stations]\nmass = 1, 0\ninertia = 1,1\nk_whirl = 1,1\nk_torsion = 1,1\n"
bad "wrong array length" "bad.ini:4: [stations] inertia: has 3 values; the model has 2 stations" \
  "[spindle]\nn = 2\n[stations]\ninertia = 1,1,1\nmass = 1,1\nk_whirl = 1,1\nk_torsion = 1,1\n"
bad "missing array" "[stations] k_torsion: is required" "[spindle]\nn = 2\n[stations]\nmass = 1,1\ninertia = 1,1\nk_whirl = 1,1\n"
bad "unknown key" "bad.ini:2: unknown key 'diameter' in [geometry]" "[geometry]\ndiameter = 0.06\n"
bad "unknown section" "bad.ini:1: unknown section [shaft]" "[shaft]\nD = 1\n"
bad "nonsense value" "bad.ini:2: [geometry] D: 'thick' is not a finite number" "[geometry]\nD = thick\n"
bad "NaN" "is not a finite number" "[spindle]\nrpm = nan\n"
bad "negative rpm" "out of range" "[spindle]\nrpm = -3000\n"
bad "duplicate key" "bad.ini:3: [geometry] E: duplicate key (first given at line 2)" "[geometry]\nE = 1e9\nE = 2e9\n"
bad "two forms" "two forms of one parameter" "[torque]\norder = 2\nfreq_hz = 100\n"
bad "rpm range reversed" "rpm_max" "[response]\nrpm_min = 5000\nrpm_max = 100\n"
bad "zeta list length" "[damping] zeta: has 3 values" "[damping]\nzeta = 0.01, 0.02, 0.03\n"
bad "mixed model" "the model is built from [stations]" "[geometry]\nD = 0.05\n[stations]\nmass = 1,1,1,1,1,1,1,1\n"
bad "too many stations" "out of range" "[spindle]\nn = 100000\n"
bad "absurd response size" "exceeds the limit" "[spindle]\nn = 4000\n[response]\npoints = 100000\n"
bad "bad enum" "not one of png|svg|both|none" "[output]\nplots = gif\n"
bad "syntax" "bad.ini:2: syntax error" "[spindle]\nthis line has no equals sign\n"
expect_bad_paths spindle ini
expect_bad "bad --set" "--set spindle.rpm: 'fast' is not a finite number" -- "$HDDYN" spindle --set spindle.rpm=fast --out "$T/out_bad"
expect_bad "--set unknown" "--set spindle.speed: unknown key" -- "$HDDYN" spindle --set spindle.speed=1 --out "$T/out_bad"
touch "$T/afile"
expect_bad "--out is a file" "not a directory" -- "$HDDYN" spindle --out "$T/afile"
finish
