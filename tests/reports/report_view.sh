#!/bin/sh
# The reports as their consumers read them (reports/README.md, issue 17):
#
#   report_view.sh chromium HUGBENCH SOURCE_DIR WORK_DIR
#     renders a failing run's report and a suite report in headless Chromium
#     (Debian `chromium`) and checks the DOM it dumps: the failing check's
#     name and first-violation time are in the run's header, every checked
#     signal has a plot, every band has a text label, the timeline has no
#     raw "a=" / "b=" codes, a run without checks says NO CHECKS, the suite
#     report has its requirement matrix.  Exit 77 (skipped) without chromium.
#
#   report_view.sh junit HUGBENCH SOURCE_DIR WORK_DIR
#     reads the suite's junit.xml with junitparser (Debian python3-junitparser):
#     wall-clock times (run.json loop_wall_s), the simulated time and the
#     requirement ids as properties, the expected failure marked, no
#     testcase text that starts with a blank line.
set -eu
mode=$1 hb=$2 src=$3 work=$4
py=/usr/bin/python3 # Debian's, with Debian's python3-* packages
fail() { echo "report_view $mode: FAIL: $*" >&2; exit 1; }

case $mode in
chromium)
  command -v chromium >/dev/null 2>&1 || { echo "report_view: chromium is not installed (Debian chromium, .ci/setup): skipped"; exit 77; } ;;
junit)
  $py -c 'import junitparser' 2>/dev/null || fail "python3-junitparser is not installed (.ci/setup installs it)" ;;
*) fail "mode $mode?" ;;
esac

rm -rf "$work"
mkdir -p "$work"
scn=$src/fixtures/scenarios
# a failing run: the nominal dive against a 150 m depth limit it must break
"$hb" test --quiet --no-dds --out "$work/fail" --set 'checks[max-depth].band[1]=150' \
  "$scn/nominal-glide-35.yaml" >"$work/fail.txt" 2>&1 && fail "the run with a 150 m limit passed"
[ -s "$work/fail/report.html" ] || fail "no report of the failing run: $(cat "$work/fail.txt")"
# a suite: nominal, a sensor fault, an expected failure, a leak
"$hb" suite --quiet --no-dds -j 2 --out "$work/suite" \
  --filter 'nominal-glide-35,depth-sensor-loss,negative-depth-limit,leak' "$scn" \
  >"$work/suite.txt" 2>&1 || fail "suite: $(cat "$work/suite.txt")"
[ "$(ls -d "$work"/suite/*/ | wc -l)" -eq 4 ] || fail "the suite did not run 4 scenarios: $(cat "$work/suite.txt")"

if [ "$mode" = junit ]; then
  if command -v xmllint >/dev/null 2>&1; then # as CI reads it: the schema of tests/reports
    xmllint --noout --schema "$src/tests/reports/junit.xsd" "$work/suite/junit.xml" 2>"$work/xsd.err" ||
      fail "junit.xml does not validate: $(tail -3 "$work/xsd.err")"
  fi
  exec $py - "$work/suite" <<'EOF'
import json, os, sys
from junitparser import JUnitXml, Properties

out = sys.argv[1]
xml = JUnitXml.fromfile(os.path.join(out, "junit.xml"))
raw = open(os.path.join(out, "junit.xml")).read()
suites = list(xml)
assert len(suites) == 4, "suites: %d" % len(suites)
total = 0.0
for s in suites:
    run = json.load(open(os.path.join(out, s.name, "run.json")))
    ver = json.load(open(os.path.join(out, s.name, "verdicts.json")))
    wall = run["loop_wall_s"]
    # wall-clock seconds (the loop's), not the simulated 900..1500 s
    assert abs(s.time - wall) < 0.0015, "%s: time %s, loop_wall_s %s" % (s.name, s.time, wall)
    assert s.time < run["simulated_s"] / 10, "%s: time %s looks simulated" % (s.name, s.time)
    total += s.time
    props = {p.name: p.value for p in s.properties()}
    assert abs(float(props["simulated_s"]) - run["simulated_s"]) < 0.2, (s.name, props)
    suite_reqs = [p.value for p in s.properties() if p.name == "requirement"]
    assert suite_reqs == run["requirements"], (s.name, suite_reqs)
    checks = {c["id"]: c for c in ver["checks"]}
    for case in s:
        el = case._elem
        pe = el.find("properties")
        cprops = [(p.get("name"), p.get("value")) for p in (pe if pe is not None else [])]
        reqs = [v for n, v in cprops if n == "requirement"]
        for child in el:
            if child.tag == "properties":
                continue
            text = child.text or ""
            assert not text.startswith("\n"), "%s/%s: <%s> starts with a blank line" % (s.name, case.name, child.tag)
        if case.name not in checks:
            continue
        c = checks[case.name]
        want = c["requirements"] or run["requirements"]
        assert reqs == want, "%s/%s: requirement properties %r, want %r" % (s.name, case.name, reqs, want)
        xfail = ("expected_failure", "true") in cprops
        assert xfail == (ver["expected_to_fail"] and c["verdict"] == "fail"), (s.name, case.name, cprops)
        if xfail:
            print("expected failure marked: %s/%s" % (s.name, case.name))
