"""Tiny test harness for test/scripts/test_*.py: collects named checks and writes a JUnit XML
file that scripts/count_results.py (and catkin_test_results) read.

usage inside a test script:
    from fel_junit import Suite
    s = Suite("scipy_crosscheck")
    with s.case("second_order_step"):
        assert abs(a - b) < 1e-9, f"difference {abs(a-b)}"
    s.skip("needs_root", "not root")   # recorded as skipped, with the reason
    sys.exit(s.finish())      # writes --junit XML, returns 0 / 1
"""
import argparse
import contextlib
import sys
import time
import traceback
import xml.etree.ElementTree as ET


def args():
    ap = argparse.ArgumentParser()
    ap.add_argument("--junit", required=True, help="JUnit XML file to write")
    ap.add_argument("--fel-sim", default="build/fel_sim", help="path of the fel_sim binary")
    ap.add_argument("--source", default=".", help="package source directory")
    return ap.parse_args()


class Suite:
    def __init__(self, name, junit=None):
        self.name = name
        self.junit = junit
        self.cases = []

    @contextlib.contextmanager
    def case(self, name):
        t0 = time.time()
        try:
            yield
            self.cases.append((name, time.time() - t0, None))
            print(f"[ OK ] {self.name}.{name}")
        except Exception:  # noqa: BLE001 - every failure is recorded, not raised
            msg = traceback.format_exc()
            self.cases.append((name, time.time() - t0, msg))
            print(f"[FAILED] {self.name}.{name}\n{msg}")

    def skip(self, name, reason):
        """Records `name` as skipped (JUnit <skipped>), printing the reason."""
        self.cases.append((name, 0.0, None, reason))
        print(f"[SKIPPED] {self.name}.{name}: {reason}")

    def finish(self):
        root = ET.Element("testsuite", name=self.name, tests=str(len(self.cases)),
                          failures=str(sum(1 for c in self.cases if c[2])), errors="0")
        for name, dt, msg, *skipped in self.cases:
            tc = ET.SubElement(root, "testcase", classname=self.name, name=name, time=f"{dt:.3f}")
            if msg:
                ET.SubElement(tc, "failure", message=msg.strip().splitlines()[-1]).text = msg
            if skipped:
                ET.SubElement(tc, "skipped", message=skipped[0])
        if self.junit:
            import os
            os.makedirs(os.path.dirname(os.path.abspath(self.junit)), exist_ok=True)
            ET.ElementTree(root).write(self.junit, encoding="utf-8", xml_declaration=True)
        failed = sum(1 for c in self.cases if c[2])
        skipped = sum(1 for c in self.cases if len(c) > 3)
        print(f"{len(self.cases) - failed - skipped} passed, {failed} failed"
              + (f", {skipped} skipped" if skipped else ""))
        return 1 if failed or not self.cases else 0
