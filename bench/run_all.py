#!/usr/bin/env python3
"""One benchmark command (not a test): every figure of the package's speed in one table, each row
next to its baseline measured in the same run.

  bash bench/run_all.sh [--quick] [--out bench/RESULTS.md] [--build build]

Rows (see bench/RESULTS.md for one run):
  floor     cyclictest (Debian rt-tests): wake-up latency of a 1 ms loop, SCHED_OTHER and FIFO 80
  raw       two-process roscpp round trip of 8 doubles with TCP_NODELAY (bench_ping_pong)
  lockstep  noguchi_3_3_alpha3 through roslaunch, processes and nodelets (on their loop thread, the
            default, and on the manager's queues): us per step / round trip
  realtime  1 kHz for 60 s (--quick: 10 s), processes and nodelets, default scheduling and with
            simulation.realtime {priority: 50, lock_memory: true}: late share, p50/p99/max of the
            wake-up latency and of the input latency (y_k out -> u_k in), where the late inputs
            came from (the plant's `timing plant_late` line); once more as nodelets with
            cyclictest at FIFO 90 beside the graph
  engine    bench_engine: Simulation (FB only) / a hand-written loop of the same blocks
  laws      bench_laws (Google Benchmark): each law's step at the theses' sizes / FB only
  searches  bench_random_search: the three searches / their FB-only baseline
  memory    peak RSS of fel_sim at 1x, 10x, 100x the horizon (histories on and off) and of each
            node at 1x and 10x
"""
import argparse
import json
import os
import platform
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
EXP = "noguchi_3_3_alpha3"
LIB = "devel/lib/feedback_error_learning"  # where the build puts bench_* (and the nodes)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(cmd, timeout=3600, env=None, check=True):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    if check and p.returncode != 0:
        raise RuntimeError("%s failed (%d):\n%s\n%s" % (" ".join(cmd), p.returncode, p.stdout[-2000:], p.stderr[-2000:]))
    return p


class Table:
    def __init__(self):
        self.rows = []

    def add(self, group, what, value, baseline="", ratio=""):
        self.rows.append((group, what, value, baseline, ratio))
        print("%-9s %-58s %-34s %-28s %s" % (group, what, value, baseline, ratio), flush=True)

    def markdown(self):
        out = ["| group | what | measured | baseline (same run) | ratio |", "|---|---|---|---|---|"]
        out += ["| %s | %s | %s | %s | %s |" % r for r in self.rows]
        return "\n".join(out)


# ------------------------------------------------------------------------------------------------
def histogram_of(text):
    """cyclictest -h output: ({latency us: count}, overflows)."""
    hist, over = {}, 0
    for line in text.splitlines():
        m = re.match(r"^(\d+)\s+(\d+)", line)
        if m:
            hist[int(m.group(1))] = int(m.group(2))
        m = re.match(r"# Histogram Overflows: (\d+)", line)
        if m:
            over = int(m.group(1))
    return hist, over


def cyclictest(t, loops):
    exe = shutil.which("cyclictest")
    if not exe:
        t.add("floor", "cyclictest", "not installed (apt-get install rt-tests)")
        return {}
    floor = {}
    for label, prio in (("SCHED_OTHER", "0"), ("SCHED_FIFO 80", "80")):
        p = run([exe, "-q", "-m", "-i", "1000", "-l", str(loops), "-p", prio, "-h", "20000"], timeout=loops / 500 + 120,
                check=False)
        hist, over = histogram_of(p.stdout)
        mx = re.search(r"# Max Latencies: (\d+)", p.stdout)
        n = sum(hist.values()) + over
        if n == 0:
            t.add("floor", "cyclictest " + label, "no output (%s)" % p.stderr.strip()[:60])
            continue

        def q(frac):
            want, seen = frac * n, 0
            for us in sorted(hist):
                seen += hist[us]
                if seen >= want:
                    return us
            return int(mx.group(1)) if mx else -1

        late_1ms = over + sum(c for us, c in hist.items() if us > 1000)
        late_300 = over + sum(c for us, c in hist.items() if us > 300)
        floor[label] = (q(0.5), q(0.99), int(mx.group(1)) if mx else -1)
        t.add("floor", "cyclictest 1 ms, %d loops, %s" % (n, label),
              "p50 %d us p99 %d us max %s us" % (q(0.5), q(0.99), mx.group(1) if mx else "?"),
              "> 1 ms: %.3f %%, > 300 us: %.3f %%" % (100.0 * late_1ms / n, 100.0 * late_300 / n))
    return floor


