#!/usr/bin/python3
"""canmatrix, reading can_io/hug.dbc, names the values of frames from the bus.

usage: dbc_names_bus.py HUG_DBC RUN_DIR

RUN_DIR is a run's record: its trace.log (candump -L, every frame on the
bus) and events.csv.  Every CTRL_HEARTBEAT and BENCH_HEARTBEAT on the bus is
decoded; each MODE, STATE and RUN_STATE must come out as a name of the
DBC's VAL_ tables, not a bare number, and each controller mode change the
bench recorded (events.csv, its text column "controller mode M; state S")
must be a (MODE, STATE) pair canmatrix decoded from a CTRL_HEARTBEAT."""
import csv
import sys

import canmatrix.formats

dbc, run = sys.argv[1], sys.argv[2]
db = canmatrix.formats.loadp_flat(dbc)
by_id = {f.arbitration_id.id: f for f in db.frames}
watch = {"CTRL_HEARTBEAT": ("MODE", "STATE"), "BENCH_HEARTBEAT": ("RUN_STATE",)}
bad, seen, pairs, n = [], {}, set(), 0
for line in open(f"{run}/trace.log"):
    parts = line.split()
    if len(parts) != 3 or "#" not in parts[2]:
        continue
    cid, data = parts[2].split("#")
    f = by_id.get(int(cid, 16))
    if f is None or f.name not in watch:
        continue
    dec = f.decode(bytearray.fromhex(data))
    names = []
    for sig in watch[f.name]:
        v = dec[sig]
        name = v.named_value
        if not isinstance(name, str):
            bad.append(f"{f.name}.{sig} = {v.raw_value}: no name in the DBC ({line.strip()})")
            continue
        seen.setdefault(f"{f.name}.{sig}", set()).add(name)
        names.append(name)
    if f.name == "CTRL_HEARTBEAT" and len(names) == 2:
        pairs.add(tuple(names))
    n += 1
changes = 0
with open(f"{run}/events.csv") as fh:
    for row in csv.DictReader(fh):
        if row["event"] != "controller_mode":
            continue
        changes += 1
        text = row["text"]
        if not text.startswith("controller mode ") or "; state " not in text:
            bad.append(f"events.csv: controller_mode text '{text}'")
            continue
        mode, state = text[len("controller mode "):].split("; state ", 1)
        if (mode, state) not in pairs:
            bad.append(f"events.csv at {row['t_s']} s: ({mode}, {state}) never decoded from the bus")
for k in sorted(seen):
    print(f"{k}: {', '.join(sorted(seen[k]))}")
print(f"canmatrix named the values of {n} heartbeat frames; {changes} mode changes matched; "
      f"{len(bad)} disagreements")
for b in bad[:20]:
    print("  " + b)
sys.exit(1 if bad or n == 0 or changes == 0 else 0)
