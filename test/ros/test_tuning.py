#!/usr/bin/env python3
"""rostest node of tuning.test (live tuning, issue #17): through dynamic_reconfigure.client,
mid-run,
  - alpha = -1 for the active pit_fel is refused (the law's rule alpha > 0), nothing changes;
  - alpha = 12 is accepted and holds from the announced step K: every LearningStatus of a step
    >= K shows alpha = 12, every earlier one alpha = 3;
  - the static feedback gain K 20 -> 25 (feedback_controller/gains), and K = inf is refused;
  - after a switch to vfel by service, the server describes vfel's gains and vfel's alpha is
    retuned; learning is frozen and resumed through learning_enabled;
then `fel_sim run` of the recorded summary.json (whose simulation.events hold those changes)
gives the graph's trace exactly (max |diff| = 0 over every column), and the untuned YAML does
not.
"""
import json
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from dynamic_reconfigure.client import Client  # noqa: E402
from dynamic_reconfigure.msg import Config as ReconfigureConfig  # noqa: E402
from feedback_error_learning.msg import FeedforwardCommand, LearningStatus  # noqa: E402
from feedback_error_learning.srv import SetLearningLaw  # noqa: E402

TIMEOUT = 300.0


def step_of(status):
    m = re.search(r"from step (\d+)", status)
    assert m, status
    return int(m.group(1))


class Tuning(unittest.TestCase):
    def test_live_tuning_replays_exactly(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        exp = rospy.get_param("~experiment")
        ff = ft.Latest(ns + "/compensator/feedforward", FeedforwardCommand)
        st = ft.Latest(ns + "/compensator/status", LearningStatus, keep_all=True)
        ff.wait(lambda ms: ms[-1].step >= 300, TIMEOUT, "the run to start")
        learn = Client(ns + "/compensator/learning", timeout=TIMEOUT)
        gains = Client(ns + "/feedback_controller/gains", timeout=TIMEOUT)
        cfg = learn.get_configuration(timeout=TIMEOUT)
        self.assertEqual(cfg["alpha"], 3.0)
        self.assertTrue(cfg["learning_enabled"])

        r = learn.update_configuration({"alpha": -1.0})
        print("alpha = -1: %s" % r["status"], flush=True)
        self.assertEqual(r["alpha"], 3.0)
        self.assertIn("refused", r["status"])
        self.assertIn("must be > 0", r["status"])

        r = learn.update_configuration({"alpha": 12.0})
        print("alpha = 12: %s" % r["status"], flush=True)
        self.assertEqual(r["alpha"], 12.0)
        k_alpha = step_of(r["status"])

        r = gains.update_configuration({"K": float("inf")})
        self.assertEqual(r["K"], 20.0)
        self.assertIn("refused", r["status"])
        r = gains.update_configuration({"K": 25.0})
        print("K = 25: %s" % r["status"], flush=True)
        self.assertEqual(r["K"], 25.0)

        # alpha's step is visible in LearningStatus (published every 100 steps)
        st.wait(lambda ms: ms[-1].step >= k_alpha + 300, TIMEOUT, "statuses after step %d" % k_alpha)
        with st.cv:
            msgs = list(st.msgs)
        before = [m for m in msgs if m.law == "pit_fel" and m.step < k_alpha]
        after = [m for m in msgs if m.law == "pit_fel" and m.step >= k_alpha]
        self.assertTrue(before and after)
        for m in before:
            self.assertEqual(dict(zip(m.gain_names, m.gains))["alpha"], 3.0, m.step)
        for m in after:
            self.assertEqual(dict(zip(m.gain_names, m.gains))["alpha"], 12.0, m.step)

        # a law switch by service: the server now describes vfel's gains
        rospy.wait_for_service(ns + "/compensator/set_learning_law", TIMEOUT)
        s = rospy.ServiceProxy(ns + "/compensator/set_learning_law", SetLearningLaw)("vfel", "", False)
        self.assertTrue(s.success, s.message)
        ff.wait(lambda ms: ms[-1].step >= s.effective_step + 10, TIMEOUT, "vfel to be active")
        # the server re-describes itself when the switch is applied (latched parameter_updates)
        updates = ft.Latest(ns + "/compensator/learning/parameter_updates", ReconfigureConfig)
        updates.wait(lambda ms: any(d.name == "alpha" and d.value == 2.0 for d in ms[-1].doubles), TIMEOUT,
                     "the description of vfel's gains")
        r = learn.update_configuration({"alpha": 5.0})
        print("vfel alpha = 5: %s" % r["status"], flush=True)
        self.assertEqual(r["alpha"], 5.0)
        k = step_of(r["status"])
        ff.wait(lambda ms: ms[-1].step >= k + 500, TIMEOUT, "500 steps")
        r = learn.update_configuration({"learning_enabled": False})
        self.assertFalse(r["learning_enabled"], r)
        k = step_of(r["status"])
        ff.wait(lambda ms: ms[-1].step >= k + 500, TIMEOUT, "500 frozen steps")
        r = learn.update_configuration({"learning_enabled": True})
        self.assertTrue(r["learning_enabled"], r)

        done = ft.wait_done(ns.strip("/"), TIMEOUT * 2)
        with open(done["summary"]) as f:
            summary = json.load(f)
        events = summary["config"]["simulation"]["events"]
        print("recorded events: %s" % json.dumps(events), flush=True)
        kinds = [next(k for k in e if k not in ("t", "value", "reset", "source")) for e in events]
        for kind in ("law_parameter", "controller_parameter", "law", "learning_enabled"):
            self.assertIn(kind, kinds)
        lp = [e for e in events if "law_parameter" in e]
        self.assertEqual(lp[0]["law_parameter"], {"law": "pit_fel", "name": "alpha", "value": 12})
        self.assertEqual(round(lp[0]["t"] / 1e-3), k_alpha)

        # replay: fel_sim run summary.json
        off = ft.run_offline(done["summary"], None)
        na, nb, d_sel, d_all = ft.compare_traces(done["trace"], os.path.join(off, "trace.csv"))
        print("replay: graph %d rows, fel_sim %d rows, max |diff| all columns = %.3g" % (na, nb, d_all), flush=True)
        self.assertEqual(na, nb)
        self.assertEqual(d_all, 0.0)
        # ... and the changes mattered: the YAML as configured gives another run
        plain = ft.run_offline(exp, "30.0")
        _, _, d_plain, _ = ft.compare_traces(done["trace"], os.path.join(plain, "trace.csv"))
        self.assertGreater(d_plain, 1e-6)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_tuning", anonymous=True)
    rostest.rosrun(ft.PKG, "test_tuning", Tuning)
