# report_browser.sh: `hddyn reproduce` writes a report that renders in a real browser: headless
# Chromium loads it, every image loads (no broken image), every expected table is present;
# a screenshot is kept in the build tree (tests/report-screenshot.png). The section on the arm
# updated to Table 3.1 gives the numbers that hddyn update, hddyn modal and hddyn correlate give
# for the same study (docs/ema.md): parameters, frequencies, the MAC of each updated mode with
# the deck's, and each updated arm in the other DOF case.
# Under memcheck the report is made by hddyn under valgrind with --quick (the updates stop at
# update.ftol = 0.01; the CLI runs it is compared with do the same); Chromium runs natively.
# ctest: timeout 2400
source "$(dirname "$0")/lib/common.bash"
CHROMIUM=$(command -v chromium || true)
[ -n "$CHROMIUM" ] || { echo "chromium not installed (scripts/install-deps --test installs it)"; exit 1; }
rep="$T/rep"
quick=(); ftol=1e-10
memcheck && { quick=(--quick); ftol=0.01; }
"$HDDYN" reproduce --out "$rep" "${quick[@]}" 2> "$T/progress.txt" || { cat "$T/progress.txt"; fail "reproduce exit $?"; finish; }
grep -q '^\[1/' "$T/progress.txt" && ok "progress printed" || fail "no progress"
[ -s "$rep/index.html" ] && ok "index.html" || { fail "no index.html"; finish; }
ls -A "$rep" | grep -q '\.tmp\.' && fail "temporaries left" || ok "no temporaries"

# every <img> in the page must refer to a file in the directory
python3 - "$rep" <<'PY' && ok "every img src exists" || fail "img src missing"
import re, os, sys
d = sys.argv[1]; html = open(os.path.join(d, "index.html")).read()
srcs = re.findall(r'<img src="([^"]+)"', html)
missing = [s for s in srcs if not os.path.isfile(os.path.join(d, s))]
print(len(srcs), "images;", "missing:", missing)
sys.exit(1 if missing or not srcs else 0)
PY

# figure captions give their numbers plainly (issue 12 item 12: "f = 5.768e+04 Hz" was one)
python3 - "$rep/index.html" <<'PY' && ok "figure captions in plain numbers" || fail "a caption in exponent form"
import re, sys
caps = re.findall(r"<figcaption>(.*?)</figcaption>", open(sys.argv[1]).read(), re.S)
bad = [c for c in caps if re.search(r"\d(\.\d+)?e[+-]?\d", c)]
print(len(caps), "captions;", "in exponent form:", bad[:5])
sys.exit(1 if bad or not caps else 0)
PY

# the model-updating section against the CLI on the same deck, targets and parameters
arm="$SRC/examples/thesis/arm.inp"
printf 'mode,freq_hz\n1,597\n2,805\n3,911\n4,1217\n5,1457\n' > "$T/t31_6dof.csv"
printf 'mode,freq_hz\n1,1559\n2,1968\n3,3887\n4,4650\n5,6934\n' > "$T/t31_inplane.csv"
P=(--param beam.RAILS.a --param beam.RAILS.b --param beam.FORK.a --param beam.FORK.b --param beam.HUB.a
   --param beam.SUSPENSION.b --param shell.CARRIAGE.thickness --param mass.M_HEADS --param mass.M_COIL)
ema_ok=1
for c in 6dof inplane; do
  if [ $c = 6dof ]; then dofs=all; other=ux,uy; else dofs=ux,uy; other=all; fi
  "$HDDYN" update "$arm" --target "$T/t31_$c.csv" "${P[@]}" --set update.dofs=$dofs --set update.ftol=$ftol \
    --set output.plots=none --out "$T/up_$c" --quiet &&
  "$HDDYN" modal "$arm" --dofs $dofs --modes 11 --plots 0 --out "$T/deck_$c" --quiet &&
  "$HDDYN" modal "$T/up_$c/updated.inp" --dofs $dofs --modes 11 --plots 0 --out "$T/upm_$c" --quiet &&
  "$HDDYN" modal "$T/up_$c/updated.inp" --dofs $other --modes 11 --plots 0 --out "$T/upo_$c" --quiet &&
  "$HDDYN" correlate "$T/deck_$c" "$T/upm_$c" --set output.plots=none --out "$T/cor_$c" --quiet || ema_ok=0
done
if [ $ema_ok = 1 ]; then
  python3 - "$rep/index.html" "$T" <<'PY' && ok "the arm's updating section equals hddyn update, modal and correlate" || fail "the arm's updating section"
import csv, html, re, sys
page, t = open(sys.argv[1]).read(), sys.argv[2]
def table(caption_start):
    m = re.search(r"<caption>" + re.escape(caption_start) + r".*?</table>", page, re.S)
    assert m, caption_start
    rows = re.findall(r"<tr>(.*?)</tr>", m.group(0), re.S)
    return [[html.unescape(re.sub(r"<[^>]+>", "", c)).strip() for c in re.findall(r"<t[dh]>(.*?)</t[dh]>", r, re.S)]
            for r in rows][1:]
