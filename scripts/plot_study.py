#!/usr/bin/env python3
"""PNG figures of a random-search study from its result CSV (fel_sim random-search --out, or
fel_sim merge --out): histograms of the final RMS and of the L2 norm of the error per method
(successes and failures stacked), and the failure rate per plant feature (the classes of the
open-loop poles, and quantile bins of the zero, of b1/a2 and of the fastest pole of the loop
with K_fb, the bins the report uses) for every method, with 95 % Wilson intervals.

usage: plot_study.py RESULTS.csv [--out DIR] [--bins 5] [--title TITLE]
writes DIR/hist_final_rms.png, DIR/hist_l2.png, DIR/failures_by_feature.png (DIR: the CSV's)
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

Z95 = 1.959963984540054
POLES = ["stable_real", "stable_complex", "unstable_real", "unstable_complex"]
FEATURES = [("zero", "zero -b0/b1 [rad/s]"), ("b1_over_a2", "high-frequency gain b1/a2"),
            ("loop_pole", "fastest loop pole |s| with K_fb [rad/s]")]
CAUSES = [("ok", "succeeded", "tab:green"), ("not_converged", "not converged", "tab:orange"),
          ("blew_up", "blew up", "tab:purple"), ("diverged", "diverged", "tab:red")]


def wilson(k, n, z=Z95):
    """The Wilson score interval of k/n (as core/studies/statistics.cpp)."""
    if n == 0:
        return 0.0, 1.0
    p, z2 = k / n, z * z
    d = 1 + z2 / n
    c = (p + z2 / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / d
    return (0.0 if k == 0 else max(0.0, c - h)), (1.0 if k == n else min(1.0, c + h))


def quantile_edges(values, bins):
    """The bin edges of study::quantileEdges: values at ranks floor(q n / bins), no repeats."""
    v = sorted(values)
    edges = []
    for q in range(1, bins):
        if not v:
            break
        e = v[q * len(v) // bins]
        if e > v[0] and (not edges or e > edges[-1]):
            edges.append(e)
    return edges


def bin_of(edges, x):
    return sum(1 for e in edges if e <= x)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"index", "method", "cause", "final_rms", "l2_norm", "poles"} | {f for f, _ in FEATURES}
    if not rows or not need <= set(rows[0]):
        sys.exit(f"{path}: not a random-search result CSV (columns {sorted(need)} expected)")
    methods = []
    for r in rows:
        if r["method"] not in methods:
            methods.append(r["method"])
    return rows, methods


def log10s(rows, key):
    out = []
    for r in rows:
        x = float(r[key])
        out.append(math.log10(x) if math.isfinite(x) and x > 0 else None)
    return out


def histograms(rows, methods, key, label, path, title):
    fig, axes = plt.subplots(len(methods), 1, figsize=(7, 2.2 * len(methods) + 0.6), squeeze=False, sharex=True)
    vals = [v for v in log10s(rows, key) if v is not None]
    lo, hi = (min(vals), max(vals)) if vals else (-1, 1)
    edges = [lo + (hi - lo + 1e-9) * i / 40 for i in range(41)]
    for ax, m in zip(axes[:, 0], methods):
        mine = [r for r in rows if r["method"] == m]
        data, names, colours = [], [], []
        for cause, name, colour in CAUSES:
            v = [x for x, r in zip(log10s(mine, key), mine) if r["cause"] == cause and x is not None]
            n_inf = sum(1 for x, r in zip(log10s(mine, key), mine) if r["cause"] == cause and x is None)
            data.append(v)
            names.append(f"{name} ({len(v)}" + (f" + {n_inf} not finite" if n_inf else "") + ")")
            colours.append(colour)
        ax.hist(data, bins=edges, stacked=True, color=colours, label=names)
        ax.set_ylabel(f"{m}\nruns")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(f"log10 {label}")
    fig.suptitle(title or f"{label} per run")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def failure_plot(rows, methods, bins, path, title):
    first = [r for r in rows if r["method"] == methods[0]]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    width = 0.8 / len(methods)

    def bars(ax, labels, groups):
        # groups[b] = plant numbers in bin b
        for j, m in enumerate(methods):
            fail = {int(r["index"]): r["cause"] != "ok" for r in rows if r["method"] == m}
            x, y, err_lo, err_hi = [], [], [], []
            for b, plants in enumerate(groups):
                k, n = sum(fail[p] for p in plants), len(plants)
                lo, hi = wilson(k, n)
                rate = k / n if n else 0.0
                x.append(b + (j - (len(methods) - 1) / 2) * width)
                y.append(100 * rate)
                err_lo.append(100 * (rate - lo))
                err_hi.append(100 * (hi - rate))
            ax.bar(x, y, width=width, yerr=[err_lo, err_hi], capsize=2, label=m)
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(labels, fontsize=7, rotation=20)
        ax.set_ylabel("failed runs [%]")
        ax.set_ylim(0, 100)
        ax.grid(axis="y", alpha=0.3)

    present = [c for c in POLES if any(r["poles"] == c for r in first)]
    groups = [[int(r["index"]) for r in first if r["poles"] == c] for c in present]
    bars(axes[0, 0], [f"{c.replace('_', ' ')}\n({len(g)})" for c, g in zip(present, groups)], groups)
    axes[0, 0].set_title("open-loop poles")
    axes[0, 0].legend(fontsize=8)
    for ax, (key, name) in zip([axes[0, 1], axes[1, 0], axes[1, 1]], FEATURES):
        v = [float(r[key]) for r in first]
        edges = quantile_edges(v, bins)
        groups = [[] for _ in range(len(edges) + 1)]
        for r, x in zip(first, v):
            groups[bin_of(edges, x)].append(int(r["index"]))
        bounds = [min(v)] + edges + [max(v)]
        labels = [f"[{bounds[i]:.3g}, {bounds[i + 1]:.3g}{']' if i == len(edges) else ')'}\n({len(g)})"
                  for i, g in enumerate(groups)]
        bars(ax, labels, groups)
        ax.set_title(f"{name}, {bins}-quantile bins")
    fig.suptitle(title or f"where the failures lie ({len(first)} plants; bars: 95 % Wilson intervals)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--out", help="output directory (default: the CSV's)")
    ap.add_argument("--bins", type=int, default=5, help="quantile bins per feature (the report's: 5)")
    ap.add_argument("--title", default="")
    o = ap.parse_args()
    if o.bins < 1:
        sys.exit("--bins must be >= 1")
    rows, methods = read(o.csv)
    out = o.out or os.path.dirname(os.path.abspath(o.csv))
    os.makedirs(out, exist_ok=True)
    written = []
    for key, label, name in (("final_rms", "final RMS of e (last window)", "hist_final_rms.png"),
                             ("l2_norm", "L2 norm of e over [0, T]", "hist_l2.png")):
        histograms(rows, methods, key, label, os.path.join(out, name), o.title)
        written.append(name)
    failure_plot(rows, methods, o.bins, os.path.join(out, "failures_by_feature.png"), o.title)
    written.append("failures_by_feature.png")
    print(f"plot_study: {len(rows)} runs of {', '.join(methods)} -> " + ", ".join(os.path.join(out, w) for w in written))


if __name__ == "__main__":
    main()
