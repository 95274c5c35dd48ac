#!/usr/bin/env python3
"""rostest node: faults of the graph (doc/failure_behaviour.md, issue #11 item 3). Each case starts
its own `roslaunch experiment.launch` (Noguchi Sec. 3.3, PIT-FEL, alpha = 3) on the test's master,
kills one node with SIGKILL mid-run and checks what the graph does then. The case is the private
parameter ~case:

- compensator_lost (lockstep): the controller waits simulation.lockstep.peer_timeout for the
  feedforward, then goes on FB only to the horizon; summary.json `peer_lost` names the step; the
  trace equals fel_sim's before that step and has u_ff = 0 from it.
- controller_lost (lockstep): the plant stops after 2 x peer_timeout with stop_reason, the
  recorder writes what there is (the rows before the lost step, equal to fel_sim's), the plant
  exits with code 3.
- realtime_controller_lost: the plant holds simulation.realtime.on_command_loss (zero) after
  command_timeout periods, says so (LoopStatus.command_lost, /diagnostics ERROR), the run ends at
  its horizon with `peer_lost` in summary.json.
- recorder_killed (lockstep, record:=true): the bag is left as <name>.bag.active; `rosbag reindex`
  makes it readable and it holds the loop topics up to about the kill.
- compensator_restart (realtime, respawn): the respawned compensator loads its checkpoint (Theta
  at resume equals the file's, bit for bit, and its state: w from the resume on equals fel_sim's)
  and the controller takes its feedforward again.
- lockstep_compensator_restart (lockstep, respawn): the respawned compensator asks to join, the
  controller (FB only since it lost it) answers with the join step K, the feedforward of step K
  is in the loop; Theta at resume equals the checkpoint's bit for bit, w from K on equals
  fel_sim's, summary.json peer_lost has rejoined_at = K, every step is in the trace.
- master_restart (lockstep, then realtime, each on its own master): the master killed mid-run and
  started again; every node registers again (topics, services, parameters; a service answers
  through the new master) while the run goes on, and it finishes with trace and summary
  (lockstep: equal to fel_sim's).
- launch_sigterm (lockstep, record:=true): SIGTERM to roslaunch mid-run (what a process manager
  sends); every node ends, the bag is readable (reindexed if it was left .active), the
  compensator's checkpoint parses and passes its checksum.
- plant_killed (lockstep, record:=true): the plant killed (SIGKILL) mid-run; the loop stops, the
  launch is then ended with SIGINT; the bag and the checkpoint as for launch_sigterm.

Every wait has a wall-clock timeout; each case prints its figures.
"""
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from feedback_error_learning.msg import FeedbackCommand, FeedforwardCommand, LearningStatus, LoopStatus, PlantOutput  # noqa: E402
from std_msgs.msg import String, UInt64  # noqa: E402
from test_recorder import bag_info  # noqa: E402

TIMEOUT = 300.0
EXP = "noguchi_3_3_alpha3"


def pid_of(node):
    """The pid of a node, through its own XML-RPC API (getPid)."""
    caller = rospy.get_name()
    uri = rosgraph.Master(caller).lookupNode(node)
    return xmlrpc.client.ServerProxy(uri).getPid(caller)[2]


def write_config(path, horizon, mode, lockstep=None, realtime=None, extra=None):
    with open(os.path.join(ft.source_dir(), "config", "experiments", EXP + ".yaml")) as f:
        c = yaml.safe_load(f)
    c["simulation"]["horizon"] = horizon
    c["simulation"]["mode"] = mode
    if lockstep:
        c["simulation"]["lockstep"] = lockstep
    if realtime:
        c["simulation"]["realtime"] = realtime
    for k, v in (extra or {}).items():
        c[k].update(v)
    with open(path, "w") as f:
        yaml.safe_dump(c, f)
    return path


def wait_respawned(la, node, pid):
    """Waits until roslaunch has started `node` again: a process other than `pid`."""
    def respawned():
        try:
            return pid_of(la.ns + "/" + node) != pid
        except Exception:
            return False
    ft.wait_until(respawned, TIMEOUT, "the %s to be respawned" % node, poll=0.2)

def rows_by_time(trace):
    h, rows = ft.read_trace(trace)
    return h, rows


def max_diff(h, a, b, prefixes=("y_", "u_fb_", "u_ff_")):
    sel = [i for i, n in enumerate(h) if n.startswith(prefixes)]
    return max((abs(x[i] - y[i]) for x, y in zip(a, b) for i in sel), default=0.0)


def fnv1a64(text):
    h = 14695981039346656037
    for b in text.encode("utf-8"):
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return "fnv1a64:%016x" % h


def check_checkpoint(path):
    """The checks of config::loadParameters on a version-2/3 parameter file: format, version, the
    checksum (FNV-1a 64 of the compact JSON without it, keys sorted, as nlohmann dumps it) and
    the block sizes. Returns the parsed file; raises AssertionError naming what is wrong."""
    with open(path) as f:
        j = json.load(f)
    assert j.get("format") == "feedback_error_learning/parameters", j.get("format")
    assert j.get("version") in (2, 3), j.get("version")
    c = {k: v for k, v in j.items() if k != "checksum"}
    got = fnv1a64(json.dumps(c, sort_keys=True, separators=(",", ":"), ensure_ascii=False))
    assert got == j.get("checksum"), "checksum: the file says %s, its content gives %s" % (j.get("checksum"), got)
    for name, b in j["blocks"].items():
        assert b["rows"] * b["cols"] == len(b["data"]), name
    return j


