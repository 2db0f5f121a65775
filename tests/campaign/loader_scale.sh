#!/bin/sh
# loader_scale.sh HUGBENCH SOURCE_DIR WORK
# The campaign loader is linear in runs + parameters (issue 23, item 18):
# `campaign list` of the documented maximum, 100,000 runs of 16 parameters
# (tests/campaign/many_runs.sh), lists every run within 60 s of CPU time
# (ulimit -t: the machine's load does not count; the loader that loaded
# every run once per parameter needed about 40 minutes) and 256 MiB of peak
# resident memory (it held 8 KiB of command per run).
set -u
hb=$1 src=$2 w=$3
rm -rf "$w" && mkdir -p "$w" || exit 1
sh "$src/tests/campaign/many_runs.sh" "$src/tests/set/short.yaml" 1000 >"$w/c.yaml" || exit 1
/usr/bin/python3 - "$hb" "$w" <<'PY'
import resource, subprocess, sys
hb, w = sys.argv[1], sys.argv[2]
def limit():
    resource.setrlimit(resource.RLIMIT_CPU, (60, 60))
with open(w + "/list.txt", "wb") as out:
    r = subprocess.run([hb, "campaign", "list", w + "/c.yaml"], stdout=out,
                       stderr=subprocess.PIPE, preexec_fn=limit)
u = resource.getrusage(resource.RUSAGE_CHILDREN)
lines = open(w + "/list.txt", "rb").read().splitlines()
sets = [l.count(b" --set ") for l in lines]
print("campaign list, 100,000 runs x 16 parameters: exit %d, %d runs listed, %.1f s CPU, peak RSS %d KiB"
      % (r.returncode, len(lines), u.ru_utime + u.ru_stime, u.ru_maxrss))
ok = r.returncode == 0 and len(lines) == 100000 and min(sets, default=0) == 16 and u.ru_maxrss < 262144
if not ok:
    print("loader_scale: FAILED (want exit 0, 100000 runs of 16 --set, under 60 s CPU and 262144 KiB): "
          + r.stderr.decode(errors="replace")[:500])
sys.exit(0 if ok else 1)
PY
