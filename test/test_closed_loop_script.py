#!/usr/bin/python3
"""Tests of scripts/closed_loop (run by `make run_tests` through catkin): its arguments, the
simulator's line-numbered error for a bad wind file, and one short headless flight (case 1's plan,
open loop, in half the jet stream) with the documented JSON keys and trajectory CSV.

Writes JUnit XML to the path given as first argument, like gtest does, so catkin_test_results counts it.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNNER = os.path.join(ROOT, "scripts", "closed_loop")
TOOL = os.path.join(ROOT, ".devel/lib/ascent_planner/ascent_plan")
HEADER = ("time_s,speed_mps,gamma_rad,heading_rad,north_m,east_m,altitude_m,throttle,thrust_n,alpha_rad,bank_rad,"
          "wind_north_mps,wind_east_mps")
KEYS = ["final_position_error_m", "final_altitude_error_m", "final_heading_error_deg", "max_airspace_excursion_m",
        "replans", "wall_s"]


def run(*args, timeout=900):
    return subprocess.run(["/usr/bin/python3", RUNNER, *args], capture_output=True, text=True, timeout=timeout)


class Arguments(unittest.TestCase):
    def test_bad_arguments_are_rejected_with_a_message(self):
        for args in (["--sim-wind", "gale"], ["--wind-scale", "-1"], ["--controller", "pid"],
                     ["--turbulence-mps", "1"], ["--seed", "-3"], ["--sim-wind", "file:"],
                     ["--first-plan-margin-m", "-5"], ["--wind-uncertainty", "1.5"]):
            r = run(*args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn("closed_loop: error:", r.stderr, args)

    def test_a_bad_wind_file_gives_the_planners_line_numbered_error(self):
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write("altitude_m,wind_east_mps,wind_north_mps\n0,1,0\n1000,abc,0\n")
        r = run("--sim-wind", "file:" + f.name, timeout=120)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn(f.name + ":3: column wind_east_mps is not a number: 'abc'", r.stderr)
        self.assertEqual(r.stdout, "")


class Flight(unittest.TestCase):
    def test_a_headless_flight_prints_the_summary_and_writes_the_flown_csv(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "flown.csv")
            r = run("--scenario", "case1", "--controller", "open_loop", "--wind-scale", "0.5", "--csv", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            summary = json.loads(r.stdout)
            self.assertEqual(list(summary), KEYS)
            self.assertEqual(summary["replans"], 0)
            self.assertGreater(summary["final_position_error_m"], 0.0)
            with open(out) as f:
                self.assertEqual(f.readline().strip(), HEADER)
                rows = list(csv.DictReader(f, fieldnames=HEADER.split(",")))
            self.assertGreater(len(rows), 1000)
            self.assertEqual(float(rows[0]["time_s"]), 0.0)
            # The wind columns are the simulated wind: half the jet stream at the flown altitude.
            for row in (rows[0], rows[len(rows) // 2], rows[-1]):
                env = subprocess.run([TOOL, "environment", "--altitude-m", row["altitude_m"]], capture_output=True,
                                     text=True, check=True)
                jet = json.loads(env.stdout)
                self.assertAlmostEqual(float(row["wind_east_mps"]), 0.5 * jet["wind_east_mps"], places=4)
                self.assertAlmostEqual(float(row["wind_north_mps"]), 0.5 * jet["wind_north_mps"], places=4)


if __name__ == "__main__":
    import junit_runner

    sys.exit(junit_runner.run(sys.modules[__name__], "test_closed_loop_script"))
