#!/usr/bin/python3
"""Closed-loop tests: hugbench run against the reference controller (hugctl)
over a CAN interface, in lockstep unless said.

usage: closed_loop.py CASE HUGBENCH HUGCTL SOURCE_DIR
CASE: glide35 glide30 thruster hybrid watchdog leak determinism realtime

Needs HUG_VCAN_IF (the vcan runner sets it); exits 77 without it.  Prints
the figures it checks; exits 0 when every check holds, 1 otherwise.
"""
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

FAILURES = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        FAILURES.append(what)


def run(hb, ctl, out, ctl_args, *bench_args, timeout=900):
    iface = os.environ["HUG_VCAN_IF"]
    # hugctl says when it listens (--controller-ready): no first heartbeat is lost
    cmd = [hb, "run", "--if", iface, "--out", out, "--controller", f"{ctl} {ctl_args}",
           "--controller-ready"]
    cmd += list(bench_args)
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    print(p.stdout + p.stderr, flush=True)
    return p


def telemetry(out):
    with open(os.path.join(out, "telemetry.csv")) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def events(out):
    with open(os.path.join(out, "events.csv")) as f:
        return list(csv.DictReader(f))


def glide_analysis(hb, vehicle, angle):
    p = subprocess.run([hb, "glide", "--vehicle", vehicle, "--angle", str(angle),
                        "--format", "csv"], capture_output=True, text=True, check=True)
    rows = list(csv.DictReader(p.stdout.splitlines()))
    dive = [r for r in rows if float(r["path_angle_deg"]) < 0][0]
    return float(dive["horizontal_m_s"]), float(dive["alpha_deg"])


def steady(rows, descending):
    """Rows of the steady part of the dive (or climb): engine at its limit,
    away from the surface and the turn."""
    maxd = max(r["depth_m"] for r in rows)
    sel = []
    for r in rows:
        if not (0.15 * maxd < r["depth_m"] < 0.85 * maxd):
            continue
        if descending and r["ballast_cc"] < -449 and r["vertical_m_s"] > 0:
            sel.append(r)
        if not descending and r["ballast_cc"] > 449 and r["vertical_m_s"] < 0:
            sel.append(r)
    return sel


def case_glide(hb, ctl, src, angle, out):
    vehicle = os.path.join(src, "fixtures/vehicles/hug200.yaml")
    vx_model, aoa = glide_analysis(hb, vehicle, angle)
    ctl_args = f"--mission glide --depth 200 --angle {angle} --aoa {aoa:.3f}"
    p = run(hb, ctl, out, ctl_args, "--clock", "lockstep", "--duration", "2500", "--until-done")
    check(p.returncode == 0, f"run exits 0 (got {p.returncode})")
    rows = telemetry(out)
    maxd = max(r["depth_m"] for r in rows)
    check(abs(maxd - 200.0) <= 5.0, f"the dive turns within 5 m of 200 m: deepest {maxd:.2f} m")
    for descending in (True, False):
        sel = steady(rows, descending)
        name = "dive" if descending else "climb"
        check(len(sel) > 100, f"steady {name}: {len(sel)} records")
        if not sel:
            continue
        path = [abs(r["path_angle_deg"]) for r in sel]
        worst = max(abs(g - angle) for g in path)
        check(worst <= 2.0, f"steady {name}: path angle {statistics.mean(path):.2f} deg, "
              f"within {worst:.2f} deg of {angle} (limit 2)")
        vx = statistics.mean(r["horizontal_m_s"] for r in sel)
        check(abs(vx / vx_model - 1) <= 0.05,
              f"steady {name}: horizontal speed {vx:.4f} m/s vs analysis {vx_model:.4f} m/s "
              f"({100 * (vx / vx_model - 1):+.2f} %, limit 5 %)")
    last = rows[-1]
    check(last["depth_m"] < 0.5, f"surfaced at the end: depth {last['depth_m']:.2f} m")
    check(int(last["ctrl_state"]) & 0x7F == 7, f"controller reports done (state {int(last['ctrl_state'])})")
    ev = [e["event"] for e in events(out)]
    check("surfaced" in ev, "a surfacing event is recorded")
    summary = open(os.path.join(out, "summary.txt")).read()
    check("(counter jumps 0, 0 frame(s) lost before them); rejected: unknown 0, length 0, rtr 0, "
          "fd 0, ext 0, error frames 0, crc 0, counter stuck 0, range 0" in summary,
          "no protocol errors at the bench")
    # lockstep is deterministic and both buses carry the same frames: the
    # same glide with the in-process reference controller on the in-process
    # bus gives the same telemetry, byte for byte
    mem = out + "-a"
    cmd = [hb, "run", "--no-dds", "--quiet", "--out", mem, "--reference", ctl_args,
           "--clock", "lockstep", "--duration", "2500", "--until-done"]
    print("$ " + " ".join(cmd), flush=True)
    q = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    check(q.returncode == 0, f"the in-process run exits 0 (got {q.returncode}: {q.stderr.strip()[-300:]})")
    same = q.returncode == 0 and open(os.path.join(out, "telemetry.csv"), "rb").read() == \
        open(os.path.join(mem, "telemetry.csv"), "rb").read()
    check(same, f"over {os.environ['HUG_VCAN_IF']} with hugctl and in process: the same telemetry.csv")


