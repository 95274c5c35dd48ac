#!/usr/bin/env python3
"""The launch files explain themselves: `roslaunch --ros-args` lists no argument of
launch/*.launch as required (each has a default) and none as undocumented, and every argument
appears in doc/ros_api.md's table for its launch file.
"""
import glob
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("launch_args", a.junit)
src = os.path.abspath(a.source)
doc = open(os.path.join(src, "doc", "ros_api.md"), encoding="utf-8").read()

for path in sorted(glob.glob(os.path.join(src, "launch", "*.launch"))):
    name = os.path.basename(path)
    with s.case(name):
        env = dict(os.environ, ROS_PACKAGE_PATH=src + ":" + os.environ.get("ROS_PACKAGE_PATH", ""))
        r = subprocess.run(["roslaunch", "--ros-args", path], capture_output=True, text=True, timeout=120, env=env)
        assert r.returncode == 0, r.stderr
        out = r.stdout
        assert "Required Arguments" not in out, out
        listed = re.findall(r"^  (\w+) \(default ", out, re.M)
        assert listed, out
        assert "undocumented" not in out, out
        # the page's section for this file: from its ### heading to the next heading
        m = re.search(r"^### `%s`\n(.*?)(?=^##)" % re.escape(name), doc, re.M | re.S)
        assert m, "doc/ros_api.md has no section ### `%s`" % name
        missing = [arg for arg in listed if "| `%s` |" % arg not in m.group(1)]
        assert not missing, "arguments of %s missing from doc/ros_api.md: %s" % (name, missing)
        print("  %s: %d arguments, all with defaults, docs and a row in doc/ros_api.md" % (name, len(listed)))

sys.exit(s.finish())
