#!/usr/bin/env python3
"""Opens rviz with the configuration of the plant of each running experiment: rviz/<plant>.rviz
(written for the namespace fel) for the plant type in <ns>/plant/type on the parameter server,
rewritten for the namespace <ns>; with several namespaces (demo.launch) the displays and the
control panel of each experiment are merged into one window, the view following the first.
Run by the launch files (rviz:=true) as a node; also by hand:

  rosrun feedback_error_learning fel_rviz.py fel          # the experiment in /fel
  fel_rviz.py a b --write /tmp/demo.rviz --no-run         # only write the merged configuration

usage: fel_rviz.py NS [NS ...] [--write FILE] [--no-run] [--timeout S] [rviz arguments after --]
"""
import argparse
import copy
import os
import sys
import tempfile
import time

import yaml

RVIZ_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "rviz")
KINDS = ("model_car", "coupled_carts", "dc_servo", "two_inertia", "two_link")


def rename(value, ns):
    """Rewrites the names of the fel namespace (/fel, /fel/..., fel/...) for ns."""
    if isinstance(value, dict):
        return {k: rename(v, ns) for k, v in value.items()}
    if isinstance(value, list):
        return [rename(v, ns) for v in value]
    if isinstance(value, str):
        if value == "/fel":
            return "/" + ns
        if value.startswith("/fel/"):
            return "/" + ns + value[4:]
        if value.startswith("fel/"):
            return ns + value[3:]
    return value


def specific(d):
    """True for a display or panel that belongs to one experiment (names something under fel)."""
    return any(isinstance(v, str) and (v == "/fel" or v.startswith("/fel/") or v.startswith("fel/"))
               for v in d.values())


def template(kind):
    name = kind if kind in KINDS else "lti"
    with open(os.path.join(RVIZ_DIR, name + ".rviz")) as f:
        return yaml.safe_load(f)


def merged(kinds):
    """kinds: [(ns, plant type)] -> one rviz configuration."""
    ns0, kind0 = kinds[0]
    cfg = template(kind0)
    if len(kinds) > 1:
        for d in cfg["Visualization Manager"]["Displays"] + cfg["Panels"]:
            if specific(d):
                d["Name"] = ns0 + ": " + d["Name"]
    cfg = rename(cfg, ns0)
    if len(kinds) == 1:
        return cfg
    vm = cfg["Visualization Manager"]
    for ns, kind in kinds[1:]:
        t = template(kind)
        for d in t["Visualization Manager"]["Displays"]:
            if specific(d):
                c = rename(copy.deepcopy(d), ns)
                c["Name"] = ns + ": " + c["Name"]
                vm["Displays"].append(c)
        for p in t["Panels"]:
            if specific(p):
                c = rename(copy.deepcopy(p), ns)
                c["Name"] = ns + ": " + c["Name"]
                cfg["Panels"].append(c)
    view = vm["Views"]["Current"]
    view["Distance"] = float(view.get("Distance", 5.0)) * 1.4  # room for the others
    return cfg


def plant_types(namespaces, timeout):
    import rospy  # only when asking the parameter server
    out = []
    t_end = time.monotonic() + timeout
    for ns in namespaces:
        key = "/" + ns.strip("/") + "/plant/type"
        while True:
            try:
                out.append((ns.strip("/"), str(rospy.get_param(key))))
                break
            except KeyError:
                if time.monotonic() > t_end:
                    sys.exit(f"fel_rviz: {key} is not on the parameter server (is the experiment launched?)")
                time.sleep(0.2)
    return out


def main():
    argv = sys.argv[1:]
    rviz_args = []
    if "--" in argv:
        i = argv.index("--")
        argv, rviz_args = argv[:i], argv[i + 1:]
    # roslaunch adds __name:= and __log:= arguments
    argv = [a for a in argv if not a.startswith("__")]
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("namespaces", nargs="+")
    ap.add_argument("--write", default=None, help="where to write the configuration (default: a temporary file)")
    ap.add_argument("--no-run", action="store_true", help="only write the configuration")
    ap.add_argument("--plant", action="append", default=[], help="NS=TYPE instead of asking the parameter server")
    ap.add_argument("--timeout", type=float, default=30.0)
    a = ap.parse_args(argv)
    given = dict(p.split("=", 1) for p in a.plant)
    if all(ns.strip("/") in given for ns in a.namespaces):
        kinds = [(ns.strip("/"), given[ns.strip("/")]) for ns in a.namespaces]
    else:
        kinds = plant_types(a.namespaces, a.timeout)
    cfg = merged(kinds)
    path = a.write
    if not path:
        fd, path = tempfile.mkstemp(prefix="fel_", suffix=".rviz")
        os.close(fd)
    with open(path, "w") as f:
        f.write("# written by scripts/fel_rviz.py for " + ", ".join(f"{n} ({k})" for n, k in kinds) + "\n")
        yaml.safe_dump(cfg, f, sort_keys=False, default_flow_style=False)
    print(f"fel_rviz: {path}: " + ", ".join(f"/{n}: {k}" for n, k in kinds), flush=True)
    if a.no_run:
        return
    os.execvp("rviz", ["rviz", "-d", path] + rviz_args)


if __name__ == "__main__":
    main()
