#!/usr/bin/env python3
"""A study on Slurm (scripts/slurm/submit.sh): starts a one-node Slurm cluster on this machine
(scripts/slurm/local_cluster.sh: munged, slurmctld, slurmd as root, config from
scripts/slurm/slurm.conf.in, state under a temporary directory), submits a 4-task job array
plus the dependent merge for a small three-method search, waits for it with a timeout and
compares the merged result with the single-machine run, byte for byte; then cancels a running
task of a second study with scancel (the merge is cancelled with it), and checks that
submit.sh --resume resubmits only that shard and the merge, and that the result again equals
the single-machine run. The daemons are stopped at the end, also on failure, and the test checks
that all three are gone. Where the cluster cannot start (not root, or Slurm / munge not
installed) the test is skipped, saying why."""
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("slurm_study", a.junit)
cluster_sh = os.path.join(a.source, "scripts", "slurm", "local_cluster.sh")
submit_sh = os.path.join(a.source, "scripts", "slurm", "submit.sh")

SMALL = ["random-search", "--method", "pit_fel,pit_fel_improved,vfel", "--generate", "12", "--seed", "7",
         "--horizon", "20", "--success-window", "5"]
# Long enough tasks (4 plants x 4000 s of VFEL, about 5 s each) to catch one running.
SLOW = ["random-search", "--method", "vfel", "--generate", "16", "--seed", "8", "--horizon", "4000"]


def why_not():
    if os.geteuid() != 0:
        return f"the one-node cluster's daemons run as root (this is uid {os.geteuid()})"
    for b in ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo"):
        if not shutil.which(b):
            return f"{b} is not installed (Debian: slurm-wlm, munge; scripts/install_deps.sh installs them)"
    return None


def run(cmd, env, timeout=120, ok=True):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    if ok:
        assert r.returncode == 0, (cmd, r.returncode, r.stdout, r.stderr)
    return r


def wait_until(what, cond, timeout):
    deadline = time.monotonic() + timeout
    while True:
        v = cond()
        if v:
            return v
        assert time.monotonic() < deadline, f"timed out after {timeout} s waiting for {what}"
        time.sleep(0.2)


def queued(env, name):
    """Jobs of the study named `name` still in the queue: {job id: state}."""
    r = run(["squeue", "-h", f"--name={name}", "-o", "%i %T"], env)
    return dict(l.split() for l in r.stdout.splitlines() if l.strip())


def study_name(study):
    for line in open(os.path.join(study, "study.env")):
        if line.startswith("declare -- name="):
            return line.split("=", 1)[1].strip().strip('"')
    raise AssertionError("no job name in study.env")


def read(path):
    with open(path, "rb") as f:
        return f.read()


