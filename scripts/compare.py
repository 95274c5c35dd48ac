#!/usr/bin/env python3
"""The comparison of doc/comparison.md: every method on every plant of a comparison spec
(config/comparison.yaml), run by `fel_sim run`, reduced to one table and one figure.

usage: compare.py [SPEC] [--fel-sim build/fel_sim] [--out out/compare] [--jobs N]
                  [--no-timing] [--doc doc/comparison.md] [--only EXPERIMENT_ID,...]

For each experiment of the spec and each of its entries (a law plus --set overrides of the
experiment file), it runs `fel_sim run` once for the trace and, unless --no-timing, once more
for the cost (trace decimation = all steps, so that writing the trace costs nothing). From the
trace it computes, on windows of the experiment's `window` length:
  error        |target - y| (Euclidean over channels; with the experiment's `true_y`, the state
               columns giving the noise-free output, y is taken from them, so that with
               plant.measurement_noise the error is the plant's, not the sensor's), target = w for the loops that track the
               prefiltered reference (the linear FEL family and FB only with the prefilter; for
               VFEL this is its virtual error w - y, not the controller's e), r for the NN laws
               and FB only without the prefilter
  ratio_k      RMS of the error over window k / the same for the FB-only entry with the same
               target (the baseline), window by window
  t10          per segment (the spec's `segments`, e.g. before / after a parameter change):
               the time from the segment's start to the end of the first window from which on
               every ratio_k of the segment is <= 0.1 ("-" when never)
  final        RMS of the error over the last window, and its ratio to the baseline's
  peak_u       max over the run of max_j |u_j|
  params       the learned parameters: the entries of Theta (linear laws) or of W and V (NN)
  cost         CPU time (user + system) of the cost run minus that of the same run cut to one
               step (parsing, set-up, writing), divided by the steps [us]; each the least of
               --repeat runs made one after the other; and its ratio to FB only (the same
               target) measured in the same invocation
  floor, jitter  experiments with `sweep: true` (the lambda sweeps): the RMS error over the window
               ending at the second segment's start (the floor before the change), and the
               standard deviation of each entry of Theta over the experiment's `jitter` window
               [t0, t1] (trace written with --theta), the largest divided by max |mean(Theta)|;
               shown in a third table
Writes OUT/results.json, OUT/table.md and OUT/comparison.png; with --doc, replaces the table
between the markers of that page and writes the figure beside it (comparison.png).
"""
import argparse
import concurrent.futures as cf
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import yaml

BEGIN = "<!-- BEGIN comparison table (scripts/compare.py) -->"
END = "<!-- END comparison table -->"


def load_spec(path):
    with open(path) as f:
        spec = yaml.safe_load(f)
    if not isinstance(spec, dict) or not isinstance(spec.get("experiments"), list):
        sys.exit(f"{path}: expected a map with a list 'experiments'")
    seen = set()
    for i, ex in enumerate(spec["experiments"]):
        for key in ("id", "file", "plant", "window", "entries"):
            if key not in ex:
                sys.exit(f"{path}: experiments[{i}].{key}: required")
        ex.setdefault("segments", [0.0])
        ex.setdefault("set", {})
        ids = set()
        for j, en in enumerate(ex["entries"]):
            for key in ("id", "label"):
                if key not in en:
                    sys.exit(f"{path}: experiments[{i}].entries[{j}].{key}: required")
            if en["id"] in ids:
                sys.exit(f"{path}: experiments[{i}].entries[{j}].id: duplicate '{en['id']}'")
            ids.add(en["id"])
            if "na" in en:
                continue
            if "law" not in en:
                sys.exit(f"{path}: experiments[{i}].entries[{j}].law: required (or na: reason)")
            en.setdefault("target", "w")
            en.setdefault("set", {})
            en.setdefault("gain", "")
            if en["target"] not in ("w", "r"):
                sys.exit(f"{path}: experiments[{i}].entries[{j}].target: 'w' or 'r'")
        if ex["id"] in seen:
            sys.exit(f"{path}: experiments[{i}].id: duplicate '{ex['id']}'")
        seen.add(ex["id"])
        ex.setdefault("kind", "methods")
        ex.setdefault("sweep", False)
        if ex["sweep"] and (len(ex["segments"]) < 2 or "jitter" not in ex):
            sys.exit(f"{path}: experiments[{i}]: sweep needs two segments and a jitter window [t0, t1]")
        if ex["kind"] not in ("methods", "lane"):
            sys.exit(f"{path}: experiments[{i}].kind: 'methods' or 'lane'")
        for en in ex["entries"]:
            if ex["kind"] == "methods" and "na" not in en and not any(b.get("law") == "fb_only" and b["target"] == en["target"]
                                          for b in ex["entries"] if "na" not in b):
                sys.exit(f"{path}: experiment {ex['id']}: no fb_only entry with target "
                         f"'{en['target']}' (the baseline of {en['id']})")
    return spec