byname = {s.name: s for s in suites}
# the per-check ids of the fixtures (not the scenario's whole list)
dsl = [c for c in byname["depth-sensor-loss"] if c.name == "depth-fault"][0]
assert [p.get("value") for p in dsl._elem.find("properties")] == ["HUG-REQ-061"]
assert abs(xml.time - total) < 0.01, "total time %s, sum %s" % (xml.time, total)
assert raw.startswith('<?xml version="1.0" encoding="UTF-8"?>\n<testsuites'), raw[:80]
print("junit: %d suites, %.3f s of wall-clock time, requirement properties per testcase" % (len(suites), total))
EOF
fi

# a run without checks (hugbench run records none), reported
"$hb" run --reference "--mission glide --depth 20 --angle 30" --clock lockstep --duration 60 --no-dds \
  --out "$work/nochecks" >"$work/nochecks.txt" 2>&1 || fail "run: $(cat "$work/nochecks.txt")"
"$hb" report --out "$work/nochecks" "$work/nochecks" >/dev/null || fail "report of the run without checks"

dump() { # FILE.html -> FILE.dom
  chromium --headless --no-sandbox --disable-gpu --dump-dom "file://$1" >"$1.dom" 2>"$1.err" ||
    fail "chromium: $(tail -3 "$1.err")"
  [ -s "$1.dom" ] || fail "chromium dumped nothing for $1"
}
dump "$work/fail/report.html"
dump "$work/suite/report.html"
dump "$work/nochecks/report.html"
if [ -n "${HUG_REPORT_PNG:-}" ]; then
  chromium --headless --no-sandbox --disable-gpu --screenshot="$HUG_REPORT_PNG" \
    --window-size=1400,4000 "file://$work/fail/report.html" >/dev/null 2>&1 || true
fi

exec $py - "$work" <<'EOF'
import json, os, re, sys
from html.parser import HTMLParser

work = sys.argv[1]

class Run:
    def __init__(self):
        self.head = ""          # the text of <header class="run-head">
        self.timeline = ""      # the text of the timeline table
        self.plots = []         # data-signals of each figure
        self.bands = []         # (plot, data-check) of each band
        self.labels = []        # (plot, data-check, text) of each band label
        self.links = []

class Dom(HTMLParser):
    def __init__(self):
        super().__init__()
        self.runs, self.matrix, self.stack = [], "", []
        self.where = set()
        self.label = None
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        cls = (a.get("class") or "").split()
        self.stack.append((tag, cls))
        if tag == "section" and "run" in cls:
            self.runs.append(Run())
        r = self.runs[-1] if self.runs else None
        if tag == "header" and "run-head" in cls: self.where.add("head")
        if tag == "table" and "timeline" in cls: self.where.add("timeline")
        if tag == "table" and "matrix" in cls: self.where.add("matrix")
        if tag == "figure" and r: r.plots.append(a.get("data-signals", ""))
        if tag == "rect" and "band" in cls and r: r.bands.append((len(r.plots), a.get("data-check")))
        if tag == "text" and "band-label" in cls and r:
            self.label = [len(r.plots), a.get("data-check"), ""]
        if tag == "a" and r and "href" in a: r.links.append(a["href"])
    def handle_endtag(self, tag):
        while self.stack:
            t, cls = self.stack.pop()
            if t == tag: break
        if tag == "header": self.where.discard("head")
        if tag == "table": self.where.discard("timeline"); self.where.discard("matrix")
        if tag == "text" and self.label is not None:
            self.runs[-1].labels.append(tuple(self.label)); self.label = None
    def handle_data(self, d):
        r = self.runs[-1] if self.runs else None
        if "head" in self.where and r: r.head += d
        if "timeline" in self.where and r: r.timeline += d
        if "matrix" in self.where: self.matrix += d
        if self.label is not None: self.label[2] += d