def readable_bag(path):
    """(message counts by topic, how): the closed bag, or the .active one after rosbag reindex."""
    if os.path.isfile(path):
        return bag_info(path), "closed with its index"
    active = path + ".active"
    assert os.path.isfile(active), "neither %s nor %s" % (path, active)
    r = subprocess.run(["rosbag", "reindex", active], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return bag_info(active), "left .active, readable after rosbag reindex"


def alive(pid):
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


class Launch:
    """A roslaunch of experiment.launch in its own namespace, its output in a log file."""

    def __init__(self, name, args):
        self.out = ft.scratch_dir("graph_faults", name)
        shutil.rmtree(self.out, ignore_errors=True)
        os.makedirs(self.out)
        self.log_path = os.path.join(self.out, "launch.log")
        self.log = open(self.log_path, "w")
        self.ns = "/" + name
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED="1", PYTHONUNBUFFERED="1")
        self.p = subprocess.Popen(["roslaunch", ft.PKG, "experiment.launch", "ns:=" + name, "out:=" + self.out,
                                   "output:=screen"] + args, stdout=self.log, stderr=subprocess.STDOUT, env=env)

    def text(self):
        with open(self.log_path, errors="replace") as f:
            return f.read()

    def wait_log(self, pattern, timeout, what):
        return ft.wait_until(lambda: re.search(pattern, self.text()), timeout,
                             "%s in %s" % (what, self.log_path), poll=0.2)

    def stop(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGINT)
            try:
                self.p.wait(timeout=120)
            except subprocess.TimeoutExpired:
                self.p.kill()
                self.p.wait()
        self.log.close()


def diag_has(diag, node_suffix, level, words):
    def pred(ms):
        return any(x.name.endswith(node_suffix) and x.level == level and words in x.message
                   for a in ms for x in a.status)
    return pred