def yaml_value(v):
    return json.dumps(v) if not isinstance(v, str) else v


def substitute(v, exp_dir):
    if isinstance(v, str):
        return v.replace("{out}", exp_dir)
    if isinstance(v, dict):
        return {k: substitute(x, exp_dir) for k, x in v.items()}
    if isinstance(v, list):
        return [substitute(x, exp_dir) for x in v]
    return v


def run_cmd(fel_sim, root, ex, en, exp_dir, timing):
    out = os.path.join(exp_dir, en["id"], "timing") if timing else os.path.join(exp_dir, en["id"])
    args = [fel_sim, "run", os.path.join(root, ex["file"]), "--quiet", "--out", out,
            "--set", f"compensator.law={en['law']}",
            # The comparison measures the laws themselves, divergence included (as the searches
            # do): the divergence guard (doc/failure_behaviour.md) is off.
            "--set", "compensator.guard.enabled=false"]
    for k, v in {**ex["set"], **en["set"]}.items():
        args += ["--set", f"{k}={yaml_value(substitute(v, exp_dir))}"]
    if "theta_from" in en:  # freeze the Theta another entry learned
        with open(os.path.join(exp_dir, en["theta_from"], "parameters.json")) as f:
            th = json.load(f)["blocks"]["theta"]
        rows = [th["data"][i * th["cols"]:(i + 1) * th["cols"]] for i in range(th["rows"])]
        args += ["--set", f"compensator.laws.{en['law']}.theta0={json.dumps(rows)}",
                 "--set", "compensator.learning_enabled=false"]
    if ex.get("sweep") and not timing and en["law"] != "fb_only":
        args += ["--theta"]
    if timing:
        args += ["--decimation", "1000000000"]
    elif en["law"] != "fb_only":
        args += ["--set", "simulation.save_parameters=" +
                 json.dumps([{"law": en["law"], "file": os.path.join(out, "parameters.json")}])]
    return args


def execute(args, cwd):
    """Runs fel_sim; returns its CPU time (user + system) [s]."""
    p = subprocess.Popen(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = p.communicate()
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}\nexit {p.returncode}: {err.strip()}")
    return None


