#!/usr/bin/env python3
"""Plot a fel_sim trace.csv (or a CSV exported from a bag by bag_to_csv.py) as PNG figures
like the theses': tracking (r, w, y), error e, control inputs (u_fb, u_ff, u) and, when present,
the learned parameters theta.

usage: plot_trace.py TRACE.csv [--out DIR] [--title TITLE] [--deg]
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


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
    return cols


def group(cols, prefix):
    return sorted([c for c in cols if c.startswith(prefix + "_") and c[len(prefix) + 1:].isdigit()],
                  key=lambda c: int(c.rsplit("_", 1)[1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trace")
    ap.add_argument("--out", default=None, help="output directory (default: beside the trace)")
    ap.add_argument("--title", default=None)
    ap.add_argument("--deg", action="store_true", help="show output-side signals in degrees")
    a = ap.parse_args()
    cols = read(a.trace)
    out = a.out or os.path.dirname(os.path.abspath(a.trace))
    os.makedirs(out, exist_ok=True)
    t = cols["t"]
    k = 180.0 / math.pi if a.deg else 1.0
    unit = " [deg]" if a.deg else ""
    title = a.title or os.path.basename(os.path.dirname(os.path.abspath(a.trace)))
    written = []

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
    fig.tight_layout()
    p = os.path.join(out, "tracking.png")
    fig.savefig(p, dpi=110)
    written.append(p)
    plt.close(fig)

    th = group(cols, "theta")
    if th:
        fig, ax = plt.subplots(figsize=(9, 4))
        for c in th:
            ax.plot(t, cols[c], lw=0.8, label=c)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("theta")
        if len(th) <= 12:
            ax.legend(loc="upper right", fontsize=7, ncol=2)
        ax.set_title(title + ": learned parameters")
        fig.tight_layout()
        p = os.path.join(out, "parameters.png")
        fig.savefig(p, dpi=110)
        written.append(p)
        plt.close(fig)
    for p in written:
        print(f"wrote {p}")


if __name__ == "__main__":
    main()
