#!/usr/bin/env python3
"""The comparison of doc/comparison.md (scripts/compare.py on config/comparison.yaml): the
command reproduces the committed table from the experiment files, and each experiment's
headline claim holds with its measured ratio. One run of the whole comparison without the cost
runs (about 3 min on 2 cores); the cost columns are measured on the machine and not compared."""
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("comparison", a.junit)
tmp = tempfile.mkdtemp(prefix="fel_compare_", dir=os.environ.get("FEL_TEST_TMP"))
script = os.path.join(a.source, "scripts", "compare.py")
doc = os.path.join(a.source, "doc", "comparison.md")
BEGIN = "<!-- BEGIN comparison table (scripts/compare.py) -->"
END = "<!-- END comparison table -->"
COST_COLUMNS = 2  # the last two columns of the main table: cost per step, cost / FB only

run = subprocess.run([sys.executable, script, "--fel-sim", a.fel_sim, "--out", tmp, "--no-timing",
                      "--jobs", "2"], capture_output=True, text=True, timeout=3000, cwd=a.source)
R = json.load(open(os.path.join(tmp, "results.json"))) if run.returncode == 0 else None


def entry(ex, en):
    return R[ex]["entries"][en]


def rows(text):
    """Table rows as lists of cells (markdown, '|' inside cells escaped as '\\|')."""
    out = []
    for line in text.splitlines():
        if line.startswith("|") and not line.startswith("|---"):
            out.append([c.strip() for c in line.replace("\\|", "¦").strip("|").split("|")])
    return out


def same(c1, c2):
    if c1 == c2:
        return True
    try:  # a 3-digit number whose last digit flips on another compiler: 1 % at most
        x, y = float(c1), float(c2)
        return abs(x - y) <= 0.01 * max(abs(x), abs(y))
    except ValueError:
        return False


with s.case("command_runs"):
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-4000:]
    assert os.path.exists(os.path.join(tmp, "table.md"))

with s.case("reproduces_the_committed_table"):
    assert R is not None, "the comparison did not run"
    page = open(doc).read()
    assert BEGIN in page and END in page, "doc/comparison.md lost its table markers"
    committed = rows(page.split(BEGIN, 1)[1].split(END, 1)[0])
    fresh = rows(open(os.path.join(tmp, "table.md")).read())
    assert len(committed) == len(fresh), f"{len(committed)} committed rows, {len(fresh)} now"
    bad = []
    for rc, rf in zip(committed, fresh):
        n = len(rc) - COST_COLUMNS if len(rc) == 10 else len(rc)  # the lane table has no cost
        if len(rc) != len(rf) or not all(same(x, y) for x, y in zip(rc[:n], rf[:n])):
            bad.append(f"committed {rc[:n]}\n      now {rf[:n]}")
    assert not bad, "rows differ (regenerate: python3 scripts/compare.py --doc doc/comparison.md):\n" \
        + "\n".join(bad)

# Item 1: the forgetting gain (Noguchi eq. (74), never simulated in the thesis) on drifting plants.
with s.case("servo_J_L_step_forgetting_reconverges_variable_does_not"):
    v, f = entry("servo", "pfi_variable"), entry("servo", "pfi_forgetting")
    # both reach 10 % of the FB-only error before the step
    assert v["t10"][0] is not None and f["t10"][0] is not None, (v["t10"], f["t10"])
    # after J_L x10: forgetting back under 10 % within 5 s, the variable gain not in 15 s
    assert f["t10"][1] is not None and f["t10"][1] <= 5.0, f["t10"]
    assert v["t10"][1] is None, v["t10"]
    ratio = v["final"] / f["final"]
    print(f"servo: final error variable / forgetting = {ratio:.1f}")
    assert ratio > 20, ratio  # measured 68

with s.case("carts_k_step_forgetting_reconverges_fixed_and_variable_do_not"):
    fx, v, f = (entry("carts", k) for k in ("pfi_fixed", "pfi_variable", "pfi_forgetting"))
    assert f["t10"][1] is not None and f["t10"][1] <= 80.0, f["t10"]
    assert fx["t10"][1] is None and v["t10"][1] is None, (fx["t10"], v["t10"])
    ratio = v["final"] / f["final"]
    print(f"carts: final error variable / forgetting = {ratio:.1f}, fixed / forgetting = "
          f"{fx['final'] / f['final']:.1f}")
    assert ratio > 20, ratio  # measured 56
    # the variable gain before the change is as good as the forgetting gain (within 2x):
    # forgetting costs nothing while the plant holds still
    k_before = int(160 / R["carts"]["window"]) - 1
    assert f["window_rms"][k_before] < 2 * v["window_rms"][k_before], \
        (f["window_rms"][k_before], v["window_rms"][k_before])

