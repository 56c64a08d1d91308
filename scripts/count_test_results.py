#!/usr/bin/env python3
"""Counts test cases in JUnit XML results (gtest, rostest, pytest) under a folder.

catkin_test_results adds a gtest file's <testsuites> total to its <testsuite> totals and so
double-counts; this reads every <testcase> once. Prints failing cases and one closing line
'N passed, N failed, N skipped'; exit status 1 if any failed or none ran.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build/test_results")
passed = failed = skipped = 0
for f in sorted(root.rglob("*.xml")):
    try:
        tree = ET.parse(f)
    except ET.ParseError as e:
        print(f"unreadable result file {f}: {e}")
        failed += 1
        continue
    for case in tree.iter("testcase"):
        name = f"{case.get('classname', '')}.{case.get('name', '')}"
        if case.find("failure") is not None or case.find("error") is not None:
            failed += 1
            print(f"FAILED: {name} ({f.name})")
        elif case.find("skipped") is not None or case.get("status") == "notrun":
            skipped += 1
        else:
            passed += 1
print(f"tests: {passed} passed, {failed} failed, {skipped} skipped")
if passed + failed == 0:
    print("no test ran")
sys.exit(1 if failed or passed + failed == 0 else 0)
