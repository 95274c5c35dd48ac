#!/usr/bin/env python3
"""scripts/run_experiment (doc/ros_api.md, "Scripted runs"): its exit code tells a script how the
run went, where plain roslaunch exits 0 whatever its nodes did.

- a normal run exits 0, says "finished normally" and where trace, summary and bag are (under
  $ROS_HOME/fel/<exp> when no out:= is given);
- a bad parameter (mode:=bogus makes every node exit 2) exits 2 and names the parameter, as
  nodes and as nodelets (the loaders fail);
- a run that diverges (divergence_bound 1e-3 on the fb_only loop) exits 1, its summary.json
  says diverged;
- a launch argument that is not NAME:=VALUE, or an experiment file that is not there, exits 2.
Each run uses its own master on a free port.
"""
import json
import os
import socket
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("run_experiment", a.junit)
launcher = os.path.join(os.path.abspath(a.source), "scripts", "run_experiment")
scratch = os.environ.get("FEL_TEST_TMP") or tempfile.mkdtemp(prefix="fel_run_experiment_")
out = os.path.join(scratch, "run_experiment")
os.makedirs(out, exist_ok=True)


def free_port():
    with socket.socket() as so:
        so.bind(("localhost", 0))
        return so.getsockname()[1]


def launch(*argv, timeout=600):
    env = dict(os.environ, ROS_HOME=os.path.join(out, "ros_home"))
    r = subprocess.run(["/usr/bin/python3", launcher, *argv, "-p", str(free_port()), "--timeout", "500"],
                       capture_output=True, text=True, timeout=timeout, env=env)
    print("run_experiment %s -> exit %d" % (" ".join(argv), r.returncode), flush=True)
    return r


with s.case("normal_run_exits_0_and_says_where_the_outputs_are"):
    # No out:=: the outputs go to $ROS_HOME/fel/<exp>.
    ok_dir = os.path.join(out, "ros_home", "fel", "noguchi_3_3_fb_only")
    r = launch("noguchi_3_3_fb_only", "horizon:=1", "record:=true")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "finished normally: 1000 steps" in r.stdout, r.stdout
    for f in ("trace.csv", "summary.json", "noguchi_3_3_fb_only.bag"):
        assert os.path.join(ok_dir, f) in r.stdout and os.path.isfile(os.path.join(ok_dir, f)), f
    assert "REQUIRED process" not in r.stdout + r.stderr

with s.case("bad_parameter_exits_2_nodes"):
    r = launch("noguchi_3_3_fb_only", "mode:=bogus", "out:=%s/bad" % out)
    assert r.returncode == 2, "exit %d\n%s\n%s" % (r.returncode, r.stdout[-3000:], r.stderr[-3000:])
    assert "simulation.mode" in r.stdout + r.stderr, r.stdout + r.stderr
    assert "failed (exit code 2)" in r.stderr, r.stderr

with s.case("bad_parameter_exits_2_nodelets"):
    r = launch("noguchi_3_3_fb_only", "mode:=bogus", "nodelets:=true", "out:=%s/bad_nodelets" % out)
    assert r.returncode == 2, "exit %d\n%s\n%s" % (r.returncode, r.stdout[-3000:], r.stderr[-3000:])
    assert "failed (exit code" in r.stderr, r.stderr

with s.case("divergence_exits_1"):
    src = os.path.join(os.path.abspath(a.source), "config", "experiments", "noguchi_3_3_fb_only.yaml")
    yaml_path = os.path.join(out, "diverging.yaml")
    with open(src) as f, open(yaml_path, "w") as g:
        g.write(f.read().replace("simulation:\n", "simulation:\n  divergence_bound: 1.0e-3\n", 1))
    r = launch(yaml_path, "horizon:=5", "out:=%s/diverged" % out)
    assert r.returncode == 1, "exit %d\n%s\n%s" % (r.returncode, r.stdout[-3000:], r.stderr[-3000:])
    assert "DIVERGED" in r.stdout, r.stdout
    with open(os.path.join(out, "diverged", "summary.json")) as f:
        summ = json.load(f)
    assert summ["diverged"] and summ["experiment"] == "diverging", summ
    assert summ["steps"] < 5000, summ["steps"]

with s.case("bad_invocation_exits_2"):
    r = launch("noguchi_3_3_fb_only", "horizon=1")
    assert r.returncode == 2 and "NAME:=VALUE" in r.stderr, r.stderr
    r = launch(os.path.join(out, "no_such.yaml"))
    assert r.returncode == 2 and "no such experiment file" in r.stderr, r.stderr

sys.exit(s.finish())