with s.case("servo_winding_heating_variable_gain_drifts_forgetting_holds"):
    v, f = entry("servo_heat", "pfi_variable"), entry("servo_heat", "pfi_forgetting")
    k_before = 14  # window [14, 15) s
    drift_v = v["final"] / v["window_rms"][k_before]
    drift_f = f["final"] / f["window_rms"][k_before]
    print(f"servo heating: final / before the drift: variable {drift_v:.2f}, forgetting {drift_f:.2f}")
    assert drift_v > 1.4 and abs(drift_f - 1) < 0.1, (drift_v, drift_f)  # measured 1.7, 1.01
    assert v["final_ratio"] < 0.1 and f["final_ratio"] < 0.1  # a small drift: both stay under 10 %

with s.case("lambda_trades_reconvergence_speed_against_the_error_floor"):
    lam = {0.1: "pfi_lambda_0p1", 0.3: "pfi_lambda_0p3", 1.0: "pfi_forgetting",
           3.0: "pfi_lambda_3", 10.0: "pfi_lambda_10"}
    fin = {l: entry("servo", k)["final"] for l, k in lam.items()}
    print("servo: final error by lambda " + ", ".join(f"{l:g}: {x:.3g}" for l, x in fin.items()))
    best = min(fin, key=fin.get)
    assert best == 1.0, fin
    # too small: slower re-convergence after the step; too large: a higher floor before it
    t_after = {l: entry("servo", k)["t10"][1] for l, k in lam.items()}
    assert t_after[0.1] is not None and t_after[1.0] is not None and t_after[0.1] > 2 * t_after[1.0], t_after
    k_before = 14  # window [14, 15) s
    floor = {l: entry("servo", k)["window_rms"][k_before] for l, k in lam.items()}
    assert floor[3.0] > 3 * floor[1.0] and floor[10.0] > 3 * floor[1.0], floor

# Item 3: both families on the same plants.
with s.case("servo_after_the_step_only_forgetting_and_nn_online_integrated_hold_10_percent"):
    ok = sorted(k for k, r in R["servo"]["entries"].items()
                if r["law"] != "fb_only" and not r["diverged"] and r["final_ratio"] <= 0.1
                and r["t10"][1] is not None)
    print("servo: under 10 % of FB only at the end:", ok)
    for k in ("pfi_forgetting", "nn_integrated", "nn_online"):
        assert k in ok, ok
    for k in ("pit_fel", "pfi_fixed", "pfi_variable", "vfel_variable", "nn_offline"):
        assert k not in ok, ok
    # the linear law with forgetting ends an order of magnitude below the best NN law
    assert entry("servo", "pfi_forgetting")["final"] * 5 < entry("servo", "nn_integrated")["final"]

with s.case("random_plant_every_law_reaches_10_percent_pit_fel_lowest"):
    ent = {k: r for k, r in R["random"]["entries"].items() if r["law"] != "fb_only"}
    for k, r in ent.items():
        assert not r["diverged"] and r["t10"][0] is not None and r["final_ratio"] < 0.02, (k, r["t10"], r["final_ratio"])
    best = min(ent, key=lambda k: ent[k]["final"])
    assert best == "pit_fel", {k: r["final"] for k, r in ent.items()}
    # the NN laws need 40 parameters where the linear laws need 7
    assert all(ent[k]["params"] == 7 for k in ("pit_fel", "pfi_variable", "vfel_variable"))
    assert all(ent[k]["params"] == 40 for k in ("nn_online", "nn_offline", "nn_integrated"))

with s.case("two_link_linear_feedforward_does_not_reach_10_percent"):
    ent = {k: r for k, r in R["two_link"]["entries"].items() if r["law"] in ("pit_fel", "pit_fel_improved", "vfel")}
    assert ent["pit_fel"]["diverged"] is False
    for k, r in ent.items():
        assert r["t10"][0] is None and 0.15 < r["final_ratio"] < 0.7, (k, r["final_ratio"])