num = lambda s: float(re.match(r"[-+0-9.e]+", s).group(0))
rd = lambda f: list(csv.DictReader(open(f)))
par = table("The arm's guessed values before and after updating")
frq = table("Frequencies before and after updating")
oth = table("Each updated arm in the other DOF case")
assert len(par) == 9 and len(frq) == 5 and len(oth) == 5, (len(par), len(frq), len(oth))
for c, col in (("6dof", 0), ("inplane", 1)):
    pc = rd(f"{t}/up_{c}/parameters.csv")
    for row, p in zip(par, pc):
        assert row[0].startswith(p["parameter"] + " "), (row, p)
        assert "%.4g" % float(p["final"]) == re.match(r"[0-9.e+-]+", row[3 + col]).group(0), (c, row, p["final"])
        assert ("bound" in row[3 + col]) == (p["at_bound"] != ""), (c, row, p)
    pairs = rd(f"{t}/up_{c}/pairs.csv")
    mac = {(int(r["a_mode"]), int(r["b_mode"])): float(r["mac"]) for r in rd(f"{t}/cor_{c}/mac.csv")}
    fo = [float(r["freq_hz"]) for r in rd(f"{t}/upo_{c}/frequencies.csv")]
    for k, (row, pr) in enumerate(zip(frq, pairs)):
        assert "%.1f" % float(pr["fe_freq_start_hz"]) == "%.1f" % num(row[2 + 4 * col]), (c, row, pr)
        assert "%.1f" % float(pr["fe_freq_final_hz"]) == "%.1f" % num(row[3 + 4 * col]), (c, row, pr)
        m = mac[(int(pr["fe_mode_start"]), int(pr["fe_mode_final"]))]
        assert abs(m - float(row[4 + 4 * col])) <= 5e-4 + 1e-12, (c, row, m)
        assert "%.1f" % fo[k] == "%.1f" % num(oth[k][2 + 2 * col]), (c, oth[k], fo[k])
print("parameters, frequencies, MACs and the other DOF case agree")
PY
else
  fail "the CLI runs of the updating study"
fi

chrome() {
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --disable-dev-shm-usage \
    --user-data-dir="$T/profile" "$@" 2>/dev/null
}
# the page itself has no script: a copy with a checker appended reports what the browser saw
python3 - "$rep/index.html" "$rep/check.html" <<'PY'
import sys
js = """<script>window.addEventListener("load", function () {
  var im = document.images, b = 0;
  for (var i = 0; i < im.length; i++) if (!(im[i].complete && im[i].naturalWidth > 0)) b++;
  var caps = Array.prototype.map.call(document.querySelectorAll("caption"),
                                      function (c) { return c.textContent.split(":")[0]; });
  var p = document.createElement("pre"); p.id = "hddyn-check";
  p.textContent = "IMAGES " + im.length + " BROKEN " + b + " TABLES " +
                  document.querySelectorAll("table").length + " CAPTIONS " + caps.join(";");
  document.body.appendChild(p);
});</script></body>"""
open(sys.argv[2], "w").write(open(sys.argv[1]).read().replace("</body>", js))
PY
dom=$(chrome --virtual-time-budget=20000 --dump-dom "file://$rep/check.html")
line=$(printf '%s\n' "$dom" | grep -o 'IMAGES [0-9]* BROKEN [0-9]* TABLES [0-9]* CAPTIONS [^<]*' | head -1)
echo "browser saw: $line"
rm -f "$rep/check.html"
[ -n "$line" ] || { fail "the browser did not run the check"; finish; }
set -- $line
[ "$2" -gt 0 ] && [ "$4" -eq 0 ] && ok "$2 images, none broken" || fail "images: $line"
for t in "Table 4.1" "Table 4.2"; do
  case "$line" in *"$t"*) ok "$t present";; *) fail "$t missing";; esac
done
# tables that come with their analyses: present when the report says the part is not missing
for t in "Table 2.1" "Table 3.1"; do
  if grep -q "<caption>$t" "$rep/index.html"; then
    case "$line" in *"$t"*) ok "$t rendered";; *) fail "$t not rendered";; esac
  else
    grep -q 'class="missing"' "$rep/index.html" && ok "$t listed as missing" || fail "$t neither present nor listed missing"
  fi
done
# the servo section: the budget against the clearance (always), the benchmark's 30-model table
# (listed as missing in the quick report, --quick under memcheck)
case "$line" in *"Head position error against the pivot clearance"*) ok "servo clearance table rendered";;
  *) fail "no servo clearance table";; esac
if memcheck; then
  grep -q "The benchmark&#39;s 30-model table\|The benchmark's 30-model table" "$rep/index.html" && ok "quick: 30-model table listed as missing" \
    || fail "quick report lacks the missing note of the 30-model table"
else
  case "$line" in *"The benchmark's 30 cases"*|*"The benchmark&#39;s 30 cases"*) ok "benchmark 30-case table rendered";;
    *) fail "no benchmark 30-case table";; esac
fi
chrome --screenshot="$T/shot.png" --window-size=1200,2400 --hide-scrollbars "file://$rep/index.html" >/dev/null
if [ -s "$T/shot.png" ]; then cp "$T/shot.png" "$(dirname "$TMPDIR_BASE")/report-screenshot.png"; ok "screenshot kept"; else fail "no screenshot"; fi
finish
