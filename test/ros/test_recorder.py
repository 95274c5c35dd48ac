#!/usr/bin/env python3
"""rostest node for the recorder (rosbag C++ API): the bag recorded from the start is read by
`rosbag info`, has the expected topics and, on each of the four loop topics, exactly one message
per step; recorder/start + recorder/stop record an explicit topic list (also a topic of any
type, recorded generically) to a new bag; a second recording cannot start while one runs.
"""
import os
import subprocess
import sys
import unittest

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from feedback_error_learning.msg import LoopStatus  # noqa: E402
from feedback_error_learning.srv import StartRecording  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

TIMEOUT = 600.0


def bag_info(path):
    out = subprocess.run(["rosbag", "info", "--yaml", path], check=True, capture_output=True, text=True,
                         timeout=120).stdout
    info = yaml.safe_load(out)
    return {t["topic"]: t["messages"] for t in info.get("topics", [])}


class Recorder(unittest.TestCase):
    def test_bag_has_one_message_per_step_and_start_stop_work(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        rospy.wait_for_service(ns + "/recorder/start", timeout=TIMEOUT)
        start = rospy.ServiceProxy(ns + "/recorder/start", StartRecording)
        stop = rospy.ServiceProxy(ns + "/recorder/stop", Trigger)
        loop = ft.Latest(ns + "/plant/loop_status", LoopStatus)
        loop.wait(lambda ms: ms[-1].running or ms[-1].finished, TIMEOUT, "the run to start")
        done = ft.wait_done(ns, TIMEOUT)
        steps = done["steps"]
        self.assertGreater(steps, 0)
        self.assertTrue(done["bag"].endswith(".bag") and os.path.isfile(done["bag"]), done)
        self.assertFalse(os.path.exists(done["bag"] + ".active"))
        counts = bag_info(done["bag"])
        print("bag %s: %s" % (done["bag"], counts), flush=True)
        for t in ("reference/output", "plant/output", "compensator/feedforward", "feedback_controller/command"):
            self.assertEqual(counts.get("%s/%s" % (ns, t)), steps, t)
        self.assertIn(ns + "/compensator/status", counts)
        self.assertIn(ns + "/plant/loop_status", counts)
        # After the run: an explicit topic list, including a topic of another type (generic).
        r = start("explicit.bag", ["plant/loop_status", "/rosout"])
        self.assertTrue(r.success, r.message)
        r1 = start("second.bag", [])  # one recording at a time
        self.assertFalse(r1.success)
        self.assertIn("already recording", r1.message)
        r2 = stop()
        self.assertTrue(r2.success, r2.message)
        path = os.path.join(os.path.dirname(done["bag"]), "explicit.bag")
        self.assertTrue(os.path.isfile(path))
        counts2 = bag_info(path)
        print("bag %s: %s" % (path, counts2), flush=True)
        self.assertTrue(set(counts2) <= {ns + "/plant/loop_status", "/rosout"}, counts2)
        self.assertFalse(stop().success)  # nothing recording any more


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_recorder", anonymous=True)
    rostest.rosrun(ft.PKG, "test_recorder", Recorder)
