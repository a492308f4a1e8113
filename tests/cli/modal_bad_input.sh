# modal_bad_input.sh: bad decks and bad options exit 2 with file:line and write nothing.
source "$(dirname "$0")/lib/common.bash"
NODES='*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 2, 0, 0\n'
ELEMS='*ELEMENT, TYPE=B31, ELSET=B\n1, 1, 2\n2, 2, 3\n'
MAT='*MATERIAL, NAME=AL\n*ELASTIC\n7e10, 0.3\n*DENSITY\n2700\n'
SEC='*BEAM SECTION, ELSET=B, MATERIAL=AL, SECTION=RECT\n0.01, 0.02\n'
BC='*BOUNDARY\n1, 1, 6\n'
bad() { expect_bad_text "$1" "$2" "$3" "$T/bad.inp" -- "$HDDYN" modal "$T/bad.inp" --out "$T/out_bad"; } # name, needle, deck text
"$HDDYN" help | grep -q "modal" && ok "help lists modal" || fail "help lacks modal"
"$HDDYN" help modal | grep -q -- "--dofs LIST" && ok "help modal" || fail "help modal"
printf '%b' "$NODES$ELEMS$MAT$SEC$BC" > "$T/good.inp"
"$HDDYN" modal "$T/good.inp" --modes 3 --plots 0 --out "$T/good" >/dev/null 2>&1 && ok "base deck solves" || fail "base deck"
bad "missing node" "bad.inp:7:" "$NODES*ELEMENT, TYPE=B31, ELSET=B\n1, 1, 2\n2, 2, 9\n$MAT$SEC$BC"
bad "missing material" "bad.inp:13:" "$NODES$ELEMS$MAT*BEAM SECTION, ELSET=B, MATERIAL=STEEL, SECTION=RECT\n0.01, 0.02\n$BC"
bad "missing section" "bad.inp:9:" "$NODES$ELEMS*ELEMENT, TYPE=B31\n3, 1, 3\n$MAT$SEC$BC"
bad "zero thickness" "bad.inp:20: shell thickness must be positive" "$NODES$ELEMS$MAT$SEC$BC*ELEMENT, TYPE=S3, ELSET=S\n3, 1, 2, 3\n*SHELL SECTION, ELSET=S, MATERIAL=AL\n0\n"
bad "negative area" "bad.inp:14: a section dimension must be positive" "$NODES$ELEMS$MAT*BEAM SECTION, ELSET=B, MATERIAL=AL, SECTION=RECT\n0.01, -0.02\n$BC"
bad "negative density" "bad.inp:12: density must not be negative" "$NODES$ELEMS*MATERIAL, NAME=AL\n*ELASTIC\n7e10, 0.3\n*DENSITY\n-2700\n$SEC$BC"
bad "zero length" "bad.inp:7:" "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 0, 0\n$ELEMS$MAT$SEC$BC"
bad "duplicate node" "bad.inp:5:" "${NODES}2, 5, 5, 5\n$ELEMS$MAT$SEC$BC"
bad "duplicate element" "bad.inp:7:" "$NODES*ELEMENT, TYPE=B31, ELSET=B\n1, 1, 2\n1, 2, 3\n$MAT$SEC$BC"
bad "unknown element type" "bad.inp:17: *ELEMENT: unknown element type 'C3D8'" "$NODES$ELEMS$MAT$SEC$BC*ELEMENT, TYPE=C3D8\n3, 1, 2, 3, 1, 2, 3, 1, 2\n"
bad "malformed number" "bad.inp:3: x coordinate: '1.0.0' is not a finite number" "*NODE\n1, 0, 0, 0\n2, 1.0.0, 0, 0\n"
bad "absurd node id" "bad.inp:2: node id 1000000000000 is out of range" "*NODE\n1000000000000, 0, 0, 0\n"
bad "unknown keyword" "bad.inp:17: unknown keyword *STATIC" "$NODES$ELEMS$MAT$SEC$BC*STATIC\n"
bad "missing include" "bad.inp:17: *INCLUDE: cannot open" "$NODES$ELEMS$MAT$SEC$BC*INCLUDE, INPUT=nothere.inp\n"
bad "empty deck" "the model has no nodes" ""
expect_bad_paths modal inp
expect_bad "no deck" "no deck given" -- "$HDDYN" modal --out "$T/out_bad"
expect_bad "--modes 0" "--modes wants an integer" -- "$HDDYN" modal "$T/good.inp" --modes 0 --out "$T/out_bad"
expect_bad "--modes junk" "--modes wants an integer" -- "$HDDYN" modal "$T/good.inp" --modes 3x --out "$T/out_bad"
expect_bad "--dofs junk" "uq" -- "$HDDYN" modal "$T/good.inp" --dofs ux,uq --out "$T/out_bad"
expect_bad "--solver junk" "--solver wants auto, dense or sparse" -- "$HDDYN" modal "$T/good.inp" --solver magic --out "$T/out_bad"
expect_bad "--set" "--set does not apply" -- "$HDDYN" modal "$T/good.inp" --set a.b=1 --out "$T/out_bad"
finish
