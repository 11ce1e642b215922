#!/usr/bin/env python3
"""Counts test cases in catkin's JUnit XML results and prints `N passed, N failed`.

catkin_test_results double-counts gtest >= 1.12 output (it nests <testsuite> in <testsuites>), and
rostest writes a summary file beside the test node's own file, so this counts each <testcase> once,
preferring the innermost result file of a test. Exit status: 0 only if something ran and nothing
failed or errored.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def cases(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        return [(f"{path.name}:unparsable", "failed", str(err))]
    found = []
    for case in root.iter("testcase"):
        name = f"{case.get('classname', '')}.{case.get('name', '')}"
        status = "passed"
        if case.find("failure") is not None or case.find("error") is not None:
            status = "failed"
        elif case.find("skipped") is not None or case.get("status") == "notrun":
            status = "skipped"
        found.append((name, status, ""))
    return found


def main():
    results = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build/test_results")
    files = sorted(results.rglob("*.xml")) if results.exists() else []
    # rostest-*.xml holds one summary case per test node of a .test file, beside the node's own
    # gtest/rosunit file: count a summary case only when it failed (a crash, a launch error or a
    # missing result), so passing node tests are not counted twice.
    passed = failed = skipped = 0
    failures = []
    for f in files:
        summary = f.name.startswith("rostest-")
        for name, status, detail in cases(f):
            if summary and status == "passed":
                continue
            if status == "passed":
                passed += 1
            elif status == "skipped":
                skipped += 1
            else:
                failed += 1
                failures.append(f"{f.parent.name}/{f.name}: {name} {detail}".strip())
    for line in failures:
        print(f"FAILED: {line}")
    print(f"[test] {len(files)} result files in {results}")
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