def case_thruster(hb, ctl, src, out):
    p = run(hb, ctl, out, "--mission thruster --depth 20 --rpm 500", "--clock", "lockstep",
            "--duration", "400", "--depth", "20", "--ballast", "0")
    check(p.returncode == 0, f"run exits 0 (got {p.returncode})")
    rows = telemetry(out)
    tail = [r for r in rows if r["t_s"] > 340]
    v = statistics.mean(r["speed_m_s"] for r in tail)
    check(abs(v - 0.46) <= 0.03, f"thruster 500 rpm: speed {v:.4f} m/s (0.46 +/- 0.03)")
    d = [r["depth_m"] for r in tail]
    check(max(abs(x - 20) for x in d) < 2.0, f"level flight at 20 m: {min(d):.2f}..{max(d):.2f} m")


def case_hybrid(hb, ctl, src, out):
    p = run(hb, ctl, out, "--mission hybrid --depth 200 --angle 35 --rpm 2000",
            "--clock", "lockstep", "--duration", "1500", "--until-done")
    check(p.returncode == 0, f"run exits 0 (got {p.returncode})")
    rows = telemetry(out)
    sel = steady(rows, True)
    check(len(sel) > 50, f"steady hybrid dive: {len(sel)} records")
    if sel:
        vx = statistics.mean(r["horizontal_m_s"] for r in sel)
        kn = vx / 0.514444
        print(f"# hybrid, full ballast and full thruster: horizontal {vx:.3f} m/s = {kn:.2f} kn "
              f"(paper: 'over 2.4 knots')")
        check(kn > 2.4, f"hybrid horizontal speed {kn:.2f} kn > 2.4 kn")


def case_watchdog(hb, ctl, src, out):
    p = run(hb, ctl, out, "--mission glide --depth 200", "--clock", "lockstep", "--duration",
            "130", "--controller-stop-at", "100", "--hb-timeout", "1.0")
    check(p.returncode == 0, f"run exits 0 (got {p.returncode})")
    trips = [float(e["t_s"]) for e in events(out) if e["event"] == "watchdog_trip"]
    check(len(trips) >= 1, f"the watchdog tripped ({len(trips)} times)")
    if trips:
        dt = trips[0] - 100.0
        check(0.0 < dt <= 1.5, f"stopped controller detected {dt:.3f} s after it stopped "
              f"(limit 1.5 x the 1.0 s timeout)")
    rows = telemetry(out)
    after = [r for r in rows if r["t_s"] > trips[0] + 1] if trips else []
    check(after and all(int(r["watchdog"]) == 1 for r in after), "the trip is held to the end")
    if after:
        b = [r["ballast_cc"] for r in after]
        moving = all(y >= x - 1e-9 for x, y in zip(b, b[1:])) and b[-1] > b[0] + 50
        check(moving and b[-1] <= 0.0, f"safe action neutral: the buoyancy engine goes to 0 cc "
              f"({b[0]:.0f} -> {b[-1]:.0f} cc)")
        check(all(abs(r["rpm"]) < 1.0 for r in after), "safe action neutral: thruster stopped")
        check(abs(after[-1]["rudder_deg"]) < 0.1, "safe action neutral: rudder centred")


def case_leak(hb, ctl, src, out):
    p = run(hb, ctl, out, "--mission glide --depth 200", "--clock", "lockstep", "--duration",
            "500", "--leak-at", "120")
    rows = telemetry(out)
    ev = events(out)
    leak_t = [float(e["t_s"]) for e in ev if e["event"] == "leak"]
    check(leak_t == [120.0], f"leak raised at 120 s ({leak_t})")
    safe = [r for r in rows if r["t_s"] >= 120 and int(r["ctrl_state"]) & 0x7F == 6]
    check(bool(safe), "the controller goes to its safe state")
    if safe:
        dt = safe[0]["t_s"] - 120
        check(dt <= 5.0, f"leak -> controller safe state in {dt:.1f} s (limit 5)")
        up = [r for r in rows if r["t_s"] >= safe[0]["t_s"] and r["cmd_ballast_cc"] > 449]
        check(bool(up), "the controller commands +450 cc")
    deepest_after = max(r["depth_m"] for r in rows if r["t_s"] >= 120)
    check(rows[-1]["depth_m"] < 1.0, f"the vehicle surfaces after the leak (deepest {deepest_after:.1f} m, "
          f"final {rows[-1]['depth_m']:.2f} m)")
    check(p.returncode in (0, 1), f"run exits 0 or 1 (got {p.returncode})")


