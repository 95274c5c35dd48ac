#!/usr/bin/env python3
"""rostest node: the service and topic examples of the documentation work on the experiment
they name. Every `rosservice call /fel/...` and `rostopic echo ... /fel/...` line of README.md
and doc/*.md, and every `rosrun dynamic_reconfigure dynparam get|set`, is run (in document order) against the experiment named by the nearest `exp:=NAME`
before it, in the namespace doc_examples.test runs that experiment in: a service call must
answer (and with `success: True` where the answer has a success field), a topic must deliver a
message. An example naming an experiment the .test file does not run fails, so a new example
cannot go unchecked.

First, on Morita's servo (dc_servo), the latched plant/description names the channels with
their units and the run-time parameters with their values, and is published again from the
step of the configured load step (J_L = J_M -> 10 J_M at 15 s) with the new J_L.
"""
import glob
import os
import re
import shlex
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from feedback_error_learning.msg import LoopStatus, PlantDescription  # noqa: E402

TIMEOUT = 300.0
EXAMPLE = re.compile(r"^\s*(rosservice call|rostopic echo|rosrun dynamic_reconfigure dynparam (get|set))\s.*?/fel/\S+.*$")


def examples():
    """(file, line number, experiment, command) for every example, in document order."""
    root = ft.source_dir()
    out = []
    for path in [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "doc", "**", "*.md"),
                                                                      recursive=True)):
        exp = None
        for i, line in enumerate(open(path, encoding="utf-8"), 1):
            # The experiment a passage is about: the last exp:=NAME before the example.
            for m in re.finditer(r"exp:=([A-Za-z0-9_]+)", line):
                exp = m.group(1)
            for cmd in re.findall(r"`((?:rosservice call|rosrun dynamic_reconfigure dynparam set) [^`]*/fel/[^`]*)`", line):
                out.append((os.path.relpath(path, root), i, exp, cmd))
            if EXAMPLE.match(line) and "`" not in line.split("#")[0]:
                out.append((os.path.relpath(path, root), i, exp, line.strip()))
    return out


class DocExamples(unittest.TestCase):
    def test_a_plant_description_matches_the_plant(self):
        ns = rospy.get_param("~namespaces")["morita_5_2_load_step"]
        desc = ft.Latest("/%s/plant/description" % ns, PlantDescription, keep_all=True)
        d0 = desc.wait(lambda ms: True, TIMEOUT, "plant/description")
        self.assertEqual(d0.type, "dc_servo")
        self.assertEqual(d0.Ts, 1e-3)
        self.assertEqual((list(d0.output_names), list(d0.output_units)), (["theta"], ["rad"]))
        self.assertEqual((list(d0.reference_names), list(d0.reference_units)), (["theta"], ["rad"]))
        self.assertEqual((list(d0.input_names), list(d0.input_units)), (["voltage"], ["V"]))
        self.assertEqual(list(d0.state_names), ["theta", "omega", "winding_temperature"])
        self.assertEqual(list(d0.state_units), ["rad", "rad/s", "degC"])
        values = dict(zip(d0.parameter_names, d0.parameter_values))
        self.assertIn("J_L", values)
        if d0.step < 15000:
            self.assertAlmostEqual(values["J_L"], 2.25e-7, delta=1e-15)
        d1 = desc.wait(lambda ms: ms[-1].step >= 15000, TIMEOUT, "the description after the load step")
        self.assertEqual(d1.step, 15000)  # republished from the step the event takes effect
        self.assertAlmostEqual(dict(zip(d1.parameter_names, d1.parameter_values))["J_L"], 2.25e-6, delta=1e-15)

    def test_every_example_works_on_the_experiment_it_names(self):
        nss = rospy.get_param("~namespaces")
        found = examples()
        print("%d examples" % len(found), flush=True)
        self.assertGreater(len(found), 5)
        for exp, ns in nss.items():  # every experiment running
            ft.Latest("/%s/plant/loop_status" % ns, LoopStatus).wait(lambda ms: ms[-1].running, TIMEOUT,
                                                                    "%s to run" % exp)
        failures = []
        for where, lineno, exp, cmd in found:
            label = "%s:%d [%s] %s" % (where, lineno, exp, cmd)
            if exp not in nss:
                failures.append("%s: the experiment %s is not run by doc_examples.test" % (label, exp))
                continue
            argv = [a.replace("/fel/", "/%s/" % nss[exp]) for a in shlex.split(cmd, comments=True)]
            if argv[:2] == ["rostopic", "echo"] and "-n" not in argv:
                argv[2:2] = ["-n", "1"]
            try:
                r = subprocess.run(argv, capture_output=True, text=True, timeout=120)
            except subprocess.TimeoutExpired:
                failures.append("%s: no answer within 120 s" % label)
                continue
            text = r.stdout + r.stderr
            if argv[:4] == ["rosrun", "dynamic_reconfigure", "dynparam", "set"] and r.returncode == 0:
                # dynparam set prints nothing; the server's status parameter says whether it was taken
                g = subprocess.run(argv[:3] + ["get", argv[4]], capture_output=True, text=True, timeout=120)
                text += g.stdout + g.stderr
                ok = g.returncode == 0 and "'status'" in g.stdout and "refused" not in g.stdout
            else:
                ok = r.returncode == 0 and r.stdout.strip() and "success: False" not in text
            print("%s %s\n    %s" % ("ok  " if ok else "FAIL", label, text.strip().replace("\n", "\n    ")[:600]),
                  flush=True)
            if not ok:
                failures.append("%s: %s" % (label, text.strip()))
        self.assertEqual(failures, [])


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_doc_examples", anonymous=True)
    rostest.rosrun(ft.PKG, "test_doc_examples", DocExamples)
