#!/usr/bin/env python3
"""rostest node for the recorder (rosbag C++ API) and its bag contract (doc/ros_api.md, recorder):

- the main bag (recorder.bag, record:=true) records from the first step to the last: `rosbag
  info` reads it and finds exactly one message per step on each of the four loop topics, although
  a bag started by recorder/start mid-run recorded beside it and recorder/stop ended that one;
- recorder/stop never ends the main bag (it answers "not recording a bag started by
  recorder/start" when no such bag is open); a second service bag, or one named like a bag of
  this run, is refused;
- summary.json lists every bag with its role, message counts and time range; the service bag's
  range lies inside the main bag's; a bag started after the end of the run (an explicit topic
  list with a topic of another type, recorded generically) is added to summary.json when stopped;
- the fb_only file's metrics over the last 20 s of its 80-s horizon are null with a note in a
  30-s run.
"""
import json
import os
import subprocess
import sys
import unittest

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from feedback_error_learning.msg import LoopStatus, PlantOutput  # noqa: E402
from feedback_error_learning.srv import StartRecording  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

TIMEOUT = 600.0
LOOP = ("reference/output", "plant/output", "compensator/feedforward", "feedback_controller/command")


def bag_info(path):
    out = subprocess.run(["rosbag", "info", "--yaml", path], check=True, capture_output=True, text=True,
                         timeout=120).stdout
    info = yaml.safe_load(out)
    return {t["topic"]: t["messages"] for t in info.get("topics", [])}


class Recorder(unittest.TestCase):
    def test_main_bag_covers_the_run_beside_a_service_bag(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        rospy.wait_for_service(ns + "/recorder/start", timeout=TIMEOUT)
        start = rospy.ServiceProxy(ns + "/recorder/start", StartRecording)
        stop = rospy.ServiceProxy(ns + "/recorder/stop", Trigger)
        y = ft.Latest(ns + "/plant/output", PlantOutput)
        y.wait(lambda ms: ms[-1].step >= 2000, TIMEOUT, "step 2000")
        # A service bag beside the main bag, mid-run.
        r = start("mid_run.bag", [])
        self.assertTrue(r.success, r.message)
        self.assertIn("beside the main bag", r.message)
        k0 = y.last().step
        self.assertFalse(start("another.bag", []).success)  # one service bag at a time
        y.wait(lambda ms: ms[-1].step >= k0 + 3000, TIMEOUT, "3000 more steps")
        r = stop()
        self.assertTrue(r.success, r.message)
        k1 = y.last().step
        print("service bag: %s" % r.message, flush=True)
        r = stop()  # nothing else to stop: the main bag goes on
        self.assertFalse(r.success)
        self.assertIn("not recording a bag started by recorder/start", r.message)
        self.assertIn("main bag", r.message)
        r = start("noguchi_3_3_fb_only.bag", [])  # the main bag's name
        self.assertFalse(r.success)
        self.assertIn("already a bag of this run", r.message)
        loop = ft.Latest(ns + "/plant/loop_status", LoopStatus)
        self.assertFalse(loop.wait(lambda ms: True, TIMEOUT, "loop status").finished, "the run ended too early")

        done = ft.wait_done(ns, TIMEOUT)
        steps = done["steps"]
        self.assertEqual(steps, 30000)
        main = done["bag"]
        self.assertTrue(main.endswith("/noguchi_3_3_fb_only.bag") and os.path.isfile(main), done)
        self.assertFalse(os.path.exists(main + ".active"))
        counts = bag_info(main)
        print("main bag %s: %s" % (main, counts), flush=True)
        for t in LOOP:
            self.assertEqual(counts.get("%s/%s" % (ns, t)), steps, t)
        self.assertIn(ns + "/compensator/status", counts)
        self.assertIn(ns + "/plant/loop_status", counts)
        mid = os.path.join(os.path.dirname(main), "mid_run.bag")
        mid_counts = bag_info(mid)
        print("service bag %s: %s" % (mid, mid_counts), flush=True)
        n_mid = mid_counts.get(ns + "/plant/output", 0)
        self.assertGreaterEqual(n_mid, 2000)
        self.assertLess(n_mid, steps)
        self.assertEqual(set(done["bags"]), {main, mid})

        with open(done["summary"]) as f:
            s = json.load(f)
        bags = {b["path"]: b for b in s["bags"]}
        self.assertEqual(set(bags), {main, mid})
        self.assertEqual((bags[main]["role"], bags[mid]["role"]), ("main", "service"))
        self.assertFalse(bags[main]["open"] or bags[mid]["open"])
        self.assertEqual(bags[main]["t_start"], 0.0)
        # Its last messages: step steps-1 on the loop topics, the final loop status at steps Ts.
        self.assertGreaterEqual(bags[main]["t_end"], (steps - 1) * 1e-3 - 1e-9)
        self.assertLessEqual(bags[main]["t_end"], steps * 1e-3 + 1e-9)
        self.assertEqual(bags[main]["topics"][ns + "/plant/output"], steps)
        self.assertEqual(bags[mid]["topics"][ns + "/plant/output"], n_mid)
        # The service bag's loop messages lie between its start and stop (stamps k Ts).
        self.assertGreaterEqual(bags[mid]["t_start"], k0 * 1e-3 - 1.0)
        self.assertLessEqual(bags[mid]["t_end"], k1 * 1e-3 + 1.0)
        self.assertLess(bags[mid]["t_start"], bags[mid]["t_end"])
        # Metrics over [60, 80) s of a 30-s run: absent, with the reason.
        for name in ("rms_e_last20s", "max_abs_y_last20s"):
            self.assertIsNone(s["metrics"][name])
            self.assertIn("no sample", s["metric_notes"][name])
        self.assertIsNotNone(s["metrics"]["l2_e"])

        # After the run: an explicit topic list, including a topic of another type (generic);
        # stopping it adds it to summary.json.
        r = start("explicit.bag", ["plant/loop_status", "/rosout"])
        self.assertTrue(r.success, r.message)
        r2 = stop()
        self.assertTrue(r2.success, r2.message)
        path = os.path.join(os.path.dirname(main), "explicit.bag")
        self.assertTrue(os.path.isfile(path))
        counts2 = bag_info(path)
        print("bag %s: %s" % (path, counts2), flush=True)
        self.assertTrue(set(counts2) <= {ns + "/plant/loop_status", "/rosout"}, counts2)
        with open(done["summary"]) as f:
            self.assertEqual([b["path"] for b in json.load(f)["bags"]], [main, mid, path])
        self.assertFalse(stop().success)  # nothing recording any more


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_recorder", anonymous=True)
    rostest.rosrun(ft.PKG, "test_recorder", Recorder)
