#!/usr/bin/env python3
"""DESIGN §2: the core library is ROS-free. Checks (1) no ROS, yaml or json include under
include/feedback_error_learning/core and src/core, (2) the built core library links no ROS
library (its ELF NEEDED entries), (3) the build's include check rejects <ros/ros.h> and any Boost
header but the header-only Boost.Odeint (the continuous-time solver) with the uBLAS vector and
matrix its stiff stepper needs."""
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

a = args()
src = Path(a.source)
build = Path(a.fel_sim).resolve().parent
s = Suite("core_is_ros_free", a.junit)

FORBIDDEN = re.compile(r'#\s*include\s*[<"](ros|roscpp|rosbag|tf2|std_msgs|nodelet|yaml-cpp|nlohmann)/')

with s.case("no_forbidden_includes"):
    bad = []
    for d in (src / "include/feedback_error_learning/core", src / "src/core"):
        for f in d.rglob("*"):
            if f.suffix in (".hpp", ".h", ".cpp"):
                for i, line in enumerate(f.read_text().splitlines(), 1):
                    if FORBIDDEN.search(line):
                        bad.append(f"{f}:{i}: {line.strip()}")
    assert not bad, "core includes ROS / file-format headers:\n" + "\n".join(bad)

with s.case("core_library_links_no_ros"):
    libs = list(build.rglob("libfeedback_error_learning_core.so"))
    assert libs, f"libfeedback_error_learning_core.so not found under {build}"
    out = subprocess.run(["readelf", "-d", str(libs[0])], capture_output=True, text=True, check=True).stdout
    needed = re.findall(r"\[(.*?)\]", "\n".join(l for l in out.splitlines() if "NEEDED" in l))
    ros = [n for n in needed if re.match(r"lib(roscpp|rosbag|rostime|rosconsole|xmlrpcpp|cpp_common|yaml-cpp)", n)]
    assert needed, "no NEEDED entries read"
    assert not ros, f"core links ROS / yaml libraries: {ros}"

with s.case("build_check_rejects_a_ros_include"):
    # Debian's ROS headers are in /usr/include, so the build enforces ROS-freeness with
    # cmake/check_core_includes.cmake (run before the core library is compiled).
    check = src / "cmake/check_core_includes.cmake"
    with tempfile.TemporaryDirectory() as tmp:
        bad = Path(tmp) / "bad.cpp"
        bad.write_text('#include "feedback_error_learning/core/sim/engine.hpp"\n#include <ros/ros.h>\n')
        r = subprocess.run(["cmake", f"-DFILES={bad}", "-P", str(check)], capture_output=True, text=True)
        assert r.returncode != 0, "the include check accepted <ros/ros.h>"
        assert "ros/ros.h" in r.stderr and "bad.cpp" in r.stderr, r.stderr[-500:]
        good = Path(tmp) / "good.cpp"
        good.write_text('#include <vector>\n#include <Eigen/Dense>\n#include "feedback_error_learning/core/types.hpp"\n'
                        '#include <boost/numeric/odeint.hpp>\n#include <boost/numeric/ublas/matrix.hpp>\n'
                        '#include <boost/numeric/ublas/vector.hpp>\n')
        r = subprocess.run(["cmake", f"-DFILES={good}", "-P", str(check)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-500:]
        # Only Boost.Odeint (and the two uBLAS containers) is let in, and a ROS header stays out
        # next to it.
        for header in ("boost/asio.hpp", "boost/numeric/ublas/lu.hpp", "boost/thread.hpp", "ros/ros.h"):
            other = Path(tmp) / "other.cpp"
            other.write_text(f'#include <boost/numeric/odeint.hpp>\n#include <{header}>\n')
            r = subprocess.run(["cmake", f"-DFILES={other}", "-P", str(check)], capture_output=True, text=True)
            assert r.returncode != 0, f"the include check accepted <{header}>"
            assert header in r.stderr, r.stderr[-500:]
    r = subprocess.run(["cmake", f"-DROOTS={src / 'include/feedback_error_learning/core'};{src / 'src/core'}",
                        "-P", str(check)], capture_output=True, text=True)
    assert r.returncode == 0, "the core itself fails the include check:\n" + r.stderr[-2000:]

sys.exit(s.finish())
