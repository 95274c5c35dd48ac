#!/usr/bin/env python3
"""rostest node of rviz.test: rviz under Xvfb (Mesa's software OpenGL).

- every configuration in rviz/ (written for its plant by scripts/fel_rviz.py, with the plant's
  URDF as robot_description) loads with the plugin: its Plot display subscribes to the loop
  topics and its Control panel to compensator/status; rviz's log then has no error and no
  warning (except the two lines of Debian's rospack about `media_export`, a package rviz looks
  for that Debian does not ship);
- a screenshot of the model car run (rviz/model_car.rviz on the running experiment) shows the
  red car and the green lane, and differs from the same configuration's window without an
  experiment (the empty scene of the first test).
Skips with a message where no X server can start (no Xvfb).
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rosgraph  # noqa: E402
import rospy  # noqa: E402
import yaml  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

SRC = ft.source_dir()
TIMEOUT = 240.0
IGNORED = ("no such package media_export", "[librospack]: error while executing command")


def start_xvfb():
    if not shutil.which("Xvfb"):
        return None, "Xvfb is not installed"
    r, w = os.pipe()
    p = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x800x24", "-nolisten", "tcp", "-noreset"],
                         pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    data = b""
    t_end = time.monotonic() + 30
    while not data.endswith(b"\n") and time.monotonic() < t_end and p.poll() is None:
        chunk = os.read(r, 16)
        if not chunk:
            break
        data += chunk
    os.close(r)
    if not data.strip().isdigit():
        p.kill()
        return None, "Xvfb did not start"
    return p, ":" + data.decode().strip()


def subscribed(topic):
    state = rosgraph.Master("/test_rviz").getSystemState()
    return any(t == topic and any(n.startswith("/rviz") for n in nodes) for t, nodes in state[1])


class Rviz(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.xvfb, cls.display = start_xvfb()
        cls.empty = {}
        out = rospy.get_param("~out")
        os.makedirs(out, exist_ok=True)
        cls.tmp = tempfile.mkdtemp(prefix="fel_rviz_", dir=out)

    @classmethod
    def tearDownClass(cls):
        if cls.xvfb:
            cls.xvfb.terminate()
            cls.xvfb.wait(30)

    def setUp(self):
        if not self.xvfb:
            self.skipTest("no X server: " + self.display)

    def launch(self, config, name):
        log = open(os.path.join(self.tmp, name + ".log"), "w+")
        env = dict(os.environ, DISPLAY=self.display)
        p = subprocess.Popen(["rviz", "-d", config, "__name:=rviz_" + name], stdout=log, stderr=subprocess.STDOUT,
                             env=env)
        return p, log

    def stop(self, p, log):
        p.send_signal(signal.SIGINT)
        try:
            p.wait(30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(30)
        log.seek(0)
        return log.read()

    def wait_for(self, pred, what, p):
        t_end = time.monotonic() + TIMEOUT
        while not pred():
            self.assertIsNone(p.poll(), "rviz exited while waiting for " + what)
            self.assertLess(time.monotonic(), t_end, "timed out waiting for " + what)
            rospy.rostime.wallsleep(0.2)

    def check_log(self, text, name):
        bad = [l for l in text.splitlines()
               if ("[ WARN]" in l or "[ERROR]" in l or "[FATAL]" in l or re.search(r"\berror\b", l, re.I))
               and not any(i in l for i in IGNORED)]
        print("%s: rviz log: %d lines, %d errors or warnings" % (name, len(text.splitlines()), len(bad)), flush=True)
        self.assertEqual(bad, [], "\n".join(bad))

    def screenshot(self, path):
        env = dict(os.environ, DISPLAY=self.display)
        for attempt in range(5):  # xwd fails while a window is being (un)mapped: try again
            r = subprocess.run(["xwd", "-root", "-silent"], capture_output=True, env=env, timeout=60)
            if r.returncode == 0:
                break
            print("xwd: %s" % r.stderr.decode(errors="replace").strip(), flush=True)
        self.assertEqual(r.returncode, 0, "xwd failed")
        subprocess.run(["convert", "xwd:-", "-type", "TrueColor", "PNG24:" + path], input=r.stdout, check=True, timeout=60)
        import matplotlib.image as mpimg
        img = mpimg.imread(path)
        return img[:, :, :3] if img.ndim == 3 else img[:, :, None].repeat(3, axis=2)

    def test_1_every_config_loads_with_the_plugin(self):
        kinds = sorted(os.path.splitext(f)[0] for f in os.listdir(os.path.join(SRC, "rviz")) if f.endswith(".rviz"))
        self.assertIn("model_car", kinds)
        for kind in kinds:
            ns = "cfg_" + kind
            exp = os.path.join(self.tmp, kind + ".yaml")
            with open(exp, "w") as f:
                yaml.safe_dump({"plant": {"type": kind}}, f)
            urdf = subprocess.run([sys.executable, os.path.join(SRC, "scripts", "fel_urdf.py"), exp, "--prefix", ns],
                                  check=True, capture_output=True, text=True).stdout
            rospy.set_param("/%s/robot_description" % ns, urdf)
            rospy.set_param("/%s/compensator/laws" % ns, {"fb_only": {}})
            cfg = os.path.join(self.tmp, kind + ".rviz")
            subprocess.run([sys.executable, os.path.join(SRC, "scripts", "fel_rviz.py"), ns, "--plant", ns + "=" + kind,
                            "--write", cfg, "--no-run"], check=True, capture_output=True)
            p, log = self.launch(cfg, kind)
            # the Plot display and the Control panel are up when rviz subscribes to their topics
            self.wait_for(lambda: subscribed("/%s/feedback_controller/command" % ns) or
                          subscribed("/%s/plant/output" % ns), "the Plot display of " + kind, p)
            self.wait_for(lambda: subscribed("/%s/compensator/status" % ns), "the Control panel of " + kind, p)
            Rviz.empty[kind] = self.screenshot(os.path.join(self.tmp, kind + ".png"))  # no data: an empty scene
            self.check_log(self.stop(p, log), kind)

    def test_2_car_screenshot_shows_the_car_and_its_lane(self):
        car_cfg = os.path.join(self.tmp, "car.rviz")
        subprocess.run([sys.executable, os.path.join(SRC, "scripts", "fel_rviz.py"), "fel", "--plant", "fel=model_car",
                        "--write", car_cfg, "--no-run"], check=True, capture_output=True)
        markers = ft.Latest("/fel/visualizer/markers", MarkerArray, keep_all=True)
        p, log = self.launch(car_cfg, "car")
        self.wait_for(lambda: subscribed("/fel/feedback_controller/command"), "rviz", p)
        out = rospy.get_param("~out")
        run_log = open(os.path.join(self.tmp, "car_experiment.log"), "w")
        exp = subprocess.Popen(["roslaunch", ft.PKG, "experiment.launch", "exp:=noguchi_5_6_1_car", "ns:=fel",
                                "horizon:=12.0", "viz:=true", "exit_when_done:=false", "output:=log",
                                "out:=" + os.path.join(out, "rviz_car")], stdout=run_log, stderr=subprocess.STDOUT)
        self.addCleanup(lambda: exp.poll() is not None or (exp.send_signal(signal.SIGINT), exp.wait(60)))
        done = ft.wait_done("fel", TIMEOUT)
        self.assertFalse(done["diverged"])
        n = len(markers.msgs)
        markers.wait(lambda ms: len(ms) >= n + 2, 30, "markers after the end")  # the final state drawn
        car = self.screenshot(os.path.join(self.tmp, "car.png"))
        self.check_log(self.stop(p, log), "car")
        # the empty scene: the same configuration without an experiment (test_1)
        empty = Rviz.empty.get("model_car")
        self.assertIsNotNone(empty, "test_1 did not run")

        def count(img, f):
            # the 3-D view (centre of the window; the plots below and the panels beside it have
            # green and red curves too)
            h, w = img.shape[:2]
            v = img[int(0.10 * h):int(0.64 * h), int(0.30 * w):int(0.62 * w)]
            r, g, b = v[:, :, 0], v[:, :, 1], v[:, :, 2]
            return int(f(r, g, b).sum())
        red = lambda r, g, b: (r > 0.45) & (g < 0.25) & (b < 0.25)          # the car's body
        green = lambda r, g, b: (g > 0.45) & (r < 0.35) & (b < 0.4)         # the lane
        diff = float((abs(car - empty).max(axis=2) > 0.1).mean())
        print("car screenshot: %d red, %d green pixels (empty scene: %d, %d); %.1f %% of the pixels differ"
              % (count(car, red), count(car, green), count(empty, red), count(empty, green), 100 * diff), flush=True)
        self.assertGreater(count(car, red), 200)
        self.assertGreater(count(car, green), 200)
        self.assertLess(count(empty, red), 50)
        self.assertLess(count(empty, green), 50)
        self.assertGreater(diff, 0.01)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_rviz", anonymous=True)
    rostest.rosrun(ft.PKG, "test_rviz", Rviz)
