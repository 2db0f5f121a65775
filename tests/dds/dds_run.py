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
  screen  the terminal screen under tmux at 80 and 132 columns while a
          scenario with a fault runs: no line wider than the pane (wrapped
          lines joined back, tmux capture-pane -J), the key fields there, the
          fault bits by name, the 132-column screen wider and shorter
  plain   piped (not a terminal): lines, no escape sequences, a line a second
          or at a change, not screens; each verdict once, the end
  tworuns two real-time runs on one domain: --list shows both (id, scenario,
          start time), --run follows the one picked and warns of the other, a
          monitor without --run warns, names the run it follows and says how
          to pick another; --list on an empty domain says so, exit 1
  usage   the help names the new options and fits 80 columns; options that
          do not go together are refused (exit 2)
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


def wait_file(path, what, done, timeout=60):
    """Reads a file that a process writes (one under tmux, which a pipe
    cannot reach) until done(its text) holds, with a deadline."""
    end = time.monotonic() + timeout
    while True:
        try:
            with open(path, errors="replace") as f:
                text = f.read()
        except FileNotFoundError:
            text = ""
        if done(text):
            return text
        if time.monotonic() > end:
            fail("%s: not within %g s; %s has: %s" % (what, timeout, path, text[-800:]))
        time.sleep(0.02)  # polled: a file, with a deadline


class Tmux:
    """A tmux server of the case's own (its socket in the case's folder)
    whose panes run monitors; stop() ends it: kill-server on that socket,
    then its pid if it is still there."""

    def __init__(self, d):
        self.d, self.sock, self.pid = d, os.path.join(d, "tmux.sock"), None

    def run(self, *args):
        if not shutil.which("tmux"):
            fail("tmux is not installed (.ci/setup installs it)")
        return subprocess.run(["tmux", "-S", self.sock, "-f", "/dev/null"] + list(args), check=True,
                              capture_output=True, text=True, timeout=30).stdout

    def monitor(self, name, cols, domain, *args):
        """A monitor on a terminal of cols x 40 in session `name`, standard
        error to NAME.err, once it says it is listening.  The pane stays
        after the monitor's end (read waits on the pane's terminal) so that
        its last screen can be captured; NAME.err then ends "exit N"."""
        import shlex
        err = os.path.join(self.d, name + ".err")
        env = "env CYCLONEDDS_URI=%s " % shlex.quote(os.environ["CYCLONEDDS_URI"]) \
            if "CYCLONEDDS_URI" in os.environ else ""
        cmd = "%s%s monitor --dds-domain %d --timeout 60 %s 2>%s; echo \"exit $?\" >>%s; read x" % (
            env, shlex.quote(hb), domain, " ".join(shlex.quote(a) for a in args), shlex.quote(err),
            shlex.quote(err))
        self.run("new-session", "-d", "-s", name, "-x", str(cols), "-y", "40", cmd)
        if self.pid is None:
            self.pid = int(self.run("display-message", "-p", "-t", name, "#{pid}"))
        wait_file(err, "the monitor at %d columns was to listen" % cols, lambda t: READY.decode() in t)
        return err

    def capture(self, name, cols, keep=True):
        """The pane's screen as lines (trailing blanks dropped), each
        checked to fit cols: -J gives a line that wrapped at the pane's edge
        back as one."""
        cap = self.run("capture-pane", "-p", "-J", "-t", name)
        if keep:
            with open(os.path.join(self.d, "screen-%s.txt" % name), "w") as f:
                f.write(cap)
        lines = [l.rstrip() for l in cap.splitlines()]
        while lines and not lines[-1]:
            lines.pop()
        for l in lines:
            if len(l) > cols:
                fail("%s: a line of %d columns on a %d-column terminal: %r\n%s" % (name, len(l), cols, l, cap))
        return lines

    def stop(self):
        subprocess.run(["tmux", "-S", self.sock, "kill-server"], capture_output=True, timeout=30)
        if self.pid:
            try:
                os.kill(self.pid, 15)
            except ProcessLookupError:
                pass


