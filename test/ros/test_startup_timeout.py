#!/usr/bin/env python3
"""rostest node: a plant whose consumers never connect gives up after
simulation.lockstep.startup_timeout, names what it waited for, and exits with code 1 (a
parameter error is 2, a normal end 0), so that a script can tell the cases apart."""
import os
import subprocess
import sys
import time
import unittest

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402

EXP = os.path.join(ft.source_dir(), "config", "experiments", "noguchi_3_3_fb_only.yaml")


class StartupTimeout(unittest.TestCase):
    def test_plant_alone_times_out_with_exit_code_1(self):
        with open(EXP) as f:
            root = yaml.safe_load(f)
        root["simulation"].setdefault("lockstep", {})["startup_timeout"] = 2.0
        ns = "/lonely"
        rospy.set_param(ns, root)
        t0 = time.time()
        r = subprocess.run([ft.find_exe("plant_node"), "__ns:=" + ns, "__name:=plant"],
                           capture_output=True, text=True, timeout=120)
        out = r.stdout + r.stderr
        print("plant alone: exit %d after %.1f s" % (r.returncode, time.time() - t0), flush=True)
        self.assertEqual(r.returncode, 1, out)
        self.assertIn("waiting for", out)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_startup_timeout", anonymous=True)
    rostest.rosrun(ft.PKG, "test_startup_timeout", StartupTimeout)