class GraphFaults(unittest.TestCase):
    def setUp(self):
        self.launches = []

    def tearDown(self):
        for la in self.launches:
            la.stop()

    def launch(self, name, args):
        la = Launch(name, args)
        self.launches.append(la)
        # the recorder's latched done message, subscribed before the run can end (with
        # exit_when_done the recorder is gone soon after it)
        la.done = ft.Latest(la.ns + "/recorder/done", String)
        return la

    @staticmethod
    def wait_done(la):
        """The recorder's done message or, when the recorder shut down before it reached us
        (exit_when_done: it exits right after publishing), the launch's end with summary.json."""
        summary = os.path.join(la.out, "summary.json")

        def done():
            m = la.done.last()
            if m is not None:
                return json.loads(m.data)
            if la.p.poll() is not None and os.path.isfile(summary):
                return {"summary": summary, "trace": os.path.join(la.out, "trace.csv")}
            return None
        return ft.wait_until(done, TIMEOUT, "%s/recorder/done" % la.ns, poll=0.2)

    def test_case(self):
        case = rospy.get_param("~case")
        getattr(self, "case_" + case)()

    # -------------------------------------------------------------------------------------------
    def case_compensator_lost(self):
        name = "comp_lost"
        cfg = write_config(ft.scratch_dir(name + ".yaml"), 20.0, "lockstep", lockstep={"peer_timeout": 2.0})
        diag = ft.Latest("/diagnostics", DiagnosticArray, keep_all=True)
        la = self.launch(name, ["config:=" + cfg, "exp:=" + name])
        loop = ft.Latest(la.ns + "/plant/loop_status", LoopStatus)
        # every command: the FB-only steps run fast, the first one is looked up, not the latest
        fb = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand, keep_all=True)
        fb.wait(lambda ms: ms[-1].step >= 3000, TIMEOUT, "step 3000")
        pid = pid_of(la.ns + "/compensator")
        os.kill(pid, signal.SIGKILL)
        t_kill = time.monotonic()
        k_kill = fb.last().step
        fb.wait(lambda ms: ms[-1].fb_only_fallback, TIMEOUT, "the FB-only continuation")
        with fb.cv:
            m = next(c for c in fb.msgs if c.fb_only_fallback)
        waited = time.monotonic() - t_kill
        print("compensator killed (SIGKILL) at about step %d; FB only from step %d after %.2f s wall "
              "(peer_timeout 2 s)" % (k_kill, m.step, waited), flush=True)
        self.assertGreaterEqual(waited, 2.0)
        self.assertEqual(list(m.u), list(m.u_fb))  # u_ff = 0
        diag.wait(diag_has(diag, "feedback_controller: feedback", 1, "compensator lost"), 60,
                  "the controller's WARN on /diagnostics")
        done = self.wait_done(la)
        with open(done["summary"]) as f:
            s = json.load(f)
        n = loop.last().num_steps
        print("summary: steps %d of %d, peer_lost %s" % (s["steps"], n, s.get("peer_lost")), flush=True)
        self.assertEqual(s["steps"], n)
        self.assertNotIn("stop_reason", s)
        lost = s["peer_lost"]
        self.assertEqual(len(lost), 1, lost)
        self.assertEqual(lost[0]["node"], "compensator")
        self.assertEqual(lost[0]["step"], m.step)
        # The trace: fel_sim's before the lost step, u_ff = 0 from it to the horizon.
        off = ft.run_offline(cfg)
        h, a = ft.read_trace(done["trace"])
        _, b = ft.read_trace(os.path.join(off, "trace.csv"))
        self.assertEqual(len(a), len(b))
        t_lost = lost[0]["step"] * 1e-3
        before = [i for i, r in enumerate(a) if r[0] < t_lost - 1e-9]
        after = [i for i, r in enumerate(a) if r[0] >= t_lost - 1e-9]
        d = max_diff(h, [a[i] for i in before], [b[i] for i in before])
        uff = [i for i, c in enumerate(h) if c.startswith("u_ff_")]
        nonzero = sum(1 for i in after if any(a[i][j] != 0.0 for j in uff))
        print("trace: %d rows before step %d, max |diff| against fel_sim %.3g; %d rows after, %d with u_ff != 0"
              % (len(before), lost[0]["step"], d, len(after), nonzero), flush=True)
        self.assertGreater(len(before), 0)
        self.assertLessEqual(d, 1e-9)
        self.assertGreater(len(after), 0)
        self.assertEqual(nonzero, 0)
        la.p.wait(timeout=120)  # exit_when_done: the launch ends by itself

    # -------------------------------------------------------------------------------------------
    def case_controller_lost(self):
        name = "ctl_lost"
        cfg = write_config(ft.scratch_dir(name + ".yaml"), 20.0, "lockstep", lockstep={"peer_timeout": 1.0})
        diag = ft.Latest("/diagnostics", DiagnosticArray, keep_all=True)
        la = self.launch(name, ["config:=" + cfg, "exp:=" + name, "exit_when_done:=false"])
        loop = ft.Latest(la.ns + "/plant/loop_status", LoopStatus)
        fb = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand)
        fb.wait(lambda ms: ms[-1].step >= 3000, TIMEOUT, "step 3000")
        os.kill(pid_of(la.ns + "/feedback_controller"), signal.SIGKILL)
        t_kill = time.monotonic()
        st = loop.wait(lambda ms: ms[-1].finished, TIMEOUT, "the plant to stop")
        waited = time.monotonic() - t_kill
        print("controller killed; plant stopped %.2f s later at step %d of %d: %s"
              % (waited, st.steps, st.num_steps, st.stop_reason), flush=True)
        # 2 x peer_timeout, counted by the plant from its last command, which came before t_kill
        # (by the test's reaction time; measured 1.1 ms once): 50 ms of slack for that, while
        # a plant that gave up after one peer_timeout (1 s) still fails.
        self.assertGreaterEqual(waited, 2.0 - 0.05)
        self.assertLess(st.steps, st.num_steps)
        self.assertEqual(st.lost_peer, "feedback_controller")
        self.assertEqual(st.lost_at, st.steps)
        self.assertIn("feedback controller is lost", st.stop_reason)
        self.assertFalse(st.diverged)
        diag.wait(diag_has(diag, "plant: loop", 2, "feedback controller is lost"), 60, "the plant's ERROR on /diagnostics")
        done = self.wait_done(la)
        with open(done["summary"]) as f:
            s = json.load(f)
        print("summary: steps %d, stop_reason %r, peer_lost %s" % (s["steps"], s.get("stop_reason"), s.get("peer_lost")),
              flush=True)
        self.assertEqual(s["steps"], st.steps)
        self.assertIn("feedback controller is lost", s["stop_reason"])
        self.assertEqual(s["peer_lost"][0]["node"], "feedback_controller")
        self.assertEqual(s["peer_lost"][0]["step"], st.steps)
        off = ft.run_offline(cfg)
        h, a = ft.read_trace(done["trace"])
        _, b = ft.read_trace(os.path.join(off, "trace.csv"))
        d = max_diff(h, a, b[:len(a)])
        print("trace: %d rows written (of %d), max |diff| against fel_sim's first rows %.3g" % (len(a), len(b), d),
              flush=True)
        self.assertEqual(len(a), (st.steps + 9) // 10)  # decimation 10
        self.assertLessEqual(d, 1e-9)
        m = la.wait_log(r"plant-\d+\] process has died \[pid \d+, exit code (-?\d+)", 60, "the plant's exit")
        print("plant exit code %s" % m.group(1), flush=True)
        self.assertEqual(int(m.group(1)), 3)

    # -------------------------------------------------------------------------------------------
    def case_realtime_controller_lost(self):
        name = "rt_ctl_lost"
        cfg = write_config(ft.scratch_dir(name + ".yaml"), 6.0, "realtime",
                           realtime={"command_timeout": 300, "on_command_loss": "zero"})
        diag = ft.Latest("/diagnostics", DiagnosticArray, keep_all=True)
        la = self.launch(name, ["config:=" + cfg, "exp:=" + name])
        loop = ft.Latest(la.ns + "/plant/loop_status", LoopStatus)
        fb = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand)
        last = fb.wait(lambda ms: ms[-1].step >= 1500, TIMEOUT, "1500 realtime steps")
        os.kill(pid_of(la.ns + "/feedback_controller"), signal.SIGKILL)
        st = loop.wait(lambda ms: ms[-1].command_lost or ms[-1].finished, TIMEOUT, "the plant to report the loss")
        print("controller killed after step %d; plant: command lost from step %d (now at %d): command_lost %s"
              % (last.step, st.lost_at, st.step, st.command_lost), flush=True)
        self.assertTrue(st.command_lost)
        self.assertEqual(st.lost_peer, "feedback_controller")
        # lost_at: the first period of the outage as the plant saw it (on a loaded machine the
        # controller's commands may already come late, i.e. stale, before the kill)
        self.assertGreater(st.lost_at, 0)
        self.assertLessEqual(st.lost_at + 300, st.step + 1)  # an outage of at least command_timeout periods
        diag.wait(diag_has(diag, "plant: loop", 2, "holding the zero input"), 60, "the plant's ERROR on /diagnostics")
        done = self.wait_done(la)
        with open(done["summary"]) as f:
            s = json.load(f)
        end = loop.last()
        print("summary: steps %d of %d, skipped rows %d, peer_lost %s" % (s["steps"], end.num_steps, s["skipped_rows"],
                                                                           s.get("peer_lost")), flush=True)
        self.assertEqual(s["steps"], end.num_steps)  # realtime goes on to its horizon
        self.assertEqual(s["peer_lost"][-1]["node"], "feedback_controller")
        self.assertEqual(s["peer_lost"][-1]["step"], st.lost_at)
        la.p.wait(timeout=120)

    # -------------------------------------------------------------------------------------------
    def case_recorder_killed(self):
        name = "rec_killed"
        la = self.launch(name, ["exp:=" + EXP, "record:=true", "bag_name:=killed.bag", "horizon:=10000",
                                "exit_when_done:=false"])
        fb = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand)
        fb.wait(lambda ms: ms[-1].step >= 20000, TIMEOUT, "step 20000")
        active = os.path.join(la.out, "killed.bag.active")
        self.assertTrue(os.path.isfile(active), os.listdir(la.out))
        os.kill(pid_of(la.ns + "/recorder"), signal.SIGKILL)
        k = fb.last().step
        # The trace rows written so far (the recorder streams them, holding at most 64 KiB).
        partial = glob.glob(os.path.join(la.out, "trace.csv.tmp.*"))
        self.assertEqual(len(partial), 1, os.listdir(la.out))
        with open(partial[0]) as f:
            text = f.read()
        lines = text.splitlines()
        print("partial trace %s: %d rows (decimation 10: steps up to %s), ends with a whole row: %s"
              % (os.path.basename(partial[0]), len(lines) - 1, lines[-1].split(",")[0], text.endswith("\n")),
              flush=True)
        self.assertTrue(lines[0].startswith("t,"), lines[0])
        self.assertTrue(text.endswith("\n"))
        self.assertGreater(len(lines) - 1, 1000)  # of about 2000 rows by step 20 000
        self.assertFalse(os.path.isfile(os.path.join(la.out, "trace.csv")))
        r = subprocess.run(["rosbag", "info", active], capture_output=True, text=True, timeout=120)
        print("recorder killed (SIGKILL) at about step %d; %s %d bytes; rosbag info before reindex: rc %d: %s"
              % (k, active, os.path.getsize(active), r.returncode, (r.stdout + r.stderr).strip().splitlines()[-1:]),
              flush=True)
        self.assertNotEqual(r.returncode, 0)  # unindexed: not readable as it is
        r = subprocess.run(["rosbag", "reindex", active], capture_output=True, text=True, timeout=300)
        print("rosbag reindex: rc %d" % r.returncode, flush=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        counts = bag_info(active)
        print("bag after reindex: %s" % counts, flush=True)
        for t in ("plant/output", "reference/output", "compensator/feedforward", "feedback_controller/command"):
            self.assertGreater(counts.get(la.ns + "/" + t, 0), 1000, t)
        self.assertLessEqual(counts[la.ns + "/plant/output"], k + 2)

    # -------------------------------------------------------------------------------------------
    def case_compensator_restart(self):
        name = "comp_restart"
        pdir = ft.scratch_dir("graph_faults", name + "_parameters")
        shutil.rmtree(pdir, ignore_errors=True)
        cfg = write_config(ft.scratch_dir(name + ".yaml"), 12.0, "realtime",
                           extra={"compensator": {"parameter_dir": pdir, "checkpoint": {"period": 1.0}}})
        la = self.launch(name, ["config:=" + cfg, "exp:=" + name, "respawn_compensator:=true"])
        loop = ft.Latest(la.ns + "/plant/loop_status", LoopStatus)
        fb = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand)
        status = ft.Latest(la.ns + "/compensator/status", LearningStatus, keep_all=True)
        cp = os.path.join(pdir, name + "_checkpoint.json")
        fb.wait(lambda ms: ms[-1].step >= 3000 and not ms[-1].fb_only_fallback, TIMEOUT,
                "3000 steps with the compensator in the loop")
        self.assertTrue(os.path.isfile(cp))
        ffs = ft.Latest(la.ns + "/compensator/feedforward", FeedforwardCommand, keep_all=True)
        pid = pid_of(la.ns + "/compensator")
        os.kill(pid, signal.SIGKILL)
        with open(cp) as f:
            j = json.load(f)
        k = fb.last().step
        print("compensator killed at about step %d; checkpoint %s: law %s, theta %s"
              % (k, cp, j["law"], j["blocks"]["theta"]["data"]), flush=True)
        fb.wait(lambda ms: ms[-1].fb_only_fallback, TIMEOUT, "FB only while the compensator is down")
        wait_respawned(la, "compensator", pid)
        resumed = status.wait(lambda ms: any(m.resumed_from_checkpoint for m in ms), TIMEOUT,
                              "the respawned compensator's status")
        first = next(m for m in status.msgs if m.resumed_from_checkpoint)
        print("respawned; resumed at step %d with theta %s" % (first.step, list(first.theta)), flush=True)
        self.assertEqual(list(first.theta), j["blocks"]["theta"]["data"])  # bit for bit (floats from JSON)
        back = fb.wait(lambda ms: ms[-1].step > first.step and not ms[-1].fb_only_fallback, TIMEOUT,
                       "the feedforward back in the loop")
        print("feedforward back in the loop at step %d (ff of step %d)" % (back.step, back.ff_step), flush=True)
        later = status.wait(lambda ms: ms[-1].resumed_from_checkpoint and ms[-1].step >= first.step + 500, TIMEOUT,
                            "500 steps of learning after the resume")
        moved = max(abs(a - b) for a, b in zip(later.theta, first.theta))
        print("learning resumed: step %d, max |theta - theta at resume| = %.3g" % (later.step, moved), flush=True)
        self.assertGreater(moved, 0.0)
        self.assertEqual(resumed.resumed_from, cp)
        later600 = status.wait(lambda ms: ms[-1].resumed_from_checkpoint and ms[-1].step >= first.step + 600, TIMEOUT,
                               "600 steps of learning after the resume")
        print("theta moved by up to %.3g over the %d steps after the resume"
              % (max(abs(a - b) for a, b in zip(later600.theta, first.theta)), later600.step - first.step), flush=True)
        done = self.wait_done(la)
        with open(done["summary"]) as f:
            s = json.load(f)
        n = loop.last().num_steps
        print("summary: steps %d of %d, skipped rows %s, peer_lost %s"
              % (s["steps"], n, s.get("skipped_rows"), s.get("peer_lost")), flush=True)
        self.assertEqual(s["steps"], n)
        self.assertEqual(j["version"], 3)
        back_rows = [p for p in s.get("peer_lost", []) if p.get("rejoined_at", 0) > first.resumed_at - 1]
        self.assertTrue(back_rows, s.get("peer_lost"))
        # w from the resume on equals fel_sim's: the prefilter's state came back and was advanced
        # (realtime rows may hold an older feedforward, so the feedforward messages themselves)
        off = ft.run_offline(cfg)
        h, b = ft.read_trace(os.path.join(off, "trace.csv"))
        ws = [i for i, c in enumerate(h) if c.startswith("w_")]
        ob = {round(r[0] * 1000): r for r in b}
        with ffs.cv:
            after = [(list(m.w), [ob[m.step][i] for i in ws]) for m in ffs.msgs
                     if m.step >= first.resumed_at and m.step in ob]
        dw = max((abs(x - y) for w, q in after for x, y in zip(w, q)), default=0.0)
        print("figures: killed at about step %d, resumed at step %d, feedforward back at step %d; %d feedforward "
              "messages from the resume on a trace row, max |w - w of fel_sim| there %.3g"
              % (k, first.resumed_at, back.step, len(after), dw), flush=True)
        self.assertGreater(len(after), 0)
        self.assertEqual(dw, 0.0)
        la.p.wait(timeout=120)

    # -------------------------------------------------------------------------------------------
    def check_rejoined_trace(self, cfg, trace, k_lost, k_join):
        """The trace of a run whose compensator was lost at k_lost and rejoined at k_join: every
        row fel_sim has; the rows before k_lost equal fel_sim's (lockstep); u_ff = 0 on the FB-only
        rows and back from k_join; w from k_join on equals fel_sim's (the prefilter's state came
        back from the checkpoint and was advanced to k_join). Returns the figures."""
        off = ft.run_offline(cfg)
        h, a = ft.read_trace(trace)
        _, b = ft.read_trace(os.path.join(off, "trace.csv"))
        self.assertEqual(len(a), len(b))
        uff = [i for i, c in enumerate(h) if c.startswith("u_ff_")]
        ws = [i for i, c in enumerate(h) if c.startswith("w_")]
        ts = 1e-3
        fb_rows = [r for r in a if k_lost * ts - 1e-9 <= r[0] < k_join * ts - 1e-9]
        after = [(r, q) for r, q in zip(a, b) if r[0] >= k_join * ts - 1e-9]
        before = [(r, q) for r, q in zip(a, b) if r[0] < k_lost * ts - 1e-9]
        f = {"rows": len(a), "offline rows": len(b),
             "max |diff| before the loss": max_diff(h, [r for r, _ in before], [q for _, q in before]),
             "FB-only rows with u_ff != 0": sum(1 for r in fb_rows if any(r[j] != 0.0 for j in uff)),
             "FB-only rows": len(fb_rows),
             "rows after the join": len(after),
             "rows after the join with u_ff != 0": sum(1 for r, _ in after if any(r[j] != 0.0 for j in uff)),
             "max |w - w of fel_sim| after the join": max((abs(r[j] - q[j]) for r, q in after for j in ws), default=0.0)}
        print("trace: %s" % f, flush=True)
        self.assertEqual(f["FB-only rows with u_ff != 0"], 0)
        self.assertGreater(f["rows after the join"], 0)
        self.assertEqual(f["rows after the join with u_ff != 0"], f["rows after the join"])
        self.assertEqual(f["max |w - w of fel_sim| after the join"], 0.0)
        return f

    def case_lockstep_compensator_restart(self):
        name = "ls_comp_restart"
        pdir = ft.scratch_dir("graph_faults", name + "_parameters")
        shutil.rmtree(pdir, ignore_errors=True)
        cfg = write_config(ft.scratch_dir(name + ".yaml"), 12.0, "lockstep", lockstep={"peer_timeout": 2.0},
                           extra={"compensator": {"parameter_dir": pdir, "checkpoint": {"period": 1.0}}})
        diag = ft.Latest("/diagnostics", DiagnosticArray, keep_all=True)
        la = self.launch(name, ["config:=" + cfg, "exp:=" + name, "respawn_compensator:=true"])
        loop = ft.Latest(la.ns + "/plant/loop_status", LoopStatus)
        fb = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand, keep_all=True)
        status = ft.Latest(la.ns + "/compensator/status", LearningStatus, keep_all=True)
        join = ft.Latest(la.ns + "/feedback_controller/join", UInt64)
        cp = os.path.join(pdir, name + "_checkpoint.json")
        fb.wait(lambda ms: ms[-1].step >= 3000, TIMEOUT, "step 3000")
        pid = pid_of(la.ns + "/compensator")
        os.kill(pid, signal.SIGKILL)
        t_kill = time.monotonic()
        k_kill = fb.last().step
        with open(cp) as f:
            j = json.load(f)
        print("compensator killed (SIGKILL) at about step %d; checkpoint %s: version %d, law %s, step %s, "
              "state blocks %s, theta %s" % (k_kill, cp, j["version"], j["law"], j.get("step"),
                                             sorted(j.get("state", {})), j["blocks"]["theta"]["data"]), flush=True)
        self.assertEqual(j["version"], 3)
        self.assertIn("prefilter.xi_w", j["state"])
        fb.wait(lambda ms: ms[-1].fb_only_fallback, TIMEOUT, "the FB-only continuation")
        with fb.cv:
            lost = next(c for c in fb.msgs if c.fb_only_fallback)
        print("FB only from step %d, %.2f s after the kill" % (lost.step, time.monotonic() - t_kill), flush=True)

        wait_respawned(la, "compensator", pid)
        status.wait(lambda ms: any(m.resumed_from_checkpoint for m in ms), TIMEOUT, "the respawned compensator's status")
        first = next(m for m in status.msgs if m.resumed_from_checkpoint)
        k_join = first.resumed_at
        print("respawned; asked to join, the controller answered step %d; resumed at step %d with theta %s"
              % (join.last().data, k_join, list(first.theta)), flush=True)
        self.assertEqual(join.last().data, k_join)
        self.assertEqual(list(first.theta), j["blocks"]["theta"]["data"])  # bit for bit (floats from JSON)
        self.assertEqual(first.resumed_from, cp)
        fb.wait(lambda ms: ms[-1].step >= k_join and not ms[-1].fb_only_fallback, TIMEOUT,
                "the feedforward back in the loop")
        with fb.cv:
            back = next(c for c in fb.msgs if c.step == k_join)
            fb_only = sum(1 for c in fb.msgs if c.fb_only_fallback)
            self.assertTrue(all(c.fb_only_fallback for c in fb.msgs if lost.step <= c.step < k_join))
        self.assertFalse(back.fb_only_fallback)
        self.assertEqual(back.ff_step, k_join)  # lockstep: the feedforward of the same step
        self.assertEqual(fb_only, k_join - lost.step)
        print("feedforward back in the loop at step %d (command of step %d: ff of step %d)"
              % (k_join, back.step, back.ff_step), flush=True)
        diag.wait(diag_has(diag, "feedback_controller: feedback", 0, "compensator rejoined at step %d" % k_join), 60,
                  "the controller's rejoin on /diagnostics")
        later = status.wait(lambda ms: ms[-1].resumed_from_checkpoint and ms[-1].step >= k_join + 600, TIMEOUT,
                            "600 steps of learning after the rejoin")
        moved = max(abs(a - b) for a, b in zip(later.theta, first.theta))
        print("learning resumed: step %d, max |theta - theta at resume| = %.3g" % (later.step, moved), flush=True)
        self.assertGreater(moved, 0.0)
        done = self.wait_done(la)
        with open(done["summary"]) as f:
            s = json.load(f)
        n = loop.last().num_steps
        print("summary: steps %d of %d, peer_lost %s" % (s["steps"], n, s.get("peer_lost")), flush=True)
        self.assertEqual(s["steps"], n)
        self.assertEqual(len(s["peer_lost"]), 1, s["peer_lost"])
        p = s["peer_lost"][0]
        self.assertEqual((p["node"], p["step"], p["rejoined_at"]), ("compensator", lost.step, k_join))
        f = self.check_rejoined_trace(cfg, done["trace"], lost.step, k_join)
        self.assertEqual(f["max |diff| before the loss"], 0.0)
        print("figures: killed at about step %d, FB only from step %d, rejoined at step %d: %d steps FB only; "
              "%d of %d steps, %d trace rows of %d" % (k_kill, lost.step, k_join, k_join - lost.step, s["steps"], n,
                                                       f["rows"], f["offline rows"]), flush=True)
        la.p.wait(timeout=120)

    # -------------------------------------------------------------------------------------------
    def case_master_restart(self):
        """The master killed mid-run and started again on its port: the run goes on over the
        connections the nodes already have, and finishes with trace and summary; what the new
        master knows of the graph afterwards is checked: every node, its topics and the
        namespace's parameters are registered again (graph::MasterWatch)."""
        for mode in ("lockstep", "realtime"):
            name = "master_" + mode
            port = 11311 + 1000 + (os.getpid() % 5000) + (0 if mode == "lockstep" else 1)
            uri = "http://127.0.0.1:%d" % port
            env = dict(os.environ, ROS_MASTER_URI=uri, ROS_IP="127.0.0.1")
            env.pop("ROS_HOSTNAME", None)
            horizon = 12.0 if mode == "lockstep" else 15.0  # room for the checks while it runs
            cfg = write_config(ft.scratch_dir(name + ".yaml"), horizon, mode,
                               lockstep={"max_rate": 1500.0} if mode == "lockstep" else None)
            master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.STDOUT)
            old_environ = dict(os.environ)
            os.environ.update(env)
            try:
                la = self.launch(name, ["config:=" + cfg, "exp:=" + name])
            finally:
                os.environ.clear()
                os.environ.update(old_environ)
            m = la.wait_log(r"graph connected, starting", TIMEOUT, "the start of the run")
            self.assertIsNotNone(m)
            t_start = time.monotonic()
            deadline = time.monotonic() + 3.0  # about a quarter of the run (wall) without the master
            while time.monotonic() < deadline:
                self.assertIsNone(la.p.poll())
                time.sleep(0.1)
            master.kill()
            master.wait()
            t_kill = time.monotonic() - t_start
            master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.STDOUT)
            try:
                # Each process registers again within a period (1 s) of seeing the new master's pid.
                expected = set("/%s/%s" % (name, n) for n in ("plant", "reference", "feedback_controller", "compensator",
                                                             "recorder"))
                t_back = time.monotonic()
                ft.wait_until(lambda: expected <= set(subprocess.run(["rosnode", "list"], env=env, capture_output=True,
                                                                     text=True, timeout=60).stdout.split()),
                              TIMEOUT, "%s: the nodes registered again with the new master" % mode, poll=0.2)
                t_back = time.monotonic() - t_back
                nodes = subprocess.run(["rosnode", "list"], env=env, capture_output=True, text=True, timeout=60).stdout.split()
                topics = subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True,
                                        timeout=60).stdout.split()
                params = subprocess.run(["rosparam", "get", "/%s/simulation/mode" % name], env=env, capture_output=True,
                                        text=True, timeout=60).stdout.strip()
                print("%s: nodes registered again %.1f s after the new master started; %d topics; "
                      "/%s/simulation/mode = %s" % (mode, t_back, len(topics), name, params), flush=True)
                services = subprocess.run(["rosservice", "list"], env=env, capture_output=True, text=True,
                                          timeout=60).stdout.split()
                print("%s: %d services registered again" % (mode, len(services)), flush=True)
                self.assertIn("/%s/plant/output" % name, topics)
                self.assertIn("/%s/compensator/set_learning_law" % name, services)
                # A service looked up through the new master answers (list_laws changes nothing).
                call = subprocess.run(["rosservice", "call", "/%s/compensator/list_laws" % name], env=env,
                                      capture_output=True, text=True, timeout=60)
                print("%s: list_laws through the new master: exit %d" % (mode, call.returncode), flush=True)
                self.assertEqual(call.returncode, 0, call.stderr)
                self.assertIn("active_law: ", call.stdout)
                self.assertEqual(params, mode)
                summary = os.path.join(la.out, "summary.json")
                ft.wait_until(lambda: os.path.isfile(summary), TIMEOUT,
                              "%s: summary.json after the master restart" % mode, poll=0.2)
                t_done = time.monotonic() - t_start
                with open(summary) as f:
                    s = json.load(f)
                print("%s: master killed %.1f s into the run and restarted; run finished %.1f s in: %d of %d steps, "
                      "skipped rows %s; nodes registered with the new master: %s"
                      % (mode, t_kill, t_done, s["steps"], int(round(horizon / 1e-3)), s.get("skipped_rows"),
                         nodes or "none"), flush=True)
                self.assertEqual(s["steps"], int(round(horizon / 1e-3)))
                if mode == "lockstep":  # the same numbers as without the fault
                    off = ft.run_offline(cfg)
                    na, nb, d, _ = ft.compare_traces(os.path.join(la.out, "trace.csv"), os.path.join(off, "trace.csv"))
                    print("lockstep: %d rows, fel_sim %d, max |diff| %.3g" % (na, nb, d), flush=True)
                    self.assertEqual(na, nb)
                    self.assertLessEqual(d, 1e-9)
                la.p.wait(timeout=120)
            finally:
                master.kill()
                master.wait()

    # -------------------------------------------------------------------------------------------
    def whole_launch_case(self, name, kill, peer_timeout=None):
        """A recording lockstep launch with a checkpoint every simulated second; `kill(la, pids)`
        ends it mid-run. Checks: no node outlives roslaunch, every bag readable, the
        checkpoint loadable; prints steps done, bag messages, checkpoint step."""
        pdir = ft.scratch_dir("graph_faults", name + "_parameters")
        shutil.rmtree(pdir, ignore_errors=True)
        cfg = write_config(ft.scratch_dir(name + ".yaml"), 10000.0, "lockstep",
                           lockstep={"peer_timeout": peer_timeout} if peer_timeout else None,
                           extra={"compensator": {"parameter_dir": pdir, "checkpoint": {"period": 1.0}}})
        la = self.launch(name, ["config:=" + cfg, "exp:=" + name, "record:=true", "bag_name:=" + name + ".bag"])
        y = ft.Latest(la.ns + "/plant/output", PlantOutput)
        y.wait(lambda ms: ms[-1].step >= 3000, TIMEOUT, "3000 steps")
        cp = os.path.join(pdir, name + "_checkpoint.json")
        self.assertTrue(os.path.isfile(cp), "no periodic checkpoint after 3 s of sim time")
        nodes = ("plant", "reference", "feedback_controller", "compensator", "recorder")
        pids = {n: pid_of(la.ns + "/" + n) for n in nodes}
        k_kill = y.last().step
        t0 = time.monotonic()
        how = kill(la, pids)
        t_signal = time.time()  # the signal that ends the launch (the last one sent)
        rc = la.p.wait(timeout=120)
        t_exit = time.monotonic() - t0
        left = [n for n, pid in pids.items() if alive(pid)]
        k_end = y.last().step
        counts, bag_state = readable_bag(os.path.join(la.out, name + ".bag"))
        j = check_checkpoint(cp)
        k_cp = j.get("step")  # the step of the parameters in the file
        t_cp = os.path.getmtime(cp) - t_signal
        print("%s at step %d: roslaunch exit %s after %.1f s, nodes still alive: %s; steps done (last plant output) "
              "%d; bag %s: %s; checkpoint %s (law %s, %s) loads: parameters of step %s, written %+.1f s after the "
              "signal" % (how, k_kill, rc, t_exit, left or "none", k_end, bag_state, counts, cp, j["law"],
                          j["checksum"], k_cp, t_cp), flush=True)
        self.assertEqual(left, [])
        self.assertIsNotNone(k_cp, "the checkpoint names no step")
        self.assertGreaterEqual(k_cp, k_kill, "the last checkpoint is older than the signal: none at shutdown")
        n = counts.get(la.ns + "/plant/output", 0)
        self.assertGreaterEqual(n, 3000)
        self.assertLessEqual(n, k_end + 1)
        for t in ("reference/output", "compensator/feedforward", "feedback_controller/command"):
            self.assertGreater(counts.get(la.ns + "/" + t, 0), 0, t)
        return la, counts, j

    def case_launch_sigterm(self):
        def kill(la, pids):
            la.p.send_signal(signal.SIGTERM)
            return "SIGTERM to roslaunch"
        self.whole_launch_case("launch_term", kill)

    def case_plant_killed(self):
        fb = {}

        def kill(la, pids):
            c = ft.Latest(la.ns + "/feedback_controller/command", FeedbackCommand)
            c.wait(lambda ms: True, TIMEOUT, "a feedback command")
            os.kill(pids["plant"], signal.SIGKILL)
            fb["t_kill"] = time.monotonic()
            # The recorder gives the plant up after twice peer_timeout (2 s here) without its
            # loop status, writes trace and summary and exits 3; the launch ends with it.
            return "plant SIGKILL (the launch ends by itself)"
        la, _, _ = self.whole_launch_case("plant_killed", kill, peer_timeout=2.0)
        summary = os.path.join(la.out, "summary.json")
        self.assertTrue(os.path.isfile(summary), "no summary.json after the plant was lost")
        with open(summary) as f:
            s = json.load(f)
        lost = [p for p in s.get("peer_lost", []) if p["node"] == "plant"]
        h, rows = ft.read_trace(os.path.join(la.out, "trace.csv"))
        print("plant lost: summary steps %d, peer_lost %s, stop_reason %r; trace %d rows" % (
            s["steps"], lost, s.get("stop_reason"), len(rows)), flush=True)
        self.assertEqual(len(lost), 1, s.get("peer_lost"))
        self.assertEqual(lost[0]["by"], "recorder")
        self.assertEqual(lost[0]["step"], s["steps"])
        self.assertGreaterEqual(s["steps"], 3000)
        self.assertIn("plant lost", s.get("stop_reason", ""))
        self.assertEqual(len(rows), (s["steps"] + 9) // 10)  # decimation 10


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_graph_faults", anonymous=True)
    rostest.rosrun(ft.PKG, "test_graph_faults", GraphFaults)
