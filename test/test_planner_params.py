#!/usr/bin/python3
"""rostest (test/planner_params.test): the node checks every parameter at startup and names the bad
one; set parameters override config/planner.yaml; the launch file sets a parameter only for an arg
that is given."""
import os
import select
import subprocess
import sys
import tempfile
import time
import unittest

import roslib.packages
import rostest

PKG = "ascent_planner"
CONFIG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "config")


def node_binary():
    return roslib.packages.find_node(PKG, "ascent_planner_node")[0]


class NodeParameters(unittest.TestCase):
    runs = 0

    def start(self, *params):
        """Starts the node under a fresh name with private parameters `name:=value`."""
        NodeParameters.runs += 1
        name = "params_probe_%d_%d" % (os.getpid(), NodeParameters.runs)
        args = [node_binary(), "__name:=" + name] + ["_" + p for p in params]
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
        return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env), name

    def fails_naming(self, expected, *params):
        proc, _ = self.start(*params)
        out, _ = proc.communicate(timeout=60)
        self.assertEqual(proc.returncode, 1, "%s: %s" % (params, out))
        self.assertIn(expected, out, params)

    def test_a_bad_parameter_stops_the_node_with_its_name(self):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("solver: slsqp\nhessian: exact\nnodes: 41\nsteps: 1000\nrefine: 8\n")  # max_solve_time missing
        cases = [
            ("~nodes: must be in [3, 401] (got 0)", "nodes:=0"),
            ("~nodes: must be an integer", "nodes:=many"),
            ("~nodes: must be an integer", "nodes:=41.5"),
            ("~steps: must be in [nodes - 1, 100000]", "steps:=10"),
            ("~refine: must be in [1, 64] (got 100)", "refine:=100"),
            ("~max_solve_time: must be in (0, 3600] s", "max_solve_time:=-1.0"),
            ("~solver: solver must be 'ipopt' or 'slsqp' (got 'cplex')", "solver:=cplex"),
            ("~reference_rate: must be in (0, 1000] Hz", "reference_rate:=0.0"),
            ("~frame_id: must be a tf2 frame name", "frame_id:=/map"),
            ("~default_scenario: unknown scenario", "default_scenario:=case9"),
            ("~config_file: /nonexistent/via200.yaml: cannot open file", "config_file:=/nonexistent/via200.yaml"),
            ("~planner_file: %s: missing key 'max_solve_time'" % f.name, "planner_file:=" + f.name),
            ("~diagnostic_period: must be in (0, 60] s", "diagnostic_period:=0.0"),
            ("~nodez: unknown parameter", "nodez:=41"),
        ]
        for expected, param in cases:
            self.fails_naming(expected, param)
        os.unlink(f.name)

    def test_set_parameters_override_planner_yaml(self):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("solver: slsqp\nhessian: exact\nnodes: 17\nsteps: 1000\nrefine: 8\nmax_solve_time: 42\n")
        for params, expected in (((), "ipopt, 41 nodes, 1000 steps, refine 8, max 180 s"),
                                 (("planner_file:=" + f.name,), "slsqp, 17 nodes, 1000 steps, refine 8, max 42 s"),
                                 (("planner_file:=" + f.name, "nodes:=21", "max_solve_time:=7"),
                                  "slsqp, 21 nodes, 1000 steps, refine 8, max 7 s")):
            proc, _ = self.start(*params)
            line, deadline = "", time.time() + 60
            while time.time() < deadline and "scenarios, default" not in line:
                if select.select([proc.stdout], [], [], 1.0)[0]:
                    line = proc.stdout.readline()
                    if not line:
                        break
            proc.terminate()
            proc.communicate(timeout=30)
            self.assertIn(expected, line, params)
        os.unlink(f.name)

    def dump(self, *args):
        out = subprocess.run(["roslaunch", "--dump-params", PKG, "ascent_planner.launch", *args],
                             capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        return out.stdout

    def test_empty_args_leave_the_node_defaults_and_given_ones_set_the_parameter(self):
        plain = self.dump()
        for name in ("nodes", "steps", "refine", "max_solve_time", "solver", "frame_id", "reference_rate",
                     "config_file", "scenarios_file", "planner_file", "default_scenario"):
            self.assertNotIn("/ascent_planner/%s:" % name, plain)
        given = self.dump("nodes:=17", "max_solve_time:=30", "solver:=ipopt", "reference_rate:=5")
        self.assertIn("/ascent_planner/nodes: 17", given)
        self.assertIn("/ascent_planner/max_solve_time: 30.0", given)
        self.assertIn("/ascent_planner/solver: ipopt", given)
        self.assertIn("/ascent_planner/reference_rate: 5.0", given)
        self.assertNotIn("/ascent_planner/steps:", given)


if __name__ == "__main__":
    rostest.rosrun(PKG, "planner_params", NodeParameters)