# The per-joint NN laws on the arm (one copy of Morita's single-channel law per joint).
with s.case("two_link_per_joint_nn_against_the_linear_laws"):
    e = R["two_link"]["entries"]
    lin = min(e[k]["final_ratio"] for k in ("pit_fel", "pfi_variable", "vfel_variable"))
    nn = {k: e[k]["final_ratio"] for k in ("nn_online_c1", "nn_online", "nn_offline", "nn_integrated")}
    print(f"arm: best linear law {lin:.3f} of FB only; per-joint NN " +
          ", ".join(f"{k} {v:.3f}" for k, v in nn.items()))
    for k in nn:
        assert not e[k]["diverged"], k
    # the per-joint NN laws need 2 x 40 parameters
    assert all(e[k]["params"] == 80 for k in nn), {k: e[k]["params"] for k in nn}
    # the integrated law (N_eps = 10 updates while |e| > eps) is the only entry on the arm that
    # ends well below the best linear law (measured 0.139 against 0.306); online ties with it
    # (0.312), and Morita's output bound is not what limits it (0.307 with |u_ff| < 1)
    assert nn["nn_integrated"] < 0.7 * lin, (nn["nn_integrated"], lin)
    assert 0.7 * lin < nn["nn_online"] < 1.3 * lin and abs(nn["nn_online_c1"] - nn["nn_online"]) < 0.1 * lin, nn
    assert nn["nn_offline"] > nn["nn_online"], nn  # frozen after one run: worse than learning on

# Item 3 (b): the NN laws' 20 % floor on the two-inertia motor side is the bound |u_ff| < 1 of
# Morita's bipolar output; with u_ff = 2 z the same law goes under 10 %.
with s.case("two_inertia_motor_nn_floor_is_the_output_bound"):
    e = R["ti_motor"]["entries"]
    c1, c2 = e["nn_online"]["final_ratio"], e["nn_online_c2"]["final_ratio"]
    print(f"two-inertia motor side: NN online {c1:.3f} of FB only, with output_scale 2 {c2:.3f}")
    assert c1 > 0.1 and c2 < 0.1 and c2 * 4 < c1, (c1, c2)

# Item 3 (a): VFEL on the servo gets worse with sigma because the foh regressor misses the
# loop's half-sample delay; with regressor_hold zoh it learns, and a large sigma is good.
with s.case("servo_vfel_with_a_zoh_regressor_learns"):
    e = R["servo"]["entries"]
    z, f2, f4 = e["vfel_zoh_1e6"], e["vfel_variable"], e["vfel_variable_1e4"]
    print(f"servo VFEL final / FB only: foh sigma 1e2 {f2['final_ratio']:.3g}, 1e4 {f4['final_ratio']:.3g}; "
          f"zoh sigma 1e6 {z['final_ratio']:.3g}")
    k = 14  # window [14, 15) s, before the J_L step (after it the variable gain cannot re-adapt)
    fb = e["fb_w"]["window_rms"][k]
    before = {n: r["window_rms"][k] / fb for n, r in (("foh 1e2", f2), ("foh 1e4", f4), ("zoh 1e6", z))}
    print("  before the step / FB only:", before)
    assert before["foh 1e4"] > 5 and before["zoh 1e6"] < 0.01 and before["zoh 1e6"] * 50 < before["foh 1e2"], before
    assert z["t10"][0] is not None and f2["t10"][0] is None, (z["t10"], f2["t10"])

# Item 1 with sensor noise: the lambda sweeps with plant.measurement_noise.
with s.case("lambda_sweep_with_sensor_noise"):
    def sweep(ex):
        return {r["lambda"]: r for r in R[ex]["entries"].values() if r["lambda"] is not None}
    sv, sn, cv, cn = sweep("servo"), sweep("servo_noise"), sweep("carts"), sweep("carts_noise")
    for name, sw in (("servo", sn), ("carts", cn)):
        print(f"{name} with noise: lambda -> floor, t10 after, jitter: " + ", ".join(
            f"{l:g}: {r['floor']:.3g}, {r['t10'][1]}, {r['jitter']:.2g}" for l, r in sorted(sw.items())))
    # servo: the re-convergence time after the step falls with lambda (15, 6, 3, 2, 2 s) ...
    t = [sn[l]["t10"][1] for l in sorted(sn)]
    assert all(x is not None for x in t) and all(a >= b for a, b in zip(t, t[1:])) and t[0] >= 5 * t[-1], t
    # ... while the floor before it is the noise the feedback loop passes to y, the same for
    # every lambda (within 2 %) and 100x the noise-free floor (5.0e-5 against 4.8e-7 rad)
    fl = [sn[l]["floor"] for l in sorted(sn)]
    assert max(fl) < 1.02 * min(fl), fl
    assert sn[1.0]["floor"] > 30 * sv[1.0]["floor"], (sn[1.0]["floor"], sv[1.0]["floor"])
    assert sn[1.0]["jitter"] > 1e3 * sv[1.0]["jitter"], (sn[1.0]["jitter"], sv[1.0]["jitter"])
    # carts: re-convergence falls with lambda (never, 100, 40, 40, 20, 20 s), the floor and the
    # jitter of Theta rise with it: lambda = 3 sits 37x above lambda = 0.3 (4.5e-3 against 1.2e-4 m)
    assert cn[0.01]["t10"][1] is None and cn[0.03]["t10"][1] > cn[0.1]["t10"][1] > cn[1.0]["t10"][1], \
        {l: r["t10"][1] for l, r in cn.items()}
    assert cn[3.0]["floor"] > 10 * cn[0.3]["floor"] and cn[3.0]["jitter"] > 10 * cn[0.1]["jitter"], \
        (cn[3.0]["floor"], cn[0.3]["floor"], cn[3.0]["jitter"], cn[0.1]["jitter"])
    # the noise lowers the carts' floor at lambda = 0.1 (1.2e-4 against 9.2e-4 m without noise)
    assert cn[0.1]["floor"] * 3 < cv[0.1]["floor"], (cn[0.1]["floor"], cv[0.1]["floor"])

