#!/usr/bin/env python3
"""rostest node (issue #11, "every input checked"): malformed messages of every kind published
into every node's inputs during a lockstep or a realtime run. Each node must refuse every one
(counted per topic and cause on ~input_faults and in summary.json) and none may crash; in
lockstep the trace must also equal the clean run's (`fel_sim run` of the same YAML). In realtime
an old or duplicated step is late, not a fault: such a message is refused as foreign_publisher
(it does not come from the graph's publisher of the topic), so every message is still counted.

Kinds, per data topic: wrong_length, nan, inf (non_finite), old_step (step 0), future_step
(step num_steps + 1000 and 2^64 - 1), duplicate (a copy of a genuine message just received;
refused as duplicate_step, old_step or foreign_publisher, depending on when it arrives). To
the recorder also: a spoofed plant/loop_status {finished: true} and a LearningStatus whose
rows x cols != len(theta).

Private parameters: ns, experiment (YAML path), horizon (the launch's override), mode
(lockstep | realtime), per_kind (messages per kind and topic), timeout (wall s). Prints the table
injected / refused per node / lost, and the injection's wall time and rate.
"""
import json
import math
import os
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from feedback_error_learning.msg import (FeedbackCommand, FeedforwardCommand, InputFaults,  # noqa: E402
                                         LearningStatus, LoopStatus, PlantOutput, Reference)

TOPICS = {  # topic: (type, the nodes that consume it in lockstep)
    "reference/output": (Reference, ["feedback_controller", "compensator", "recorder"]),
    "plant/output": (PlantOutput, ["feedback_controller", "reference", "recorder"]),
    "compensator/feedforward": (FeedforwardCommand, ["feedback_controller", "recorder"]),
    "feedback_controller/command": (FeedbackCommand, ["plant", "compensator", "recorder"]),
}
VECTORS = {  # the fields a node checks; the first one is made malformed
    "reference/output": ["r", "r_dot", "r_ddot"],
    "plant/output": ["y", "x"],
    "compensator/feedforward": ["u_ff", "fb_reference", "w"],
    "feedback_controller/command": ["u", "e", "u_fb", "y"],
}
SIZES = {"r": 1, "r_dot": 1, "r_ddot": 1, "y": 1, "x": 2, "u_ff": 1, "fb_reference": 1, "w": 1, "u": 1, "e": 1,
         "u_fb": 1}
KINDS = ["wrong_length", "nan", "inf", "old_step", "future_step", "duplicate"]


class Genuine(ft.Latest):
    """ft.Latest without this node's own messages (rospy hands a node what it publishes too)."""

    def _cb(self, m):
        if getattr(m, "_connection_header", {}).get("callerid") != rospy.get_name():
            ft.Latest._cb(self, m)


