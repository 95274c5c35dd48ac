#!/usr/bin/env python3
"""Studies in shards (fel_sim random-search / sweep --shard K/N, fel_sim merge): a 12-plant x
20-s search of the three methods split 1/1, 3/3 and 5/5 merges to the same result CSV, report
and plant table as the unsharded run, byte for byte; merge refuses a missing, a duplicated and
a foreign shard (another seed, another option value, an edited plant table) with a message
naming it; the same for a sweep. Options that change no result (--jobs, --quiet) leave the
study's configuration hash alone."""
import glob
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("study_shards", a.junit)
root = os.environ.get("FEL_TEST_TMP") or tempfile.gettempdir()
os.makedirs(root, exist_ok=True)
tmp = tempfile.mkdtemp(prefix="fel_shards_", dir=root)

SEARCH = ["random-search", "--method", "pit_fel,pit_fel_improved,vfel", "--generate", "12",
          "--seed", "2011", "--horizon", "20", "--success-window", "5"]
EXPERIMENT = os.path.join(a.source, "config", "experiments", "noguchi_3_3_fb_only.yaml")
SWEEP = ["sweep", EXPERIMENT, "--x", "feedback_controller.K=5,10,20", "--y", "reference.period=2,5"]


def fel(*argv, ok=True):
    r = subprocess.run([a.fel_sim, *argv], capture_output=True, text=True, timeout=600)
    if ok:
        assert r.returncode == 0, (argv, r.returncode, r.stdout, r.stderr)
    return r


def read(path):
    with open(path, "rb") as f:
        return f.read()


def shards(cmd, n, out, jobs=lambda k: "1", extra=()):
    for k in range(1, n + 1):
        fel(*cmd, *extra, "--shard", f"{k}/{n}", "--jobs", jobs(k), "--quiet", "--out", out)


def refused(dirs, out, needles):
    r = fel("merge", *dirs, "--out", out, ok=False)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    for n in needles:
        assert n in r.stderr, (n, r.stderr)
    assert not os.path.exists(out), f"{out} written by a refused merge"
    return r.stderr


def report_lines(stdout):
    """The printed report: from its first line ('random search: ...') to before 'wrote ...'."""
    lines = stdout.splitlines()
    first = next(i for i, l in enumerate(lines) if l.startswith("random search: "))
    return [l for l in lines[first:] if not l.startswith("wrote ")]


def first_difference(a, b):
    return next(((i, x, y) for i, (x, y) in enumerate(zip(a, b)) if x != y), (len(a), len(b)))


full = os.path.join(tmp, "full", "results.csv")
with s.case("search_unsharded_writes_csv_report_and_plants"):
    r = fel(*SEARCH, "--out", full, "--jobs", "2")
    full_stdout = r.stdout
    rows = read(full).decode().splitlines()
    assert len(rows) == 1 + 3 * 12, len(rows)
    assert rows[0].startswith("index,l2_norm,final_rms,max_abs_e,diverged,success,"), rows[0]
    assert [l.split(",")[9] for l in rows[1:]] == ["pit_fel"] * 12 + ["pit_fel_improved"] * 12 + ["vfel"] * 12
    rep = read(full[:-4] + "_report.txt").decode()
    for needle in ("95 % Wilson interval", "McNemar", "where the failures lie", "failure causes:"):
        assert needle in rep, (needle, rep)
    assert os.path.exists(full[:-4] + "_plants.csv")

