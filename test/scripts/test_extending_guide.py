#!/usr/bin/env python3
"""doc/extending.md is a worked example that must work: every code block of the page that starts
with `// <path>` is taken as written, the new core files and the test into a scratch tree, the
`(add)` blocks for src/config/blocks/ into one translation unit (their includes, their factories,
and each `registerX("name", factory) &&` line as one registration), compiled against the built
core and config libraries, and the page's test is run: it must pass. A second case checks that
the page's test can fail (a wrong holding torque is caught)."""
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
lib = build / "devel" / "lib"
s = Suite("extending_guide", a.junit)

page = (src / "doc" / "extending.md").read_text()
blocks = re.findall(r"```cpp\n// (\S+)( \(add\))?\n(.*?)```", page, re.S)


def registration_unit(adds):
    """The (add) fragments as one file: includes first, then the factories in fel::config, and
    the chain lines `registerX("name", f) &&` as registrations."""
    includes, body, regs = [], [], []
    for _, text in adds:
        for line in text.splitlines():
            m = re.match(r'\s*(register(?:Plant|Controller|Reference|Law))\("(\w+)", (\w+)\) &&\s*$', line)
            if line.startswith("#include"):
                includes.append(line)
            elif m:
                regs.append("const bool k_%s = %s(\"%s\", %s);" % (m.group(2), m.group(1), m.group(2), m.group(3)))
            else:
                body.append(line)
    return "\n".join(['#include "feedback_error_learning/config/parsers.hpp"',
                      '#include "feedback_error_learning/config/registry.hpp"'] + includes +
                     ["namespace fel {", "namespace config {", "namespace {"] + body + regs +
                     ["}  // namespace", "}  // namespace config", "}  // namespace fel", ""])


def build_and_run(tmp, test_text):
    tmp = Path(tmp)
    sources = []
    adds = []
    for path, add, text in blocks:
        if add:
            adds.append((path, text))
            continue
        if path.startswith("test/"):
            text = test_text(text)
        f = tmp / path
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
        if f.suffix == ".cpp":
            sources.append(str(f))
    reg = tmp / "registration.cpp"
    reg.write_text(registration_unit(adds))
    sources.append(str(reg))
    exe = tmp / "guide_test"
    cmd = ["g++", "-std=c++17", "-O1", "-Wall", "-Wextra", "-I", str(tmp / "include"), "-I", str(src / "include"),
           "-isystem", "/usr/include/eigen3", *sources, "-L", str(lib), "-Wl,-rpath," + str(lib),
           "-lfeedback_error_learning_config", "-lfeedback_error_learning_core", "-lyaml-cpp", "-lgtest",
           "-lgtest_main", "-pthread", "-o", str(exe)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, "the page's code does not compile:\n" + r.stderr[-4000:]
    return subprocess.run([str(exe)], capture_output=True, text=True, timeout=600)


with s.case("page_has_the_worked_example"):
    paths = [p for p, _, _ in blocks]
    for p in ("include/feedback_error_learning/core/plants/pendulum.hpp", "src/core/plants/pendulum.cpp",
              "src/config/blocks/plants.cpp", "include/feedback_error_learning/core/laws/static_fel.hpp",
              "src/core/laws/static_fel.cpp", "src/config/blocks/laws.cpp", "test/unit/test_extending_example.cpp"):
        assert p in paths, "doc/extending.md has no code block for " + p
    # The registration files the page names exist and use the same chain form.
    for f in ("plants.cpp", "laws.cpp"):
        assert "const bool kRegistered" in (src / "src/config/blocks" / f).read_text(), f

with s.case("worked_example_compiles_and_its_test_passes"):
    with tempfile.TemporaryDirectory() as tmp:
        r = build_and_run(tmp, lambda t: t)
        print(r.stdout[-1500:])
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
        assert "[  PASSED  ] 2 tests" in r.stdout, r.stdout[-2000:]

with s.case("worked_example_test_can_fail"):
    # The same test with a wrong holding torque (sin r replaced by r) must fail.
    with tempfile.TemporaryDirectory() as tmp:
        r = build_and_run(tmp, lambda t: t.replace("std::sin(0.5)", "0.5"))
        assert r.returncode != 0 and "StaticFelLearnsThePendulumsHoldingTorque" in r.stdout, r.stdout[-2000:]

sys.exit(s.finish())
