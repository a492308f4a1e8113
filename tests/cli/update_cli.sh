# update_cli.sh: hddyn update on a deck whose parameters were perturbed by a known amount.
# The steel cantilever of examples/modal/cantilever_b31.inp with a 0.5 kg tip mass is the truth;
# the same deck with E 19% high and the tip mass 30% low is the start. Against the truth's modes
# (hddyn modal's output directory: pairs by MAC) and against its first four frequencies alone
# (pairs in order), both methods (Levenberg-Marquardt, BOBYQA) update E and the mass back to the
# truth within 1e-8 (and E alone with update.dofs = ux,uy against the in-plane modes); updated.inp differs from the start deck in exactly the two value fields and
# gives the truth's frequencies in hddyn modal and, when CalculiX is installed, in ccx (whose
# frequencies of updated.inp and of the true deck agree to 1e-9). Bad inputs (an unknown
# parameter, one from an INI file, bounds that exclude the deck's value, a target that pairs with
# no FE mode, no --target) exit 2 naming the file (and line) and write nothing. Under valgrind
# (memcheck) only the Levenberg-Marquardt run against the shapes is made (the unit test covers
# BOBYQA and frequency-only targets there too).
source "$(dirname "$0")/lib/common.bash"
tip_mass_decks "$T"
"$HDDYN" modal "$T/true.inp" --plots 0 --out "$T/truth" --quiet || fail "modal of the true deck"
# the first four frequencies only: mode,freq_hz
awk -F, 'NR == 1 {print "mode,freq_hz"} NR > 1 && NR <= 5 {print $1 "," $2}' "$T/truth/frequencies.csv" > "$T/freqs.csv"

check_params() { # dir what
  awk -F, -v what="$2" 'NR > 1 { t = ($1 == "material.STEEL.E") ? 2.1e11 : 0.5; e = $5 / t - 1; if (e < 0) e = -e
      printf "  %s: %s = %s (relative error %.2e)\n", what, $1, $5, e; if (e > 1e-8) bad = 1 }
      END { exit bad }' "$1/parameters.csv"
}
methods="lm bobyqa"
memcheck && methods=lm
for method in $methods; do
  "$HDDYN" update "$T/wrong.inp" --target "$T/truth" --param material.STEEL.E --param mass.TIP \
    --set update.method=$method --set output.plots=none --out "$T/up_$method" > "$T/up_$method.txt" \
    || { fail "update ($method)"; cat "$T/up_$method.txt"; continue; }
  check_params "$T/up_$method" "$method, target with shapes" && ok "$method: E and the tip mass recovered within 1e-8 (pairs by MAC)" \
    || fail "$method: parameters not recovered"
done
cat "$T/up_lm.txt"
if ! memcheck; then
  "$HDDYN" update "$T/wrong.inp" --target "$T/freqs.csv" --param material.STEEL.E=1e11:4e11 --param mass.TIP=0.1:1 \
    --out "$T/up_f" > "$T/up_f.txt" || fail "update against frequencies"
  check_params "$T/up_f" "frequencies only" && ok "frequency-only target (4 modes, in order): recovered within 1e-8" \
    || fail "frequency-only update"
  grep -q "paired in order" "$T/up_f.txt" && ok "frequency-only target pairs in order" || fail "pairing in order not reported"
fi
# the updated deck: two fields changed, and it runs
[ "$(diff "$T/wrong.inp" "$T/up_lm/updated.inp" | grep -c '^>')" = 2 ] && ok "updated.inp: exactly two lines changed" \
  || { fail "updated.inp changed other lines"; diff "$T/wrong.inp" "$T/up_lm/updated.inp"; }
"$HDDYN" modal "$T/up_lm/updated.inp" --plots 0 --out "$T/again" --quiet || fail "modal of updated.inp"
paste -d, "$T/truth/frequencies.csv" "$T/again/frequencies.csv" | awk -F, -v n="$(head -1 "$T/truth/frequencies.csv" | awk -F, '{print NF}')" \
  'NR > 1 { e = $(n + 2) / $2 - 1; if (e < 0) e = -e; if (e > w) w = e } END { printf "  worst frequency difference %.2e\n", w; exit !(w < 1e-9) }' \
  && ok "hddyn modal of updated.inp gives the truth's frequencies" || fail "updated.inp frequencies"
