"""Runs a unittest module and, when the command line names a .xml file, writes its JUnit XML there
(catkin's run_tests.py reads it; it owns the dashed options of the command line)."""
import os
import sys
import unittest
import xml.etree.ElementTree as ET


def _all(suite):
    for t in suite:
        if isinstance(t, unittest.TestSuite):
            yield from _all(t)
        else:
            yield t


def run(module, suite_name):
    """Runs the tests of `module`; returns the process exit status (0: all passed)."""
    xml_path = None
    if len(sys.argv) > 1 and sys.argv[1].endswith(".xml"):
        xml_path = sys.argv.pop(1)
    suite = unittest.defaultTestLoader.loadTestsFromModule(module)
    tests = list(_all(suite))  # the suite forgets its tests once run
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if xml_path:
        os.makedirs(os.path.dirname(xml_path), exist_ok=True)
        root = ET.Element("testsuite", name=suite_name, tests=str(result.testsRun),
                          failures=str(len(result.failures)), errors=str(len(result.errors)))
        bad = {t.id(): ("failure", m) for t, m in result.failures}
        bad.update({t.id(): ("error", m) for t, m in result.errors})
        for test in tests:
            case = ET.SubElement(root, "testcase", classname=test.id().rsplit(".", 1)[0],
                                 name=test.id().rsplit(".", 1)[1])
            if test.id() in bad:
                kind, msg = bad[test.id()]
                ET.SubElement(case, kind, message=msg.splitlines()[-1]).text = msg
        ET.ElementTree(root).write(xml_path)
    return 0 if result.wasSuccessful() else 1
