#!/usr/bin/python3
"""Decodes the frames printed by canio_vectors with canmatrix reading
can_io/hug.dbc, and checks every physical value against hugbench's own.

usage: dbc_decode.py HUG_DBC VECTORS_PROGRAM
Exit 0 when all agree; 1 with the first disagreements listed otherwise."""
import subprocess
import sys

import canmatrix.formats


def main():
    dbc, prog = sys.argv[1], sys.argv[2]
    db = canmatrix.formats.loadp_flat(dbc)
    out = subprocess.run([prog], check=True, capture_output=True, text=True).stdout
    bad, n = [], 0
    for line in out.splitlines():
        fields = line.split()
        fid, length, data = int(fields[0], 16), int(fields[1]), bytes.fromhex(fields[2])
        expect = dict(kv.split("=") for kv in fields[3:])
        frame = db.frame_by_id(canmatrix.ArbitrationId(fid))
        if frame is None or frame.size != length:
            bad.append(f"{fields[0]}: not in the DBC or wrong length")
            continue
        decoded = frame.decode(data)
        for name, value in expect.items():
            got = float(decoded[name].phys_value)
            if abs(got - float(value)) > 1e-9 * max(1.0, abs(got)):
                bad.append(f"{frame.name}.{name}: hugbench {value}, canmatrix {got} ({line})")
            n += 1
    print(f"canmatrix decoded {len(out.splitlines())} frames, {n} signals, {len(bad)} disagreements")
    for b in bad[:20]:
        print("  " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
