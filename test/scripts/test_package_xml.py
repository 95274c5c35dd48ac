#!/usr/bin/env python3
"""package.xml declares what the package uses, with rosdep keys, and doc/installing.md lists them:

- every catkin component of CMakeLists.txt's find_package(catkin COMPONENTS ...) and every
  third-party find_package is a dependency, under its rosdep key (eigen, yaml-cpp,
  nlohmann-json-dev, cli11, gtest: rosdistro's rosdep/base.yaml);
- every module imported by the Python programs (scripts/, test/) is the standard library's, the
  package's own, or a declared key (rospy, rosbag, python3-yaml, ...);
- every command-line tool the tests and scripts run (rosbag, rosnode, rosservice, rostopic,
  roslaunch) belongs to a declared package;
- doc/installing.md's table lists exactly the keys of package.xml, each with the dependency type
  package.xml gives it. (Whether a key exists in rosdistro was checked against its published
  rosdep/base.yaml, rosdep/python.yaml and noetic/distribution.yaml when it was chosen; this test
  runs offline.)
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
s = Suite("package_xml", a.junit)
src = os.path.abspath(a.source)
root = ET.parse(os.path.join(src, "package.xml")).getroot()
deps = {}
for tag in ("buildtool_depend", "depend", "build_depend", "exec_depend", "test_depend"):
    for e in root.findall(tag):
        deps.setdefault(e.text.strip(), set()).add(tag)
cmake = open(os.path.join(src, "CMakeLists.txt")).read()

# Python module -> rosdep key providing it.
MODULE_KEYS = {"rospy": "rospy", "rosbag": "rosbag", "roslib": "roslib", "rostest": "rostest",
               "roslaunch": "roslaunch", "rospkg": "python3-rospkg", "yaml": "python3-yaml",
               "numpy": "python3-numpy", "scipy": "python3-scipy", "matplotlib": "python3-matplotlib",
               "std_msgs": "std_msgs", "std_srvs": "std_srvs", "diagnostic_msgs": "diagnostic_msgs",
               "rosgraph_msgs": "rosgraph_msgs", "rosgraph": "rosgraph", "tf2_ros": "tf2_ros", "tf2_msgs": "tf2_msgs",
               "geometry_msgs": "geometry_msgs", "sensor_msgs": "sensor_msgs",
               "visualization_msgs": "visualization_msgs", "dynamic_reconfigure": "dynamic_reconfigure"}
OWN = {"feedback_error_learning", "fel_junit", "fel_rostest", "test_recorder"}
# find_package name -> rosdep key
CMAKE_KEYS = {"Eigen3": "eigen", "yaml-cpp": "yaml-cpp", "nlohmann_json": "nlohmann-json-dev", "CLI11": "cli11",
              "rostest": "rostest", "rviz": "rviz", "Qt5": "qtbase5-dev"}
# command-line tool -> the package that installs it
TOOL_KEYS = {"rosbag": "rosbag", "rosnode": "rosnode", "rosservice": "rosservice", "rostopic": "rostopic",
             "roslaunch": "roslaunch", "rosrun": "rosbash", "rospack": "rospack", "catkin_make": "catkin",
             "Xvfb": "xvfb", "convert": "imagemagick"}


def python_programs():
    for d in ("scripts", "test/ros", "test/scripts"):
        for f in sorted(os.listdir(os.path.join(src, d))):
            p = os.path.join(src, d, f)
            if os.path.isfile(p) and (f.endswith(".py") or open(p, errors="replace").readline().startswith("#!/usr/bin/env python")):
                yield os.path.join(d, f), open(p).read()


with s.case("cmake_dependencies_are_declared"):
    m = re.search(r"find_package\(catkin REQUIRED COMPONENTS(.*?)\)", cmake, re.S)
    comps = m.group(1).split()
    missing = [c for c in comps if c not in deps]
    for name, key in CMAKE_KEYS.items():
        if re.search(r"find_package\(%s\b" % re.escape(name), cmake) and key not in deps:
            missing.append("%s (find_package %s)" % (key, name))
    if "catkin_add_gtest" in cmake and "gtest" not in deps:
        missing.append("gtest")
    assert not missing, "used by CMakeLists.txt, not in package.xml: %s" % missing
    # build-time only where the code needs it at build time
    assert deps["cli11"] == {"build_depend"} and "message_generation" in deps

with s.case("python_imports_are_declared"):
    stdlib = set(sys.stdlib_module_names)
    missing = []
    for rel, text in python_programs():
        for mod in re.findall(r"^\s*(?:import|from)\s+([A-Za-z_][A-Za-z0-9_]*)", text, re.M):
            if mod in stdlib or mod in OWN:
                continue
            key = MODULE_KEYS.get(mod)
            if key is None or key not in deps:
                missing.append("%s: import %s (%s)" % (rel, mod, key or "no rosdep key known: add it to MODULE_KEYS"))
    assert not missing, "\n".join(missing)

with s.case("command_line_tools_are_declared"):
    missing, seen = [], set()
    for rel, text in python_programs():
        for tool, key in TOOL_KEYS.items():
            # an argument list ["rosbag", ...] or a shell command "rosrun ...", "... && rospack ..."
            if re.search(r'\[\s*"%s"\s*,|"%s |(&&|;) %s ' % ((re.escape(tool),) * 3), text):
                seen.add(tool)
                if key not in deps:
                    missing.append("%s runs %s (package %s)" % (rel, tool, key))
    assert not missing, "\n".join(missing)
    assert {"rosbag", "rosnode", "rosrun", "rospack", "roslaunch", "catkin_make"} <= seen, seen  # the check sees them

with s.case("installing_md_lists_every_key"):
    doc = open(os.path.join(src, "doc", "installing.md"), encoding="utf-8").read()
    table = {}
    for key, kind in re.findall(r"^\| `([a-z0-9_.+-]+)` \| ([a-z_, ]+) \|", doc, re.M):
        table[key] = {k.strip() for k in kind.split(",")}
    assert set(table) == set(deps), "only in package.xml: %s; only in doc/installing.md: %s" % (
        sorted(set(deps) - set(table)), sorted(set(table) - set(deps)))
    wrong = {k: (sorted(table[k]), sorted(deps[k])) for k in deps if table[k] != deps[k]}
    assert not wrong, "dependency types differ (doc, package.xml): %s" % wrong

sys.exit(s.finish())