def verdict_ids(run_dir):
    import json
    with open(os.path.join(run_dir, "verdicts.json")) as f:
        return [c["id"] for c in json.load(f)["checks"]]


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
        if not any(l.startswith("check %s " % cid) for l in mo.splitlines()):
            fail("check %s, decided before the monitor started, is not shown" % cid)
    if "checks 8: 8 pass" not in mo:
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
elif case == "screen":
    tm = Tmux(d)
    sizes = (80, 132)
    try:
        for cols in sizes:
            tm.monitor("m%d" % cols, cols, 100)
        run = run_scenario(100, d, "leak.yaml")
        rc, o, e = wait(run, "the run")
        if rc != 0:
            fail("run exit %d: %s" % (rc, e))
        checks = verdict_ids(os.path.join(d, "leak"))
        screens = {}
        for cols in sizes:
            text = wait_file(os.path.join(d, "m%d.err" % cols), "the monitor at %d columns was to end" % cols,
                             lambda t: "exit " in t, timeout=30)
            if "exit 0" not in text:
                fail("the monitor at %d columns: %s" % (cols, text))
            lines = screens[cols] = tm.capture("m%d" % cols, cols)
            screen = "\n".join(lines)
            want = ["hugbench monitor  run leak-", "Leak alarm at 100 s", "ENDED", "lockstep clock",
                    "in-process", "started 20", "depth", "pitch", "heading", "ballast", "shifter",
                    "thruster", "battery", "mode abort", "state safe (fault)", "faults leak", "LEAK",
                    "active leak", "kinds leak", "tx ", "4 checks", "4 pass", "0 fail",
                    "the run ended (completed)"]
            want += ["  %s " % c for c in checks]
            miss = [w for w in want if w not in screen]
            if miss:
                fail("%d columns: missing %s on the screen:\n%s" % (cols, miss, screen))
        n80, n132 = len(screens[80]), len(screens[132])
        if not n132 < n80 or max(len(l) for l in screens[132]) <= 80:
            fail("the 132-column screen is not laid out wider (%d lines against %d at 80)" % (n132, n80))
        print("dds_run screen: %d lines at 80 columns, %d at 132, none wider than its pane; "
              "captures in %s" % (n80, n132, d))
    finally:
        tm.stop()
elif case == "plain":
    mon = monitor(101)
    t0 = time.monotonic()
    run = run_scenario(101, d, "leak.yaml")
    rc, o, e = wait(run, "the run")
    mrc, mo, me = wait(mon, "the monitor", 30)
    wall = time.monotonic() - t0
    if rc != 0 or mrc != 0:
        fail("run exit %d, monitor exit %d: %s %s" % (rc, mrc, e, me))
    if "\x1b" in mo:
        fail("an escape sequence in the piped output: %r" % mo[:300])
    lines = mo.splitlines()
    status = [l for l in lines if l.startswith("t=")]
    verdicts = [l for l in lines if l.startswith("check ")]
    other = [l for l in lines if l not in status and l not in verdicts]
    if len(other) != 2 or not other[0].startswith("hugbench monitor: run leak-") \
            or not other[1].startswith("hugbench monitor: the run ended (completed): checks 4: 4 pass"):
        fail("the lines besides status and checks: %s" % other)
    # a line a second and one at each change (run state, faults, controller
    # state or fault bits): a few dozen, not a screen 4 times a second
    if not 2 <= len(status) <= wall + 40:
        fail("%d status lines in %.1f s:\n%s" % (len(status), wall, mo))
    keys = ["t=", " run=", " depth=", " pitch=", " heading=", " speed=", " ballast=", " state=",
            " ctl_faults=", " faults=", " pass=", " fail=", " pending="]
    full = [l for l in status if all(k in l for k in keys)]
    if not full:
        fail("no status line with every key: %s" % status)
    if not any(" ctl_faults=leak " in l and " faults=leak " in l for l in status):
        fail("no line with the leak decoded (controller and bench): %s" % status)
    if " run=ended " not in status[-1]:
        fail("the last status line is not the end: %s" % status[-1])
    ids = verdict_ids(os.path.join(d, "leak"))
    for c in ids:
        n = sum(1 for l in verdicts if l.startswith("check %s pass " % c))
        if n != 1:
            fail("check %s: %d lines: %s" % (c, n, verdicts))
    print("dds_run plain: %d lines in %.1f s (%d status, %d checks), no escape sequences"
          % (len(lines), wall, len(status), len(verdicts)))
