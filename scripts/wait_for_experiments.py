#!/usr/bin/env python3
"""Waits until the recorders of the given experiment namespaces are done (their latched
<ns>/recorder/done message), prints where each trace, summary and bag is, and exits 0 — run as
a required node, it ends the launch (demo.launch). Exits 1 when --timeout [s wall] passes first.
With --screenshot FILE it first writes a PNG of the X display ($DISPLAY, e.g. rviz under Xvfb),
once the first experiment's visualizer has re-published its markers after the end (so that
rviz shows the final state).

usage: wait_for_experiments.py NS [NS ...] [--timeout S] [--screenshot FILE]
"""
import argparse
import json
import os
import subprocess
import sys
import threading
import time

import rospy
from std_msgs.msg import String


def screenshot(ns, path):
    """xwd of the root window -> PNG, after one more marker message of the visualizer of ns."""
    from visualization_msgs.msg import MarkerArray
    cv = threading.Condition()
    seen = [0]

    def cb(_):
        with cv:
            seen[0] += 1
            cv.notify_all()

    sub = rospy.Subscriber("/%s/visualizer/markers" % ns.strip("/"), MarkerArray, cb)
    t_end = time.monotonic() + 5.0
    with cv:
        while seen[0] < 2 and time.monotonic() < t_end and not rospy.is_shutdown():
            cv.wait(0.1)
    sub.unregister()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    try:
        xwd = subprocess.run(["xwd", "-root", "-silent"], check=True, capture_output=True, timeout=30).stdout
        subprocess.run(["convert", "xwd:-", path], input=xwd, check=True, timeout=60)
        print("screenshot: %s" % path, flush=True)
    except (OSError, subprocess.SubprocessError) as e:
        print("screenshot: not written (%s)" % e, flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("namespaces", nargs="+")
    ap.add_argument("--timeout", type=float, default=0.0, help="wall seconds; 0 = wait forever")
    ap.add_argument("--screenshot", default="", help="PNG of the display once the runs are done ('' or none: no screenshot)")
    a = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("wait_for_experiments", anonymous=True, disable_signals=False)
    done = {}
    cv = threading.Condition()

    def cb(msg, ns):
        with cv:
            done[ns] = json.loads(msg.data)
            cv.notify_all()

    subs = [rospy.Subscriber("/%s/recorder/done" % ns.strip("/"), String, cb, callback_args=ns)
            for ns in a.namespaces]
    t_end = time.monotonic() + a.timeout if a.timeout > 0 else None
    with cv:
        while len(done) < len(a.namespaces) and not rospy.is_shutdown():
            if t_end is not None and time.monotonic() > t_end:
                break
            cv.wait(0.2)
    del subs
    if a.screenshot not in ("", "none") and len(done) == len(a.namespaces):
        screenshot(a.namespaces[0], a.screenshot)
    print("", flush=True)
    for ns in a.namespaces:
        d = done.get(ns)
        if d is None:
            print("[%s] not finished" % ns, flush=True)
            continue
        print("[%s] %s: %d steps%s" % (ns, d["experiment"], d["steps"], " (DIVERGED)" if d["diverged"] else ""), flush=True)
        for key in ("trace", "summary", "bag"):
            if d.get(key):
                print("    %-8s %s" % (key + ":", d[key]), flush=True)
    return 0 if len(done) == len(a.namespaces) else 1


if __name__ == "__main__":
    sys.exit(main())
