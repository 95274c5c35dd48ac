#!/usr/bin/env python3
"""Independent check of the Sec. 5.5.2 non-reproduction (Noguchi 2011, Figs. 85-86): why the
Ch. 4 law (improved PIT-FEL, variable gain sigma = 200, f = s + 3) and its Block B test loop
(Fig. 82) do not diverge in our runs, where the thesis shows both diverging.

Block B is the FB loop with only the loop G(t): u2 = K (w - y2) + G xi_g2,
xi_g2' = A_f xi_g2 + B_f u2, y2 = P u2 (A_f = -3 I, B_f = I, K = 0.5 I). For a frozen G its
state matrix is [[A - K B C, B G], [-K C, A_f + G]] with (A, B, C) a realization of P built
here with numpy from the experiment file's transfer matrix (independently of fel_sim). The check:
  1. with the tied G = I_2 (x) G^ (Sec. 4.2), the frozen Block B is unstable exactly for G^
     above a bound g* (computed here, by bisection on the largest real part of the eigenvalues);
  2. with g_structure: tied (the default), fel_sim's learned G(t) (trace with --theta, every
     0.1 s, 100 s) keeps the structure (off-diagonal 0, equal diagonal), max G^(t) < g*, and the
     frozen Block B is stable at every recorded time. So the learned G never enters the region
     where the G loop destabilizes the loop; the thesis's divergence needs G^(t) > g* on the way,
     which depends on its unstated choices (ell, Theta(0), the integrator).
  3. with g_structure: full the run stays bounded too; how long the frozen Block B is unstable
     on the way (a transient of under a second) is reported, not asserted.

Usage: test_block_b_stability.py --junit OUT.xml --fel-sim PATH --source DIR
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
import traceback
import xml.etree.ElementTree as ET

import numpy as np
import yaml

FILE = "noguchi_5_5_2.yaml"


def plant_realization(tf):
    """Per-column controllable canonical realization of a strictly proper transfer matrix."""
    m_out, m_in = len(tf), len(tf[0])
    blocks = []
    for j in range(m_in):
        den = np.array(tf[0][j]["den"], float)
        for i in range(m_out):
            assert np.allclose(np.array(tf[i][j]["den"], float), den), "column with different denominators"
        den = den / den[0]
        n = len(den) - 1
        Ac = np.zeros((n, n))
        Ac[:-1, 1:] = np.eye(n - 1)
        Ac[-1, :] = -den[1:][::-1]
        Cj = np.zeros((m_out, n))
        for i in range(m_out):
            num = np.array(tf[i][j]["num"], float) / tf[i][j]["den"][0]
            assert len(num) <= n, "not strictly proper"
            Cj[i, :len(num)] = num[::-1]
        blocks.append((Ac, Cj))
    N = sum(b[0].shape[0] for b in blocks)
    A = np.zeros((N, N)); B = np.zeros((N, m_in)); C = np.zeros((m_out, N))
    o = 0
    for j, (Ac, Cj) in enumerate(blocks):
        n = Ac.shape[0]
        A[o:o + n, o:o + n] = Ac
        B[o + n - 1, j] = 1.0
        C[:, o:o + n] = Cj
        o += n
    return A, B, C


def check_realization(tf, A, B, C):
    for s in (0.3j, 1.7 + 0.4j, 5j):
        P = np.array([[np.polyval(e["num"], s) / np.polyval(e["den"], s) for e in row] for row in tf])
        P2 = C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B)
        assert np.abs(P - P2).max() < 1e-10, "realization error %g" % np.abs(P - P2).max()


def block_b_matrix(A, B, C, K, a, G):
    m = G.shape[0]
    return np.block([[A - K * B @ C, B @ G], [-K * C, -a * np.eye(m) + G]])


def max_re(M):
    return float(np.max(np.linalg.eigvals(M).real))


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d):\n%s" % (" ".join(cmd), p.returncode, p.stdout))


def learned_g(fel_sim, source, tmp, structure, m, c0):
    out = os.path.join(tmp, "b_" + structure)
    run([fel_sim, "run", os.path.join(source, "config", "experiments", FILE), "--out", out, "--quiet", "--theta",
         "--decimation", "100", "--set", "compensator.law=pit_fel_improved",
         "--set", "compensator.laws.pit_fel_improved.g_structure=" + structure])
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "trace.csv")) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    th = [i for i, h in enumerate(head) if h.startswith("theta_")]
    fs = summary["final_status"]["theta"]
    k = fs["cols"]
    assert fs["rows"] == m and len(th) == m * k
    final = np.array(fs["data"], float).reshape(m, k)  # summary.json: row-major
    # trace.csv's theta_l are Theta's entries column by column (Eigen's storage order); the
    # last recorded row (0.1 s before the end) must be close to the final Theta of summary.json.
    unpack = lambda r: np.array([float(r[i]) for i in th]).reshape(k, m).T
    d = np.abs(unpack(rows[-1]) - final).max()
    assert d <= 1e-2 * max(1.0, np.abs(final).max()), \
        "trace.csv theta layout: last row %s is not the final Theta %s" % (unpack(rows[-1]), final)
    Gs = [(float(r[0]), unpack(r)[:, c0:c0 + m]) for r in rows[1:]]
    return summary, Gs


def case(fel_sim, source, tmp):
    with open(os.path.join(source, "config", "experiments", FILE)) as f:
        ex = yaml.safe_load(f)
    tf = ex["plant"]["tf"]
    K = float(ex["feedback_controller"]["K"])
    fpoly = ex["compensator"]["laws"]["pit_fel_improved"]["f"]
    assert len(fpoly) == 2, "nu = 1 expected"
    a = float(fpoly[1])
    m = len(tf)
    A, B, C = plant_realization(tf)
    check_realization(tf, A, B, C)
    # 1. The tied bound g*: stable at G^ = 0 (the FB loop), unstable at large G^.
    f = lambda g: max_re(block_b_matrix(A, B, C, K, a, g * np.eye(m)))
    assert f(0.0) < 0, "FB-only Block B unstable"
    lo, hi = 0.0, 100.0
    assert f(hi) > 0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    gstar = lo
    # Stable for every G^ below g* (down to -100: a sampled scan).
    scan = np.linspace(-100.0, gstar - 1e-6, 2001)
    assert all(f(g) < 0 for g in scan), "Block B unstable for some G^ < g*"
    # 2. fel_sim's learned G(t). Columns of Theta: [xi_f (m nu + rho) | xi_g (m nu) | r (m)].
    rho = m  # both prefilters of degree 1
    c0 = m * 1 + rho
    msgs = ["g* = %.4f" % gstar]
    for structure in ("tied", "full"):
        summary, Gs = learned_g(fel_sim, source, tmp, structure, m, c0)
        assert not summary["diverged"], structure + ": diverged"
        res = [(t, max_re(block_b_matrix(A, B, C, K, a, G))) for t, G in Gs]
        worst = max(r for _, r in res)
        unstable = [t for t, r in res if r >= 0]
        msg = "%s: %d samples, largest Re(eig) of the frozen Block B %.4f" % (structure, len(Gs), worst)
        if unstable:
            msg += " (>= 0 on %d samples, t in [%.1f, %.1f] s)" % (len(unstable), unstable[0], unstable[-1])
        if structure == "tied":
            assert worst < 0, "tied: frozen Block B unstable at some recorded time (max Re %g)" % worst
            for t, G in Gs:
                assert abs(G[0, 1]) < 1e-12 and abs(G[1, 0]) < 1e-12 and abs(G[0, 0] - G[1, 1]) < 1e-12, \
                    "tied: G(%g) = %s is not I (x) G^" % (t, G)
            gmax = max(G[0, 0] for _, G in Gs)
            gmin = min(G[0, 0] for _, G in Gs)
            assert gmax < gstar
            msg += ", G^(t) in [%.4f, %.4f], final %.4f" % (gmin, gmax, Gs[-1][1][0, 0])
        else:
            msg += ", final G = %s" % np.array2string(Gs[-1][1], precision=4)
        msgs.append(msg)
    return "; ".join(msgs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--junit", required=True)
    ap.add_argument("--fel-sim", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    suite = ET.Element("testsuite", name="block_b_stability")
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        name = "Noguchi_5_5_2_LearnedGKeepsBlockBStable"
        t0 = time.time()
        tc = ET.SubElement(suite, "testcase", classname="BlockBStability", name=name)
        try:
            print("[ OK ] %s: %s" % (name, case(a.fel_sim, a.source, tmp)))
        except Exception as e:  # noqa: BLE001 - every failure is reported in the XML
            failures += 1
            fl = ET.SubElement(tc, "failure", message=str(e))
            fl.text = traceback.format_exc()
            print("[ FAILED ] %s: %s" % (name, e))
        tc.set("time", "%.3f" % (time.time() - t0))
    suite.set("tests", str(len(suite)))
    suite.set("failures", str(failures))
    suite.set("errors", "0")
    suite.set("skipped", "0")
    os.makedirs(os.path.dirname(os.path.abspath(a.junit)), exist_ok=True)
    ET.ElementTree(suite).write(a.junit, encoding="utf-8", xml_declaration=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