elif case == "tworuns":
    import re
    runs = [realtime_run(102, os.path.join(d, "run%d" % i), 20) for i in (1, 2)]
    try:
        for i, r in enumerate(runs, 1):
            # the run is in its loop (and its feed up): telemetry rows
            wait_file(os.path.join(d, "run%d" % i, "telemetry.csv"), "run %d was to write telemetry" % i,
                      lambda t: t.count("\n") >= 3)
        b = monitor(102)  # no --run: it follows one and warns of the other
        ids = {}
        lst = subprocess.run([hb, "monitor", "--dds-domain", "102", "--list", "--timeout", "5"],
                             capture_output=True, text=True, timeout=60)
        if lst.returncode != 0:
            fail("--list: exit %d: %s %s" % (lst.returncode, lst.stdout, lst.stderr))
        rows = lst.stdout.splitlines()
        if not rows or not rows[0].startswith("RUN ID"):
            fail("--list: no header: %s" % lst.stdout)
        for r in runs:
            row = [l for l in rows[1:] if re.match(r"\S+-%d " % r.pid, l)]
            if len(row) != 1:
                fail("--list: run of pid %d not listed once:\n%s" % (r.pid, lst.stdout))
            f = row[0].split()
            m = re.match(r"(.*)-(\d{8}T\d{6}Z)-%d$" % r.pid, f[0])
            # the start time is the run id's, in the STARTED column
            when = time.strftime("%Y-%m-%d %H:%M:%S", time.strptime(m.group(2), "%Y%m%dT%H%M%SZ"))
            if not m or f[1] != "run" or " ".join(f[2:4]) != when or f[4] != "running,":
                fail("--list: row %r (scenario run, started %s, running)" % (row[0], when))
            ids[r.pid] = f[0]
        picked, other = ids[runs[1].pid], ids[runs[0].pid]
        a = monitor(102, "--run", picked)
        # on a terminal, 80 columns: the screen says so too, while the runs run
        tm = Tmux(d)
        try:
            err = tm.monitor("w80", 80, 102)
            end = time.monotonic() + 60
            while True:
                screen = "\n".join(tm.capture("w80", 80, keep=False))
                if all(w in screen for w in ("2 publish on this domain", "running", "vehicle")):
                    break
                if time.monotonic() > end:
                    fail("80 columns: no warning of two runs on the screen:\n%s" % screen)
                time.sleep(0.05)  # polled: the screen, with a deadline
            lines = tm.capture("w80", 80)
            screen = "\n".join(lines)
            for w in ("following the first heard", "--run ID picks one, --list lists them", "realtime clock",
                      "latency", "p99"):
                if w not in screen:
                    fail("80 columns, two runs: no %r on the screen:\n%s" % (w, screen))
            with open(err) as f:
                if "warning: 2 runs publish on DDS domain 102: following" not in f.read():
                    fail("80 columns, two runs: no warning on standard error")
        finally:
            tm.stop()
        arc, ao, ae = wait(a, "the --run monitor", 60)
        brc, bo, be = wait(b, "the monitor without --run", 60)
        if arc != 0 or brc != 0:
            fail("monitors' exit %d and %d: %s %s" % (arc, brc, ae, be))
        if not ao.startswith("hugbench monitor: run %s: " % picked) or other in ao \
                or "the run ended (completed)" not in ao:
            fail("--run %s: it did not follow that run alone:\n%s" % (picked, ao[:2000]))
        if "warning: 2 runs publish on DDS domain 102: following %s (--run); ignored: %s" % (picked, other) \
                not in ae:
            fail("--run: no warning of the other run: %s" % ae)
        m = re.search(r"warning: 2 runs publish on DDS domain 102: following (\S+) \(the first heard\), "
                      r"not (\S+); --run ID follows another \(--list lists them\)", be)
        if not m or {m.group(1), m.group(2)} != set(ids.values()):
            fail("no --run: no warning naming both runs: %s" % be)
        if not bo.startswith("hugbench monitor: run %s: " % m.group(1)):
            fail("no --run: it follows another run than it says: %s" % bo[:300])
        for i, r in enumerate(runs, 1):
            rc, o, e = wait(r, "run %d" % i, 60)
            if rc != 0:
                fail("run %d exit %d: %s" % (i, rc, e))
    finally:
        for r in runs:
            if r.poll() is None:
                r.kill()
                r.wait()
    none = subprocess.run([hb, "monitor", "--dds-domain", "103", "--list", "--timeout", "1"],
                          capture_output=True, text=True, timeout=60)
    if none.returncode != 1 or none.stdout or "no run heard on DDS domain 103 within 1 s" not in none.stderr:
        fail("--list on an empty domain: exit %d, %r %r" % (none.returncode, none.stdout, none.stderr))
    print("dds_run tworuns: --list showed both runs; --run followed %s and warned of %s; "
          "without --run it warned and named the run it followed" % (picked, other))
elif case == "usage":
    h = subprocess.run([hb, "monitor", "--help"], capture_output=True, text=True, timeout=30)
    if h.returncode != 0 or any(len(l) > 80 for l in h.stdout.splitlines()):
        fail("--help: exit %d, or a line wider than 80 columns:\n%s" % (h.returncode, h.stdout))
    for w in ("--list", "--run ID", "--plain", "--csv", "--timeout S", "key=value", "80 columns",
              "Exit status"):
        if w not in h.stdout:
            fail("--help does not say %r" % w)
    for args, msg in ((["--list", "--run", "x"], "--list goes with no --run"),
                      (["--list", "--csv"], "--list goes with no"),
                      (["--csv", "--plain"], "--csv or --plain, not both"),
                      (["--run", ""], "--run: a run id"),
                      (["--timeout", "0"], "--timeout: a positive number")):
        r = subprocess.run([hb, "monitor"] + args, capture_output=True, text=True, timeout=30)
        if r.returncode != 2 or msg not in r.stderr:
            fail("%s: exit %d, %r (expected 2 and %r)" % (" ".join(args), r.returncode, r.stderr, msg))
    print("dds_run usage: the help fits 80 columns; bad combinations exit 2")
else:
    fail("unknown case")
