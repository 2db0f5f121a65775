#!/usr/bin/python3
"""Runs watched over DDS on loopback (CYCLONEDDS_URI pins Cyclone to lo).

dds_run.py CASE HUGBENCH SRC OUT
  csv     a monitor streams --csv while a scenario runs; its rows equal the
          run's telemetry.csv at the same times, and it exits by itself when
          the run ends
  late    a monitor that starts after verdicts have fallen still gets the
          latest status and every verdict (transient-local)
  ros2    --ros2-names on both sides works; a native monitor hears nothing
  nodds   DDS that cannot start (a configuration Cyclone refuses): the bench
          says so and the run goes on; --no-dds publishes nothing
  sigint  the monitor ends cleanly on Ctrl-C
  peergone  a monitor killed (SIGKILL) in the middle of a real-time run: the
          bench runs on to its end with nothing lost, and a monitor started
          after that still sees the run and its end
  loopback  with no CYCLONEDDS_URI (the built-in loopback configuration) a
          monitor sees a real-time run, and every UDP socket of both
          processes, as `ss` shows it, is on 127.0.0.0/8 or ::1, or bound to
          the device lo (Cyclone's receive sockets, on all addresses of lo
          only: dds/README.md)
  ros2std  a real-time run with --ros2-names --native-names: a subscriber
          built only from the standard ROS 2 message IDL (ros2_std_sub, the
          5th argument) gets Imu and Odometry at the documented rates (50 Hz:
          the IMU's 100 Hz, as the live feed's --dds-rate 50 samples it; the
          truth at --dds-rate), FluidPressure at 10 Hz and NavSatFix at 1 Hz,
          with increasing stamps on the sampling grid, unit quaternions,
          the IMU's attitude near the truth's, the pressure consistent with
          the depth, the frames and covariances of dds/README.md, the
          writers' type names and sensor-data QoS as discovered; a native
          and a ROS 2 monitor both follow the same run
Each case uses a DDS domain of its own.  Nothing here sleeps to wait: a
monitor is used once it has said it is listening (its line on standard
error), and the other waits are on what the case is about (a CSV row, a
verdict in events.csv, a process's end), each with a deadline.
"""
import csv
import os
import select
import shutil
import subprocess
import sys
import time

case, hb, src, out = sys.argv[1:5]
SCN = os.path.join(src, "fixtures", "scenarios")


def fail(msg):
    print("dds_run %s: %s" % (case, msg), file=sys.stderr)
    sys.exit(1)


def fresh(d):
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


READY = b"hugbench monitor: listening"


def read_until(p, stream, what, done, timeout=30):
    """Reads stream (p's stdout or stderr) until done(bytes so far) holds;
    fails naming `what` when p ends first or after timeout seconds.  What
    was read is kept in p.early[stream] (wait() puts it back in front)."""
    fd = stream.fileno()
    buf = b""
    end = time.monotonic() + timeout
    while not done(buf):
        left = end - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            p.kill()
            p.wait()
            fail("%s: nothing within %g s; it printed: %s" % (what, timeout, buf.decode(errors="replace")))
        chunk = os.read(fd, 65536)
        if not chunk:
            p.wait()
            fail("%s: it ended first (exit %s); it printed: %s"
                 % (what, p.returncode, buf.decode(errors="replace")))
        buf += chunk
    if not hasattr(p, "early"):
        p.early = {}
    p.early[stream] = p.early.get(stream, b"") + buf
    return buf


