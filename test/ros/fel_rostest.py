"""Helpers shared by the rostest test nodes of feedback_error_learning (test/ros/*.py).

Every wait is on a condition with a wall-clock timeout (the graph runs on sim time, so rospy
time is not used for timeouts); nothing sleeps for a fixed time to "let things settle".
"""
import csv
import json
import os
import subprocess
import tempfile
import threading
import time

import roslib.packages
import rospy
from std_msgs.msg import String

PKG = "feedback_error_learning"


def source_dir():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def scratch_dir(*parts):
    """The test run's scratch directory ($FEL_TEST_TMP, which scripts/run_tests.sh sets to
    <build>/test_tmp so that two builds can run their tests at once; else /tmp/fel_rostest)."""
    return os.path.join(os.environ.get("FEL_TEST_TMP", "/tmp/fel_rostest"), *parts)


def find_exe(name):
    hits = roslib.packages.find_node(PKG, name)
    if not hits:
        raise RuntimeError("cannot find %s in package %s (built?)" % (name, PKG))
    return hits[0]


class Latest:
    """Keeps the latest (or every) message of a topic; wait() blocks until a predicate holds."""

    def __init__(self, topic, msg_type, keep_all=False):
        self.cv = threading.Condition()
        self.msgs = []
        self.keep_all = keep_all
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=None, tcp_nodelay=True)

    def _cb(self, m):
        with self.cv:
            if self.keep_all:
                self.msgs.append(m)
            else:
                self.msgs[:] = [m]
            self.cv.notify_all()

    def last(self):
        with self.cv:
            return self.msgs[-1] if self.msgs else None

    def wait(self, pred, timeout, what):
        t_end = time.monotonic() + timeout
        with self.cv:
            while not (self.msgs and pred(self.msgs)):
                left = t_end - time.monotonic()
                if left <= 0 or rospy.is_shutdown():
                    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))
                self.cv.wait(min(left, 0.5))
            return self.msgs[-1]


def wait_until(cond, timeout, what, poll=0.05):
    """Polls cond() until it returns something truthy and returns that; AssertionError naming
    `what` after `timeout` wall seconds. For conditions no topic announces (a log line, a file,
    a process); a topic is waited for with Latest.wait."""
    t_end = time.monotonic() + timeout
    while True:
        v = cond()
        if v:
            return v
        if time.monotonic() >= t_end:
            raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))
        time.sleep(poll)  # the poll interval of a wait with a deadline, not a settling time


def wait_done(ns, timeout):
    """The recorder's latched done message (JSON with trace, summary, bag paths)."""
    d = Latest("/%s/recorder/done" % ns.strip("/"), String)
    m = d.wait(lambda ms: True, timeout, "/%s/recorder/done" % ns)
    return json.loads(m.data)


def run_offline(experiment, horizon=None, sets=()):
    """fel_sim run of the same YAML; returns the output directory."""
    out = tempfile.mkdtemp(prefix="fel_offline_")
    cmd = [find_exe("fel_sim"), "run", experiment, "--out", out, "--quiet"]
    if horizon:
        cmd += ["--set", "simulation.horizon=%s" % horizon]
    for s in sets:
        cmd += ["--set", s]
    # From the repository root: relative paths in the YAML (weights_file) are relative to it.
    subprocess.run(cmd, check=True, timeout=600, cwd=source_dir())
    return out


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def compare_traces(a_path, b_path, prefixes=("y_", "u_fb_", "u_ff_")):
    """(rows_a, rows_b, max |a - b| over the columns starting with prefixes, max over all)."""
    ha, ra = read_trace(a_path)
    hb, rb = read_trace(b_path)
    if ha != hb:
        raise AssertionError("trace headers differ: %s vs %s" % (ha, hb))
    sel = [i for i, h in enumerate(ha) if h.startswith(prefixes)]
    d_sel = d_all = 0.0
    for x, y in zip(ra, rb):
        for i in range(len(x)):
            d = abs(x[i] - y[i])
            d_all = max(d_all, d)
            if i in sel:
                d_sel = max(d_sel, d)
    return len(ra), len(rb), d_sel, d_all