def single_machine(cmd, out):
    r = subprocess.run([a.fel_sim, *cmd, "--out", out, "--quiet"], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr


def merged(study):
    log = os.path.join(study, "logs", "merge.out")
    text = open(log).read() if os.path.exists(log) else "(no merge log)"
    assert os.path.exists(os.path.join(study, "results_report.txt")), f"no merged report; {log}:\n{text}"


def same_result(study, reference):
    for suffix in (".csv", "_report.txt", "_plants.csv"):
        got, want = os.path.join(study, "results" + suffix), reference[:-4] + suffix
        assert read(got) == read(want), f"{got} differs from {want}"


def alive(pid):
    """pid exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


reason = why_not()
if reason:
    s.skip("slurm_cluster", f"Slurm cannot start here: {reason}")
    sys.exit(s.finish())

tmp = tempfile.mkdtemp(prefix="fel_slurm_")  # short: the munge socket path must fit 108 bytes
os.chmod(tmp, 0o755)  # munged wants every directory above its socket searchable by all
state = os.path.join(tmp, "cluster")
env = dict(os.environ, SLURM_CONF=os.path.join(state, "slurm.conf"), FEL_SIM=a.fel_sim)
daemons = {}  # name: pid, once the cluster is up
try:
    with s.case("cluster_starts"):
        r = run(["bash", cluster_sh, "start", state], env, timeout=120)
        assert "local_cluster: up" in r.stdout, r.stdout
    if s.cases[-1][2]:
        raise SystemExit  # no cluster: the cases below cannot run (the failure is recorded)
    daemons = {n: int(open(os.path.join(state, f)).read()) for n, f in (
        ("slurmctld", "slurmctld.pid"), ("slurmd", "slurmd.pid"), ("munged", os.path.join("munge", "munged.pid")))}

    with s.case("array_and_merge_equal_the_single_machine_run"):
        study = os.path.join(tmp, "small")
        r = run(["bash", submit_sh, *SMALL, "--tasks", "4", "--out", study], env)
        assert "job array" in r.stdout and "squeue -j" in r.stdout and "--resume" in r.stdout, r.stdout
        assert "results_report.txt" in r.stdout, r.stdout
        name = study_name(study)
        wait_until("the study's jobs to finish", lambda: not queued(env, name), 300)
        merged(study)
        assert sorted(os.listdir(os.path.join(study, "shards"))) == sorted(
            f"shard-{k:04d}-of-0004.{e}" for k in range(1, 5) for e in ("csv", "json")), os.listdir(study)
        ref = os.path.join(tmp, "small_ref", "results.csv")
        single_machine(SMALL, ref)
        same_result(study, ref)
        merge_log = open(os.path.join(study, "logs", "merge.out")).read()
        assert merge_log.startswith("merged 4 shards of random-search (12 units, 36 rows"), merge_log

    with s.case("scancel_task_then_resume_redoes_only_that_shard"):
        study = os.path.join(tmp, "slow")
        r = run(["bash", submit_sh, *SLOW, "--tasks", "4", "--out", study], env)
        name = study_name(study)
        array = r.stdout.split("job array ")[1].split()[0]
        task2 = f"{array}_2"
        wait_until(f"task {task2} running", lambda: queued(env, name).get(task2) == "RUNNING", 120)
        run(["scancel", task2], env)
        # The other tasks finish; the merge, whose dependency can no longer be met, is cancelled.
        wait_until("the study's jobs to leave the queue", lambda: not queued(env, name), 600)
        shards = os.path.join(study, "shards")
        assert not os.path.exists(os.path.join(shards, "shard-0002-of-0004.json")), os.listdir(shards)
        assert not os.path.exists(os.path.join(shards, "shard-0002-of-0004.csv")), "a half-written shard"
        for k in (1, 3, 4):
            assert os.path.exists(os.path.join(shards, f"shard-{k:04d}-of-0004.json")), (k, os.listdir(shards))
        assert not os.path.exists(os.path.join(study, "results.csv")), "merged without shard 2"
        done = {k: os.path.getmtime(os.path.join(shards, f"shard-{k:04d}-of-0004.json")) for k in (1, 3, 4)}
        r = run(["bash", submit_sh, "--resume", study], env)
        assert "(tasks 2)" in r.stdout, r.stdout
        wait_until("the resumed study's jobs to finish", lambda: not queued(env, name), 300)
        merged(study)
        for k, t in done.items():  # not redone
            assert os.path.getmtime(os.path.join(shards, f"shard-{k:04d}-of-0004.json")) == t, k
        ref = os.path.join(tmp, "slow_ref", "results.csv")
        single_machine(SLOW, ref)
        same_result(study, ref)
        r = run(["bash", submit_sh, "--resume", study], env)
        assert "all 4 shards are done and merged" in r.stdout, r.stdout
except SystemExit:
    pass
finally:
    r = subprocess.run(["bash", cluster_sh, "stop", state], capture_output=True, text=True, timeout=120, env=env)
    print(r.stdout + r.stderr)
    if daemons:
        with s.case("cluster_stop_ends_every_daemon"):
            assert r.returncode == 0 and "local_cluster: stopped" in r.stdout, (r.returncode, r.stdout, r.stderr)
            for n, pid in daemons.items():
                wait_until(f"{n} (pid {pid}) to end", lambda: not alive(pid), 30)
    if s.cases and not any(c[2] for c in s.cases):
        shutil.rmtree(tmp, ignore_errors=True)
    else:
        print(f"slurm_study: the cluster's logs are in {state}/log")

sys.exit(s.finish())