def cpu_seconds(args, cwd):
    """CPU time (user + system) of one fel_sim run, from the child's resource usage."""
    pid = os.fork()
    if pid == 0:  # child
        try:
            os.chdir(cwd)
            fd = os.open(os.devnull, os.O_WRONLY)
            os.dup2(fd, 1)
            os.execv(args[0], args)
        finally:
            os._exit(127)
    _, status, ru = os.wait4(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        execute(args, cwd)  # reruns it to report the error
        raise RuntimeError(f"{' '.join(args)}: failed")
    return ru.ru_utime + ru.ru_stime


def waves(entries):
    """Entries in dependency order (`after: <entry id>`): lists that can run in parallel."""
    done, left, out = set(), [e for e in entries if "na" not in e], []
    while left:
        ready = [e for e in left if e.get("after") in (None, *done)]
        if not ready:
            sys.exit("comparison spec: a cycle or an unknown id in 'after'")
        out.append(ready)
        done |= {e["id"] for e in ready}
        left = [e for e in left if e not in ready]
    return out


def read_trace(path):
    with open(path) as f:
        head = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {h: data[:, i] for i, h in enumerate(head)}


def channels(cols, prefix):
    n = 0
    while f"{prefix}_{n}" in cols:
        n += 1
    return np.column_stack([cols[f"{prefix}_{i}"] for i in range(n)])


def count_params(path, law):
    if not os.path.exists(path):
        return 0
    with open(path) as f:
        blocks = json.load(f)["blocks"]
    names = ["W", "V"] if law.startswith("nn_") else ["theta"]
    # per-joint NN laws: blocks joint<j>.W, joint<j>.V
    return sum(b["rows"] * b["cols"] for k, b in blocks.items() if k.split(".")[-1] in names)


def analyse(ex, en, out):
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    cols = read_trace(os.path.join(out, "trace.csv"))
    t = cols["t"]
    y = (np.column_stack([cols[c] for c in ex["true_y"]]) if ex.get("true_y")
         else channels(cols, "y"))
    err = np.linalg.norm(channels(cols, en["target"]) - y, axis=1)
    jitter = None
    if ex.get("sweep") and "theta_0" in cols:
        t0, t1 = (float(x) for x in ex["jitter"])
        th = channels(cols, "theta")[(t >= t0) & (t < t1)]
        jitter = float(np.max(np.std(th, axis=0)) / np.max(np.abs(np.mean(th, axis=0))))
    u = channels(cols, "u")
    horizon = summary["config"]["simulation"]["horizon"]
    W = float(ex["window"])
    nwin = int(round(horizon / W))
    idx = np.minimum((t / W + 1e-9).astype(int), nwin - 1)
    rms = np.array([math.sqrt(np.mean(err[idx == k] ** 2)) if np.any(idx == k) else math.nan
                    for k in range(nwin)])
    return {
        "id": en["id"], "label": en["label"], "law": en["law"], "gain": en["gain"],
        "target": en["target"], "diverged": bool(summary["diverged"]),
        "diverged_at": summary["diverged_at"], "window_rms": rms.tolist(),
        "peak_u": float(np.max(np.abs(u))) if len(u) else math.nan,
        "max_abs_x0": float(np.max(np.abs(cols["x_0"]))) if "x_0" in cols else math.nan,
        "amplitude": en.get("amplitude"),
        "params": count_params(os.path.join(out, "parameters.json"), en["law"]),
        "steps": summary["steps"], "horizon": horizon, "jitter": jitter,
        "lambda": en.get("lambda"),
    }


def finish(ex, res, horizon):
    W = float(ex["window"])
    if ex["kind"] == "lane":
        for r in res.values():
            r["final"] = math.inf if r["diverged"] else r["window_rms"][-1]
            r["keeps_x0"] = (not r["diverged"]) and r["max_abs_x0"] < math.pi / 6
        return
    nwin = int(round(horizon / W))
    segs = [float(s) for s in ex["segments"]] + [horizon]
    base = {r["target"]: r for r in res.values() if r["law"] == "fb_only"}
    for r in res.values():
        b = np.array(base[r["target"]]["window_rms"])
        if r["diverged"]:
            r.update(ratio=[], t10=[None] * (len(segs) - 1), final=math.inf, final_ratio=math.inf)
            continue
        ratio = np.array(r["window_rms"]) / b
        r["ratio"] = ratio.tolist()
        t10 = []
        for s0, s1 in zip(segs[:-1], segs[1:]):
            k0, k1 = int(round(s0 / W)), int(round(s1 / W))
            hit = None
            for k in range(k1 - 1, k0 - 1, -1):
                if ratio[k] <= 0.1:
                    hit = k
                else:
                    break
            t10.append(None if hit is None else round((hit + 1) * W - s0, 9))
        r["t10"] = t10
        r["final"] = r["window_rms"][nwin - 1]
        r["final_ratio"] = float(ratio[nwin - 1])
        if ex.get("sweep"):
            kb = int(round(float(ex["segments"][1]) / W)) - 1  # the last window before the change
            r["floor"] = r["window_rms"][kb]
            r["floor_ratio"] = float(ratio[kb])


def fmt(x, digits=3):
    if x is None:
        return "—"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


def table(spec, results):
    lines = ["| plant | method | error | t₁₀ [s] | final RMS error | final / FB only | peak \\|u\\| "
             "| learned parameters | cost [µs/step] | cost / FB only |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for ex in spec["experiments"]:
        if ex["kind"] != "methods":
            continue
        res = results[ex["id"]]
        for en in ex["entries"]:
            if "|" in en["label"]:
                sys.exit(f"entry {ex['id']}.{en['id']}: its label has a '|', which splits the table cell")
            if "na" in en:
                lines.append(f"| {ex['plant']} | {en['label']} | — | not run: {en['na']} "
                             "| | | | | | |")
                continue
            r = res["entries"][en["id"]]
            err = f"{r['target']} − y"
            if r["diverged"]:
                lines.append(f"| {ex['plant']} | {en['label']} | {err} | diverged at "
                             f"{fmt(r['diverged_at'])} s | | | | {r['params']} | | |")
                continue
            t10 = " / ".join(fmt(x) for x in r["t10"]) if r["law"] != "fb_only" else "—"
            cost = r.get("us_per_step")
            cr = r.get("cost_ratio")
            lines.append(
                f"| {ex['plant']} | {en['label']} | {err} | {t10} | {fmt(r['final'])} "
                f"| {fmt(r['final_ratio'])} | {fmt(r['peak_u'])} | {r['params']} "
                f"| {fmt(cost, 2) if cost is not None else 'n/m'} "
                f"| {fmt(cr, 2) if cr is not None else 'n/m'} |")
    sweeps = [ex for ex in spec["experiments"] if ex.get("sweep")]
    if sweeps:
        lines += ["", "λ sweeps of the forgetting gain: the floor (RMS error over the last window before the "
                  "change), the re-convergence after it and the jitter of Θ before it:", "",
                  "| plant | λ [1/s] | floor before the change | floor / FB only | t₁₀ after the change [s] "
                  "| final / FB only | Θ jitter |",
                  "|---|---|---|---|---|---|---|"]
        for ex in sweeps:
            for en in ex["entries"]:
                if "na" in en or en.get("lambda") is None:
                    continue
                r = results[ex["id"]]["entries"][en["id"]]
                if r["diverged"]:
                    lines.append(f"| {ex['plant']} | {fmt(en['lambda'])} | diverged at {fmt(r['diverged_at'])} s | | | | |")
                    continue
                lines.append(f"| {ex['plant']} | {fmt(en['lambda'])} | {fmt(r['floor'])} | {fmt(r['floor_ratio'])} "
                             f"| {fmt(r['t10'][1])} | {fmt(r['final_ratio'])} | {fmt(r['jitter'], 2)} |")
    lane = [ex for ex in spec["experiments"] if ex["kind"] == "lane"]
    for ex in lane:
        lines += ["", f"{ex['plant']}:", "",
                  "| run | lane amplitude A [m] | max \\|x₀\\| [rad] | \\|x₀\\| < π/6 "
                  "| final RMS error w − y [m] | final error / A | peak \\|u\\| [rad] |",
                  "|---|---|---|---|---|---|---|"]
        for en in ex["entries"]:
            r = results[ex["id"]]["entries"][en["id"]]
            a = r["amplitude"]
            if r["diverged"]:
                lines.append(f"| {en['label']} | {fmt(a)} | diverged at {fmt(r['diverged_at'])} s "
                             "| no | | | |")
                continue
            lines.append(f"| {en['label']} | {fmt(a) if a else '—'} | {fmt(r['max_abs_x0'])} "
                         f"| {'yes' if r['keeps_x0'] else 'no'} | {fmt(r['final'])} "
                         f"| {fmt(r['final'] / a) if a else '—'} | {fmt(r['peak_u'])} |")
    return "\n".join(lines) + "\n"


def figure(spec, results, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("compare: matplotlib not available, no figure", file=sys.stderr)
        return False
    exs = [ex for ex in spec["experiments"] if ex.get("figure", True)]
    if not exs:
        return False
    fig, axes = plt.subplots(len(exs), 1, figsize=(9, 3.2 * len(exs)), squeeze=False)
    for ax, ex in zip(axes[:, 0], exs):
        ax.set_title(ex["plant"], fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        if ex["kind"] == "lane":
            pts = sorted((r["amplitude"], r["max_abs_x0"] if not r["diverged"] else math.inf)
                         for r in results[ex["id"]]["entries"].values() if r["amplitude"])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="max |x₀| (nonlinear car)")
            ax.axhline(math.pi / 6, color="r", ls=":", lw=0.8, label="π/6")
            ax.set_xlabel("lane amplitude A [m]")
            ax.set_ylabel("max |x₀| [rad]")
            ax.legend(fontsize=7)
            continue
        W = float(ex["window"])
        for en in ex["entries"]:
            if "na" in en or en.get("law") == "fb_only" or not en.get("figure", True):
                continue
            r = results[ex["id"]]["entries"][en["id"]]
            if r["diverged"] or not r["ratio"]:
                continue
            k = np.arange(1, len(r["ratio"]) + 1) * W
            ax.semilogy(k, r["ratio"], label=en["label"], lw=1.2)
        ax.axhline(0.1, color="k", ls=":", lw=0.8)
        for s in ex["segments"][1:]:
            ax.axvline(s, color="grey", ls="--", lw=0.8)
        ax.set_ylabel("RMS error / FB only")
        ax.set_xlabel("t [s] (end of each window)")
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec", nargs="?", default=os.path.join(root, "config", "comparison.yaml"))
    ap.add_argument("--fel-sim", default=os.path.join(root, "build", "fel_sim"))
    ap.add_argument("--out", default="out/compare")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--no-timing", action="store_true", help="skip the cost runs")
    ap.add_argument("--repeat", type=int, default=3, help="cost runs per entry (the least is kept)")
    ap.add_argument("--doc", default=None, help="page whose table (between the markers) to replace")
    ap.add_argument("--only", default=None, help="comma-separated experiment ids")
    a = ap.parse_args()
    spec = load_spec(a.spec)
    if a.only:
        keep = set(a.only.split(","))
        unknown = keep - {ex["id"] for ex in spec["experiments"]}
        if unknown:
            sys.exit(f"--only: unknown experiment id(s) {sorted(unknown)}")
        spec["experiments"] = [ex for ex in spec["experiments"] if ex["id"] in keep]
    if not os.access(a.fel_sim, os.X_OK):
        sys.exit(f"--fel-sim: {a.fel_sim} is not an executable (build first: scripts/build.sh)")
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    results, cpu = {}, {}
    with cf.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        # Trace runs, wave by wave (an entry may need the parameters another one saved).
        plan = [(ex, waves(ex["entries"])) for ex in spec["experiments"]]
        depth = max(len(w) for _, w in plan)
        for i in range(depth):
            jobs = [pool.submit(execute, run_cmd(a.fel_sim, root, ex, en,
                                                 os.path.join(out, ex["id"]), False), root)
                    for ex, w in plan if i < len(w) for en in w[i]]
            for j in jobs:
                j.result()
        if not a.no_timing:
            # Cost runs: one at a time, each `--repeat` times, the least CPU time kept.
            for ex, w in plan:
                if ex["kind"] != "methods":
                    continue
                for wave in w:
                    for en in wave:
                        cmd = run_cmd(a.fel_sim, root, ex, en, os.path.join(out, ex["id"]), True)
                        # the same run cut to one step: parsing, set-up and writing, subtracted
                        ts = float(yaml.safe_load(open(os.path.join(root, ex["file"])))
                                   ["simulation"].get("Ts", 0.001))
                        one = cmd + ["--set", f"simulation.horizon={ts!r}"]
                        n = max(1, a.repeat)
                        cpu[(ex["id"], en["id"])] = (min(cpu_seconds(cmd, root) for _ in range(n)),
                                                     min(cpu_seconds(one, root) for _ in range(n)))
    for ex in spec["experiments"]:
        res = {}
        for en in ex["entries"]:
            if "na" in en:
                continue
            d = os.path.join(out, ex["id"], en["id"])
            res[en["id"]] = analyse(ex, en, d)
            if not a.no_timing and ex["kind"] == "methods":
                full, one = cpu[(ex["id"], en["id"])]
                steps = res[en["id"]]["steps"]  # of the trace run (a diverged run stops early)
                res[en["id"]]["us_per_step"] = 1e6 * max(0.0, full - one) / max(1, steps - 1)
        finish(ex, res, float(res[next(iter(res))]["horizon"]))
        if not a.no_timing and ex["kind"] == "methods":
            for r in res.values():
                b = next(x for x in res.values() if x["law"] == "fb_only" and x["target"] == r["target"])
                r["cost_ratio"] = r["us_per_step"] / b["us_per_step"]
        results[ex["id"]] = {"plant": ex["plant"], "file": ex["file"], "window": ex["window"],
                             "segments": ex["segments"], "entries": res}
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    tab = table(spec, results)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(tab)
    fig = os.path.join(out, "comparison.png")
    have_fig = figure(spec, results, fig)
    print(tab, end="")
    print(f"wrote {out}/results.json, {out}/table.md" + (f", {fig}" if have_fig else ""))
    if a.doc:
        with open(a.doc) as f:
            page = f.read()
        if BEGIN not in page or END not in page:
            sys.exit(f"--doc: {a.doc} has no '{BEGIN}' ... '{END}' markers")
        head, rest = page.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        tmp_doc = a.doc + ".tmp"
        with open(tmp_doc, "w") as f:
            f.write(head + BEGIN + "\n" + tab + END + tail)
        os.replace(tmp_doc, a.doc)  # atomic: a reader sees the old page or the new one
        if have_fig:
            shutil.copyfile(fig, os.path.join(os.path.dirname(os.path.abspath(a.doc)),
                                              "comparison.png"))
        print(f"updated {a.doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