def case_determinism(hb, ctl, src, out):
    outs = [out + s for s in ("-a", "-b", "-c")]
    for o, seed in zip(outs, (5, 5, 6)):
        run(hb, ctl, o, "--mission glide --depth 60", "--clock", "lockstep", "--duration", "150",
            "--seed", str(seed), "--quiet")
    a, b, c = (open(os.path.join(o, "telemetry.csv"), "rb").read() for o in outs)
    check(len(a) > 10000 and a == b, f"same seed: identical telemetry ({len(a)} bytes)")
    ra, rc = telemetry(outs[0]), telemetry(outs[2])
    diff = sum(1 for x, y in zip(ra, rc) if x["imu_roll_deg"] != y["imu_roll_deg"])
    check(a != c and diff > len(ra) // 2, f"another seed: different noise ({diff} of {len(ra)} rows differ)")


def case_realtime(hb, ctl, src, out):
    # inside User-Mode Linux, on a host that may be busy, the loop can fall
    # behind: the closed loop is tested here, not the host's timing (the
    # verdict "not real time" has its own test, realtime_honest)
    p = run(hb, ctl, out, "--mission glide --depth 30", "--clock", "realtime", "--duration", "20",
            "--max-overruns", "100%", "--max-latency", "3600")
    check(p.returncode == 0, f"run exits 0 (got {p.returncode})")
    s = open(os.path.join(out, "summary.txt")).read()
    check("rejected: unknown 0, length 0, rtr 0, fd 0, ext 0, error frames 0, crc 0, "
          "counter stuck 0" in s, "zero protocol errors at the bench")
    m = re.search(r"wake latency +min ([\d.]+) us, p50 ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us", s)
    check(m is not None, "wake-latency statistics reported" + (f": p50 {m.group(2)} us, p99 {m.group(3)} us, max {m.group(4)} us" if m else ""))
    rows = telemetry(out)
    check(rows[-1]["t_s"] > 19.0, f"20 s simulated in real time ({rows[-1]['t_s']:.1f} s)")
    trips = [e for e in events(out) if e["event"] == "watchdog_trip"]
    print(f"# real time: {len(trips)} watchdog trips (scheduling stalls of the host show here)")
    # the controller ends cleanly: by itself when it sees the run's end, or,
    # when a loaded host keeps it from doing so within the bench's second of
    # grace, at the bench's SIGTERM (hugctl then sends its safe commands and
    # exits 0); never killed, never another status
    m2 = re.search(r"controller process (exited|stopped with SIGTERM) \(status (\d+)\)", p.stdout)
    check(m2 is not None and m2.group(2) == "0",
          "the controller exits 0" + (f" ({m2.group(1)})" if m2 else ""))


def main():
    if not os.environ.get("HUG_VCAN_IF"):
        print("HUG_VCAN_IF is not set: skipped (the 'vcan' test runs this on a vcan interface)")
        return 77
    case, hb, ctl, src = sys.argv[1:5]
    out = tempfile.mkdtemp(prefix=f"hug-{case}-")
    try:
        if case == "glide35":
            case_glide(hb, ctl, src, 35, out)
        elif case == "glide30":
            case_glide(hb, ctl, src, 30, out)
        elif case == "thruster":
            case_thruster(hb, ctl, src, out)
        elif case == "hybrid":
            case_hybrid(hb, ctl, src, out)
        elif case == "watchdog":
            case_watchdog(hb, ctl, src, out)
        elif case == "leak":
            case_leak(hb, ctl, src, out)
        elif case == "determinism":
            case_determinism(hb, ctl, src, out)
        elif case == "realtime":
            case_realtime(hb, ctl, src, out)
        else:
            print(f"unknown case {case}")
            return 2
    finally:
        if not FAILURES and not os.environ.get("HUG_KEEP_RUNS"):
            for d in (out, out + "-a", out + "-b", out + "-c"):
                shutil.rmtree(d, ignore_errors=True)
        else:
            print(f"run directory kept: {out}")
    print(f"{case}: {len(FAILURES)} failed checks")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
