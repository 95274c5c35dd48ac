#!/usr/bin/env python3
"""Soak runs (issue #11; a benchmark, not in CI): is memory flat and the step rate steady over
a long run?

  (a) lockstep through the processes: `roslaunch experiment.launch` of a shipped experiment with
      a long horizon (default 3600 s of simulated time) and a decimated trace, on a master of its
      own (a free port, loopback); samples every node's RSS and the plant's step rate.
  (b) `fel_sim run` of the same experiment over a day (86 400 s) with the trace decimated and
      no per-step histories (simulation.record_history: false; the metrics are streamed, as in
      the recorder of part (a)); samples RSS and the step rate
      (fel_sim run --progress).

Prints one table per part and, per quantity, the ratio of its mean over the last quarter of
the samples to the mean over the first quarter; "flat" when the RSS ratio is <= 1.10 and the
rate ratio is in [0.8, 1.25].

  /usr/bin/python3 bench/soak.py [--part a|b|ab] [--sim-a 3600] [--sim-b 86400] [--every 10]
                                 [--exp noguchi_3_3_alpha3] [--decimation 1000] [--out DIR]

Needs a built workspace (scripts/build.sh); part (a) sources build/devel/setup.bash itself.
"""
import argparse
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rss_mb(pid):
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def children(pid):
    """Direct children of pid: {pid: name} (name: __name:= of a ROS node, else the executable)."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                st = f.read()
            ppid = int(st[st.rindex(")") + 2:].split()[1])
            if ppid != pid:
                continue
            with open("/proc/%s/cmdline" % d, "rb") as f:
                argv = f.read().split(b"\0")
        except (OSError, ValueError):
            continue
        name = os.path.basename(argv[0].decode()) if argv and argv[0] else d
        if name.startswith("python") and len(argv) > 1 and argv[1]:
            name = os.path.basename(argv[1].decode())  # rosmaster
        for a in argv:
            if a.startswith(b"__name:="):
                name = a[8:].decode()
        out[int(d)] = name
    return out


def experiment_yaml(exp, horizon, decimation, tmp, offline):
    import yaml  # Debian's python3-yaml
    with open(os.path.join(ROOT, "config", "experiments", exp + ".yaml")) as f:
        y = yaml.safe_load(f)
    sim = y["simulation"]
    sim["horizon"] = float(horizon)
    sim["decimation"] = int(decimation)
    if offline:  # no per-step histories (8 doubles a step); the metrics stream without them
        sim["record_history"] = False
    # metrics windows relative to the shipped horizon would fall outside a shorter run
    for m in sim.get("metrics", []) or []:
        m.pop("from", None)
        m.pop("to", None)
    path = os.path.join(tmp, "%s_%s.yaml" % (exp, "offline" if offline else "graph"))
    with open(path, "w") as f:
        yaml.safe_dump(y, f)
    return path


def ratio(values):
    v = [x for x in values if x == x]
    if len(v) < 4:
        return float("nan")
    q = max(1, len(v) // 4)
    first, last = sum(v[:q]) / q, sum(v[-q:]) / q
    return last / first if first else float("nan")


def verdict(name, rss_r, rate_r):
    flat_m = rss_r <= 1.10
    flat_r = 0.8 <= rate_r <= 1.25
    print("%s: RSS last/first quarter %.3f (%s), step rate last/first quarter %.3f (%s)"
          % (name, rss_r, "flat" if flat_m else "GROWING", rate_r, "flat" if flat_r else "NOT FLAT"), flush=True)
    return flat_m and flat_r


def part_b(a):
    exe = os.path.join(ROOT, "build", "fel_sim")
    tmp = tempfile.mkdtemp(prefix="soak_b_", dir=a.out)
    cfg = experiment_yaml(a.exp, a.sim_b, a.decimation, tmp, offline=True)
    print("(b) fel_sim run %s: %g s simulated, trace every %d steps, record_history false, a sample every %g s"
          % (a.exp, a.sim_b, a.decimation, a.every), flush=True)
    t0 = time.monotonic()
    p = subprocess.Popen([exe, "run", cfg, "-q", "-o", os.path.join(tmp, "out"), "--progress", str(a.every)],
                         stderr=subprocess.PIPE, universal_newlines=True, cwd=ROOT)
    rows, last = [], None
    print("%9s %12s %12s %14s %9s" % ("wall [s]", "sim t [s]", "step", "rate [step/s]", "RSS [MB]"), flush=True)
    for line in p.stderr:
        m = re.match(r"progress: step (\d+) t (\S+) wall (\S+)", line)
        if not m:
            sys.stderr.write(line)
            continue
        k, t, w = int(m.group(1)), float(m.group(2)), float(m.group(3))
        rss = rss_mb(p.pid)
        rate = (k - last[0]) / (w - last[1]) if last and w > last[1] else float("nan")
        last = (k, w)
        rows.append((w, t, k, rate, rss))
        print("%9.1f %12.1f %12d %14.0f %9.1f" % rows[-1], flush=True)
    rc = p.wait()
    wall = time.monotonic() - t0
    print("(b) exit %d after %.1f s wall (%.0f simulated seconds per wall second)" % (rc, wall, a.sim_b / wall),
          flush=True)
    ok = verdict("(b) fel_sim", ratio([r[4] for r in rows]), ratio([r[3] for r in rows]))
    shutil.rmtree(tmp, ignore_errors=True)
    return rc == 0 and ok


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def part_a(a):
    tmp = tempfile.mkdtemp(prefix="soak_a_", dir=a.out)
    cfg = experiment_yaml(a.exp, a.sim_a, a.decimation, tmp, offline=False)
    port = free_port()
    env = dict(os.environ)
    env.update(ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1", ROS_HOME=os.path.join(tmp, "ros"),
               ROSCONSOLE_STDOUT_LINE_BUFFERED="1", PATH="/usr/bin:" + env.get("PATH", ""))
    env.pop("ROS_HOSTNAME", None)
    setup = os.path.join(ROOT, "build", "devel", "setup.bash")
    ns = "soak"
    cmd = ("source %s && exec roslaunch -p %d feedback_error_learning experiment.launch config:=%s exp:=soak "
           "ns:=%s mode:=lockstep out:=%s output:=log exit_when_done:=true"
           % (setup, port, cfg, ns, os.path.join(tmp, "out")))
    print("(a) roslaunch %s in lockstep: %g s simulated, trace every %d steps, master on port %d, a sample every %g s"
          % (a.exp, a.sim_a, a.decimation, port, a.every), flush=True)
    t0 = time.monotonic()
    launch = subprocess.Popen(["bash", "-c", cmd], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                              preexec_fn=os.setsid)
    # The plant's step from plant/loop_status, read by a rostopic child (keeps this script ROS-free).
    latest = {}

    def watch():
        while launch.poll() is None and "step" not in latest:  # rostopic exits until the master is up
            watch_once()
            time.sleep(1.0)

    def watch_once():
        p = subprocess.Popen(["bash", "-c", "source %s && exec rostopic echo /%s/plant/loop_status" % (setup, ns)],
                             env=dict(env, PYTHONUNBUFFERED="1"), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             universal_newlines=True)
        latest["proc"] = p
        for line in p.stdout:
            m = re.match(r"^step: (\d+)", line)
            if m:
                latest["step"] = (int(m.group(1)), time.monotonic())
            m = re.match(r"^finished: (\w+)", line)
            if m:
                latest["finished"] = m.group(1) == "True"

    th = threading.Thread(target=watch, daemon=True)
    th.start()
    names, rows, last = None, [], None
    try:
        while launch.poll() is None:
            time.sleep(a.every)
            if "step" not in latest:
                continue
            # bash -c "exec roslaunch": launch.pid is roslaunch itself; its children are the nodes
            nodes = {pid: n for pid, n in children(launch.pid).items() if n != "rosout"}
            if names is None and len(nodes) >= 6:
                names = sorted(set(nodes.values()))
                print("%9s %10s %14s " % ("wall [s]", "step", "rate [step/s]") +
                      " ".join("%12s" % n[:12] for n in names) + "   (RSS [MB])", flush=True)
            if names is None:
                continue
            k, w = latest["step"]
            rate = (k - last[0]) / (w - last[1]) if last and w > last[1] else float("nan")
            last = (k, w)
            by_name = {n: rss_mb(pid) for pid, n in nodes.items()}
            rows.append((w - t0, k, rate, [by_name.get(n, float("nan")) for n in names]))
            print("%9.1f %10d %14.0f " % rows[-1][:3] + " ".join("%12.1f" % r for r in rows[-1][3]), flush=True)
            if latest.get("finished"):
                break
    finally:
        try:
            launch.wait(timeout=120)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGINT)
            launch.wait(timeout=60)
        if "proc" in latest:
            latest["proc"].terminate()
    wall = time.monotonic() - t0
    print("(a) roslaunch exit %s after %.1f s wall" % (launch.returncode, wall), flush=True)
    ok = True
    if names:
        rate_r = ratio([r[2] for r in rows[1:]])
        for i, n in enumerate(names):
            ok = verdict("(a) %-20s" % n, ratio([r[3][i] for r in rows]), rate_r) and ok
    out = os.path.join(tmp, "out")
    if os.path.exists(os.path.join(out, "summary.json")):
        print("(a) summary.json and trace.csv written to %s" % out, flush=True)
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--part", default="ab", help="a (graph, lockstep), b (fel_sim) or ab")
    ap.add_argument("--sim-a", type=float, default=3600.0, help="simulated seconds of part (a)")
    ap.add_argument("--sim-b", type=float, default=86400.0, help="simulated seconds of part (b)")
    ap.add_argument("--every", type=float, default=10.0, help="a sample every this many wall seconds")
    ap.add_argument("--exp", default="noguchi_3_3_alpha3", help="shipped experiment (config/experiments/EXP.yaml)")
    ap.add_argument("--decimation", type=int, default=1000, help="trace every N-th step")
    ap.add_argument("--out", default=tempfile.gettempdir(), help="scratch directory")
    a = ap.parse_args()
    ok = True
    if "b" in a.part:
        ok = part_b(a) and ok
    if "a" in a.part:
        ok = part_a(a) and ok
    print("soak: %s" % ("flat" if ok else "NOT FLAT (see above)"), flush=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
