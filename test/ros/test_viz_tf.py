#!/usr/bin/env python3
"""rostest node of viz_tf.test: the visualizer's frames are the plant's state.

- model car (ns fel): at every stamp of fel/car received on /tf that is a row of the recorded
  trace (but t = 0, which means "the latest" to tf2), a tf2_ros.Buffer's transform fel/world -> fel/car is (x2, x1) with yaw x0 of that row,
  to 1e-9, and world -> fel/car exists (the static world -> fel/world);
- 2-link arm (ns arm, visualizer as a nodelet, realtime): at the stamps of arm/joint_states that
  robot_state_publisher sent on, the end-effector frame it computes from the URDF equals the
  forward kinematics p3 = l (cos q1, sin q1) + l (cos q2, sin q2) of the recorded joint angles,
  to 1e-9;
- the visualizer changes no step: the car's lockstep trace equals `fel_sim run` of its YAML.
"""
import math
import os
import signal
import subprocess
import sys
import threading
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
import tf2_ros  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

TIMEOUT = 600.0
TOL = 1e-9
CAR = ("noguchi_3_4_2_car", "fel", "4.0", [])
# realtime: robot_state_publisher subscribes to joint_states with a queue of 1, so it can drop
# joint states of a lockstep run faster than real time; at 50 Hz wall it takes every one.
ARM = ("textbook_5_5_two_link_dob", "arm", "3.0", ["nodelets:=true", "clock:=/arm/clock", "mode:=realtime"])


def experiment(name):
    return os.path.join(ft.source_dir(), "config", "experiments", name + ".yaml")


def launch(exp, ns, horizon, extra, out):
    """roslaunch experiment.launch with viz:=true on the test's master."""
    log = open(os.path.join(out, "viz_tf_%s.log" % ns), "w")
    return subprocess.Popen(["roslaunch", ft.PKG, "experiment.launch", "exp:=" + exp, "ns:=" + ns,
                             "horizon:=" + horizon, "viz:=true", "exit_when_done:=false", "output:=log",
                             "out:=" + os.path.join(out, "viz_tf_" + ns)] + extra,
                            stdout=log, stderr=subprocess.STDOUT)


def rows_by_time(path):
    head, rows = ft.read_trace(path)
    i = {h: n for n, h in enumerate(head)}
    return i, {round(r[i["t"]], 6): r for r in rows}


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class VizFrames(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.buf = tf2_ros.Buffer(cache_time=rospy.Duration(120.0))
        cls.listener = tf2_ros.TransformListener(cls.buf)
        cls.lock = threading.Lock()
        cls.car_stamps, cls.arm_stamps = [], []
        cls.arm_links = {}  # stamp -> links robot_state_publisher sent for it

        def on_tf(m):
            with cls.lock:
                for t in m.transforms:
                    if t.child_frame_id == "fel/car":
                        cls.car_stamps.append(t.header.stamp)
                    if t.child_frame_id in ("arm/link1", "arm/link2"):
                        cls.arm_links.setdefault(t.header.stamp, set()).add(t.child_frame_id)

        def on_js(m):
            with cls.lock:
                cls.arm_stamps.append(m.header.stamp)

        cls.subs = [rospy.Subscriber("/tf", TFMessage, on_tf, queue_size=None),
                    rospy.Subscriber("/arm/joint_states", JointState, on_js, queue_size=None)]
        out = rospy.get_param("~out")
        os.makedirs(out, exist_ok=True)
        cls.launches = [launch(*CAR, out), launch(*ARM, out)]
        cls.car = ft.wait_done("fel", TIMEOUT)
        cls.arm = ft.wait_done("arm", TIMEOUT)

    @classmethod
    def tearDownClass(cls):
        for p in cls.launches:
            p.send_signal(signal.SIGINT)
        for p in cls.launches:
            try:
                p.wait(60)
            except subprocess.TimeoutExpired:
                p.kill()

    def test_car_frame_is_the_recorded_state(self):
        i, rows = rows_by_time(self.car["trace"])
        with self.lock:
            stamps = list(self.car_stamps)
        compared, worst = 0, 0.0
        for s in stamps:
            row = rows.get(round(s.to_sec(), 6))
            if row is None or s.is_zero():  # stamp 0 asks tf2 for the latest transform
                continue
            tr = self.buf.lookup_transform("fel/world", "fel/car", s).transform
            d = max(abs(tr.translation.x - row[i["x_2"]]), abs(tr.translation.y - row[i["x_1"]]),
                    abs(tr.translation.z), abs(yaw(tr.rotation) - row[i["x_0"]]))
            worst = max(worst, d)
            compared += 1
        print("car: %d stamps received, %d compared with the trace, max |diff| %.3g" % (len(stamps), compared, worst),
              flush=True)
        self.assertGreaterEqual(compared, 100)
        self.assertLessEqual(worst, TOL)
        # world -> fel/car through the static world -> fel/world (origin [0, 0, 0])
        self.buf.lookup_transform("world", "fel/car", stamps[-1])

    def test_arm_end_effector_is_the_forward_kinematics(self):
        l = float(rospy.get_param("/arm/plant/l"))
        i, rows = rows_by_time(self.arm["trace"])
        with self.lock:
            stamps = list(self.arm_stamps)
            sent = {s for s, links in self.arm_links.items() if len(links) == 2}
        compared, worst = 0, 0.0
        for s in stamps:
            row = rows.get(round(s.to_sec(), 6))
            # stamp 0 asks tf2 for the latest transform; a stamp robot_state_publisher did not
            # send would be interpolated
            if row is None or s.is_zero() or s not in sent:
                continue
            try:
                tr = self.buf.lookup_transform("arm/world", "arm/end_effector", s).transform  # no wait: sim time has stopped
            except tf2_ros.TransformException:
                continue  # robot_state_publisher may thin out a stamp
            q1, q2 = row[i["x_0"]], row[i["x_1"]]
            px = l * math.cos(q1) + l * math.cos(q2)
            py = l * math.sin(q1) + l * math.sin(q2)
            d = max(abs(tr.translation.x - px), abs(tr.translation.y - py), abs(tr.translation.z))
            if d > TOL and worst <= TOL:
                print("arm: first mismatch at t = %.3f: frame (%.6f, %.6f), FK of q = (%.6f, %.6f): (%.6f, %.6f)"
                      % (s.to_sec(), tr.translation.x, tr.translation.y, q1, q2, px, py), flush=True)
            worst = max(worst, d)
            compared += 1
        print("arm: %d joint states, %d sent on by robot_state_publisher, %d end-effector frames compared, "
              "max |diff| %.3g" % (len(stamps), len(sent), compared, worst), flush=True)
        self.assertGreaterEqual(compared, 100)
        self.assertLessEqual(worst, TOL)

    def test_visualizers_change_no_step(self):
        for done, (exp, _, h, _) in ((self.car, CAR),):  # the arm runs in realtime
            off = ft.run_offline(experiment(exp), h)
            na, nb, d_sel, d_all = ft.compare_traces(done["trace"], os.path.join(off, "trace.csv"))
            print("%s: graph %d rows, fel_sim %d rows, max |diff| %.3g" % (done["experiment"], na, nb, d_all), flush=True)
            self.assertEqual(na, nb)
            self.assertLessEqual(d_sel, 1e-9)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_viz_tf", anonymous=True)
    rostest.rosrun(ft.PKG, "test_viz_tf", VizFrames)
