#!/usr/bin/env python3
"""The package builds, installs and runs from a catkin workspace like a released ROS package
(doc/installing.md).

A copy of the source tree goes into <scratch>/install_ws/src; `catkin_make` and
`catkin_make install` build it (tests and benchmarks off) and install it to install_ws/install.
Then, from the install space alone -- a clean environment that sources install/setup.bash, with
the workspace's src/ and build/ moved out of reach and the repository not on ROS_PACKAGE_PATH:
  - experiment.launch in lockstep, as nodes (run_experiment, PIT-FEL) and as nodelets (Morita's
    integrated network, whose weights file the install space must provide), gives the trace of
    the installed `fel_sim run` bit for bit;
  - demo.launch completes, with both experiments' summaries and bags; bag_to_csv.py reads a bag.
Where Debian's catkin-tools is installed, `catkin build` (install, merged devel layout) of a
second copy installs the same files.

The two workspace builds share ccache entries (same relative layout, CCACHE_NOHASHDIR), so the
second one costs little; each phase prints its wall time.
"""
import atexit
import csv
import glob
import json
import os
import shutil
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("install_space", a.junit)
src = os.path.abspath(a.source)
scratch = os.environ.get("FEL_TEST_TMP") or os.path.join(os.path.dirname(os.path.abspath(a.fel_sim)), "test_tmp")
root = os.path.join(scratch, "install_ws")
ws, ws_tools = os.path.join(root, "catkin_make"), os.path.join(root, "catkin_build")
jobs = os.environ.get("FEL_JOBS") or str(os.cpu_count() or 2)
PKG = "feedback_error_learning"
CMAKE_ARGS = ["-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DCATKIN_ENABLE_TESTING=OFF", "-DFEL_BUILD_BENCHMARKS=OFF"]
timings = []


def clean_env(**extra):
    """A bare environment: Debian's tools first, no ROS workspace sourced, no pyenv Python."""
    env = {"PATH": "/usr/bin:/bin:/usr/sbin:/sbin", "HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8",
           "ROS_HOME": os.path.join(root, "ros_home"), "ROSCONSOLE_STDOUT_LINE_BUFFERED": "1",
           "PYTHONUNBUFFERED": "1", "CCACHE_DIR": os.environ.get("CCACHE_DIR", "/root/.ccache"),
           "CCACHE_BASEDIR": root, "CCACHE_NOHASHDIR": "1"}
    env.update(extra)
    return env


def run(cmd, cwd=None, env=None, timeout=3600, what=None):
    t0 = time.monotonic()
    r = subprocess.run(cmd, cwd=cwd, env=env or clean_env(), capture_output=True, text=True, timeout=timeout)
    dt = time.monotonic() - t0
    if what:
        timings.append((what, dt))
        print("  %-40s %6.1f s (exit %d)" % (what, dt, r.returncode), flush=True)
    return r


def check(r, what):
    assert r.returncode == 0, "%s failed (exit %d):\n%s\n%s" % (what, r.returncode, r.stdout[-4000:], r.stderr[-4000:])


def copy_source(dest):
    """The repository's files (tracked and untracked, not ignored) into dest."""
    shutil.rmtree(dest, ignore_errors=True)
    files = subprocess.run(["git", "-C", src, "ls-files", "-co", "--exclude-standard", "-z"], capture_output=True,
                           text=True)
    if files.returncode == 0 and files.stdout:
        for rel in files.stdout.split("\0"):
            if not rel or not os.path.isfile(os.path.join(src, rel)):
                continue
            os.makedirs(os.path.dirname(os.path.join(dest, rel)), exist_ok=True)
            shutil.copy2(os.path.join(src, rel), os.path.join(dest, rel))
    else:  # not a git checkout: everything but build and output folders
        shutil.copytree(src, dest, ignore=shutil.ignore_patterns("build*", "out", ".git"))


def free_port():
    with socket.socket() as so:
        so.bind(("localhost", 0))
        return so.getsockname()[1]


def installed(cmd, timeout=900, what=None):
    """A shell command run from the install space alone, with a private master port."""
    port = free_port()
    env = clean_env(ROS_MASTER_URI="http://localhost:%d" % port)
    script = "set -e; source %s/install/setup.bash; %s" % (ws, cmd.replace("$PORT", str(port)))
    return run(["bash", "-c", script], cwd=root, env=env, timeout=timeout, what=what)


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same_trace(a_path, b_path):
    ha, ra = read_trace(a_path)
    hb, rb = read_trace(b_path)
    assert ha == hb, "headers differ"
    assert len(ra) == len(rb) and ra, "rows: %d vs %d" % (len(ra), len(rb))
    diff = max(abs(float(x) - float(y)) for p, q in zip(ra, rb) for x, y in zip(p, q))
    return len(ra), diff


