#!/usr/bin/env python3
"""fel_sim random-search as a command (Noguchi 2011 Secs. 3.5, 4.6, 5.7): --generate with a
fixed seed writes the same plants on every run, every generated plant satisfies the thesis's
selection rule (checked here independently with numpy roots), the result CSV has the
documented columns, a thesis table is recognised and compared, and bad input exits with 2
naming the problem. Short horizons only: the full searches are in test/reproduction."""
import csv
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("random_search_cli", a.junit)
tmp = tempfile.mkdtemp(prefix="fel_rs_")


def run(*argv):
    return subprocess.run([a.fel_sim, "random-search", *argv], capture_output=True, text=True,
                          timeout=600)


def plants(path):
    rows = [l for l in open(path) if l.strip() and not l.startswith("#")]
    assert rows[0].strip() == "a2,a1,a0,b1,b0", rows[0]
    return [tuple(float(x) for x in r.split(",")) for r in rows[1:]]


with s.case("generate_is_deterministic"):
    f1, f2, f3 = (os.path.join(tmp, n) for n in ("g1.csv", "g2.csv", "g3.csv"))
    for f, seed in ((f1, "11"), (f2, "11"), (f3, "12")):
        r = run("--method", "fb_only", "--generate", "30", "--seed", seed, "--no-run",
                "--write-plants", f)
        assert r.returncode == 0, r.stderr
    assert open(f1).read() == open(f2).read()
    assert plants(f1) != plants(f3)
    assert len(plants(f1)) == 30

with s.case("generated_plants_satisfy_the_selection_rule"):
    import numpy as np
    for v in plants(f1):
        a2, a1, a0, b1, b0 = v
        assert all(-100 <= c <= 100 for c in v), v
        assert -b0 / b1 < 0, f"non-minimum phase {v}"
        # closed loop with K_fb = (0.505 s + 0.5)/(0.01 s + 1)
        cl = np.polyadd(np.polymul([a2, a1, a0], [0.01, 1.0]), np.polymul([b1, b0], [0.505, 0.5]))
        assert max(np.roots(cl).real) < 0, f"unstable loop {v}"

with s.case("result_csv_columns_and_generate_plus_run"):
    out = os.path.join(tmp, "new", "dir", "gen_run.csv")  # --out creates missing directories
    r = run("--method", "fb_only", "--generate", "3", "--seed", "5", "--horizon", "120",
            "--out", out, "--jobs", "2")
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(out)))
    assert list(rows[0].keys())[:6] == ["index", "l2_norm", "final_rms", "max_abs_e", "diverged",
                                        "success"], rows[0].keys()
    assert [int(x["index"]) for x in rows] == [1, 2, 3]
    assert os.path.exists(os.path.join(tmp, "new", "dir", "gen_run_plants.csv"))
    assert "0/3 succeeded" in r.stdout, r.stdout  # FB only never reaches e -> 0

with s.case("thesis_table_is_recognised"):
    table = os.path.join(a.source, "data", "noguchi", "random_search_ch3_plants.csv")
    r = run("--method", "fb_only", "--plants", table, "--only", "1,19", "--horizon", "120")
    assert r.returncode == 0, r.stderr
    assert "thesis Ch. 3 table" in r.stdout, r.stdout
    assert "printed 1/2 succeeded, failed 19" in r.stdout, r.stdout

with s.case("bad_input_exits_2_naming_it"):
    for argv, needle in (
        (["--method", "nope", "--generate", "2"], "--method"),
        (["--method", "fb_only"], "--plants"),
        (["--method", "fb_only", "--plants", "/nonexistent.csv"], "/nonexistent.csv"),
        (["--method", "pit_fel", "--gain", "variable", "--generate", "2"], "--gain"),
        (["--method", "fb_only", "--generate", "2", "--horizon", "50"], "--horizon"),
        (["--method", "fb_only", "--generate", "2", "--retuned"], "--retuned"),
        (["--method", "vfel", "--generate", "2", "--regressor-hold", "cubic"], "--regressor-hold"),
        (["--method", "vfel", "--generate", "2", "--kfb-hold", "tustin"], "--kfb-hold"),
        (["--method", "vfel", "--generate", "2", "--resync-steps", "-1"], "--resync-steps"),
        (["--method", "vfel", "--generate", "2", "--success-peak", "0"], "success rule"),
        (["--method", "vfel", "--generate", "2", "--ell", "1 x"], "--ell"),
        (["--method", "vfel", "--generate", "2", "--ell", "1 -5"], "compensator.laws.vfel.ell"),
    ):
        r = run(*argv)
        assert r.returncode == 2, (argv, r.returncode, r.stdout, r.stderr)
        assert needle in r.stderr, (argv, r.stderr)

sys.exit(s.finish())
