#!/usr/bin/env python3
"""rostest node: a node (and a nodelet) started with a bad parameter exits non-zero and names the
parameter with exactly the message `fel_sim run` gives for the same value (both parse the
experiment through the same config factories; the nodes read it from the parameter server).
"""
import os
import subprocess
import sys
import unittest

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import roslib.packages  # noqa: E402
import rospy  # noqa: E402

EXP = os.path.join(ft.source_dir(), "config", "experiments", "noguchi_3_3_fb_only.yaml")
# (executable, node name, key, bad value, offline check possible)
CASES = [
    ("plant_node", "plant", "plant.tf.den", "[1, 7, abc]", True),
    ("plant_node", "plant", "simulation.Ts", "-0.001", True),
    ("reference_node", "reference", "reference.period", "-5", True),
    ("feedback_controller_node", "feedback_controller", "feedback_controller.K", "{a: 1}", True),
    ("feedback_controller_node", "feedback_controller", "feedback_controller.type", "no_such_type", True),
    ("compensator_node", "compensator", "compensator.law", "no_such_law", True),
    ("compensator_node", "compensator", "compensator.prefilter", "[1, -4, 4]", True),
    ("plant_node", "plant", "simulation.realtime.priority", "120", False),
    ("feedback_controller_node", "feedback_controller", "simulation.realtime.cpu_affinity", "{plant: [64]}", False),
    ("compensator_node", "compensator", "simulation.realtime.cpu_affinity", "{no_such_node: [0]}", False),
    ("plant_node", "plant", "simulation.clock_decimation", "0", False),
    ("feedback_controller_node", "feedback_controller", "simulation.lockstep.peer_timeout", "-1", False),
    ("plant_node", "plant", "simulation.realtime.command_timeout", "0", False),
    ("plant_node", "plant", "simulation.realtime.on_command_loss", "hold", False),
    ("recorder_node", "recorder", "recorder.bag_name", "../escape.bag", False),
    ("recorder_node", "recorder", "recorder.no_such_key", "1", False),
]


def experiment_with(key, value):
    with open(EXP) as f:
        root = yaml.safe_load(f)
    d = root
    parts = key.split(".")
    for p in parts[:-1]:
        d = d.setdefault(p, {})
    d[parts[-1]] = yaml.safe_load(value)
    return root


def fel_sim_error(key, value):
    r = subprocess.run([ft.find_exe("fel_sim"), "run", EXP, "--out", ft.scratch_dir("bad_offline"), "--quiet",
                        "--set", "%s=%s" % (key, value)], capture_output=True, text=True, timeout=120)
    assert r.returncode != 0, "fel_sim accepted %s=%s" % (key, value)
    return r.stderr.strip().split("error: ", 1)[1]


class BadParameters(unittest.TestCase):
    def run_node(self, cmd, timeout=120):
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return r.returncode, r.stdout + r.stderr

    def test_each_node_exits_nonzero_naming_the_parameter(self):
        for i, (exe, name, key, value, offline) in enumerate(CASES):
            ns = "/bad_%d" % i
            rospy.set_param(ns, experiment_with(key, value))
            # The executable itself, not rosrun: rosrun skips <package>/build/, where the devel
            # space of this repository lives.
            rc, out = self.run_node([ft.find_exe(exe), "__ns:=" + ns, "__name:=" + name])
            expected = fel_sim_error(key, value) if offline else key
            print("%s with %s=%s: exit %d, expected %r" % (exe, key, value, rc, expected), flush=True)
            self.assertNotEqual(rc, 0, out)
            self.assertIn(expected, out)
            self.assertIn(key, expected)

    def test_nodelet_fails_its_load_naming_the_parameter(self):
        ns = "/bad_nodelet"
        key, value = "plant.tf.den", "[1, 7, abc]"
        rospy.set_param(ns, experiment_with(key, value))
        nodelet = roslib.packages.find_node("nodelet", "nodelet")[0]
        rc, out = self.run_node([nodelet, "standalone", "feedback_error_learning/PlantNodelet", "__ns:=" + ns,
                                 "__name:=plant"])
        print("standalone PlantNodelet: exit %d" % rc, flush=True)
        self.assertNotEqual(rc, 0, out)
        self.assertIn(fel_sim_error(key, value), out)

    def test_alias_bomb_stops_roslaunch_before_its_reader_expands_it(self):
        # Seven levels of ten aliases: 10^7 nodes with the aliases expanded, ten times the
        # reader's bound. roslaunch's own YAML reader keeps the aliases as shared objects but
        # expands them when it sends the parameters to the master; experiment.launch checks the
        # file with the package's reader first (fel_check_config.py -> fel_sim check).
        lines = ["l0: &l0 [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]"]
        for i in range(1, 7):
            lines.append("l%d: &l%d [%s]" % (i, i, ", ".join(["*l%d" % (i - 1)] * 10)))
        bomb = os.path.join(ft.scratch_dir("bad_yaml"), "alias_bomb.yaml")
        os.makedirs(os.path.dirname(bomb), exist_ok=True)
        with open(bomb, "w") as f:
            f.write("\n".join(lines) + "\n")
        roslaunch = roslib.packages.find_node("roslaunch", "roslaunch") or ["roslaunch"]
        r = subprocess.run([roslaunch[0], ft.PKG, "experiment.launch", "config:=" + bomb, "ns:=bomb"],
                           capture_output=True, text=True, timeout=120)
        out = r.stdout + r.stderr
        print("roslaunch of a %d-byte alias bomb: exit %d; %s" % (os.path.getsize(bomb), r.returncode,
              [l for l in out.splitlines() if "alias bomb" in l]), flush=True)
        self.assertNotEqual(r.returncode, 0, out)
        self.assertIn(bomb + ": has more than 1000000 YAML nodes with its aliases expanded", out)
        self.assertIn("config_check", out)  # stopped at the check, while roslaunch parsed the file
        # Nothing of the file reached the master.
        self.assertFalse(rospy.has_param("/bomb/l0"))


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_bad_params", anonymous=True)
    rostest.rosrun(ft.PKG, "test_bad_params", BadParameters)
