#!/usr/bin/env python3
"""The figure tool (scripts/plot_trace.py, scripts/bag_to_csv.py): from a fel_sim trace it draws
the tracking, parameter (with the true values of `fel_sim true-params` dashed), car trajectory
and car heading figures; a bag recorded here (rosbag API, the recorder's topics) converts to
the same columns and values as the trace it was made from, theta included, and draws the same
figures; a comparison of two runs has both runs' curves; a sweep table gives a heat map."""
import csv
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("plot_trace", a.junit)
tmp = tempfile.mkdtemp(prefix="fel_plot_")
PY = "/usr/bin/python3"
PLOT = os.path.join(a.source, "scripts", "plot_trace.py")
B2C = os.path.join(a.source, "scripts", "bag_to_csv.py")
CAR = os.path.join(a.source, "config", "experiments", "noguchi_3_4_2_car.yaml")
CAR_FB = os.path.join(a.source, "config", "experiments", "noguchi_3_4_2_car_fb_only.yaml")


def run(*cmd):
    r = subprocess.run(list(cmd), capture_output=True, text=True, timeout=600, cwd=a.source)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def figures(out):
    with open(os.path.join(out, "figures.json")) as f:
        return json.load(f)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


pit = os.path.join(tmp, "pit")
fb = os.path.join(tmp, "fb")
run(a.fel_sim, "run", CAR, "--set", "simulation.horizon=5", "--theta", "--out", pit, "--quiet")
run(a.fel_sim, "run", CAR_FB, "--set", "simulation.horizon=5", "--out", fb, "--quiet")

with s.case("trace_figures_with_true_values"):
    out = os.path.join(tmp, "fig_trace")
    run(PY, PLOT, os.path.join(pit, "trace.csv"), "--out", out, "--experiment", CAR, "--fel-sim", a.fel_sim)
    f = figures(out)
    for name in ("tracking.png", "parameters.png", "car_trajectory.png", "car_heading.png"):
        assert name in f, f
        assert os.path.getsize(os.path.join(out, name)) > 10000, name
    # pit_fel: theta = [H, J0, J1], true values 1, 8, 3 (fel_sim true-params) dashed
    assert {"theta_0", "theta_1", "theta_2"} <= set(f["parameters.png"]), f["parameters.png"]
    assert {"theta_0 true", "theta_1 true", "theta_2 true"} <= set(f["parameters.png"]), f["parameters.png"]
    assert "lane r(x2), x2 = v t" in f["car_trajectory.png"] and "car x1(x2)" in f["car_trajectory.png"], f

with s.case("summary_beside_the_trace_is_the_experiment"):
    out = os.path.join(tmp, "fig_summary")
    run(PY, PLOT, os.path.join(pit, "trace.csv"), "--out", out, "--fel-sim", a.fel_sim)
    assert "car_trajectory.png" in figures(out) and "theta_0 true" in figures(out)["parameters.png"]

with s.case("comparison_has_both_runs"):
    out = os.path.join(tmp, "fig_cmp")
    run(PY, PLOT, os.path.join(pit, "trace.csv"), "--compare", os.path.join(fb, "trace.csv"), "--labels",
        "PIT-FEL,FB only", "--only", "comparison", "--out", out)
    labels = figures(out)["comparison.png"]
    assert "PIT-FEL: w_0 - y_0" in labels and "FB only: w_0 - y_0" in labels, labels
    assert "PIT-FEL: y_0" in labels and "FB only: y_0" in labels, labels
    assert list(figures(out)) == ["comparison.png"]

with s.case("bag_recorded_here_gives_the_trace_and_its_figures"):
    import rosbag
    import rospy
    from feedback_error_learning.msg import (FeedbackCommand, FeedforwardCommand, LearningStatus, PlantOutput,
                                             Reference)
    head, rows = read(os.path.join(pit, "trace.csv"))
    col = {h: i for i, h in enumerate(head)}
    pick = lambda r, p: [r[col[h]] for h in head if h.startswith(p + "_") and h[len(p) + 1:].isdigit()]  # noqa: E731
    bag_path = os.path.join(tmp, "t.bag")
    Ts = 1e-3
    with rosbag.Bag(bag_path, "w") as bag:
        for r in rows:
            k = int(round(r[col["t"]] / Ts))
            st = rospy.Time(max(r[col["t"]], 1e-9))
            ref = Reference(step=k, r=pick(r, "r"))
            y = PlantOutput(step=k, y=pick(r, "y"), x=pick(r, "x"))
            ff = FeedforwardCommand(step=k, law="pit_fel", fb_reference=pick(r, "fb_reference"), u_ff=pick(r, "u_ff"),
                                    w=pick(r, "w"))
            fbm = FeedbackCommand(step=k, e=pick(r, "e"), u_fb=pick(r, "u_fb"), u=pick(r, "u"), y=pick(r, "y"), ff_step=k)
            th = pick(r, "theta")
            status = LearningStatus(step=k, law="pit_fel", theta_rows=1, theta_cols=len(th), theta=th)
            for m in (ref, y, ff, fbm, status):
                m.header.stamp = rospy.Time.from_sec(r[col["t"]])
            for topic, m in (("reference/output", ref), ("plant/output", y), ("compensator/feedforward", ff),
                             ("feedback_controller/command", fbm), ("compensator/status", status)):
                bag.write("/t/" + topic, m, st)
    csv_path = os.path.join(tmp, "bag_trace.csv")
    run(PY, B2C, bag_path, "--out", csv_path, "--theta")
    h2, rows2 = read(csv_path)
    assert h2 == head, (h2, head)
    assert len(rows2) == len(rows)
    d = max(abs(x - y) for ra, rb in zip(rows, rows2) for x, y in zip(ra, rb))
    assert d < 1e-12, d
    out = os.path.join(tmp, "fig_bag")
    run(PY, PLOT, csv_path, "--out", out, "--experiment", CAR, "--fel-sim", a.fel_sim)
    assert {"tracking.png", "parameters.png", "car_trajectory.png", "car_heading.png"} <= set(figures(out))

with s.case("sweep_table_heat_map"):
    out = os.path.join(tmp, "fig_sweep")
    run(PY, PLOT, "--sweep", os.path.join(a.source, "data", "morita", "table6_1.csv"), "--out", out)
    assert os.path.getsize(os.path.join(out, "sweep_table6_1.png")) > 10000

sys.exit(s.finish())
