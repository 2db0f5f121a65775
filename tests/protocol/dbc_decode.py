#!/usr/bin/python3
"""Decodes the frames printed by canio_vectors with canmatrix reading
can_io/hug.dbc, and checks every physical value against hugbench's own;
then checks that canmatrix reads each message's timing as the table gives
it (canio_vectors --timing): a cyclic message's cycle time, an event
message's send type and repetitions (and no cycle time).

usage: dbc_decode.py HUG_DBC VECTORS_PROGRAM
       dbc_decode.py --candump HUG_DBC CANDUMP_LOG EXPECTED
In the second form the frames come from a candump -L log captured on the
bus, and EXPECTED holds one line "ID NAME=VALUE ..." per frame, in order.
Exit 0 when all agree; 1 with the first disagreements listed otherwise."""
import subprocess
import sys

import canmatrix.formats


def from_candump(log, expected):
    """Builds the vectors' line format from a candump -L log and the
    expected values, frame by frame."""
    frames = []
    with open(log) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3 or "#" not in parts[2]:
                continue
            cid, data = parts[2].split("#")
            frames.append((cid, data))
    with open(expected) as f:
        exp = [l.split() for l in f if l.strip()]
    if len(frames) != len(exp):
        raise SystemExit(f"candump captured {len(frames)} frames, {len(exp)} were sent")
    lines = []
    for (cid, data), e in zip(frames, exp):
        if int(cid, 16) != int(e[0], 16):
            raise SystemExit(f"frame order differs: bus {cid}, sent {e[0]}")
        lines.append(" ".join([cid, str(len(data) // 2), data] + e[1:]))
    return "\n".join(lines)


def check_timing(db, prog):
    """Disagreements between the table's timing and canmatrix's reading."""
    bad = []
    out = subprocess.run([prog, "--timing"], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        fields = line.split()
        fid, cycle, repeats = int(fields[0], 16), int(fields[1]), int(fields[2])
        frame = db.frame_by_id(canmatrix.ArbitrationId(fid))
        if frame is None:
            bad.append(f"{fid:03X}: not in the DBC")
            continue
        send = frame.attribute("GenMsgSendType", db=db)
        if repeats == 0:
            got = (frame.cycle_time, send)
            want = (cycle, "Cyclic")
        else:
            got = (frame.cycle_time, send, int(frame.attribute("GenMsgNrOfRepetition", db=db)),
                   int(frame.attribute("GenMsgCycleTimeFast", db=db)))
            want = (0, "NoMsgSendType", repeats, cycle)
        if got != want:
            bad.append(f"{frame.name}: timing {got} in canmatrix, {want} in the table")
    print(f"canmatrix read the timing of {len(out.splitlines())} messages, {len(bad)} disagreements")
    return bad


def check_values(db, prog):
    """Disagreements between the table's value names (canio_vectors
    --values) and the VAL_ tables canmatrix read."""
    want = {}
    out = subprocess.run([prog, "--values"], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        fid, sig, value, name = line.split(" ", 3)
        want.setdefault((int(fid, 16), sig), {})[int(value)] = name
    bad = []
    for (fid, sig), names in sorted(want.items()):
        frame = db.frame_by_id(canmatrix.ArbitrationId(fid))
        s = frame.signal_by_name(sig) if frame else None
        got = {int(k): v for k, v in (s.values if s else {}).items()}
        if got != names:
            bad.append(f"{fid:03X} {sig}: values {got} in canmatrix, {names} in the table")
    if not want:
        bad.append("the table names no values")
    print(f"canmatrix read the value names of {len(want)} signals, {len(bad)} disagreements")
    return bad


def main():
    if sys.argv[1] == "--candump":
        db = canmatrix.formats.loadp_flat(sys.argv[2])
        out = from_candump(sys.argv[3], sys.argv[4])
        timing = []
    else:
        dbc, prog = sys.argv[1], sys.argv[2]
        db = canmatrix.formats.loadp_flat(dbc)
        out = subprocess.run([prog], check=True, capture_output=True, text=True).stdout
        timing = check_timing(db, prog) + check_values(db, prog)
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
    bad = timing + bad
    for b in bad[:20]:
        print("  " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