python3 -c "
import json, sys
j = json.load(open('$T/up_lm/summary.json'))
assert j['pairs'] == 8 and j['pairing'] == 'MAC', j
assert j['start']['freq_rms_pct'] > 5 and j['final']['freq_rms_pct'] < 1e-6
assert all(p['mac'] > 0.999999 for p in j['final']['pairs'])
" && ok "summary.json: 8 pairs by MAC, residual 13.8% -> < 1e-6%, final MAC 1" || fail "summary.json"
# pairs.csv says what summary.json says, column by column (its mac_final once held the target frequency)
python3 - "$T/up_lm" "$T/truth/frequencies.csv" <<'PY' && ok "pairs.csv: target frequencies, FE frequencies and MACs as in summary.json" || fail "pairs.csv"
import csv, json, sys
d = sys.argv[1]
j = json.load(open(d + "/summary.json"))
truth = [float(r["freq_hz"]) for r in csv.DictReader(open(sys.argv[2]))]
rows = list(csv.DictReader(open(d + "/pairs.csv")))
assert len(rows) == j["pairs"], (len(rows), j["pairs"])
for r, s0, s1 in zip(rows, j["start"]["pairs"], j["final"]["pairs"]):
    t = int(r["target_mode"])
    assert abs(float(r["target_freq_hz"]) / truth[t - 1] - 1) < 1e-12, (r, truth[t - 1])
    for when, s in (("start", s0), ("final", s1)):
        assert int(r["fe_mode_" + when]) == s["fe_mode"], (r, s)
        assert float(r["fe_freq_%s_hz" % when]) == s["fe_freq_hz"], (r, s)
        assert abs(float(r["mac_" + when]) - s["mac"]) < 1e-15 and 0 <= float(r["mac_" + when]) <= 1 + 1e-12, (r, s)
print(len(rows), "pairs agree")
PY
if command -v ccx >/dev/null && ! memcheck; then
  for d in true up; do mkdir -p "$T/ccx_$d"; done
  cp "$T/true.inp" "$T/ccx_true/c.inp"; cp "$T/up_lm/updated.inp" "$T/ccx_up/c.inp"
  (cd "$T/ccx_true" && ccx -i c > log 2>&1) && (cd "$T/ccx_up" && ccx -i c > log 2>&1) || fail "ccx"
  python3 "$SRC/tests/cli/modal_check.py" ccxfreq "$T/ccx_true/c.dat" > "$T/ccx_true.f"
  python3 "$SRC/tests/cli/modal_check.py" ccxfreq "$T/ccx_up/c.dat" > "$T/ccx_up.f"
  paste "$T/ccx_true.f" "$T/ccx_up.f" | awk '{ e = $2 / $1 - 1; if (e < 0) e = -e; if (e > w) w = e; n++ }
      END { printf "  ccx: %d modes, worst difference %.2e\n", n, w; exit !(n >= 8 && w < 1e-9) }' \
    && ok "CalculiX reads updated.inp unchanged: its frequencies equal those of the true deck" || fail "ccx on updated.inp"
fi
# update.dofs: the in-plane case (ux, uy kept), E alone perturbed
sed 's/2.1E11, 0.3/2.4E11, 0.3/' "$T/true.inp" > "$T/wrong_e.inp"
"$HDDYN" modal "$T/true.inp" --dofs ux,uy --modes 4 --plots 0 --out "$T/truth_xy" --quiet || fail "modal --dofs ux,uy"
"$HDDYN" update "$T/wrong_e.inp" --target "$T/truth_xy" --param material.STEEL.E --set update.dofs=ux,uy \
  --set output.plots=none --out "$T/up_xy" --quiet || fail "update with update.dofs"
awk -F, 'NR == 2 { e = $5 / 2.1e11 - 1; if (e < 0) e = -e; printf "  in-plane: E = %s (relative error %.2e)\n", $5, e; exit !(e < 1e-8) }' \
  "$T/up_xy/parameters.csv" && ok "update.dofs = ux,uy: E recovered against the in-plane modes" || fail "update.dofs"
# bad input: exit 2, file (and line), nothing written
expect_bad "bad update.dofs" "dofs:" -- "$HDDYN" update "$T/wrong.inp" --target "$T/truth" --param mass.TIP \
  --set update.dofs=uq --out "$T/out_bad"
expect_bad "unknown material" "wrong.inp: parameter 'material.STEL.E': no *MATERIAL named STEL (the deck has STEEL)" -- \
  "$HDDYN" update "$T/wrong.inp" --target "$T/truth" --param material.STEL.E --out "$T/out_bad"
printf '[update]\nparams = mass.TIP, beam.BEAM.c\n' > "$T/bad.ini"
expect_bad "unknown dimension in an INI" "bad.ini:2: [update] params: parameter 'beam.BEAM.c': a RECT section's dimensions are a, b" -- \
  "$HDDYN" update "$T/wrong.inp" --target "$T/truth" --config "$T/bad.ini" --out "$T/out_bad"
expect_bad "bounds excluding the deck" "lies outside the bounds" -- \
  "$HDDYN" update "$T/wrong.inp" --target "$T/truth" --param material.STEEL.E=3e11:4e11 --out "$T/out_bad"
printf 'mode,freq_hz,11x_re,11x_im,21x_re,21x_im\n1,5.5,1,0,-1,0\n' > "$T/axial.csv"
expect_bad "no paired modes" "axial.csv:1: no target mode pairs with an FE mode" -- \
  "$HDDYN" update "$T/wrong.inp" --target "$T/axial.csv" --param mass.TIP --set update.min_mac=0.9 --out "$T/out_bad"
expect_bad "no parameter" "no parameter to update" -- "$HDDYN" update "$T/wrong.inp" --target "$T/truth" --out "$T/out_bad"
expect_bad "no target" "--target MODES is required" -- "$HDDYN" update "$T/wrong.inp" --param mass.TIP --out "$T/out_bad"
finish
