#!/usr/bin/env python3
"""Counts JUnit XML test results under a directory: prints one line per file and the summary
line 'N passed, N failed' (failed = failures + errors, counted per <testcase>). A result file
that cannot be parsed, or a test binary that crashed before writing one (catkin then writes a
'MISSING-RESULT' failure), counts as failed. Each failure is printed with the last lines of its
message (and of the test's own output, when the result file holds it), just before the summary
line, so that a log that keeps only its tail still says why. Exit status 1 when anything failed
or nothing ran."""
import sys
import xml.etree.ElementTree as ET

TAIL_LINES = 12


def tail(text, n=TAIL_LINES):
    lines = [x for x in (text or "").strip().splitlines() if x.strip()]
    return ["    | " + x[:300] for x in lines[-n:]]


def why(case, tree_root):
    """The last lines of a failing testcase's message, then of its system-out."""
    out = []
    for tag in ("failure", "error"):
        x = case.find(tag)
        if x is not None:
            msg, body = x.get("message") or "", x.text or ""
            out += tail(body if msg.strip() in body else msg + "\n" + body)
    so = case.find("system-out")
    if so is None:
        so = tree_root.find("system-out")
    if so is not None and so.text and so.text.strip():
        out.append("    | -- its output, last lines:")
        out += tail(so.text, 8)
    return out
from pathlib import Path


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "build/test_results")
    passed = failed = skipped = 0
    failures = []
    for f in sorted(root.rglob("*.xml")):
        try:
            tree = ET.parse(f)
        except ET.ParseError as e:
            failed += 1
            failures.append(f"{f.name}: unreadable result file ({e})")
            continue
        p = fl = sk = 0
        # A rostest-*.xml aggregates the rosunit-*.xml its test node wrote (one passing
        # testcase per <test>): count only its failures (a crashed or timed-out test node),
        # so that passing rostest cases are not counted twice.
        aggregate = f.name.startswith("rostest-")
        for case in tree.iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                fl += 1
                failures.append(f"{f.name}: {name}\n" + "\n".join(why(case, tree.getroot())))
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                sk += 1
            elif not aggregate:
                p += 1
        print(f"{f.relative_to(root)}: {p} passed, {fl} failed, {sk} skipped")
        passed, failed, skipped = passed + p, failed + fl, skipped + sk
    for x in failures:
        print(f"FAILED: {x}")
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