# Item 2: the two-inertia system (a plant neither thesis tried) and the nonlinear model car.
with s.case("two_inertia_motor_side_linear_laws_reach_10_percent_nn_laws_do_not"):
    e = R["ti_motor"]["entries"]
    for k in ("pfi_variable", "vfel_variable"):
        assert e[k]["t10"][0] is not None and e[k]["final_ratio"] < 0.1, (k, e[k]["final_ratio"])
    assert e["pfi_variable"]["t10"][0] < e["vfel_variable"]["t10"][0], \
        (e["pfi_variable"]["t10"], e["vfel_variable"]["t10"])
    for k in ("nn_online", "nn_offline", "nn_integrated"):
        assert e[k]["t10"][0] is None and 0.1 < e[k]["final_ratio"] < 0.5, (k, e[k]["final_ratio"])
    assert e["pit_fel"]["final_ratio"] > 0.5, e["pit_fel"]["final_ratio"]

with s.case("two_inertia_load_side_only_vfel_learns_improved_pit_fel_diverges"):
    e = R["ti_load"]["entries"]
    assert e["pfi_variable"]["diverged"], "improved PIT-FEL was expected to diverge on the load side"
    assert not e["vfel_variable"]["diverged"] and e["vfel_variable"]["final_ratio"] < 0.15, \
        e["vfel_variable"]["final_ratio"]
    for k in ("pit_fel", "nn_online", "nn_offline", "nn_integrated"):
        assert not e[k]["diverged"] and e[k]["final_ratio"] > 0.5, (k, e[k]["final_ratio"])

# The nonlinear model car under the law learned on the linear model.
with s.case("car_keeps_heading_within_pi_over_6_up_to_0p64_m_not_beyond"):
    ent = sorted((r for r in R["car"]["entries"].values() if r["amplitude"]),
                 key=lambda r: r["amplitude"])
    keep = [r["amplitude"] for r in ent if r["keeps_x0"]]
    lose = [r["amplitude"] for r in ent if not r["keeps_x0"]]
    assert keep and lose and max(keep) < min(lose), (keep, lose)
    assert max(keep) == 0.64 and min(lose) == 0.66, (keep, lose)
    # independent check: with y close to w the heading is x0 = asin(w'/v) (eq. (39)); w'max =
    # A omega / |L(j omega)| for the lane's sine through L = 0.04 s^2 + 0.4 s + 1
    om, v = 2 * math.pi / 5, 1.5
    gain = abs(complex(1 - 0.04 * om * om, 0.4 * om))
    for r in ent:
        arg = r["amplitude"] * om / gain / v
        if r["amplitude"] <= 0.7:  # beyond, y no longer follows w closely (measured: -3.7 % at 0.8)
            pred = math.asin(arg)
            assert abs(r["max_abs_x0"] - pred) < 0.03 * pred, (r["amplitude"], r["max_abs_x0"], pred)

with s.case("bad_spec_names_the_key"):
    bad = os.path.join(tmp, "bad.yaml")
    with open(bad, "w") as f:
        f.write("experiments:\n  - {id: x, file: config/experiments/compare_two_link.yaml, plant: p, entries: []}\n")
    r = subprocess.run([sys.executable, script, bad, "--fel-sim", a.fel_sim, "--out", tmp],
                       capture_output=True, text=True, timeout=60, cwd=a.source)
    assert r.returncode != 0 and "experiments[0].window" in r.stderr, (r.returncode, r.stderr)

sys.exit(s.finish())