class Injection(unittest.TestCase):
    def test_every_malformed_message_is_refused_and_the_trace_is_unchanged(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        exp = rospy.get_param("~experiment")
        per_kind = int(rospy.get_param("~per_kind", 100))
        mode = rospy.get_param("~mode", "lockstep")
        timeout = float(rospy.get_param("~timeout", 600))
        genuine = {}
        for t, (typ, _) in TOPICS.items():
            genuine[t] = Genuine(ns + "/" + t, typ)
        loop = Genuine(ns + "/plant/loop_status", LoopStatus)
        pubs = {t: rospy.Publisher(ns + "/" + t, typ, queue_size=100000) for t, (typ, _) in TOPICS.items()}
        # rospy drops the oldest queued message of a full publisher queue without a word: each
        # queue holds everything this test publishes on it (2 x per_kind on loop_status).
        loop_pub = rospy.Publisher(ns + "/plant/loop_status", LoopStatus, queue_size=100000)
        status_pub = rospy.Publisher(ns + "/compensator/status", LearningStatus, queue_size=100000)
        # Every consumer has connected to the injector (the graph's nodes subscribe at start).
        ft.wait_until(lambda: all(p.get_num_connections() >= len(TOPICS[t][1]) + 1 for t, p in pubs.items()),  # + this node
                      60, "the consumers to connect to the injector")
        ls = loop.wait(lambda ms: ms[-1].running and ms[-1].step >= 500, timeout, "the run to pass step 500")
        n = ls.num_steps

        injected = {t: {k: 0 for k in KINDS} for t in TOPICS}
        # The injector is fast enough for 1000 messages per kind (27 000 in all) within a 20-s
        # lockstep run when (1) every message is built before the publishing starts, from one
        # genuine message per topic (a duplicate is a copy of it), and (2) this node stops
        # listening to the data topics first: rospy delivers a node's own messages to its own
        # subscribers over TCP, so each injected message was also deserialized here, besides the
        # 4000 genuine messages a second, all under the GIL of the publishing thread.
        bases = {}
        for t in TOPICS:
            bases[t] = genuine[t].last()
            self.assertIsNotNone(bases[t], "no genuine message on %s" % t)
            genuine[t].sub.unregister()
        batches = []
        for t, (typ, _) in TOPICS.items():
            base = bases[t]
            for kind in KINDS:
                msgs = []
                for i in range(per_kind):
                    m = typ()
                    for f in VECTORS[t]:
                        setattr(m, f, [0.5] * SIZES[f])
                    m.step = base.step + 2
                    f0 = VECTORS[t][0]
                    if kind == "wrong_length":
                        setattr(m, f0, [0.5] * (SIZES[f0] + 1 + i % 3))
                    elif kind == "nan":
                        setattr(m, f0, [math.nan] * SIZES[f0])
                    elif kind == "inf":
                        setattr(m, f0, [(-1) ** i * math.inf] * SIZES[f0])
                    elif kind == "old_step":
                        m.step = 0
                    elif kind == "future_step":
                        m.step = (2 ** 64 - 1) if i % 2 else n + 1000
                    elif kind == "duplicate":
                        m = base
                    msgs.append(m)
                batches.append((t, kind, msgs))
        t_inject = time.monotonic()
        for t, kind, msgs in batches:
            pub = pubs[t]
            for m in msgs:
                pub.publish(m)
            injected[t][kind] += len(msgs)
        # To the recorder: a spoofed end of the run, a status of the wrong size, a foreign horizon.
        spoof = LoopStatus(step=5683, num_steps=n, mode="lockstep", running=False, finished=True, steps=5683)
        wrong = LoopStatus(step=5, num_steps=n + 7, finished=True, steps=5)
        bad_status = LearningStatus(law="pit_fel", theta_rows=3, theta_cols=5, theta=[1.0, 2.0])
        for i in range(per_kind):
            loop_pub.publish(spoof)
            loop_pub.publish(wrong)
            status_pub.publish(bad_status)
        still = loop.last()
        wall = time.monotonic() - t_inject
        n_inj = sum(sum(v.values()) for v in injected.values()) + 3 * per_kind
        print("%s: injected %d messages in %.1f s (%.0f per s) while the plant went from step %d to %d of %d"
              % (mode, n_inj, wall, n_inj / wall, ls.step, still.step, n), flush=True)
        self.assertFalse(still.finished, "the run ended before the injection did: use a longer horizon")

        done = ft.wait_done(ns, timeout)
        self.assertFalse(done["diverged"], done)
        with open(done["summary"]) as f:
            summary = json.load(f)
        counted = summary["input_faults"]
        print("summary.json input_faults: %s" % json.dumps(counted, sort_keys=True), flush=True)
        # 1. Every injected message is refused by every node that consumes its topic.
        lost = 0
        print("%-30s %-14s %8s  refused by: node=count (lost)" % ("topic", "kind", "injected"), flush=True)
        for t, (typ, consumers) in TOPICS.items():
            total = sum(injected[t].values())
            row = []
            for node in consumers:
                c = counted.get(node, {}).get(t, {})
                got = sum(c.values())
                lost += max(0, total - got)
                row.append("%s=%d (%d)" % (node, got, total - got))
                self.assertEqual(got, total, "%s refused %d of %d on %s: %s" % (node, got, total, t, c))
                if node != "reference":  # the reference node uses the step of plant/output only
                    self.assertEqual(c.get("wrong_length", 0), injected[t]["wrong_length"], (node, t, c))
                    self.assertEqual(c.get("non_finite", 0), injected[t]["nan"] + injected[t]["inf"], (node, t, c))
                self.assertEqual(c.get("future_step", 0), injected[t]["future_step"], (node, t, c))
            for kind in KINDS:
                print("%-30s %-14s %8d" % (t, kind, injected[t][kind]), flush=True)
            print("%-30s %-14s %8d  %s" % (t, "all", total, ", ".join(row)), flush=True)
        rec = counted["recorder"]
        print("recorder plant/loop_status: %s; compensator/status: %s (each %d spoofed / wrong)"
              % (rec.get("plant/loop_status"), rec.get("compensator/status"), per_kind), flush=True)
        self.assertEqual(rec["plant/loop_status"].get("foreign_publisher", 0), per_kind)
        self.assertEqual(rec["plant/loop_status"].get("wrong_length", 0), per_kind)
        self.assertEqual(rec["compensator/status"].get("wrong_length", 0), per_kind)
        self.assertEqual(lost, 0)
        print("%s: %d injected, %d refusals counted, %d lost" % (
            mode, n_inj, sum(sum(c.values()) for node in counted.values() if isinstance(node, dict)
                             for c in node.values() if isinstance(c, dict)), lost), flush=True)
        # 2. Nothing crashed and the run is complete: every step recorded (in lockstep as
        #    fel_sim gives it; realtime runs on the wall clock, so its trace is its own).
        self.assertEqual(summary["steps"], n)
        if mode == "realtime":
            print("%s: summary steps %d of %d, diverged %s, late inputs %s (no trace comparison in realtime)"
                  % (ns, summary["steps"], n, done["diverged"], summary.get("late_inputs")), flush=True)
        else:
            off = ft.run_offline(exp, str(rospy.get_param("~horizon", "")) or None)
            na, nb, d_sel, d_all = ft.compare_traces(done["trace"], os.path.join(off, "trace.csv"))
            print("%s: graph %d rows, fel_sim %d rows, max |diff| y/u_fb/u_ff = %.3g, all columns = %.3g"
                  % (ns, na, nb, d_sel, d_all), flush=True)
            self.assertEqual(na, nb)
            self.assertLessEqual(d_sel, 1e-9)
        # 3. The periodic checkpoint (every 5 s of sim time): the last one, at the last step, holds
        #    the final Theta and loads (version 3, checksum checked by the node).
        from feedback_error_learning.srv import LoadParameters
        pdir = rospy.get_param(ns + "/compensator/parameter_dir")
        cp_name = ns.strip("/") + "_checkpoint.json"
        cp = os.path.join(pdir, cp_name)
        # The compensator writes its checkpoint of the last step on its slow lane, which can
        # come after the recorder's summary: in lockstep, wait for the file of the last step (it
        # is renamed into place whole, so every read sees one complete checkpoint). Realtime
        # compares no Theta with fel_sim, so any complete checkpoint will do.
        def last_checkpoint():
            try:
                with open(cp) as f:
                    c = json.load(f)
            except (OSError, ValueError):
                return None
            return c if mode == "realtime" or c.get("step") == n else None
        j = ft.wait_until(last_checkpoint, 60, "the checkpoint of step %d in %s" % (n, cp))
        theta = summary["final_status"]["theta"]
        print("checkpoint %s: version %s, %s, law %s, theta %s; the recorder's final status (%s updates): theta %s"
              % (cp, j["version"], j["checksum"], j["law"], j["blocks"]["theta"]["data"],
                 summary["final_status"].get("updates"), theta["data"]), flush=True)
        self.assertEqual(j["version"], 3)
        if mode != "realtime":
            # The final Theta as fel_sim gives it (the lockstep run equals it): the recorder's
            # final status can be the one of a status_decimation step before the end, when the
            # last status arrives after the summary is written (seen under the load of 27 000
            # injected messages: 19 900 updates of 20 000).
            with open(os.path.join(off, "summary.json")) as f:
                final = json.load(f)["final_status"]
            print("fel_sim final status (%s updates): theta %s" % (final.get("updates"), final["theta"]["data"]),
                  flush=True)
            self.assertEqual(j["blocks"]["theta"]["data"], final["theta"]["data"])
        rospy.wait_for_service(ns + "/compensator/load_parameters", 30)
        r = rospy.ServiceProxy(ns + "/compensator/load_parameters", LoadParameters)(name=cp_name)
        print("load_parameters(%s): %s %s" % (cp_name, r.success, r.message), flush=True)
        self.assertTrue(r.success, r.message)
        # 4. The nodes' own counts agree with the summary (~input_faults is latched: subscribing
        #    now gets each node's last count; not listening during the injection spares this
        #    node one InputFaults message per refusal).
        faults = {n: ft.Latest(ns + "/%s/input_faults" % n, InputFaults)
                  for n in ("plant", "reference", "feedback_controller", "compensator", "recorder")}
        for lat in faults.values():
            try:
                lat.wait(lambda ms: True, 10, "a latched input_faults")
            except AssertionError:
                pass  # a node that refused nothing has published nothing
        for node, lat in faults.items():
            m = lat.last()
            if m is not None:
                self.assertEqual(m.total, sum(sum(v.values()) for v in counted.get(node, {}).values()), node)


if __name__ == "__main__":
    import rostest
    rospy.init_node("inject", anonymous=True)
    rostest.rosrun(ft.PKG, "test_injection", Injection)
