#!/usr/bin/env python3
"""Figures like the theses' from a fel_sim trace.csv (or a CSV exported from a bag by
bag_to_csv.py), as PNG files:

  tracking.png        r, w, y; the error e; the control inputs u_fb, u_ff, u
  parameters.png      the learned parameters theta(t) (trace columns theta_l: fel_sim run
                      --theta, bag_to_csv.py --theta), with the true values Theta_0 dashed
                      (from `fel_sim true-params` of the experiment) where the law has them
  car_trajectory.png  model car: the travelled path x2-x1 over the lane r(x2 = v t), a mark
                      every 0.25 s (Noguchi Figs. 21, 26, ...)
  car_heading.png     model car: the heading x0(t) and the steering u(t) with the +-pi/6 band
                      of the linear range (Noguchi Sec. 3.4.2)
  comparison.png      --compare: the tracking error w - y and y(t) of several runs on the same axes
                      (conventional vs proposed, online vs offline vs integrated)
  sweep_<name>.png    --sweep TABLE.csv: a fel_sim sweep table (Morita Tables 6.1-6.4 layout)
                      as a heat map

The experiment (plant type, car speed v, true values) is read from --experiment (a YAML or a
summary.json), else from summary.json beside the trace, when there is one. figures.json in the
output directory lists each figure written with the labels of its curves.

usage: plot_trace.py TRACE.csv [--out DIR] [--title T] [--deg] [--experiment FILE]
                     [--compare TRACE2.csv ...] [--labels A,B,...] [--fel-sim PATH] [--only LIST]
       plot_trace.py --sweep TABLE.csv [--out DIR]
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{path}: empty trace")
    head, data = rows[0], rows[1:]
    cols = {h: [] for h in head}
    for r in data:
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(math.nan)
    if "t" not in cols:
        sys.exit(f"{path}: no column t (not a trace)")
    return cols


def group(cols, prefix):
    return sorted([c for c in cols if c.startswith(prefix + "_") and c[len(prefix) + 1:].isdigit()],
                  key=lambda c: int(c.rsplit("_", 1)[1]))


def load_experiment(path):
    """(config dict, path of a YAML/JSON file fel_sim can read) of an experiment or summary."""
    if path.endswith(".json"):
        with open(path) as f:
            j = json.load(f)
        cfg = j.get("config", j)
        fd, tmp = tempfile.mkstemp(prefix="fel_plot_", suffix=".json")
        with os.fdopen(fd, "w") as f:
            json.dump(cfg, f)
        return cfg, tmp
    import yaml
    with open(path) as f:
        return yaml.safe_load(f), path


def true_values(fel_sim, exp_file, law):
    """{theta column index: true value} of `law` from `fel_sim true-params` (row r, column c of
    Theta_0 is trace column theta_{c * rows + r}: Eigen's column-major order)."""
    if not fel_sim or not law:
        return {}
    try:
        out = subprocess.run([fel_sim, "true-params", exp_file, "--law", law], capture_output=True, text=True,
                             timeout=120, cwd=ROOT)
    except (OSError, subprocess.SubprocessError):
        return {}
    rows = [l for l in out.stdout.splitlines() if re.match(r"\s+row \d+:", l)]
    vals = [[float(v) for v in re.findall(r"=(\S+)", l)] for l in rows]
    if not vals:
        return {}
    n = len(vals)
    return {c * n + r: v for r, row in enumerate(vals) for c, v in enumerate(row)}


MANIFEST = {}


def save(fig, out, name, written):
    p = os.path.join(out, name)
    MANIFEST[name] = [l.get_label() for ax in fig.axes for l in ax.get_lines() if not l.get_label().startswith("_")]
    fig.tight_layout()
    fig.savefig(p, dpi=110)
    plt.close(fig)
    written.append(p)


def tracking(cols, title, k, unit, out, written):
    t = cols["t"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for c in group(cols, "w"):
        axes[0].plot(t, [v * k for v in cols[c]], "--", label=c)
    for c in group(cols, "y"):
        axes[0].plot(t, [v * k for v in cols[c]], label=c)
    axes[0].set_ylabel("w, y" + unit)
    axes[0].legend(loc="upper right", fontsize=8)
    for c in group(cols, "e"):
        axes[1].plot(t, [v * k for v in cols[c]], label=c)
    axes[1].set_ylabel("e" + unit)
    axes[1].legend(loc="upper right", fontsize=8)
    for name in ("u_fb", "u_ff", "u"):
        for c in group(cols, name):
            axes[2].plot(t, cols[c], label=c, lw=0.8)
    axes[2].set_ylabel("u")
    axes[2].set_xlabel("t [s]")
    axes[2].legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    save(fig, out, "tracking.png", written)


def parameters(cols, title, truth, out, written):
    th = group(cols, "theta")
    if not th:
        return
    t = cols["t"]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for i, c in enumerate(th):
        line, = ax.plot(t, cols[c], lw=1.0, label=c)
        if i in truth:
            ax.axhline(truth[i], ls="--", lw=0.9, color=line.get_color(), label=c + " true")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("theta")
    if len(th) <= 12:
        ax.legend(handles=[l for l in ax.get_lines() if not l.get_label().endswith(" true")], loc="upper right",
                  fontsize=7, ncol=2)
    ax.set_title(title + ": learned parameters" + (" (dashed: true values)" if truth else ""))
    save(fig, out, "parameters.png", written)


def car(cols, cfg, title, out, written):
    if not all(c in cols for c in ("x_0", "x_1", "x_2")):
        return
    plant = cfg.get("plant", {}) if cfg else {}
    v = float(plant.get("v", 1.5))
    t, x0, x1, x2 = cols["t"], cols["x_0"], cols["x_1"], cols["x_2"]
    fig, ax = plt.subplots(figsize=(10, 3.6))
    ax.plot([v * s for s in t], cols.get("r_0", [math.nan] * len(t)), color="tab:green", lw=1.2, label="lane r(x2), x2 = v t")
    if "w_0" in cols:
        ax.plot([v * s for s in t], cols["w_0"], "k--", lw=0.8, label="w = W r (what the loop tracks)")
    ax.plot(x2, x1, color="tab:blue", lw=1.0, label="car x1(x2)")
    dt = t[1] - t[0] if len(t) > 1 else 1.0
    every = max(1, int(round(0.25 / dt)))
    ax.plot(x2[::every], x1[::every], ".", ms=3, color="navy", label="every 0.25 s")
    ax.set_xlabel("x2 (forward) [m]")
    ax.set_ylabel("x1 (lateral) [m]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title + ": trajectory")
    save(fig, out, "car_trajectory.png", written)
    band = math.pi / 6
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for ax, y, name in ((axes[0], x0, "x0 (heading) [rad]"), (axes[1], cols.get("u_0", []), "u (steering) [rad]")):
        ax.plot(t[:len(y)], y, lw=0.9)
        ax.axhspan(-band, band, color="tab:green", alpha=0.08)
        for s in (-band, band):
            ax.axhline(s, ls="--", lw=0.8, color="tab:green")
        ax.set_ylabel(name)
    axes[0].set_title(title + ": heading and steering (band: |.| < pi/6, the linear range)")
    axes[1].set_xlabel("t [s]")
    save(fig, out, "car_heading.png", written)


def comparison(traces, labels, title, k, unit, out, written):
    """The tracking error w - y (for VFEL the virtual error, whose e is w~ - y) and y of each run."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for (path, cols), label in zip(traces, labels):
        for cw, cy in zip(group(cols, "w"), group(cols, "y")):
            i = cy.rsplit("_", 1)[1]
            axes[0].plot(cols["t"], [(a - b) * k for a, b in zip(cols[cw], cols[cy])], lw=0.8,
                         label=f"{label}: w_{i} - y_{i}")
        for c in group(cols, "y"):
            axes[1].plot(cols["t"], [v * k for v in cols[c]], lw=0.8, label=f"{label}: {c}")
    first = traces[0][1]
    for c in group(first, "w"):
        axes[1].plot(first["t"], [v * k for v in first[c]], "k--", lw=0.8, label=c)
    axes[0].set_ylabel("w - y" + unit)
    axes[1].set_ylabel("y" + unit)
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.legend(loc="upper right", fontsize=7)
    axes[0].set_title(title + ": " + " vs ".join(labels))
    save(fig, out, "comparison.png", written)


def sweep(path, out, written):
    with open(path, newline="") as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    comment = [l[1:].strip() for l in open(path) if l.startswith("#")]
    rows = list(csv.reader(lines))
    head = rows[0]
    ys = [float(v) for v in head[1:]]
    xs = [float(r[0]) for r in rows[1:]]
    z = [[float(v) for v in r[1:]] for r in rows[1:]]
    fig, ax = plt.subplots(figsize=(7, 5))
    flat = [v for r in z for v in r if math.isfinite(v)]
    norm = None
    if flat and min(flat) > 0 and max(flat) / min(flat) > 100:  # spans decades: a log scale
        from matplotlib.colors import LogNorm
        norm = LogNorm(vmin=min(flat), vmax=max(flat))
    im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis", norm=norm)
    ax.set_xticks(range(len(ys)), [f"{v:g}" for v in ys])
    ax.set_yticks(range(len(xs)), [f"{v:g}" for v in xs])
    m = re.search(r"columns?:\s*([^;.]+)", " ".join(comment))
    ax.set_xlabel(m.group(1).strip() if m else "columns")
    ax.set_ylabel(head[0])
    for i, r in enumerate(z):
        for j, v in enumerate(r):
            ax.text(j, i, f"{v:.3g}", ha="center", va="center", fontsize=6, color="w")
    fig.colorbar(im, ax=ax)
    ax.set_title((comment[0][:80] if comment else os.path.basename(path)), fontsize=8)
    save(fig, out, "sweep_" + os.path.splitext(os.path.basename(path))[0] + ".png", written)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trace", nargs="?")
    ap.add_argument("--out", default=None, help="output directory (default: beside the trace)")
    ap.add_argument("--title", default=None)
    ap.add_argument("--deg", action="store_true", help="show output-side signals in degrees")
    ap.add_argument("--experiment", default=None, help="experiment YAML or summary.json (default: summary.json beside the trace)")
    ap.add_argument("--compare", nargs="+", default=[], help="more traces: comparison.png of all on the same axes")
    ap.add_argument("--labels", default=None, help="comma-separated labels of the trace and the --compare traces")
    ap.add_argument("--sweep", nargs="+", default=[], help="fel_sim sweep tables: a heat map each")
    ap.add_argument("--fel-sim", default=os.path.join(ROOT, "build", "fel_sim"), help="for the true values")
    ap.add_argument("--only", default=None, help="comma-separated: tracking, parameters, car, comparison (default: all that apply)")
    a = ap.parse_args()
    if not a.trace and not a.sweep:
        ap.error("give a trace or --sweep TABLE.csv")
    out = a.out or (os.path.dirname(os.path.abspath(a.trace)) if a.trace else os.path.dirname(os.path.abspath(a.sweep[0])))
    os.makedirs(out, exist_ok=True)
    written = []
    for s in a.sweep:
        sweep(s, out, written)
    if a.trace:
        cols = read(a.trace)
        k = 180.0 / math.pi if a.deg else 1.0
        unit = " [deg]" if a.deg else ""
        title = a.title or os.path.basename(os.path.dirname(os.path.abspath(a.trace)))
        exp = a.experiment
        beside = os.path.join(os.path.dirname(os.path.abspath(a.trace)), "summary.json")
        if exp is None and os.path.exists(beside):
            exp = beside
        cfg, exp_file = load_experiment(exp) if exp else ({}, None)
        law = ((cfg or {}).get("compensator") or {}).get("law")
        truth = true_values(a.fel_sim if os.path.exists(a.fel_sim) else None, exp_file, law) if exp_file else {}
        want = set(a.only.split(",")) if a.only else {"tracking", "parameters", "car", "comparison"}
        if "tracking" in want:
            tracking(cols, title, k, unit, out, written)
        if "parameters" in want:
            parameters(cols, title, truth, out, written)
        if "car" in want and ((cfg or {}).get("plant") or {}).get("type") == "model_car":
            car(cols, cfg, title, out, written)
        if a.compare and "comparison" in want:
            traces = [(a.trace, cols)] + [(p, read(p)) for p in a.compare]
            labels = a.labels.split(",") if a.labels else [os.path.basename(os.path.dirname(os.path.abspath(p)))
                                                           for p, _ in traces]
            if len(labels) != len(traces):
                sys.exit(f"--labels: {len(labels)} labels for {len(traces)} traces")
            comparison(traces, labels, title, k, unit, out, written)
    if written:
        path = os.path.join(out, "figures.json")
        old = {}
        if os.path.exists(path):
            with open(path) as f:
                old = json.load(f)
        old.update(MANIFEST)
        with open(path, "w") as f:
            json.dump(old, f, indent=1)
    for p in written:
        print(f"wrote {p}")


if __name__ == "__main__":
    main()