def start_monitor(domain, *args, env=None):
    """A monitor on the domain, once it says it is listening (readers up,
    Ctrl-C handled)."""
    p = subprocess.Popen([hb, "monitor", "--dds-domain", str(domain)] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    read_until(p, p.stderr, "the monitor (domain %d %s) was to say it listens" % (domain, " ".join(args)),
               lambda b: READY in b and b"\n" in b[b.index(READY):])
    return p


def monitor(domain, *args, env=None):
    return start_monitor(domain, "--timeout", "60", *args, env=env)


def realtime_run(domain, outdir, seconds, env=None):
    """A real-time run of the reference controller in this process.  (DDS is
    tested, not the host's timing: a loaded machine may make the loop fall
    behind, which the two limits tolerate here.)"""
    return subprocess.Popen([hb, "run", "--clock", "realtime", "--priority", "0", "--duration", str(seconds),
                             "--max-overruns", "100%", "--max-latency", "3600",
                             "--dds-domain", str(domain), "--reference", "--mission glide --depth 30",
                             "--out", outdir],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def udp_sockets(pid):
    """The local addresses of the UDP sockets of process pid, as `ss -uapn`
    prints them (a socket bound to a device: ADDR%DEV:PORT)."""
    o = subprocess.run(["ss", "-uapn"], capture_output=True, text=True, check=True).stdout
    return [l.split()[3] for l in o.splitlines()[1:] if "pid=%d," % pid in l]


def run_scenario(domain, outdir, name, *args):
    return subprocess.Popen([hb, "test", "--quiet", "--dds-domain", str(domain), "--out", outdir]
                            + list(args) + [os.path.join(SCN, name)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wait(p, what, timeout=300):
    try:
        o, e = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        fail("%s did not end" % what)
    early = getattr(p, "early", {})
    o = early.get(p.stdout, b"").decode(errors="replace") + (o or "")
    e = early.get(p.stderr, b"").decode(errors="replace") + (e or "")
    return p.returncode, o, e


d = fresh(os.path.join(out, case))
if case == "csv":
    mon = monitor(81, "--csv")
    # 10 state samples per simulated second: each at a telemetry time (a
    # best-effort stream at 600x real time loses samples on a busy machine;
    # those that arrive must be equal)
    run = run_scenario(81, d, "nominal-glide-35.yaml", "--dds-rate", "10")
    rc, o, e = wait(run, "the run")
    if rc != 0:
        fail("run exit %d: %s" % (rc, e))
    mrc, mo, me = wait(mon, "the monitor", 30)
    if mrc != 0:
        fail("monitor exit %d (it should end with the run): %s" % (mrc, me))
    rows = list(csv.DictReader(mo.splitlines()))
    with open(os.path.join(d, "nominal-glide-35", "telemetry.csv")) as f:
        tel = {r["t_s"]: r for r in csv.DictReader(f)}
    matched = 0
    for r in rows:
        t = tel.get(r["t_s"])
        if t is None:
            continue
        matched += 1
        for k, v in r.items():
            if t[k] != v:
                fail("t = %s s: %s is %s on DDS, %s in telemetry.csv" % (r["t_s"], k, v, t[k]))
    if matched < 200 or matched != len(rows):
        fail("only %d CSV rows, %d at telemetry times" % (len(rows), matched))
    print("dds_run csv: %d rows streamed, %d at telemetry times, all equal" % (len(rows), matched))
elif case == "late":
    run = run_scenario(82, d, "nominal-glide-35.yaml")
    ev = os.path.join(d, "nominal-glide-35", "events.csv")
    early = set()
    end = time.monotonic() + 120  # until a verdict has fallen (up to 120 s: slow under TSan)
    while True:
        ended = run.poll() is not None
        if os.path.exists(ev):
            with open(ev) as f:
                early = {l.split(",")[4].strip() for l in f if ",check," in l}
        if early or ended or time.monotonic() > end:
            break
        time.sleep(0.01)  # polled: events.csv, with a deadline
    if not early:
        fail("no verdict fell within 120 s (run exit %s)" % run.poll())
    mon = monitor(82)
    rc, o, e = wait(run, "the run")
    mrc, mo, me = wait(mon, "the monitor", 30)
    if rc != 0 or mrc != 0:
        fail("run exit %d, monitor exit %d: %s %s" % (rc, mrc, e, me))
    if "the run ended (completed)" not in mo:
        fail("the monitor did not see the end: %s" % mo[-500:])
    for cid in early:
        if not any(l.strip().startswith(cid + " ") for l in mo.splitlines()):
            fail("check %s, decided before the monitor started, is not shown" % cid)
    checks = [l for l in mo.splitlines() if l.startswith("    ") and " pass " in l]
    if "checks  8: 8 pass" not in mo:
        fail("the final status does not count 8 passed checks: %s" % mo[-800:])
    print("dds_run late: joined after %s; got the status and all 8 verdicts" % sorted(early))
elif case == "ros2":
    mon = monitor(83, "--ros2-names")
    native = start_monitor(83, "--timeout", "3")
    run = run_scenario(83, d, "leak.yaml", "--ros2-names")
    rc, o, e = wait(run, "the run")
    mrc, mo, me = wait(mon, "the ROS 2 monitor", 30)
    nrc, no, ne = wait(native, "the native monitor", 30)
    if rc or mrc:
        fail("run exit %d, ROS 2 monitor exit %d\nrun stdout: %s\nrun stderr: %s\nmonitor stderr: %s"
             % (rc, mrc, o, e, me))
    if "the run ended (completed)" not in mo or "leak-to-surfacing" not in mo:
        fail("the ROS 2 monitor missed the run: %s" % mo[-500:])
    if nrc != 1 or "nothing heard" not in ne:
        fail("a native monitor heard a ROS 2-named run (exit %d)" % nrc)
    print("dds_run ros2: the ROS 2-named run seen by a ROS 2 monitor only")
elif case == "nodds":
    bad = "<CycloneDDS><Domain><General><NoSuchSetting/></General></Domain></CycloneDDS>"
    run = run_scenario(84, d, "leak.yaml", "--dds-config", bad)
    rc, o, e = wait(run, "the run")
    if rc != 0:
        fail("the run failed (exit %d) when DDS could not start: %s" % (rc, e))
    if "the run goes on without DDS" not in e or "configuration not accepted" not in e:
        fail("no clear message: %s" % e)
    if not os.path.exists(os.path.join(d, "leak", "verdicts.json")):
        fail("the run left no verdicts")
    mon = start_monitor(85, "--timeout", "3")
    run = run_scenario(85, fresh(os.path.join(out, "nodds2")), "leak.yaml", "--no-dds")
    rc, o, e = wait(run, "the --no-dds run")
    mrc, mo, me = wait(mon, "the monitor", 30)
    if rc != 0 or mrc != 1:
        fail("--no-dds: run exit %d, monitor exit %d (expected 0 and 1: nothing heard)" % (rc, mrc))
    print("dds_run nodds: a refused configuration is reported and the run goes on; --no-dds is silent")
elif case == "peergone":
    a = monitor(86, "--csv")
    run = realtime_run(86, os.path.join(d, "run"), 8)
    # the monitor hears the run (its header, then a first CSV row): the
    # bench's writers have matched its readers
    read_until(a, a.stdout, "the first monitor was to hear the run",
               lambda b: b.count(b"\n") >= 2, timeout=60)
    if a.poll() is not None:
        fail("the first monitor ended early: %s" % a.stderr.read())
    if run.poll() is not None:
        fail("the run ended (exit %d) before its monitor was killed" % run.returncode)
    a.kill()  # SIGKILL: no goodbye to the bench's writers
    a.wait()
    b = monitor(86)
    rc, o, e = wait(run, "the run", 60)
    mrc, mo, me = wait(b, "the second monitor", 30)
    if rc != 0:
        fail("the run failed (exit %d) after its reader vanished: %s" % (rc, e))
    if "DDS" in e and "warning" in e:
        fail("the bench complained: %s" % e)
    if mrc != 0 or "the run ended (completed)" not in mo:
        fail("the second monitor did not see the run end (exit %d): %s %s" % (mrc, mo[-400:], me))
    with open(os.path.join(d, "run", "telemetry.csv")) as f:
        rows = sum(1 for _ in f) - 1
    with open(os.path.join(d, "run", "run.json")) as f:
        if '"complete": true' not in f.read():
            fail("run.json does not say complete")
    if rows < 79:  # 8 s at 10 rows per second
        fail("only %d telemetry rows" % rows)
    print("dds_run peergone: a monitor killed once it heard the run; the run went on (%d rows, "
          "complete); a new monitor saw its end" % rows)
elif case == "loopback":
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}
    mon = monitor(89, "--csv", env=env)
    run = realtime_run(89, os.path.join(d, "run"), 8, env=env)
    # the monitor hears the run (its header, then a first CSV row): both
    # participants exist and have matched, every socket is open
    read_until(mon, mon.stdout, "the monitor was to hear the run", lambda b: b.count(b"\n") >= 2, timeout=60)
    if run.poll() is not None:
        fail("the run ended (exit %d) before its sockets were seen" % run.returncode)
    seen = {}
    for who, p in (("bench", run), ("monitor", mon)):
        socks = udp_sockets(p.pid)
        seen[who] = socks
        if len(socks) < 2:  # Cyclone's receive and send sockets at least
            fail("%s: only %d UDP sockets seen: %s" % (who, len(socks), socks))
        for a in socks:
            host = a.rsplit(":", 1)[0]
            if host.startswith("127.") or host == "[::1]" or host.endswith("%lo"):
                continue
            fail("%s: a UDP socket on %s, beyond loopback (all: %s)" % (who, a, socks))
    rc, o, e = wait(run, "the run", 60)
    mrc, mo, me = wait(mon, "the monitor", 30)
    if rc != 0 or ("DDS" in e and "warning" in e):
        fail("the run failed (exit %d) or complained about DDS: %s" % (rc, e))
    if mrc != 0 or len(mo.splitlines()) < 2:
        fail("the monitor did not follow the run to its end (exit %d): %s" % (mrc, me))
    print("dds_run loopback: a monitor saw the run; UDP sockets bench %s, monitor %s"
          % (" ".join(seen["bench"]), " ".join(seen["monitor"])))
elif case == "ros2std":
    import math
    import signal
    sub_exe = sys.argv[5]
        # its samples into a file (a pipe nobody reads during the run would fill
    # and hold the subscriber up)
    sub_out = os.path.join(d, "ros2_std_sub.txt")
    with open(sub_out, "w") as f:
        sub = subprocess.Popen([sub_exe, "90"], stdout=f, stderr=subprocess.PIPE, text=True)
    read_until(sub, sub.stderr, "the ROS 2-type subscriber was to say it listens",
               lambda b: b"ros2_std_sub: listening" in b and b"\n" in b[b.index(b"listening"):])
    native = monitor(90, "--csv")
    ros2mon = monitor(90, "--ros2-names")
    seconds = 8
    run = subprocess.Popen([hb, "run", "--clock", "realtime", "--priority", "0", "--duration", str(seconds),
                            "--max-overruns", "100%", "--max-latency", "3600", "--dds-domain", "90",
                            "--ros2-names", "--native-names", "--reference", "--mission glide --depth 30",
                            "--out", os.path.join(d, "run")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rc, o, e = wait(run, "the run", 120)
    if rc != 0 or ("DDS" in e and "warning" in e):
        fail("the run failed (exit %d) or complained about DDS: %s" % (rc, e))
    nrc, no, ne = wait(native, "the native monitor", 30)
    mrc, mo, me = wait(ros2mon, "the ROS 2 monitor", 30)
    if nrc != 0 or len(no.splitlines()) < 2:
        fail("the native monitor did not follow the run (exit %d): %s" % (nrc, ne))
    if mrc != 0:
        fail("the ROS 2 monitor did not follow the run (exit %d): %s" % (mrc, me))
    sub.send_signal(signal.SIGINT)
    src_, so, se = wait(sub, "the ROS 2-type subscriber", 30)
    if src_ != 0:
        fail("the subscriber exit %d: %s" % (src_, se))
    rows = {}
    with open(sub_out) as f:
        so = f.read()
    for line in so.splitlines():
        f = line.split()
        rows.setdefault(f[0], []).append(f)
    def stamp(f):
        return int(f[2]) + int(f[3]) * 1e-9
    # the writers as discovery shows them: rmw_cyclonedds_cpp's names and
    # ROS 2's sensor-data QoS
    types = {"imu": "sensor_msgs::msg::dds_::Imu_", "odom": "nav_msgs::msg::dds_::Odometry_",
             "depth": "sensor_msgs::msg::dds_::FluidPressure_", "gps": "sensor_msgs::msg::dds_::NavSatFix_"}
    writers = {f[1]: f[2:] for f in rows.get("writer", [])}
    for topic, typ in types.items():
        w = writers.get("rt/hugbench/" + topic)
        if w != [typ, "best_effort", "volatile", "keep_last", "5"]:
            fail("rt/hugbench/%s: writer %s, expected %s best-effort, volatile, keep last 5" % (topic, w, typ))
    measured = {}
    # topic: (documented rate in simulated Hz, the fewest samples of an 8 s run)
    for topic, rate, least in (("imu", 50.0, 200), ("odom", 50.0, 200), ("depth", 10.0, 40), ("gps", 1.0, 4)):
        r = rows.get(topic, [])
        if len(r) < least:
            fail("%s: %d samples (at least %d expected of %d s at %g Hz)" % (topic, len(r), least, seconds, rate))
        st = [stamp(f) for f in r]
        for a_, b_ in zip(st, st[1:]):
            if not b_ > a_:
                fail("%s: stamp %.9f after %.9f: not increasing" % (topic, b_, a_))
            k = (b_ - a_) * rate  # whole sampling periods between two samples
            if abs(k - round(k)) > 1e-6:
                fail("%s: stamps %.9f, %.9f are not on the %g Hz grid" % (topic, a_, b_, rate))
        sim_rate = (len(st) - 1) / (st[-1] - st[0])
        wl = [float(f[1]) for f in r]
        wall_rate = (len(wl) - 1) / (wl[-1] - wl[0])
        # best-effort on loopback may lose a sample; the stamps say what was sent
        if not 0.9 * rate <= sim_rate <= rate * (1 + 1e-9):
            fail("%s: %.2f samples per simulated second, documented %g" % (topic, sim_rate, rate))
        # the run is real time: the wall rate follows (loosely: a loaded or a
        # ThreadSanitizer build's loop may fall behind)
        if not 0.5 * rate <= wall_rate <= 1.5 * rate:
            fail("%s: %.2f samples per wall second, documented %g" % (topic, wall_rate, rate))
        measured[topic] = (len(st), sim_rate, wall_rate)
    def qnorm(f, i):
        return math.sqrt(sum(float(x) ** 2 for x in f[i:i + 4]))
    def qdot(a_, b_):
        return abs(sum(float(x) * float(y) for x, y in zip(a_, b_)))
    odom = {f[2] + "." + f[3]: f for f in rows["odom"]}
    compared = 0
    for f in rows["imu"]:
        if f[4] != "base_link":
            fail("Imu frame_id %s, not base_link" % f[4])
        if abs(qnorm(f, 5) - 1) > 1e-9:
            fail("Imu quaternion of norm %.12f at %.3f s" % (qnorm(f, 5), stamp(f)))
        acc = [float(x) for x in f[12:15]]
        if not (7.0 < math.sqrt(sum(x * x for x in acc)) < 12.6 and acc[2] > 7.0):
            fail("Imu specific force %s at %.3f s: not about +g up (FLU)" % (acc, stamp(f)))
        cov = [float(x) for x in f[15:21]]
        if not all(c > 0 for c in cov) or cov[0] != cov[1] or cov[4] != cov[5]:
            fail("Imu covariances %s: not the sensor noise on the diagonal" % cov)
        o_ = odom.get(f[2] + "." + f[3])
        if o_:  # the same instant: the IMU's attitude within 1 deg of the truth's
            compared += 1
            ang = 2 * math.degrees(math.acos(min(1.0, qdot(f[5:9], o_[9:13]))))
            if ang > 1.0:
                fail("Imu attitude %.2f deg from the truth at %.3f s" % (ang, stamp(f)))
    if compared < 100:
        fail("only %d Imu samples at an Odometry stamp" % compared)
    for f in rows["odom"]:
        if f[4] != "odom" or f[5] != "base_link":
            fail("Odometry frames %s -> %s, not odom -> base_link" % (f[4], f[5]))
        if abs(qnorm(f, 9) - 1) > 1e-9:
            fail("Odometry quaternion of norm %.12f" % qnorm(f, 9))
        if not -40.0 < float(f[8]) <= 0.5:
            fail("Odometry z %s: not minus a depth" % f[8])
    depth_pairs = 0
    for f in rows["depth"]:
        p, var = float(f[5]), float(f[6])
        o_ = odom.get(f[2] + "." + f[3])
        if var <= 0:
            fail("FluidPressure variance %g: not the sensor's" % var)
        if o_:
            z = -float(o_[8])
            expect = 101325.0 + 1025.0 * 9.81 * max(z, 0.0)
            if abs(p - expect) > 5 * math.sqrt(var) + 0.02 * (expect - 101325.0):
                fail("FluidPressure %.0f Pa at depth %.3f m (expected about %.0f)" % (p, z, expect))
            depth_pairs += 1
    if depth_pairs < 30:
        fail("only %d FluidPressure samples at an Odometry stamp" % depth_pairs)
    for f in rows["gps"]:
        status, lat = int(f[5]), float(f[7])
        if status not in (-1, 0) or f[6] != "1":
            fail("NavSatFix status %s service %s" % (f[5], f[6]))
        if status == 0 and not (abs(lat) <= 90 and float(f[10]) == 2 and float(f[11]) > 0):
            fail("NavSatFix with a fix: %s" % f)
        if status == -1 and not math.isnan(lat):
            fail("NavSatFix without a fix has a latitude: %s" % f)
    print("dds_run ros2std: " + "; ".join(
        "%s %d samples, %.2f Hz simulated, %.2f Hz wall" % ((k,) + v) for k, v in measured.items())
        + "; %d Imu attitudes against the truth, %d pressures against the depth; writers best-effort, "
        "volatile, keep last 5; native and ROS 2 "
        "monitors followed the run" % (compared, depth_pairs))
elif case == "sigint":
    import signal
    mon = monitor(86)
    t0 = time.time()
    mon.send_signal(signal.SIGINT)
    rc, o, e = wait(mon, "the monitor after SIGINT", 10)
    if rc != 0 or time.time() - t0 > 2.0:
        fail("Ctrl-C: exit %d after %.1f s: %s" % (rc, time.time() - t0, e))
    print("dds_run sigint: the monitor ends cleanly on Ctrl-C (exit 0, %.2f s)" % (time.time() - t0))
else:
    fail("unknown case")
