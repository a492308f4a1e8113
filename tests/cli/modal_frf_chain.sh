# modal_frf_chain.sh: hddyn modal --frf, FRFs synthesised from the FE modes, through the whole
# test-to-model chain on data whose answer is known. The steel cantilever of
# examples/modal/cantilever_b31.inp with a 0.5 kg tip mass, forces at 21z and 13y, responses uy and
# uz at five nodes, modal damping 1%: hddyn identify (frf.csv, and frf.uff the same) finds the 7
# modes of the band with the FE frequencies within 1e-6 and the damping ratio within 2e-4 (relative;
# from frf.uff, whose values carry 13 digits, within 1e-5 of those from frf.csv);
# hddyn correlate pairs each with its FE mode at MAC > 0.9999; hddyn update of the deck with E and
# the tip mass perturbed (+19%, -30%) against the identified modes recovers both within 1e-5.
# (The synthesis itself equals the direct inverse (K - w^2 M + i w C)^-1 to 5e-15:
# tests/unit/test_fe_frf.c.) Bad --frf options exit 2 and write nothing. Under valgrind the band
# identify computes orders up to 16 instead of 30.
source "$(dirname "$0")/lib/common.bash"
tip_mass_decks "$T"
lines=3000 omax=30
memcheck && omax=16
"$HDDYN" modal "$T/true.inp" --plots 0 --frf 21z,13y --frf-out 5z,9z,13z,17z,21z,5y,9y,13y,17y,21y --damping 0.01 \
  --frf-band 0:300 --frf-lines $lines --out "$T/fe" > "$T/fe.txt" || fail "modal --frf"
grep -q "FRFs: 10 responses x 2 references on $lines lines" "$T/fe.txt" && ok "modal --frf: 10 x 2 FRFs on $lines lines" \
  || { fail "modal --frf summary"; cat "$T/fe.txt"; }
[ -s "$T/fe/frf.csv" ] && [ -s "$T/fe/frf.uff" ] && [ -s "$T/fe/frequencies.csv" ] && ok "frf.csv, frf.uff beside the modal files" \
  || fail "modal --frf outputs"
for src in csv uff; do
  "$HDDYN" identify "$T/fe/frf.$src" --set identify.order_max=$omax --set output.plots=none --out "$T/id_$src" > "$T/id_$src.txt" \
    || { fail "identify frf.$src"; cat "$T/id_$src.txt"; }
done
python3 - "$T" <<'PY' && ok "identify: 7 modes, FE frequencies within 1e-6, damping 1% within 2e-4; frf.uff gives the same" || fail "identify on the synthesised FRFs"
import csv, sys
T = sys.argv[1]
fe = [float(r["freq_hz"]) for r in csv.DictReader(open(f"{T}/fe/frequencies.csv"))]
a = list(csv.DictReader(open(f"{T}/id_csv/modes.csv")))
b = list(csv.DictReader(open(f"{T}/id_uff/modes.csv")))
assert len(a) == 7 and len(b) == 7, (len(a), len(b))
worst_f = max(abs(float(r["freq_hz"]) / fe[k] - 1) for k, r in enumerate(a))
worst_z = max(abs(float(r["damping_ratio"]) / 0.01 - 1) for r in a)
same = max(abs(float(x["freq_hz"]) / float(y["freq_hz"]) - 1) for x, y in zip(a, b))
print(f"  frequencies within {worst_f:.2e}, damping within {worst_z:.2e}, csv vs uff {same:.2e}")
assert worst_f < 1e-6 and worst_z < 2e-4 and same < 1e-5  # frf.uff holds 13 digits
PY
"$HDDYN" correlate "$T/id_csv/modes.csv" "$T/fe" --set output.plots=none --out "$T/co" --quiet || fail "correlate"
python3 - "$T" <<'PY' && ok "correlate: every identified mode pairs with its FE mode, MAC > 0.9999" || fail "correlate pairs"
import csv, sys
p = list(csv.DictReader(open(f"{sys.argv[1]}/co/pairs.csv")))
print("  MAC:", " ".join("%.6f" % float(r["mac"]) for r in p))
assert len(p) == 7 and all(r["a_mode"] == r["b_mode"] and float(r["mac"]) > 0.9999 for r in p)
PY
"$HDDYN" update "$T/wrong.inp" --target "$T/id_csv/modes.csv" --param material.STEEL.E --param mass.TIP \
  --set output.plots=none --out "$T/up" > "$T/up.txt" || { fail "update"; cat "$T/up.txt"; }
awk -F, 'NR > 1 { t = ($1 == "material.STEEL.E") ? 2.1e11 : 0.5; e = $5 / t - 1; if (e < 0) e = -e
    printf "  %s = %s (relative error %.2e)\n", $1, $5, e; if (e > 1e-5) bad = 1 } END { exit bad }' "$T/up/parameters.csv" \
  && ok "update against the identified modes: E and the tip mass within 1e-5" || fail "update against identified modes"
# bad --frf options: exit 2, nothing written
expect_bad "unknown node" "DOF 99z: node 99 is not in the deck" -- "$HDDYN" modal "$T/true.inp" --frf 99z --out "$T/out_bad"
expect_bad "constrained DOF" "DOF 1z moves in none of the" -- "$HDDYN" modal "$T/true.inp" --frf 1z --out "$T/out_bad"
expect_bad "not a DOF label" "'21q' is not a DOF label" -- "$HDDYN" modal "$T/true.inp" --frf 21q --out "$T/out_bad"
expect_bad "damping out of range" "--damping wants" -- "$HDDYN" modal "$T/true.inp" --frf 21z --damping 1.5 --out "$T/out_bad"
expect_bad "band" "--frf-band wants LO:HI" -- "$HDDYN" modal "$T/true.inp" --frf 21z --frf-band 300:100 --out "$T/out_bad"
expect_bad "--frf-out alone" "--frf-out needs --frf IN" -- "$HDDYN" modal "$T/true.inp" --frf-out 21z --out "$T/out_bad"
finish
