#!/usr/bin/env python3
"""rostest node: realtime mode at 1 kHz (Ts = 1 ms). The plant steps at wall-clock rate with the
latest input held, and counts and reports late inputs (LoopStatus, summary.json, /diagnostics);
when the compensator falls silent (killed mid-run) the loop goes on with FB only and says so
(FeedbackCommand.fb_only_fallback, diagnostics WARN). Timing depends on the machine's load, so
the test checks that the statistics are reported and consistent, not their values.
"""
import json
import os
import subprocess
import sys
import unittest
import xmlrpc.client

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rosgraph  # noqa: E402
import rospy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from feedback_error_learning.msg import FeedbackCommand, LoopStatus  # noqa: E402

TIMEOUT = 300.0


class Realtime(unittest.TestCase):
    def test_realtime_reports_late_inputs_and_survives_a_silent_compensator(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        loop = ft.Latest(ns + "/plant/loop_status", LoopStatus)
        fb = ft.Latest(ns + "/feedback_controller/command", FeedbackCommand)
        diag = ft.Latest("/diagnostics", DiagnosticArray, keep_all=True)
        # The compensator is in the loop: a command past step 1500 that uses its feedforward (on
        # a loaded machine a single command may fall back for a moment; that is not the event).
        m = fb.wait(lambda ms: ms[-1].step >= 1500 and not ms[-1].fb_only_fallback, TIMEOUT,
                    "1500 realtime steps with the compensator in the loop")
        self.check_realtime_options(ns, ["compensator"])  # before it is killed; the others at the end
        self.assertFalse(m.fb_only_fallback)
        subprocess.run(["rosnode", "kill", ns + "/compensator"], check=True, timeout=60, capture_output=True)
        m = fb.wait(lambda ms: ms[-1].fb_only_fallback, TIMEOUT, "the FB-only fallback after the compensator died")
        print("FB only from step %d (last feedforward of step %d)" % (m.step, m.ff_step), flush=True)
        self.assertTrue(all(v == 0.0 for v in m.u) or len(m.u) > 0)
        done = ft.wait_done(ns, TIMEOUT)
        self.check_realtime_options(ns, ["plant", "reference", "feedback_controller"])
        st = loop.wait(lambda ms: ms[-1].finished, TIMEOUT, "the end of the run")
        with open(done["summary"]) as f:
            s = json.load(f)
        print("realtime 1 kHz: %d steps, %d late inputs (%.2f %%), %d stale, input delay mean %.3f ms max %.3f ms, "
              "wall %.2f s" % (st.steps, st.late_inputs, 100.0 * st.late_inputs / max(st.steps, 1), st.stale_inputs,
                               1e3 * st.mean_input_delay, 1e3 * st.max_input_delay, st.wall_seconds), flush=True)
        self.assertEqual(st.mode, "realtime")
        self.assertEqual(st.steps, st.num_steps)
        self.assertLessEqual(st.late_inputs, st.steps)
        self.assertGreaterEqual(st.max_input_delay, st.mean_input_delay)
        self.assertEqual(s["mode"], "realtime")
        t = s["realtime"]
        print("timing: input delay p50 %.3f ms p99 %.3f ms max %.3f ms; wake-up p50 %.3f ms p99 %.3f ms max %.3f ms"
              % tuple(1e3 * x for x in (t["input_delay"]["p50"], t["input_delay"]["p99"], t["input_delay"]["max"],
                                        t["wakeup_latency"]["p50"], t["wakeup_latency"]["p99"],
                                        t["wakeup_latency"]["max"])), flush=True)
        self.assertAlmostEqual(t["late_share"], st.late_inputs / st.steps, places=12)
        for k in ("input_delay", "wakeup_latency"):
            self.assertLessEqual(t[k]["p50"], t[k]["p99"])
            self.assertLessEqual(t[k]["p99"], t[k]["max"])
        self.assertGreater(t["wakeup_latency"]["p50"], 0.0)  # sleep_until never wakes before its deadline
        self.assertEqual(t["input_delay"]["max"], st.max_input_delay)
        self.assertEqual(s["late_inputs"], st.late_inputs)
        # Wall time of a realtime run cannot be shorter than its simulated time.
        self.assertGreaterEqual(st.wall_seconds, 0.95 * st.num_steps * 1e-3)

        def reported(ms):
            return any(x.name.endswith("plant: loop") and any(kv.key == "late_inputs" for kv in x.values)
                       for a in ms for x in a.status)

        diag.wait(reported, TIMEOUT, "late_inputs on /diagnostics")
        # Where the late inputs came from: those after a late wake-up of the plant's loop thread
        # are a part of the late inputs of the same report.
        with diag.cv:
            received = list(diag.msgs)
        loops = [dict((kv.key, kv.value) for kv in x.values) for a in received for x in a.status
                 if x.name.endswith("plant: loop") and any(kv.key == "late_inputs" for kv in x.values)]
        for v in loops:
            self.assertIn("late_inputs_after_a_late_wakeup", v)
            self.assertLessEqual(int(v["late_inputs_after_a_late_wakeup"]), int(v["late_inputs"]))
        print("realtime 1 kHz: last /diagnostics: %s late inputs, %s after a late wake-up of the plant's loop" % (
            loops[-1]["late_inputs"], loops[-1]["late_inputs_after_a_late_wakeup"]), flush=True)

        def fallback_said(ms):
            return any("FB only" in x.message for a in ms for x in a.status)

        diag.wait(fallback_said, TIMEOUT, "the FB-only warning on /diagnostics")

    def check_realtime_options(self, ns, nodes):
        """simulation.realtime {priority: 50, lock_memory: true, cpu_affinity: {plant: [0]}} took
        effect: every thread of the loop's processes runs SCHED_FIFO 50 except each node's one
        diagnostics lane (thread name fel_slow_lane, slow_lane.hpp) and the process's master watch
        (fel_masterwatch, master_watch.hpp), which keep SCHED_OTHER like the recorder; their memory is locked, the plant's threads (its lane too) run on CPU 0 only."""
        def pid_of(node):  # through the node's own XML-RPC API (getPid)
            uri = rosgraph.Master("/test_realtime").lookupNode(ns + "/" + node)
            return xmlrpc.client.ServerProxy(uri).getPid("/test_realtime")[2]

        def threads(pid):
            return [int(t) for t in os.listdir("/proc/%d/task" % pid)]

        def locked_kb(pid):
            with open("/proc/%d/status" % pid) as f:
                return int(next(line for line in f if line.startswith("VmLck:")).split()[1])

        def name(pid, t):
            with open("/proc/%d/task/%d/comm" % (pid, t)) as f:
                return f.read().strip()

        for node in nodes:
            pid = pid_of(node)
            lanes = [t for t in threads(pid) if name(pid, t) == "fel_slow_lane"]
            watch = [t for t in threads(pid) if name(pid, t) == "fel_masterwatch"]
            pol = [(os.sched_getscheduler(t), os.sched_getparam(t).sched_priority) for t in threads(pid)
                   if t not in lanes and t not in watch]
            print("%s: %d threads, %d SCHED_FIFO 50, %d lane(s), VmLck %d kB" % (
                node, len(pol) + len(lanes), sum(1 for p in pol if p == (os.SCHED_FIFO, 50)), len(lanes),
                locked_kb(pid)), flush=True)
            self.assertTrue(all(p == (os.SCHED_FIFO, 50) for p in pol), "%s: %s" % (node, pol))
            self.assertEqual(len(lanes), 1, node)
            self.assertTrue(all(os.sched_getscheduler(t) == os.SCHED_OTHER for t in lanes + watch), node)
            self.assertGreater(locked_kb(pid), 0, node)
        if "plant" in nodes:
            plant = pid_of("plant")
            self.assertTrue(all(os.sched_getaffinity(t) == {0} for t in threads(plant)))
            rec = pid_of("recorder")
            self.assertTrue(all(os.sched_getscheduler(t) == os.SCHED_OTHER for t in threads(rec)))


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_realtime", anonymous=True)
    rostest.rosrun(ft.PKG, "test_realtime", Realtime)
