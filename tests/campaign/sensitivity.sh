#!/bin/sh
# sensitivity.sh HUGBENCH SOURCE_DIR WORK
# A campaign over the axial drag coefficient, +-20 % (uniform, 20 draws) of
# a 300 s dive (tests/campaign/drag.yaml): sorted by drag, the steady
# horizontal speed that campaign.json records falls monotonically.  An
# inversion up to TOL = 0.002 m/s is allowed (none is seen: the steps are
# 0.002 to 0.026 m/s), and the whole fall must be more than 0.05 m/s.
set -u
hb=$1 src=$2 w=$3
rm -rf "$w" && mkdir -p "$w" || exit 1
cd "$src" || exit 1
"$hb" campaign run tests/campaign/drag.yaml --out "$w/drag" -j 2 --quiet >"$w/out" 2>&1 ||
  { echo "sensitivity: campaign run: exit $?"; cat "$w/out"; exit 1; }
/usr/bin/python3 - "$w/drag/campaign.json" <<'PY'
import json, sys
TOL = 0.002
d = json.load(open(sys.argv[1]))
runs = d["runs"]
assert len(runs) == 20, "%d runs, not 20" % len(runs)
pts = []
for r in runs:
    v = [x for x in r["values"] if x["key"] == "vehicle.hull_hydrodynamics.cd_axial"][0]
    f = float(v["set"].lstrip("*"))
    assert 0.8 <= f <= 1.2, "%s: factor %g outside 0.8 .. 1.2" % (r["id"], f)
    assert r["verdict"] == "pass", "%s: %s" % (r["id"], r["verdict"])
    pts.append((v["si"], r["metrics"]["steady_horizontal_m_s"], r["id"]))
pts.sort()
bad = [(a, b) for a, b in zip(pts, pts[1:]) if b[1] > a[1] + TOL]
for a, b in bad:
    print("sensitivity: %s (cd %.5f) %.4f m/s -> %s (cd %.5f) %.4f m/s: faster with more drag"
          % (a[2], a[0], a[1], b[2], b[0], b[1]))
fall = pts[0][1] - pts[-1][1]
if fall <= 0.05:
    print("sensitivity: the speed falls by %.4f m/s only over cd %.5f .. %.5f" % (fall, pts[0][0], pts[-1][0]))
if bad or fall <= 0.05:
    sys.exit(1)
print("sensitivity: 20 runs, cd %.5f .. %.5f: steady horizontal speed %.4f -> %.4f m/s, monotone (tolerance %g m/s)"
      % (pts[0][0], pts[-1][0], pts[0][1], pts[-1][1], TOL))
PY
