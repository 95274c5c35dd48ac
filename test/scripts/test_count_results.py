#!/usr/bin/env python3
"""scripts/count_results.py, the suite's last word: it counts JUnit results and says why each
failure failed, just before the summary line (CI keeps only the tail of the log)."""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fel_junit import Suite, args  # noqa: E402

PASSING = """<?xml version="1.0"?><testsuite name="a" tests="2" failures="0" errors="0">
<testcase classname="a" name="one" time="0.1"/><testcase classname="a" name="two" time="0.1"/></testsuite>"""
FAILING = """<?xml version="1.0"?><testsuite name="b" tests="2" failures="1" errors="0">
<testcase classname="__main__.Injection" name="test_refused" time="1.0"><failure type="AssertionError">Traceback:
  File "t.py", line 3, in test_refused
AssertionError: 999 != 1000 : recorder refused 999 of 1000 on plant/loop_status</failure></testcase>
<testcase classname="b" name="fine" time="0.1"/>
<system-out><![CDATA[lockstep: injected 27000 messages in 9.5 s]]></system-out></testsuite>"""


def run(files):
    d = tempfile.mkdtemp(prefix="count_results_")
    for name, text in files.items():
        with open(os.path.join(d, name), "w") as f:
            f.write(text)
    p = subprocess.run([sys.executable, os.path.join(a.source, "scripts", "count_results.py"), d],
                       capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout.strip().splitlines()


a = args()
s = Suite("count_results", a.junit)
with s.case("all_passing_exit_0_and_summary_last"):
    rc, lines = run({"rosunit-a.xml": PASSING})
    assert rc == 0, (rc, lines)
    assert lines[-1] == "2 passed, 0 failed", lines
with s.case("a_failure_prints_its_reason_before_the_summary"):
    rc, lines = run({"rosunit-a.xml": PASSING, "rosunit-b.xml": FAILING})
    assert rc == 1, (rc, lines)
    assert lines[-1] == "3 passed, 1 failed", lines
    i = next(i for i, x in enumerate(lines) if x.startswith("FAILED: rosunit-b.xml: __main__.Injection.test_refused"))
    reason = "\n".join(lines[i + 1:-1])
    assert "recorder refused 999 of 1000 on plant/loop_status" in reason, lines
    assert "injected 27000 messages" in reason, lines  # the test's own output
    assert reason.count("recorder refused 999") == 1, reason
with s.case("an_unreadable_file_is_a_failure"):
    rc, lines = run({"rosunit-a.xml": PASSING, "gtest-c.xml": "<testsuite"})
    assert rc == 1 and lines[-1] == "2 passed, 1 failed", lines
with s.case("nothing_ran_is_a_failure"):
    rc, lines = run({})
    assert rc == 1 and lines[-1] == "0 passed, 0 failed", lines
sys.exit(s.finish())
