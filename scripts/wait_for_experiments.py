#!/usr/bin/env python3
"""Waits until the recorders of the given experiment namespaces are done (their latched
<ns>/recorder/done message), prints where each trace, summary and bag is, and exits 0 — run as
a required node, it ends the launch (demo.launch). Exits 1 when --timeout [s wall] passes first.

usage: wait_for_experiments.py NS [NS ...] [--timeout S]
"""
import argparse
import json
import sys
import threading
import time

import rospy
from std_msgs.msg import String


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("namespaces", nargs="+")
    ap.add_argument("--timeout", type=float, default=0.0, help="wall seconds; 0 = wait forever")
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
