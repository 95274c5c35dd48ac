#!/usr/bin/env python3
"""Cross-check of fel_sim's LTI closed loops against scipy.signal (an independent library).

For each case, fel_sim runs an FB-only experiment (trace at every step); the same sampled-data
loop is rebuilt here from scipy.signal: the plant, the controller and the prefilter are
realised with tf2ss / the thesis's state-space matrices (Noguchi (43)-(44), (49)-(50)) and
discretised with cont2discrete(method='zoh'), then iterated in the per-step order of DESIGN §3
(y_k = C x_k, w_k = W r_k, e_k = w_k - y_k, u_k = K e_k, then every block steps with its
step-k input). The controller is discretized with the experiment's `discretization` (zoh, or
foh: scipy's triangle hold). The outputs y and inputs u must agree to 1e-8.

Cases: Noguchi Fig. 8 (P = 1/(s^2+7s+12), K = 20, W = 1/(s+2)^2), the model car (linear, 9/s^2,
integrated by fel_sim's RK4, with the PD 0.1 + 0.1 s/(0.01 s + 1)) and the coupled carts (MIMO,
(49)-(50), PD 2 + 2.25 s/(0.01 s + 1) per channel, two prefilters).

Usage: test_scipy_crosscheck.py --junit OUT.xml --fel-sim PATH --source DIR
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
import traceback
import xml.etree.ElementTree as ET

import numpy as np
import yaml
from scipy import signal

HORIZON = 5.0
TOL = 1e-8


def zoh(A, B, C, D, Ts):
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, C, D), Ts, method="zoh")
    return Ad, Bd, Cd, Dd


def tf_zoh(num, den, Ts, method="zoh"):
    A, B, C, D = signal.tf2ss(num, den)
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, C, D), Ts, method=method)
    return Ad, Bd, Cd, Dd


def controller_hold(source, name):
    """The experiment's feedback_controller.discretization (zoh or foh; scipy's 'foh' is the
    same triangle hold as fel::discretizeFoh)."""
    with open(os.path.join(source, "config", "experiments", name + ".yaml")) as f:
        return yaml.safe_load(f)["feedback_controller"].get("discretization", "zoh")


def block_diag_systems(systems):
    """Stacks independent SISO discrete systems into one MIMO block-diagonal system."""
    n = sum(s[0].shape[0] for s in systems)
    m = len(systems)
    Ad = np.zeros((n, n)); Bd = np.zeros((n, m)); Cd = np.zeros((m, n)); Dd = np.zeros((m, m))
    i = 0
    for j, (a, b, c, d) in enumerate(systems):
        k = a.shape[0]
        Ad[i:i + k, i:i + k] = a
        Bd[i:i + k, j:j + 1] = b
        Cd[j:j + 1, i:i + k] = c
        Dd[j, j] = d[0, 0]
        i += k
    return Ad, Bd, Cd, Dd


def simulate(plant, controller, prefilter, refs, Ts, steps):
    Ap, Bp, Cp, _ = plant
    Ac, Bc, Cc, Dc = controller
    Aw, Bw, Cw, Dw = prefilter
    xp = np.zeros(Ap.shape[0]); xc = np.zeros(Ac.shape[0]); xw = np.zeros(Aw.shape[0])
    Y, U = [], []
    for k in range(steps):
        t = k * Ts
        r = np.array([f(t) for f in refs])
        y = Cp @ xp
        w = Cw @ xw + Dw @ r
        e = w - y
        u = Cc @ xc + Dc @ e
        Y.append(y); U.append(u)
        xp = Ap @ xp + Bp @ u
        xc = Ac @ xc + Bc @ e
        xw = Aw @ xw + Bw @ r
    return np.array(Y), np.array(U)


def pd(kp, kd, tau):
    return [kp * tau + kd, kp], [tau, 1.0]


def run_fel_sim(fel_sim, source, name, outdir):
    exp = os.path.join(source, "config", "experiments", name + ".yaml")
    out = os.path.join(outdir, name)
    subprocess.run([fel_sim, "run", exp, "--out", out, "--quiet", "--decimation", "1",
                    "--set", "simulation.horizon=%g" % HORIZON], check=True)
    with open(os.path.join(out, "trace.csv")) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(os.path.join(out, "trace.csv"), delimiter=",", skiprows=1, ndmin=2)
    cols = {h: i for i, h in enumerate(header)}
    return data, cols


def columns(data, cols, prefix, n):
    return np.column_stack([data[:, cols["%s_%d" % (prefix, i)]] for i in range(n)])


def case_fig8(fel_sim, source, outdir):
    Ts = 1e-3
    data, cols = run_fel_sim(fel_sim, source, "noguchi_3_3_fb_only", outdir)
    plant = tf_zoh([1.0], [1.0, 7.0, 12.0], Ts)
    ctrl = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[20.0]]))
    pre = tf_zoh([1.0], [1.0, 4.0, 4.0], Ts)
    refs = [lambda t: np.sin(2 * np.pi * t / 5.0)]
    return compare(data, cols, plant, ctrl, pre, refs, Ts, 1, 1)


def case_car(fel_sim, source, outdir):
    Ts = 1e-3
    data, cols = run_fel_sim(fel_sim, source, "noguchi_3_4_2_car_fb_only", outdir)
    # Noguchi Sec. 3.4.1, (43)-(44): A = [[0, 0], [v, 0]], B = [v/l; 0], C = [0 1].
    v, l = 1.5, 0.25
    plant = zoh(np.array([[0.0, 0.0], [v, 0.0]]), np.array([[v / l], [0.0]]),
                np.array([[0.0, 1.0]]), np.zeros((1, 1)), Ts)
    ctrl = tf_zoh(*pd(0.1, 0.1, 0.01), Ts, controller_hold(source, "noguchi_3_4_2_car_fb_only"))
    pre = tf_zoh([25.0], [1.0, 10.0, 25.0], Ts)
    refs = [lambda t: 0.25 * np.sin(2 * np.pi * t / 5.0)]
    return compare(data, cols, plant, ctrl, pre, refs, Ts, 1, 1)


def case_carts(fel_sim, source, outdir):
    Ts = 1e-3
    data, cols = run_fel_sim(fel_sim, source, "noguchi_3_4_4_carts_fb_only", outdir)
    m1, m2, k, d = 0.5, 0.3, 0.5, 0.1
    A = np.array([[0, 1, 0, 0], [-k / m1, -d / m1, k / m1, d / m1], [0, 0, 0, 1],
                  [k / m2, d / m2, -k / m2, -d / m2]])
    B = np.array([[0, 0], [1 / m1, 0], [0, 0], [0, 1 / m2]])
    C = np.array([[1, 0, 0, 0], [0, 0, 1, 0]], dtype=float)
    plant = zoh(A, B, C, np.zeros((2, 2)), Ts)
    c = tf_zoh(*pd(2.0, 2.25, 0.01), Ts, controller_hold(source, "noguchi_3_4_4_carts_fb_only"))
    ctrl = block_diag_systems([c, c])
    pre = block_diag_systems([tf_zoh([16.0], [1.0, 8.0, 16.0], Ts), tf_zoh([20.25], [1.0, 9.0, 20.25], Ts)])
    refs = [lambda t: np.sin(2 * np.pi * t / 5.0), lambda t: 0.8 * np.sin(2 * np.pi * t / 4.0)]
    return compare(data, cols, plant, ctrl, pre, refs, Ts, 2, 2)


def compare(data, cols, plant, ctrl, pre, refs, Ts, m, n_u):
    steps = data.shape[0]
    Y, U = simulate(plant, ctrl, pre, refs, Ts, steps)
    y_fel = columns(data, cols, "y", m)
    u_fel = columns(data, cols, "u", n_u)
    dy = float(np.max(np.abs(y_fel - Y)))
    du = float(np.max(np.abs(u_fel - U)))
    scale = float(np.max(np.abs(Y)))
    msg = "steps=%d max|y|=%.3g max|dy|=%.3g max|du|=%.3g" % (steps, scale, dy, du)
    if steps != int(round(HORIZON / Ts)):
        raise AssertionError("trace has %d rows, expected %d" % (steps, int(round(HORIZON / Ts))))
    if scale < 1e-3:
        raise AssertionError("the response is trivially small: " + msg)
    if dy > TOL or du > TOL:
        raise AssertionError("fel_sim and scipy differ: " + msg)
    return msg


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--junit", required=True)
    ap.add_argument("--fel-sim", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    suite = ET.Element("testsuite", name="scipy_crosscheck")
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, fn in [("Noguchi_3_3_Fig8_siso", case_fig8), ("Noguchi_3_4_2_car_rk4", case_car),
                         ("Noguchi_3_4_4_carts_mimo", case_carts)]:
            t0 = time.time()
            case = ET.SubElement(suite, "testcase", classname="ScipyCrossCheck", name=name)
            try:
                msg = fn(a.fel_sim, a.source, tmp)
                print("[ OK ] %s: %s" % (name, msg))
            except Exception as e:  # noqa: BLE001 - every failure is reported in the XML
                failures += 1
                f = ET.SubElement(case, "failure", message=str(e))
                f.text = traceback.format_exc()
                print("[ FAILED ] %s: %s" % (name, e))
            case.set("time", "%.3f" % (time.time() - t0))
    suite.set("tests", str(len(suite)))
    suite.set("failures", str(failures))
    suite.set("errors", "0")  # catkin's result checker requires the attribute
    suite.set("skipped", "0")
    os.makedirs(os.path.dirname(os.path.abspath(a.junit)), exist_ok=True)
    ET.ElementTree(suite).write(a.junit, encoding="utf-8", xml_declaration=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
