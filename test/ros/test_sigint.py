#!/usr/bin/env python3
"""rostest node: stopping a recording launch with SIGINT (Ctrl-C) mid-run still leaves a valid
bag: the recorder closes it on shutdown (index written, .active renamed), `rosbag info` reads
it and it holds the steps run so far on every loop topic.
"""
import os
import shutil
import signal
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from feedback_error_learning.msg import PlantOutput  # noqa: E402
from test_recorder import bag_info  # noqa: E402

TIMEOUT = 600.0


class Sigint(unittest.TestCase):
    def test_sigint_leaves_a_valid_bag(self):
        out = ft.scratch_dir("sigint")
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(ft.scratch_dir(), exist_ok=True)
        log = open(ft.scratch_dir("sigint_launch.log"), "w")
        p = subprocess.Popen(["roslaunch", "feedback_error_learning", "experiment.launch", "ns:=sig", "record:=true",
                              "horizon:=10000", "out:=" + out, "bag_name:=sigint.bag", "output:=log"],
                             stdout=log, stderr=subprocess.STDOUT)
        try:
            y = ft.Latest("/sig/plant/output", PlantOutput)
            y.wait(lambda ms: ms[-1].step >= 3000, TIMEOUT, "3000 steps")
            self.assertTrue(os.path.isfile(os.path.join(out, "sigint.bag.active")))
            p.send_signal(signal.SIGINT)
            rc = p.wait(timeout=120)
        finally:
            if p.poll() is None:
                p.kill()
        print("roslaunch exited with %s" % rc, flush=True)
        bag = os.path.join(out, "sigint.bag")
        self.assertTrue(os.path.isfile(bag), os.listdir(out))
        self.assertFalse(os.path.exists(bag + ".active"))
        counts = bag_info(bag)
        print("bag after SIGINT: %s" % counts, flush=True)
        n = counts.get("/sig/plant/output", 0)
        self.assertGreaterEqual(n, 3000)
        for t in ("reference/output", "compensator/feedforward", "feedback_controller/command"):
            self.assertGreater(counts.get("/sig/" + t, 0), 0, t)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_sigint", anonymous=True)
    rostest.rosrun(ft.PKG, "test_sigint", Sigint)