def load(path):
    d = Dom()
    d.feed(open(path).read())
    return d

def fail(msg):
    print("report_view chromium: FAIL: " + msg, file=sys.stderr)
    sys.exit(1)

def check_run(r, rundir, name):
    ver = json.load(open(os.path.join(rundir, "verdicts.json")))
    cols = open(os.path.join(rundir, "telemetry.csv")).readline().strip().split(",")
    plotted = set(" ".join(r.plots).split())
    for c in ver["checks"]:
        if c["signal"] and c["signal"] in cols and c["signal"] not in plotted:
            fail("%s: check %s: no plot of its signal %s (plots: %r)" % (name, c["id"], c["signal"], r.plots))
        if c["verdict"] != "pass":
            if c["id"] not in r.head:
                fail("%s: the check %s that did not pass is not in the header: %r" % (name, c["id"], r.head))
            fv = c.get("first_violation")
            if fv and ("%.3f" % fv["t_s"]) not in r.head:
                fail("%s: check %s: its first violation at %.3f s is not in the header" % (name, c["id"], fv["t_s"]))
    labels = {(p, k) for p, k, t in r.labels if t.strip()}
    for b in r.bands:
        if b not in labels:
            fail("%s: a band of check %s (plot %d) has no text label" % (name, ver["checks"][int(b[1])]["id"], b[0]))
    for p, k, t in r.labels:
        if ver["checks"][int(k)]["id"] not in t:
            fail("%s: band label %r does not name its check" % (name, t))
    if re.search(r"\b[ab]=", r.timeline):
        fail("%s: raw codes in the timeline: %r" % (name, re.findall(r".{20}\b[ab]=.{10}", r.timeline)))
    if not r.timeline.strip():
        fail("%s: no timeline" % name)
    for f in ("telemetry.csv", "trace.log", "events.csv"):
        if not any(h.endswith("/" + f) and os.path.exists(os.path.join(os.path.dirname(rundir), h)) for h in r.links):
            fail("%s: no working link to %s (links %r)" % (name, f, r.links))
    return len(r.bands)

d = load(os.path.join(work, "fail", "report.html.dom"))
if len(d.runs) != 1: fail("failing report: %d runs" % len(d.runs))
r = d.runs[0]
if "FAIL" not in r.head or "max-depth" not in r.head:
    fail("failing report: the header does not say FAIL max-depth: %r" % r.head)
nb = check_run(r, os.path.join(work, "fail", "nominal-glide-35"), "fail")
if "wall-clock" not in r.head: fail("no wall-clock duration in the header")
print("failing run: header names max-depth and its first violation; %d plots, %d bands labelled" % (len(r.plots), nb))

s = load(os.path.join(work, "suite", "report.html.dom"))
ids = sorted(os.path.basename(p.rstrip("/")) for p in os.listdir(os.path.join(work, "suite")) if os.path.isdir(os.path.join(work, "suite", p)))
if len(s.runs) != 4: fail("suite report: %d runs" % len(s.runs))
total = 0
for run in s.runs:
    name = run.head.split()[0] if run.head.split() else ""
    if name not in ids: fail("suite: a run section's header names none of %r: %r" % (ids, run.head[:80]))
    total += check_run(run, os.path.join(work, "suite", name), name)
    if name == "depth-sensor-loss" and not any("depth_sensor_m" in p for p in run.plots):
        fail("depth-sensor-loss: no plot of the depth sensor against the truth")
for req, scn_check in (("HUG-REQ-010", "max-depth"), ("HUG-REQ-061", "depth-fault"), ("HUG-REQ-060", "leak")):
    if req not in s.matrix or scn_check not in s.matrix:
        fail("suite: the requirement matrix lacks %s / %s: %r" % (req, scn_check, s.matrix[:300]))
print("suite: 4 runs, every checked signal plotted, %d bands labelled, requirement matrix" % total)

n = load(os.path.join(work, "nochecks", "report.html.dom"))
if "NO CHECKS" not in n.runs[0].head or "PASS" in n.runs[0].head:
    fail("a run without checks: %r" % n.runs[0].head)
print("a run without checks: NO CHECKS")
EOF
