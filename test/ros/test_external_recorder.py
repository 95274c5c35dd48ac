#!/usr/bin/env python3
"""rostest node: an external `rosbag record` (node <ns>/bag) named in graph/extra_consumers loses
nothing in lockstep. Once the run is done the test stops it (`rosnode kill`, which lets rosbag
close its bag) and `rosbag info` must count exactly one message per step on each of the four
loop topics: the start-up gate waited for its subscriptions before the first step.
"""
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from test_recorder import LOOP, bag_info  # noqa: E402

TIMEOUT = 600.0


class ExternalRecorder(unittest.TestCase):
    def test_rosbag_record_in_the_gate_loses_nothing(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        bag = rospy.get_param("~bag")
        if os.path.exists(bag):  # a previous run's; rosbag writes <bag>.active until it is stopped
            os.remove(bag)
        done = ft.wait_done(ns, TIMEOUT)
        steps = done["steps"]
        self.assertEqual(steps, 4000)
        subprocess.run(["rosnode", "kill", ns + "/bag"], check=True, timeout=60, capture_output=True)
        # rosbag renames x.bag.active on close
        ft.wait_until(lambda: os.path.isfile(bag), 120, "rosbag record to close %s" % bag, poll=0.2)
        counts = bag_info(bag)
        print("external bag %s: %s (%d steps)" % (bag, counts, steps), flush=True)
        for t in LOOP:
            self.assertEqual(counts.get("%s/%s" % (ns, t)), steps, t)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_external_recorder", anonymous=True)
    rostest.rosrun(ft.PKG, "test_external_recorder", ExternalRecorder)
