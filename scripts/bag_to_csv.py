#!/usr/bin/env python3
"""Convert a bag recorded by the feedback_error_learning recorder into a trace CSV with the
columns of `fel_sim run` (t, r_i, w_i, fb_reference_i, y_i, e_i, u_fb_j, u_ff_j, u_j, x_k), so
scripts/plot_trace.py draws the same figures from a bag as from an offline run. With --theta the
learned parameters of compensator/status (published every compensator.status_decimation steps)
are added as columns theta_l (column-major, as `fel_sim run --theta`), each row holding the
latest status at or before its step.

usage: bag_to_csv.py BAG [--ns NS] [--out trace.csv] [--decimation N] [--theta]
(NS: the experiment namespace; default: found from the bag's */plant/output topic)
"""
import argparse
import os
import sys

import rosbag


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag")
    ap.add_argument("--ns", default=None)
    ap.add_argument("--out", default=None, help="default: trace.csv beside the bag")
    ap.add_argument("--decimation", type=int, default=1)
    ap.add_argument("--theta", action="store_true", help="add the learned parameters (compensator/status)")
    a = ap.parse_args()
    bag = rosbag.Bag(a.bag)
    topics = bag.get_type_and_topic_info().topics
    ns = a.ns
    if ns is None:
        cands = [t[: -len("/plant/output")] for t in topics if t.endswith("/plant/output")]
        if len(cands) != 1:
            sys.exit("%s: cannot tell the experiment namespace (found %s); give --ns" % (a.bag, cands))
        ns = cands[0]
    ns = "/" + ns.strip("/")
    names = {ns + "/reference/output": "ref", ns + "/plant/output": "y",
             ns + "/compensator/feedforward": "ff", ns + "/feedback_controller/command": "fb"}
    missing = [t for t in names if t not in topics]
    if missing:
        sys.exit("%s: topics missing from the bag: %s" % (a.bag, ", ".join(missing)))
    steps = {}
    status = []  # (step, theta column-major)
    status_topic = ns + "/compensator/status"
    read = list(names) + ([status_topic] if a.theta and status_topic in topics else [])
    for topic, msg, _ in bag.read_messages(topics=read):
        if topic == status_topic:
            r, c = msg.theta_rows, msg.theta_cols
            status.append((msg.step, [msg.theta[i * c + j] for j in range(c) for i in range(r)]))
            continue
        steps.setdefault(msg.step, {})[names[topic]] = msg
    bag.close()
    status.sort(key=lambda s: s[0])
    if a.theta and not status:
        sys.exit("%s: --theta: no %s in the bag" % (a.bag, status_topic))
    first = next((s for s in steps.values() if len(s) == 4), None)
    if first is None:
        sys.exit("%s: no complete step" % a.bag)
    m, n, nx = len(first["y"].y), len(first["fb"].u), len(first["y"].x)
    ts = None
    head = ["t"] + ["%s_%d" % (c, i) for c, w in (("r", m), ("w", m), ("fb_reference", m), ("y", m), ("e", m),
                                                    ("u_fb", n), ("u_ff", n), ("u", n), ("x", nx)) for i in range(w)]
    ntheta = max((len(th) for _, th in status), default=0)
    head += ["theta_%d" % i for i in range(ntheta)]
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.bag)), "trace.csv")
    rows = 0
    si, theta = 0, [float("nan")] * ntheta
    with open(out, "w") as f:
        f.write(",".join(head) + "\n")
        for k in sorted(steps):
            s = steps[k]
            if len(s) != 4 or k % max(1, a.decimation):
                continue
            t = s["y"].header.stamp.to_sec()
            ts = t if ts is None else ts
            while si < len(status) and status[si][0] <= k:
                theta = (status[si][1] + [float("nan")] * ntheta)[:ntheta]
                si += 1
            vals = [s["ref"].r, s["ff"].w, s["ff"].fb_reference, s["y"].y, s["fb"].e, s["fb"].u_fb, s["ff"].u_ff,
                    s["fb"].u, s["y"].x] + ([theta] if ntheta else [])
            f.write("%.9g," % t + ",".join("%.17g" % v for vs in vals for v in vs) + "\n")
            rows += 1
    print("%s: %d steps -> %s (%d rows)" % (a.bag, len(steps), out, rows))


if __name__ == "__main__":
    main()