with s.case("plot_study_draws_the_histograms_and_the_feature_plot"):
    plots = os.path.join(tmp, "plots")
    r = subprocess.run(["/usr/bin/python3", os.path.join(a.source, "scripts", "plot_study.py"), full,
                        "--out", plots], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for png in ("hist_final_rms.png", "hist_l2.png", "failures_by_feature.png"):
        data = read(os.path.join(plots, png))
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000, (png, len(data))

for n in (1, 3, 5):
    with s.case(f"search_split_{n}_of_{n}_merges_to_the_unsharded_files"):
        d = os.path.join(tmp, f"s{n}")
        shards(SEARCH, n, d, jobs=lambda k: str(1 + k % 2))  # --jobs is not part of the study
        assert len(glob.glob(os.path.join(d, "shard-*.json"))) == n
        out = os.path.join(tmp, f"m{n}", "results.csv")
        r = fel("merge", d, "--out", out)
        for suffix in ("", "_report.txt", "_plants.csv"):
            f = out[:-4] + suffix + (".csv" if suffix == "" else "")
            g = full[:-4] + suffix + (".csv" if suffix == "" else "")
            assert read(f) == read(g), f"{f} differs from {g}"
        got, want = report_lines(r.stdout), report_lines(full_stdout)
        assert got == want, first_difference(got, want)
        assert r.stdout.startswith(f"merged {n} shards of random-search (12 units, 36 rows"), r.stdout

s3 = os.path.join(tmp, "s3")
with s.case("search_missing_shard_is_refused"):
    d = os.path.join(tmp, "missing")
    shutil.copytree(s3, d)
    os.remove(os.path.join(d, "shard-0002-of-0003.json"))
    refused([d], os.path.join(tmp, "x", "r.csv"), ["missing shard 2/3 (shard-0002-of-0003.json)", "--resume"])

with s.case("search_duplicate_shard_is_refused"):
    d = os.path.join(tmp, "dup")
    os.makedirs(d)
    for f in ("shard-0002-of-0003.json", "shard-0002-of-0003.csv"):
        shutil.copy(os.path.join(s3, f), d)
    refused([s3, d], os.path.join(tmp, "x", "r.csv"),
            ["duplicate shard: shard 2/3", os.path.join(d, "shard-0002-of-0003.json")])

with s.case("search_foreign_shards_are_refused"):
    for name, change in (("seed", ["--seed", "2012"]), ("alpha", ["--alpha", "50"]),
                         ("horizon", ["--horizon", "21"])):
        d = os.path.join(tmp, f"foreign_{name}")
        cmd = [x for x in SEARCH]
        i = cmd.index(change[0]) if change[0] in cmd else None
        if i is None:
            cmd += change
        else:
            cmd[i + 1] = change[1]
        fel(*cmd, "--shard", "2/3", "--quiet", "--out", d)
        m = os.path.join(tmp, f"mix_{name}")
        shutil.copytree(s3, m)
        os.remove(os.path.join(m, "shard-0002-of-0003.json"))
        refused([m, d], os.path.join(tmp, "x", "r.csv"),
                ["foreign shard", os.path.join(d, "shard-0002-of-0003.json")])
    # Split differently: 2/4 does not belong to a 3-shard study.
    d = os.path.join(tmp, "foreign_split")
    fel(*SEARCH, "--shard", "2/4", "--quiet", "--out", d)
    refused([s3, d], os.path.join(tmp, "x", "r.csv"), ["shard-0002-of-0004.json: foreign shard"])

with s.case("search_edited_plant_table_is_a_foreign_study"):
    table = os.path.join(tmp, "table.csv")
    shutil.copy(full[:-4] + "_plants.csv", table)
    cmd = ["random-search", "--method", "vfel", "--plants", table, "--horizon", "20", "--success-window", "5"]
    d = os.path.join(tmp, "table_shards")
    shards(cmd, 2, d)
    lines = open(table).read().splitlines()
    lines[-1] = lines[-1].replace(lines[-1].split(",")[0], "1.5", 1)  # another a2 for the last plant
    open(table, "w").write("\n".join(lines) + "\n")
    # The shards ran on the old table: merging them now is refused, ...
    stderr = refused([d], os.path.join(tmp, "x", "r.csv"), ["the study has changed since its shards ran"])
    assert "shard-0001-of-0002.json" in stderr, stderr
    # ... and a shard run on the new table is foreign to the old ones.
    d2 = os.path.join(tmp, "table_new")
    fel(*cmd, "--shard", "2/2", "--quiet", "--out", d2)
    os.remove(os.path.join(d, "shard-0002-of-0002.json"))
    refused([d, d2], os.path.join(tmp, "x", "r.csv"), ["foreign shard"])

with s.case("search_check_prints_units_and_hash_and_bad_shard_exits_2"):
    r = fel(*SEARCH, "--check")
    assert r.stdout.startswith("random-search: 12 units, configuration hash fnv1a64:"), r.stdout
    assert fel(*SEARCH, "--check", "--jobs", "7").stdout == r.stdout
    assert fel(*SEARCH[:-2], "--success-window", "6", "--check").stdout != r.stdout
    for bad, needle in ((["--shard", "4/3", "--out", tmp], "--shard"), (["--shard", "1/3"], "--out DIR"),
                        (["--method", "vfel,vfel"], "given twice")):
        r = fel(*SEARCH, *bad, ok=False)
        assert r.returncode == 2 and needle in r.stderr, (bad, r.returncode, r.stderr)
    r = fel("merge", tmp, "--out", os.path.join(tmp, "x.csv"), ok=False)
    assert r.returncode == 2 and "no shard manifests" in r.stderr, r.stderr

sweep_full = os.path.join(tmp, "sweep_full")
with s.case("sweep_split_merges_to_the_unsharded_tables"):
    fel(*SWEEP, "--out", sweep_full, "--quiet")
    tables = sorted(os.path.basename(f) for f in glob.glob(os.path.join(sweep_full, "*.csv")))
    assert tables == ["cells.csv", "l2_e.csv", "max_abs_w_last20s.csv", "max_abs_y_last20s.csv",
                      "rms_e_last20s.csv"], tables
    assert len(read(os.path.join(sweep_full, "cells.csv")).decode().splitlines()) == 7
    for n in (1, 3, 5):
        d = os.path.join(tmp, f"sweep_s{n}")
        shards(SWEEP, n, d)
        out = os.path.join(tmp, f"sweep_m{n}")
        r = fel("merge", d, "--out", out)
        assert "wrote 4 tables (3 x 2) and cells.csv" in r.stdout, r.stdout
        for t in tables:
            assert read(os.path.join(out, t)) == read(os.path.join(sweep_full, t)), (n, t)

with s.case("sweep_missing_duplicate_foreign_are_refused"):
    s3w = os.path.join(tmp, "sweep_s3")
    d = os.path.join(tmp, "sweep_missing")
    shutil.copytree(s3w, d)
    os.remove(os.path.join(d, "shard-0001-of-0003.json"))
    refused([d], os.path.join(tmp, "sweep_x"), ["missing shard 1/3"])
    dup = os.path.join(tmp, "sweep_dup")
    os.makedirs(dup)
    for f in ("shard-0003-of-0003.json", "shard-0003-of-0003.csv"):
        shutil.copy(os.path.join(s3w, f), dup)
    refused([s3w, dup], os.path.join(tmp, "sweep_x"), ["duplicate shard: shard 3/3"])
    foreign = os.path.join(tmp, "sweep_foreign")
    fel(*SWEEP, "--set", "simulation.Ts=0.002", "--shard", "1/3", "--quiet", "--out", foreign)
    refused([d, foreign], os.path.join(tmp, "sweep_x"),
            ["foreign shard", os.path.join(foreign, "shard-0001-of-0003.json")])

sys.exit(s.finish())
