#!/usr/bin/env python3
"""rostest node: the trace the node graph recorded in lockstep equals `fel_sim run` of the same
YAML (DESIGN §3: the same blocks in the same per-step order give the same numbers), max abs
difference <= ~tolerance (1e-9) on y, u_fb, u_ff, with the same number of rows.

Private parameters: ns (experiment namespace), experiment (YAML path), horizon (the override
given to the launch, '' for none), timeout (wall s), tolerance, expect_guard_trips (the number
of divergence-guard trips both runs must report; default 0), loop_threads and threads_of
(optional: the process of node threads_of, e.g. the nodelet manager, has exactly loop_threads
threads named fel_loop, loop_queue.hpp; checked while the graph still runs).
The divergence guard's trips (summary.json guard_trips: step, law, cause) must be equal too, and
the plant's measured round trip (summary.json lockstep) must be the graph's share of the run.
"""
import json
import os
import sys
import unittest
import xmlrpc.client

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rosgraph  # noqa: E402
import rospy  # noqa: E402


def thread_names(ns, node):
    """The names of the threads of the process of node ns/node (its XML-RPC getPid, /proc)."""
    uri = rosgraph.Master("/check_lockstep").lookupNode("/%s/%s" % (ns.strip("/"), node))
    pid = xmlrpc.client.ServerProxy(uri).getPid("/check_lockstep")[2]
    names = []
    for t in os.listdir("/proc/%d/task" % pid):
        with open("/proc/%d/task/%s/comm" % (pid, t)) as f:
            names.append(f.read().strip())
    return names


class LockstepEqualsOffline(unittest.TestCase):
    def test_graph_trace_equals_fel_sim_run(self):
        ns = rospy.get_param("~ns")
        exp = rospy.get_param("~experiment")
        horizon = str(rospy.get_param("~horizon", ""))
        tol = float(rospy.get_param("~tolerance", 1e-9))
        done = ft.wait_done(ns, float(rospy.get_param("~timeout", 600)))
        if rospy.has_param("~threads_of"):  # graph/loop_thread: the loop's callbacks on one thread
            names = thread_names(ns, rospy.get_param("~threads_of"))
            print("%s: %d threads, %d named fel_loop" % (ns, len(names), names.count("fel_loop")), flush=True)
            self.assertEqual(names.count("fel_loop"), int(rospy.get_param("~loop_threads")), names)
        self.assertFalse(done["diverged"], done)
        off = ft.run_offline(exp, horizon or None)
        na, nb, d_sel, d_all = ft.compare_traces(done["trace"], os.path.join(off, "trace.csv"))
        print("%s: graph %d rows, fel_sim %d rows, max |diff| y/u_fb/u_ff = %.3g, all columns = %.3g"
              % (ns, na, nb, d_sel, d_all), flush=True)
        self.assertGreater(na, 0)
        self.assertEqual(na, nb, "row counts differ")
        self.assertLessEqual(d_sel, tol)
        with open(done["summary"]) as f:
            summary = json.load(f)
        trips_graph = summary.get("guard_trips")
        # The plant's round trip y_k out -> u_k in (summary.json lockstep, doc/ros_api.md) is the
        # part of each step spent in the graph: its mean times the steps is at most the run's wall
        # time (the plant's own step is the rest) and, the plant's work being microseconds, most of it.
        rt = summary["lockstep"]["round_trip"]
        share = rt["mean"] * summary["steps"] / summary["wall_seconds"]
        print("%s: round trip p50 %.1f us, p99 %.1f us, max %.1f us; mean x steps = %.3f of the wall time"
              % (ns, 1e6 * rt["p50"], 1e6 * rt["p99"], 1e6 * rt["max"], share), flush=True)
        self.assertTrue(0 < rt["p50"] <= rt["p99"] <= rt["max"], rt)
        self.assertTrue(0.5 < share <= 1.0 + 1e-6, share)
        with open(os.path.join(off, "summary.json")) as f:
            trips_off = json.load(f).get("guard_trips")
        print("%s: guard trips graph %s, fel_sim %s" % (ns, trips_graph, trips_off), flush=True)
        key = lambda ts: [(t["step"], t["law"], t["cause"]) for t in ts]  # noqa: E731
        self.assertEqual(key(trips_graph), key(trips_off))
        self.assertEqual(len(trips_off), int(rospy.get_param("~expect_guard_trips", 0)))


if __name__ == "__main__":
    import rostest
    rospy.init_node("check_lockstep", anonymous=True)
    rostest.rosrun(ft.PKG, "check_lockstep", LockstepEqualsOffline)