def install_files(prefix):
    """The package's installed files (relative), without the workspace-level setup files."""
    out = set()
    for d in ("bin", "lib", "share", "include"):
        for dp, _, fs in os.walk(os.path.join(prefix, d)):
            for f in fs:
                rel = os.path.relpath(os.path.join(dp, f), prefix)
                if "__pycache__" not in rel and not rel.startswith("lib/pkgconfig"):
                    out.add(rel)
    return out


hidden = []
os.makedirs(root, exist_ok=True)
atexit.register(shutil.rmtree, root, ignore_errors=True)  # also when a case fails (see the end)
print("workspace %s, %s jobs" % (root, jobs), flush=True)

with s.case("catkin_make_and_install"):
    copy_source(os.path.join(ws, "src", PKG))
    for d in ("build", "devel", "install"):
        shutil.rmtree(os.path.join(ws, d), ignore_errors=True)
    run(["ccache", "-z"])
    r = run(["catkin_make", "-C", ws, "-j" + jobs] + CMAKE_ARGS, what="catkin_make")
    check(r, "catkin_make")
    st = run(["ccache", "-s"]).stdout
    print("  ccache after catkin_make: %s" % " | ".join(l.strip() for l in st.splitlines() if "Hits" in l or "Misses" in l),
          flush=True)
    r = run(["catkin_make", "-C", ws, "install", "-j" + jobs] + CMAKE_ARGS, what="catkin_make install")
    check(r, "catkin_make install")
    inst = os.path.join(ws, "install")
    for rel in ("lib/%s/plant_node" % PKG, "lib/%s/recorder_node" % PKG, "lib/%s/fel_sim" % PKG,
                "lib/%s/run_experiment" % PKG, "lib/%s/wait_for_experiments.py" % PKG,
                "lib/libfeedback_error_learning_nodelets.so", "lib/libfeedback_error_learning_ros.so",
                "share/%s/nodelet_plugins.xml" % PKG, "share/%s/launch/experiment.launch" % PKG,
                "share/%s/config/experiments/noguchi_3_3_alpha3.yaml" % PKG,
                "share/%s/data/morita/trained_weights.json" % PKG, "lib/%s/visualizer_node" % PKG,
                "lib/%s/fel_urdf.py" % PKG, "lib/%s/fel_rviz.py" % PKG, "share/%s/plugin_description.xml" % PKG,
                "share/%s/urdf/dc_servo.urdf" % PKG, "share/%s/rviz/model_car.rviz" % PKG) + tuple(
                    # the rviz plugin, where this machine builds it
                    ["lib/libfeedback_error_learning_rviz_plugin.so"] if glob.glob(os.path.join(
                        os.path.dirname(os.path.abspath(a.fel_sim)), "devel", "lib",
                        "libfeedback_error_learning_rviz_plugin.so")) else []):
        assert os.path.exists(os.path.join(inst, rel)), "not installed: " + rel
    # Out of reach from here on: the workspace's source and build trees.
    for d in ("src", "build", "devel"):
        os.rename(os.path.join(ws, d), os.path.join(ws, d + ".hidden"))
        hidden.append(d)

with s.case("install_space_alone_is_on_the_package_path"):
    # rospkg resolves packages as roslaunch's $(find ...) does (rospack printed nothing here, exit 0)
    r = installed("/usr/bin/python3 -c \"import rospkg; print(rospkg.RosPack().get_path('%s'))\"; echo $ROS_PACKAGE_PATH"
                  % PKG)
    check(r, "rospkg get_path")
    where = r.stdout.split()[0]
    assert where == os.path.join(ws, "install", "share", PKG), r.stdout
    entries = r.stdout.split()[1].split(":")  # the scratch workspace may lie inside the repository
    assert not any(os.path.normpath(e) == os.path.normpath(src) for e in entries), \
        "the repository is on the package path: " + r.stdout

out = os.path.join(root, "out")
shutil.rmtree(out, ignore_errors=True)
exps = os.path.join(ws, "install", "share", PKG, "config", "experiments")

with s.case("experiment_launch_lockstep_nodes_equals_fel_sim"):
    r = installed("rosrun %s run_experiment noguchi_3_3_alpha3 horizon:=4 out:=%s/nodes -p $PORT" % (PKG, out),
                  what="run_experiment (nodes)")
    check(r, "run_experiment")
    assert "finished normally" in r.stdout, r.stdout
    r = installed("cd $(rospack find %s) && rosrun %s fel_sim run %s/noguchi_3_3_alpha3.yaml --quiet "
                  "--set simulation.horizon=4 --out %s/offline_alpha3" % (PKG, PKG, exps, out))
    check(r, "fel_sim run")
    rows, diff = same_trace(os.path.join(out, "nodes", "trace.csv"), os.path.join(out, "offline_alpha3", "trace.csv"))
    print("  nodes: %d rows, max |diff| = %g" % (rows, diff), flush=True)
    assert diff == 0.0, diff