# ------------------------------------------------------------------------------------------------
class Master:
    """A private roscore for the ROS rows."""

    def __init__(self):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % self.port, ROS_IP="127.0.0.1")
        self.proc = subprocess.Popen(["roscore", "-p", str(self.port)], env=self.env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        t0 = time.time()
        while run(["rosparam", "list"], env=self.env, check=False, timeout=30).returncode != 0:
            if time.time() - t0 > 60:
                raise RuntimeError("roscore did not start")
            time.sleep(0.2)

    def close(self):
        self.proc.terminate()
        self.proc.wait(30)


def ping_pong(t, master, build, n):
    exe = os.path.join(build, LIB, "bench_ping_pong")
    pong = subprocess.Popen([exe, "pong"], env=master.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out = run([exe, "ping", str(n)], env=master.env, timeout=600).stdout
    finally:
        pong.terminate()
        pong.wait(30)
    m = re.search(r"mean ([\d.]+) p50 ([\d.]+) p99 ([\d.]+) max ([\d.]+)", out)
    rtt = float(m.group(2))
    t.add("raw", "roscpp round trip, 2 processes, 8 doubles, TCP_NODELAY",
          "p50 %s us (mean %s, p99 %s)" % (m.group(2), m.group(1), m.group(3)))
    return rtt


class RssSampler(threading.Thread):
    """Peak RSS [MB] per node of one namespace while a launch runs (from /proc, every 0.2 s)."""

    def __init__(self, ns):
        super().__init__(daemon=True)
        self.ns, self.peak, self.stop = ns, {}, False

    def run(self):
        while not self.stop:
            for pid in os.listdir("/proc"):
                if not pid.isdigit():
                    continue
                try:
                    with open("/proc/%s/cmdline" % pid, "rb") as f:
                        cmd = f.read().split(b"\0")
                    with open("/proc/%s/environ" % pid, "rb") as f:
                        env = f.read()
                    # roslaunch sets ROS_NAMESPACE=/<ns> or /<ns>/ (versions differ)
                    if not re.search(b"(^|\0)ROS_NAMESPACE=/" + re.escape(self.ns.encode()) + b"/?\0", env):
                        continue
                    name = next((c[8:].decode() for c in cmd if c.startswith(b"__name:=")), None)
                    if not name:
                        continue
                    with open("/proc/%s/status" % pid) as f:
                        rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:")) / 1024.0
                    self.peak[name] = max(self.peak.get(name, 0.0), rss)
                except (OSError, StopIteration):
                    pass
            time.sleep(0.2)


def launch(master, out, horizon, mode="lockstep", nodelets=False, extra=(), sample_rss=False, timing=None):
    """Runs EXP through roslaunch; returns its summary and the peak RSS per node. With `timing` (a
    dict), fills it with the nodes' own timing lines (`<ns>: timing <node>: ...`, printed at the
    end of a lockstep run), which needs the nodes' output on the screen."""
    ns = "bench%d" % free_port()
    cmd = ["roslaunch", "feedback_error_learning", "experiment.launch", "exp:=" + EXP, "ns:=" + ns, "mode:=" + mode,
           "horizon:=%g" % horizon, "out:=" + out, "output:=" + ("screen" if timing is not None else "log"),
           "nodelets:=%s" % str(nodelets).lower()]
    cmd += list(extra)
    sampler = RssSampler(ns) if sample_rss else None
    if sampler:
        sampler.start()
    p = run(cmd, env=master.env, timeout=horizon * 20 + 600)
    if sampler:
        sampler.stop = True
        sampler.join()
    if timing is not None:
        for line in (p.stdout + p.stderr).splitlines():
            m = re.search(r": timing (\w+): (.*)$", line)
            if m:
                timing[m.group(1)] = m.group(2).strip()
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return s, (sampler.peak if sampler else {})


def latency_of(text, what):
    """(p50, mean) [us] of the latency `what` in a node's timing line ("<what>: p50 12.3 us, p99 ...,
    max ..., mean 14.1 us, n ...")."""
    m = re.search(re.escape(what) + r"[^:]*: p50 ([\d.]+) us, p99 [\d.]+ us, max [\d.]+ us, mean ([\d.]+) us, n (\d+)",
                  text)
    return (float(m.group(1)), float(m.group(2)), int(m.group(3))) if m else (float("nan"), float("nan"), 0)


def pm(v):
    return "p50 %.1f / mean %.1f us (%d steps)" % v


def lockstep(t, master, tmp, rtt, horizon):
    """us per step of the lockstep graph against the raw round trip, and where a step goes: each
    node's own measurement (plant: y_k out -> u_k in; controller: the wait of y_k for u_ff_k and
    its compute time; compensator: u_k in -> u_ff_{k+1} out), p50 over the run."""
    per = {}
    cases = [("processes", False, ()), ("nodelets", True, ()),
             ("nodelets on the manager's queues (loop_thread:=false)", True, ("loop_thread:=false",)),
             ("processes, /clock every step", False, ("clock_decimation:=1",))]
    for label, nodelets, extra in cases:
        timing = {}
        s, _ = launch(master, os.path.join(tmp, "ls_%d" % len(per)), horizon, nodelets=nodelets, extra=extra,
                      timing=timing)
        us = 1e6 * s["wall_seconds"] / s["steps"]
        per[label] = us
        t.add("lockstep", "%s, %s, %d steps" % (label, EXP, s["steps"]), "%.1f us per step" % us,
              "round trip %.1f us" % rtt, "%.2f x" % (us / rtt))
        if extra:
            continue
        plant = latency_of(timing.get("plant", ""), "round trip")
        ctrl = timing.get("feedback_controller", "")
        comp = latency_of(timing.get("compensator", ""), "u_k in")
        t.add("lockstep", "  %s: plant, y_k out -> u_k in" % label, pm(plant), "per step %.1f us" % us,
              "mean = %.2f of a step" % (plant[1] / us))
        t.add("lockstep", "  %s: controller, u_ff_k later than y_k by" % label, pm(latency_of(ctrl, "u_ff_k after y_k")))
        t.add("lockstep", "  %s: controller, y_k later than u_ff_k by" % label, pm(latency_of(ctrl, "y_k after u_ff_k")))
        t.add("lockstep", "  %s: controller compute, later input -> u_k out" % label, pm(latency_of(ctrl, "compute")))
        t.add("lockstep", "  %s: compensator, u_k in -> u_ff_{k+1} out" % label, pm(comp))
    t.add("lockstep", "nodelets against processes", "", "", "%.1f x faster" % (per["processes"] / per["nodelets"]))
    t.add("lockstep", "nodelets: the loop thread (default) against the manager's queues", "", "",
          "%.1f x faster" % (per["nodelets on the manager's queues (loop_thread:=false)"] / per["nodelets"]))
    t.add("lockstep", "/clock every 10 steps (default) against every step", "", "",
          "%.2f x faster" % (per["processes, /clock every step"] / per["processes"]))


def realtime(t, master, tmp, seconds, floor):
    base = floor.get("SCHED_FIFO 80")
    for nodelets in (False, True):
        for opts in (False, True):
            label = ("nodelets" if nodelets else "processes") + (", FIFO 50 + mlockall" if opts else ", SCHED_OTHER")
            out = os.path.join(tmp, "rt_%d_%d" % (nodelets, opts))
            extra = []
            if opts:  # a copy of the experiment with the realtime options
                cfg = overlay(os.path.join(ROOT, "config/experiments/%s.yaml" % EXP),
                              os.path.join(tmp, "rt_%d.yaml" % nodelets),
                              {"realtime": {"priority": 50, "lock_memory": True}})
                extra = ["config:=" + cfg]
            timing = {}
            s, _ = launch(master, out, seconds, mode="realtime", nodelets=nodelets, extra=extra, timing=timing)
            realtime_rows(t, "1 kHz %g s, %s" % (seconds, label), s, timing,
                          ("floor (cyclictest FIFO 80) p99 %d us" % base[1]) if base else "")
    # The machine's floor during a run: cyclictest at FIFO 90 (above every thread of the graph)
    # beside the nodelets at FIFO 50, so its late wake-ups are those our threads cannot cause by
    # running (only by what they make the kernel do).
    exe = shutil.which("cyclictest")
    if exe:
        out = os.path.join(tmp, "rt_beside")
        cfg = overlay(os.path.join(ROOT, "config/experiments/%s.yaml" % EXP), os.path.join(tmp, "rt_beside.yaml"),
                      {"realtime": {"priority": 50, "lock_memory": True}})
        loops = int(seconds * 1000)
        ct = subprocess.Popen([exe, "-q", "-m", "-i", "1000", "-l", str(loops + 30000), "-p", "90", "-h", "20000"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        timing = {}
        s, _ = launch(master, out, seconds, mode="realtime", nodelets=True, extra=["config:=" + cfg], timing=timing)
        cout, _ = ct.communicate(timeout=seconds + 120)
        hist, over = histogram_of(cout)
        n = sum(hist.values()) + over
        late = over + sum(c for us, c in hist.items() if us > 500)
        realtime_rows(t, "1 kHz %g s, nodelets, FIFO 50 + mlockall, cyclictest FIFO 90 beside" % seconds, s, timing,
                      "cyclictest beside: %d of %d wake-ups > 500 us late (%.3f %%)" % (late, n, 100.0 * late / max(n, 1)))


def realtime_rows(t, what, s, timing, floor_text):
    """The row of a realtime run and the row of where its late inputs came from (the plant's
    `timing plant_late` line: late steps after a late wake-up of the plant's loop thread, and the
    round trip of the commands that came too late)."""
    r = s["realtime"]
    t.add("realtime", what,
          "late %.2f %%; wake p50/p99/max %.0f/%.0f/%.0f us" % (
              100 * r["late_share"], *(1e6 * r["wakeup_latency"][k] for k in ("p50", "p99", "max"))),
          "input latency p50/p99/max %.0f/%.0f/%.0f us" % tuple(1e6 * r["input_delay"][k] for k in ("p50", "p99", "max")),
          floor_text)
    m = re.search(r"(\d+) late inputs of (\d+) steps, (\d+) after a wake-up .*; (\d+) whose command came later, "
                  r"(\d+) whose command never came, (\d+) of them before the first command", timing.get("plant_late", ""))
    late_rt = re.search(r"p50 ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us, mean [\d.]+ us, n (\d+)",
                        timing.get("plant_late", ""))
    if m:
        late, steps, after, later, never, start = (int(m.group(i)) for i in (1, 2, 3, 4, 5, 6))
        t.add("realtime", "  where its late inputs came from",
              "%d at the start (before the first command); in the run %d = %.3f %%, %d of them after the plant's "
              "loop woke > Ts/2 late; of all %d, %d commands came later, %d never" % (
                  start, late - start, 100.0 * (late - start) / max(steps, 1), after, late, later, never),
              ("late commands' round trip p50/p99/max %.0f/%.0f/%.0f us (%s)" % (
                  float(late_rt.group(1)), float(late_rt.group(2)), float(late_rt.group(3)), late_rt.group(4)))
              if late_rt else "")


# ------------------------------------------------------------------------------------------------
def engine(t, build, horizon):
    out = run([os.path.join(build, LIB, "bench_engine"), str(horizon)]).stdout
    base = float(re.search(r"baseline hand loop:\s+([\d.]+)", out).group(1))
    eng = float(re.search(r"engine \(fb_only\):\s+([\d.]+)", out).group(1))
    t.add("engine", "Simulation, FB only, %g s at 1 ms (fastest of 5, CPU time)" % horizon, "%.1f ns per step" % eng,
          "hand-written loop %.1f ns" % base, "%.1f x" % (eng / base))


def laws(t, build, quick):
    exe = os.path.join(build, LIB, "bench_laws")
    if not os.path.exists(exe):
        t.add("laws", "bench_laws", "not built (needs libbenchmark-dev)")
        return
    # bench_laws prints through its own console reporter; the JSON goes to a file
    out = os.path.join(tempfile.mkdtemp(prefix="fel_bench_laws_"), "laws.json")
    args = [exe, "--benchmark_out=" + out, "--benchmark_out_format=json"] + (["--benchmark_min_time=0.1"] if quick else [])
    run(args, timeout=1800)
    with open(out) as f:
        data = json.load(f)
    base = {}
    for b in data["benchmarks"]:
        name, ns = b["name"], b["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
        exp = name.rsplit(": ", 1)[1]
        if name.startswith("fb_only baseline"):
            base[exp] = ns
            continue
        law = ns - base[exp]
        t.add("laws", name.rsplit(": ", 1)[0], "%.0f ns per step (law %.0f ns)" % (ns, law),
              "FB only %.0f ns" % base[exp], "%.1f x; law = %.3f %% of 1 ms" % (ns / base[exp], 100 * law / 1e6))


def searches(t, build, plants, horizon):
    out = run([os.path.join(build, LIB, "bench_random_search"), str(plants), str(horizon), "0"], timeout=7200).stdout
    base = {}
    for line in out.splitlines():
        m = re.match(r"^(Ch\. (\d)) (\S+)( \(base\))?\s+([\d.]+) s wall.*\((\d+)/(\d+) ok\)", line)
        if not m:
            continue
        ch, method, wall = m.group(1), m.group(3), float(m.group(5))
        if m.group(4):
            base[ch] = wall
        elif method != "solve/step":
            t.add("searches", "%s %s, %d plants x %g s, all cores" % (ch, method, plants, horizon),
                  "%.2f s wall (%s/%s succeed)" % (wall, m.group(6), m.group(7)), "FB only %.2f s" % base[ch],
                  "%.2f x" % (wall / base[ch]))
    m = re.search(r"all three searches: ([\d.]+) s wall \(([\d.]+)x the FB-only baseline of ([\d.]+) s\)", out)
    if m:
        t.add("searches", "all three", "%s s wall" % m.group(1), "FB only %s s" % m.group(3), "%s x" % m.group(2))


def overlay(src, dst, simulation):
    """A copy of experiment file `src` with simulation keys replaced (yaml round trip)."""
    import yaml
    with open(src) as f:
        d = yaml.safe_load(f)
    for k, v in simulation.items():
        if v is None:
            d.setdefault("simulation", {}).pop(k, None)
        elif isinstance(v, dict):
            d.setdefault("simulation", {}).setdefault(k, {}).update(v)
        else:
            d.setdefault("simulation", {})[k] = v
    with open(dst, "w") as f:
        yaml.safe_dump(d, f)
    return dst


def memory(t, build, master, tmp, horizon):
    fel_sim = os.path.join(build, "fel_sim")
    cfg = os.path.join(ROOT, "config/experiments/%s.yaml" % EXP)
    nohist = overlay(cfg, os.path.join(tmp, "nohist.yaml"), {"record_history": False, "metrics": None})
    for hist in ("true", "false"):
        peaks = []
        for mult in (1, 10, 100):
            p = run(["/usr/bin/time", "-f", "%M", fel_sim, "run", cfg if hist == "true" else nohist, "-q",
                     "-o", os.path.join(tmp, "mem"), "-d", "1000",
                     "--set", "simulation.horizon=%g" % (horizon * mult)], timeout=3600)
            peaks.append(int(p.stderr.strip().splitlines()[-1]) / 1024.0)
        t.add("memory", "fel_sim run, trace every 1000th step, histories %s" % ("on" if hist == "true" else "off"),
              "1x/10x/100x: %.0f / %.0f / %.0f MB" % tuple(peaks), "1x = %g s" % horizon,
              "%.2f x at 100x" % (peaks[2] / peaks[0]))
    node_peaks = []
    for mult in (1, 10):
        _, peak = launch(master, os.path.join(tmp, "mem_nodes_%d" % mult), horizon * mult, sample_rss=True)
        node_peaks.append(peak)
    for node in sorted(node_peaks[0]):
        a, b = node_peaks[0][node], node_peaks[1].get(node, float("nan"))
        t.add("memory", "node %s, lockstep, 1x / 10x horizon" % node, "%.0f / %.0f MB" % (a, b), "", "%.2f x" % (b / a))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="", help="write the table as markdown with the machine and command")
    ap.add_argument("--quick", action="store_true", help="shorter runs (for a try, not for RESULTS.md)")
    ap.add_argument("--only", default="", help="comma list of groups: floor,raw,lockstep,realtime,engine,laws,searches,memory")
    a = ap.parse_args()
    only = set(a.only.split(",")) if a.only else None

    def want(g):
        return only is None or g in only

    t = Table()
    tmp = tempfile.mkdtemp(prefix="fel_bench_")
    started = time.time()
    load_before = os.getloadavg()
    floor = cyclictest(t, 10000 if a.quick else 60000) if want("floor") or want("realtime") else {}
    master = Master() if any(want(g) for g in ("raw", "lockstep", "realtime", "memory")) else None
    try:
        rtt = ping_pong(t, master, a.build, 5000 if a.quick else 20000) if want("raw") or want("lockstep") else 0
        if want("lockstep"):
            lockstep(t, master, tmp, rtt, 5.0 if a.quick else 20.0)
        if want("realtime"):
            realtime(t, master, tmp, 10.0 if a.quick else 60.0, floor)
        if want("engine"):
            engine(t, a.build, 50.0 if a.quick else 200.0)
        if want("laws"):
            laws(t, a.build, a.quick)
        if want("searches"):
            searches(t, a.build, 10 if a.quick else 50, 200.0 if a.quick else 1000.0)
        if want("memory"):
            memory(t, a.build, master, tmp, 20.0)
    finally:
        if master:
            master.close()
    took = time.time() - started
    if a.out:
        cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), "?")
        with open(a.out, "w") as f:
            f.write("# Benchmark results\n\nOne run of `bash bench/run_all.sh %s` (%.0f s). Machine: %s, %d CPUs, %s; "
                    "load average before %.2f / %.2f / %.2f, after %.2f / %.2f / %.2f. Ratios compare rows "
                    "measured in this run only; numbers from another run or machine are not comparable.\n\n"
                    % (" ".join(sys.argv[1:]), took, cpu, os.cpu_count(), platform.platform(), *load_before,
                       *os.getloadavg()))
            f.write(t.markdown() + "\n")
        print("wrote " + a.out)
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