with s.case("experiment_launch_nodelets_equals_fel_sim"):
    r = installed("rosrun %s run_experiment morita_5_2_load_step nodelets:=true horizon:=1 out:=%s/nodelets -p $PORT"
                  % (PKG, out), what="run_experiment (nodelets)")
    check(r, "run_experiment nodelets")
    r = installed("cd $(rospack find %s) && rosrun %s fel_sim run %s/morita_5_2_load_step.yaml --quiet "
                  "--set simulation.horizon=1 --out %s/offline_morita" % (PKG, PKG, exps, out))
    check(r, "fel_sim run")
    rows, diff = same_trace(os.path.join(out, "nodelets", "trace.csv"),
                            os.path.join(out, "offline_morita", "trace.csv"))
    print("  nodelets: %d rows, max |diff| = %g" % (rows, diff), flush=True)
    assert diff == 0.0, diff

with s.case("demo_launch_completes"):
    r = installed("roslaunch -p $PORT %s demo.launch out:=%s/demo horizon:=2 timeout:=600" % (PKG, out),
                  timeout=900, what="demo.launch")
    check(r, "demo.launch")
    bags = {}
    for ns in ("a", "b"):
        with open(os.path.join(out, "demo", ns, "summary.json")) as f:
            summ = json.load(f)
        assert summ["steps"] == 2000 and not summ["diverged"], summ
        assert os.path.isfile(summ["bag"]), summ["bag"]
        bags[ns] = summ["bag"]
    r = installed("rosrun %s bag_to_csv.py %s --out %s/demo/a/bag_trace.csv" % (PKG, bags["a"], out))
    check(r, "bag_to_csv.py")
    assert os.path.getsize(os.path.join(out, "demo", "a", "bag_trace.csv")) > 0

with s.case("viz_launch_resolves_from_the_install_space"):
    # viz:=true writes robot_description by running scripts/fel_urdf.py: found in lib/ (roslaunch
    # resolves $(find pkg)/scripts/X to the installed program X), with the installed urdf/.
    r = installed("roslaunch --dump-params %s experiment.launch exp:=morita_5_2_load_step viz:=true" % PKG)
    check(r, "roslaunch --dump-params viz:=true")
    assert "/fel/robot_description" in r.stdout and "<robot" in r.stdout, r.stdout[-2000:]

for d in hidden:
    os.rename(os.path.join(ws, d + ".hidden"), os.path.join(ws, d))

if shutil.which("catkin") and run(["catkin", "--version"]).returncode == 0:
    with s.case("catkin_build_installs_the_same_files"):
        copy_source(os.path.join(ws_tools, "src", PKG))
        for d in ("build", "devel", "install", "logs", ".catkin_tools"):
            shutil.rmtree(os.path.join(ws_tools, d), ignore_errors=True)
        check(run(["catkin", "init", "-w", ws_tools]), "catkin init")
        check(run(["catkin", "config", "-w", ws_tools, "--install", "--merge-devel",
                   "--cmake-args"] + CMAKE_ARGS), "catkin config")
        run(["ccache", "-z"])
        r = run(["catkin", "build", "-w", ws_tools, "--no-status", "--no-notify", "-j", jobs], what="catkin build")
        check(r, "catkin build")
        st = run(["ccache", "-s"]).stdout
        print("  ccache after catkin build: %s" % " | ".join(l.strip() for l in st.splitlines()
                                                              if "Hits" in l or "Misses" in l), flush=True)
        a_files, b_files = install_files(os.path.join(ws, "install")), install_files(os.path.join(ws_tools, "install"))
        assert a_files == b_files, "only catkin_make: %s; only catkin build: %s" % (
            sorted(a_files - b_files)[:20], sorted(b_files - a_files)[:20])
        print("  %d files installed by both" % len(a_files), flush=True)
else:
    print("catkin build: catkin-tools not installed, skipped", flush=True)

print("timings: " + ", ".join("%s %.0f s" % t for t in timings), flush=True)
# The workspaces hold copies of the package (sources, test nodes, programs) inside the package's
# own tree (the build directory): roslaunch and rostest, which search the whole package directory
# for a node or test file by name, would find them too. ccache keeps what the next run reuses.
shutil.rmtree(root, ignore_errors=True)
sys.exit(s.finish())
