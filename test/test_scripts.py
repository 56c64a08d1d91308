#!/usr/bin/python3
"""Tests of the command line and the scripts (run by `make run_tests` through catkin).

Writes JUnit XML to the path given as first argument, like gtest does, so catkin_test_results counts it.
"""
import importlib.machinery
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.environ.get("ASCENT_PLAN", os.path.join(ROOT, ".devel/lib/ascent_planner/ascent_plan"))
PY = "/usr/bin/python3"


def run(*args):
    return subprocess.run([TOOL, *args], capture_output=True, text=True)


def load_script(name):
    loader = importlib.machinery.SourceFileLoader(name, os.path.join(ROOT, "scripts", name))
    spec = importlib.util.spec_from_loader(name, loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


class CommandLine(unittest.TestCase):
    def test_trim_prints_the_documented_keys(self):
        r = run("trim", "--altitude-m", "0", "--gamma-deg", "0")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = json.loads(r.stdout)
        for k in ("speed_mps", "alpha_deg", "thrust_n"):
            self.assertIn(k, d)
        self.assertAlmostEqual(d["speed_mps"], 8.43, delta=0.005 * 8.43)

    def test_environment_prints_the_documented_keys(self):
        r = run("environment", "--altitude-m", "12135")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = json.loads(r.stdout)
        for k in ("density_kgpm3", "temperature_k", "pressure_pa", "wind_east_mps", "wind_north_mps", "total_mass_kg"):
            self.assertIn(k, d)
        self.assertAlmostEqual(d["wind_east_mps"], 42.6254, places=4)

    def test_bad_arguments_and_files_fail_with_a_message(self):
        for args in (["trim", "--altitude-m", "abc", "--gamma-deg", "0"], ["trim", "--gamma-deg", "0"], ["nonsense"],
                     ["environment", "--altitude-m", "0", "--config", "/nonexistent.yaml"]):
            r = run(*args)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertTrue(r.stderr.strip() or r.stdout.strip(), args)
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("airship: {mass_kg: 1}\n")
        r = run("environment", "--altitude-m", "0", "--config", f.name)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("missing key", r.stderr)

    def test_simulate_writes_the_trajectory_csv(self):
        with tempfile.TemporaryDirectory() as d:
            ctrl, out = os.path.join(d, "c.csv"), os.path.join(d, "t.csv")
            with open(ctrl, "w") as f:
                f.write("time_s,throttle,alpha_rad,bank_rad\n0,1,0.03,0\n600,1,0.03,0.05\n")
            r = run("simulate", "--controls", ctrl, "--csv", out, "--dt-s", "10")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out) as f:
                lines = f.read().splitlines()
            self.assertEqual(lines[0], "time_s,speed_mps,gamma_rad,heading_rad,north_m,east_m,altitude_m,throttle,"
                                       "thrust_n,alpha_rad,bank_rad,wind_north_mps,wind_east_mps")
            self.assertEqual(len(lines), 1 + 61)
            with open(ctrl, "w") as f:
                f.write("time_s,throttle,alpha_rad,bank_rad\n0,1,0.03,0\n600,1,abc,0\n")
            r = run("simulate", "--controls", ctrl, "--csv", out)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn(":3:", r.stderr)  # names the line

    def test_solve_defaults_come_from_planner_yaml(self):
        with tempfile.TemporaryDirectory() as d:
            for name in ("via200.yaml", "scenarios.yaml"):
                os.symlink(os.path.join(ROOT, "config", name), os.path.join(d, name))
            with open(os.path.join(ROOT, "config", "planner.yaml")) as f:
                text = f.read()
            env = dict(os.environ, ASCENT_PLANNER_CONFIG_DIR=d)
            with open(os.path.join(d, "planner.yaml"), "w") as f:
                f.write(text.replace("nodes: 41", "nodes: 17").replace("max_solve_time: 180", "max_solve_time: 42"))
            r = subprocess.run([TOOL, "solve", "--help"], capture_output=True, text=True, env=env)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertRegex(r.stdout, r"--nodes INT=17 ")
            self.assertRegex(r.stdout, r"--max-time-s FLOAT=42 ")
            self.assertRegex(r.stdout, r"--steps INT=1000 ")
            with open(os.path.join(d, "planner.yaml"), "w") as f:
                f.write(text.replace("refine: 8", "refine: eight"))
            r = subprocess.run([TOOL, "solve", "--scenario", "case1"], capture_output=True, text=True, env=env)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("planner.yaml: refine: must be a number", r.stderr)


class PlanningCommands(unittest.TestCase):
    def test_solve_rejects_an_unknown_backend_and_a_flag_it_does_not_have(self):
        for args, why in ((["--solver", "cplex"], "--solver"), (["--sharpness", "200"], "--sharpness"),
                          (["--hessian", "bfgs"], "--hessian"), (["--nodes", "2"], "nodes"),
                          (["--solver", "slsqp", "--hessian", "exact"], "--hessian applies to --solver ipopt only")):
            r = run("solve", "--scenario", "case1", "--quiet", *args)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn(why, r.stdout + r.stderr, args)

    def test_bench_and_sweep_reject_the_flags_they_do_not_honour(self):
        # They plan the scenarios' own winds; --hold-wind is solve's.
        for cmd in ("bench", "sweep"):
            for args in (["--wind", "none"], ["--wind-profile", __file__], ["--hold-wind"]):
                r = run(cmd, "--quiet", *args)
                self.assertNotEqual(r.returncode, 0, (cmd, args))
                self.assertIn(args[0], r.stdout + r.stderr, (cmd, args))

    def test_bench_replans_each_verified_plan_from_six_mid_flight_states(self):
        r = run("bench", "--solver", "ipopt", "--replans", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        for case in ("case1", "case2", "case3", "case4"):  # its cold row and six replans
            self.assertEqual(sum(l.startswith(f"| {case} | ipopt | ") for l in lines), 7, r.stdout)
        self.assertIn("| case1 | ipopt | 50 %, 500 m N, 50 m down | yes |", r.stdout)
        self.assertRegex(r.stdout, r"ipopt replans: [0-9]+ of 24 verified; wall median [0-9.]+ s")

    def test_sweep_prints_its_summary_and_writes_one_row_per_request(self):
        with tempfile.TemporaryDirectory() as d:
            csv = os.path.join(d, "sweep.csv")
            r = run("sweep", "--count", "2", "--nodes", "41", "--steps", "200", "--refine", "1", "--csv", csv)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertRegex(r.stdout, r"\| all \| [0-9]+ \| [0-9]+ \|")
            self.assertIn("station_calm", r.stdout)
            self.assertIn("stations from case2", r.stdout)  # the default
            with open(csv) as f:
                rows = f.read().splitlines()
            self.assertTrue(rows[0].startswith("name,category,wind,eta,"))
            self.assertGreaterEqual(len(rows), 3)
            # A row is the request to the last digit (random stations need more than 6 of them).
            north = rows[1].split(",")[rows[0].split(",").index("target_north_m")]
            self.assertGreater(len(north.lstrip("-").replace(".", "")), 10, rows[1])

    def test_sweep_draws_its_stations_from_the_scenario_it_is_given(self):
        # A ceiling of 12 km, below every generated station (15-23 km up): each request carries the
        # scenario's constraints, and is refused for them by name before any solve.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "low.yaml")
            with open(path, "w") as f:
                f.write("default: low\nscenarios:\n  low:\n    xi: 1.0\n    eta: 0.0\n    wind: none\n"
                        "    gamma_limit: true\n    power_limit: false\n    target: {altitude_m: 10000}\n"
                        "    constraints: {altitude_max_m: 12000}\n")
            r = run("sweep", "--count", "2", "--scenarios", path, "--scenario", "low", "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("stations from low", r.stdout)
            self.assertEqual(r.stdout.count("INVALID_REQUEST: target.altitude_m"), 2, r.stdout)
            self.assertIn("| all | 2 | 0 |", r.stdout)
        r = run("sweep", "--count", "2", "--scenario", "nope", "--quiet")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("unknown scenario 'nope'", r.stdout + r.stderr)


class PlotAscent(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp()
        ctrl = os.path.join(cls.dir, "c.csv")
        with open(ctrl, "w") as f:
            f.write("time_s,throttle,alpha_rad,bank_rad\n0,1,0.03,0\n1800,1,0.02,0.08\n3600,0.8,0.02,-0.05\n")
        cls.csv = os.path.join(cls.dir, "traj.csv")
        r = run("simulate", "--controls", ctrl, "--csv", cls.csv)
        assert r.returncode == 0, r.stderr

    def test_every_figure_is_written_and_not_empty(self):
        out = os.path.join(self.dir, "figs")
        r = subprocess.run([PY, os.path.join(ROOT, "scripts/plot_ascent"), "--out", out, self.csv + ":sim",
                            self.csv + ":again"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        mod = load_script("plot_ascent")
        for name in mod.FIGURES:
            p = os.path.join(out, name + ".png")
            self.assertTrue(os.path.isfile(p), p)
            self.assertGreater(os.path.getsize(p), 1000, p)

    def test_missing_or_malformed_files_fail_with_a_message(self):
        bad = os.path.join(self.dir, "bad.csv")
        with open(bad, "w") as f:
            f.write("time_s,speed_mps\n0,1\n")
        for path in ("/nonexistent.csv", bad):
            r = subprocess.run([PY, os.path.join(ROOT, "scripts/plot_ascent"), "--out", self.dir, path],
                               capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("error", r.stderr)


class ReproducePaper(unittest.TestCase):
    def test_table_matches_the_csvs_it_read(self):
        mod = load_script("reproduce_paper")
        figs = os.path.join(ROOT, "docs/figures")
        summaries = {}
        for name in ("case1", "case2"):
            with open(os.path.join(figs, name + ".json")) as f:
                summaries[name] = json.load(f)
        text = mod.table(summaries)
        for name, d in summaries.items():
            cols = {}
            with open(os.path.join(figs, name + ".csv")) as f:
                header = f.readline().strip().split(",")
                rows = [list(map(float, l.split(","))) for l in f if l.strip()]
            for i, h in enumerate(header):
                cols[h] = [r[i] for r in rows]
            row = next(l for l in text.splitlines() if l.startswith(f"| {name} |")).split("|")
            self.assertAlmostEqual(float(row[3]), cols["time_s"][-1] / 3600.0, places=3)
            north = [float(v) for v in row[8].split("..")]
            east = [float(v) for v in row[9].split("..")]
            self.assertAlmostEqual(north[0], min(cols["north_m"]) / 1e3, places=1)
            self.assertAlmostEqual(north[1], max(cols["north_m"]) / 1e3, places=1)
            self.assertAlmostEqual(east[0], min(cols["east_m"]) / 1e3, places=1)
            self.assertAlmostEqual(east[1], max(cols["east_m"]) / 1e3, places=1)


class SweepRoutes(unittest.TestCase):
    """scripts/sweep_routes: each request of a sweep's progress lines sorted by the route that planned it."""

    LOG = "\n".join([
        "[sweep] 1/6 station_jet_0: SUCCESS in 1.5 s (coarse CONVERGED 60 it 0.9 s, violation 1e-06; "
        "solve CONVERGED 20 it 0.4 s, violation 1e-06; refine REFINED 5 it 0.2 s, violation 1e-12)",
        "[sweep] 2/6 station_calm_1: SUCCESS in 0.5 s (coarse CONVERGED 60 it 0.3 s, violation 1e-06)",
        "[sweep] 3/6 station_jet_2: SUCCESS in 9 s (direct_wind_0 CONVERGED 40 it 0.3 s, violation 1e-06; "
        "direct_wind_0.5 IRREPRODUCIBLE 80 it 0.7 s, violation 1e-06; into_wind_wind_0 CONVERGED 30 it 0.2 s, "
        "violation 1e-06; heading_0 CONVERGED 20 it 0.2 s, violation 1e-06; solve CONVERGED 20 it 0.3 s, "
        "violation 1e-06; refine REFINED 5 it 0.1 s, violation 1e-12)",
        "[sweep] 4/6 station_jet_4: SUCCESS in 6 s (direct_wind_0 CONVERGED 40 it 0.3 s, violation 1e-06; "
        "direct_wind_1 CONVERGED 80 it 0.7 s, violation 1e-06; direct_solve CONVERGED 20 it 0.3 s, violation "
        "1e-06; direct_refine REFINE_FAILED 5 it 0.1 s, violation 1e-12; direct_refine REFINE_FAILED 5 it 0.2 s, "
        "violation 1e-12; upwind_coarse NUMERICAL_FAILURE 10 it 0.1 s, violation 3; coarse CONVERGED 60 it "
        "0.9 s, violation 1e-06; solve CONVERGED 20 it 0.4 s, violation 1e-06; refine REFINED 5 it 0.2 s, "
        "violation 1e-12)",
        "[sweep] 5/6 station_jet_6: VERIFICATION_FAILED in 20 s (wind_0 CONVERGED 40 it 0.3 s, violation 1e-06; "
        "wind_0.5 ITERATION_LIMIT 150 it 1.2 s, violation 0.5; into_wind_wind_0 CONVERGED 30 it 0.2 s, "
        "violation 1e-06)",
        "[sweep] 6/6 station_jet_0_replan_25: SUCCESS in 0.2 s (solve CONVERGED 8 it 0.2 s, violation 1e-06)",
        ""])

    def routes(self, *args):
        with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
            f.write(self.LOG)
        try:
            return subprocess.run([PY, os.path.join(ROOT, "scripts", "sweep_routes"), *args, f.name],
                                  capture_output=True, text=True)
        finally:
            os.unlink(f.name)

    def test_each_jet_stream_station_has_its_route(self):
        r = self.routes()
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = {l.split("|")[1].strip(): l.split("|") for l in r.stdout.splitlines() if l.startswith("| ")}
        self.assertEqual(rows["first start"][2].strip(), "1")
        self.assertEqual(rows["later start, first stopped on an irreproducible branch"][2].strip(), "1")
        self.assertEqual(rows["later start, first converged but refused"][2].strip(), "1")
        self.assertEqual(rows["later start, first failed"][2].strip(), "1")
        all_row = rows["all"]
        self.assertEqual(all_row[2].strip(), "4")  # the calm station and the replan are not station_jet_<n>
        self.assertEqual(all_row[3].strip(), "3")  # planned
        self.assertAlmostEqual(float(all_row[4]), 36.5)
        # The first start's seconds of the refused one: its direct_* stages.
        self.assertAlmostEqual(float(rows["later start, first converged but refused"][7]), 1.6)

    def test_a_log_it_cannot_read_fails_with_a_message(self):
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "sweep_routes"), "/nonexistent/sweep.log"],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("cannot read /nonexistent/sweep.log", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_a_category_with_no_requests_fails_with_a_message(self):
        r = self.routes("--category", "sounding")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no sounding requests", r.stderr)


class SweepAltitudes(unittest.TestCase):
    """scripts/sweep_altitudes: a sweep CSV's requests of one category in bands of the station's altitude."""

    HEADER = ("name,category,wind,eta,target_altitude_m,target_north_m,target_east_m,target_heading_deg,"
              "initial_heading_deg,success,verified,status,final_time_h,solve_time_s,iterations")
    ROWS = [
        # name, category, altitude (m), verified, seconds, iterations
        ("station_jet_0", "station_jet", 15200.0, 1, 12.0, 700),
        ("station_jet_2", "station_jet", 15900.0, 0, 30.0, 2000),
        ("station_jet_4", "station_jet", 20100.0, 1, 2.0, 100),
        ("station_jet_6", "station_jet", 20900.0, 1, 2.5, 90),
        ("station_jet_8", "station_jet", 20500.0, 1, 4.0, 140),
        ("station_calm_1", "station_calm", 15500.0, 1, 1.0, 50),
    ]

    def run_script(self, *args, text=None):
        if text is None:
            text = "\n".join([self.HEADER] + [
                "%s,%s,jet_stream,0,%r,0,0,90,90,%d,%d,SUCCESS,5,%r,%d" % (n, c, h, v, v, t, i)
                for n, c, h, v, t, i in self.ROWS]) + "\n"
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write(text)
        try:
            return subprocess.run([PY, os.path.join(ROOT, "scripts", "sweep_altitudes"), *args, f.name],
                                  capture_output=True, text=True)
        finally:
            os.unlink(f.name)

    @staticmethod
    def table(stdout):
        return {l.split("|")[1].strip(): [c.strip() for c in l.split("|")[2:-1]]
                for l in stdout.splitlines() if l.startswith("| ") and not l.startswith("| station")}

    def test_each_band_counts_its_stations(self):
        r = self.run_script()
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = self.table(r.stdout)
        self.assertEqual(sorted(rows), ["15-16", "20-21", "all"])  # no band without a station
        # requests, planned and verified, of them <= 3 s, median (s), p90 (s), median iterations
        self.assertEqual(rows["15-16"], ["2", "1", "0", "21.00", "30.00", "1350"])
        self.assertEqual(rows["20-21"], ["3", "3", "2", "2.50", "4.00", "100"])
        self.assertEqual(rows["all"][:3], ["5", "4", "2"])  # the calm-air station is another category

    def test_other_categories_and_bands(self):
        r = self.run_script("--category", "station_calm", "--band-km", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(self.table(r.stdout)["14-16"], ["1", "1", "1", "1.00", "1.00", "50"])

    def test_bad_input_fails_with_a_message(self):
        for args, text, message in [
                ((), None, "cannot read /nonexistent/sweep.csv"),
                (("--category", "sounding"), None, "no sounding requests"),
                (("--band-km", "0"), None, "--band-km must be positive"),
                ((), "name,category\nx,station_jet\n", "has no column target_altitude_m"),
                ((), self.HEADER + "\nx,station_jet,jet_stream,0,high,0,0,90,90,1,1,SUCCESS,5,1.0,10\n",
                 "line 2: not a number"),
        ]:
            extra = ("/nonexistent/sweep.csv",) if message.startswith("cannot read") else ()
            r = self.run_script(*args, *extra, text=text)
            self.assertNotEqual(r.returncode, 0, message)
            self.assertIn(message, r.stderr)
            self.assertNotIn("Traceback", r.stderr)


class MidflightRequests(unittest.TestCase):
    HEADER = ("time_s,speed_mps,gamma_rad,heading_rad,north_m,east_m,altitude_m,throttle,thrust_n,alpha_rad,"
              "bank_rad,wind_north_mps,wind_east_mps")

    def test_plans_a_request_from_each_state_inside_the_bounds(self):
        # On the ground (no mid-flight state), 770 m up 4.6 km west (the jet x0.8 flight at 600 s),
        # 190 km east (outside the airspace); the last row only ends the flight.
        rows = ["0,8.184,0,4.712,0,0,0,0,0,0,0,0,0",
                "600,10.2212,0.19,4.5324,-82.5,-4631.3,769.9,1,0,0,0,0,0",
                "1200,10,0.1,4.7,0,190000,5000,1,0,0,0,0,0",
                "1800,10,0.1,4.7,0,190000,6000,1,0,0,0,0,0"]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "flown.csv")
            with open(path, "w") as f:
                f.write(self.HEADER + "\n" + "\n".join(rows) + "\n")
            yaml_path = os.path.join(d, "requests.yaml")
            script = os.path.join(ROOT, "scripts", "midflight_requests")
            r = subprocess.run([PY, script, "--every-s", "600", "--first-s", "0", "--tail-s", "0", "--keep-yaml",
                                yaml_path, path], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            table = [l for l in r.stdout.splitlines() if l.startswith("| flown_")]
            self.assertEqual(len(table), 1, r.stdout)
            self.assertTrue(table[0].startswith("| flown_600 | 0.8 | SUCCESS |"), r.stdout)
            self.assertIn("1 of 1 planned and verified", r.stdout)
            with open(yaml_path) as f:
                text = f.read()
            self.assertIn("gamma_deg: 9.99", text)  # 10.9 deg clamped inside the limit
            bad = subprocess.run([PY, script, "--every-s", "0", path], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("--every-s", bad.stderr)
            # --last-s: from 1250 s before the end (550 s: the state at 600 s) on, not from --first-s.
            r = subprocess.run([PY, script, "--every-s", "600", "--first-s", "0", "--tail-s", "0", "--last-s", "1250",
                                "--keep-yaml", yaml_path, path], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            names = [l.split("|")[1].strip() for l in r.stdout.splitlines() if l.startswith("| flown_")]
            self.assertEqual(names, ["flown_550"], r.stdout)
            bad = subprocess.run([PY, script, "--last-s", "0", path], capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("--last-s", bad.stderr)


SOUNDING = os.path.join(ROOT, "../shared/data/soundings/camborne-03808-2012-06-22-12Z.txt")


class WindsCommandLine(unittest.TestCase):
    """`wind`, `environment` and `trim` with a sounding and a launch site, and plot_wind (docs/WINDS.md)."""

    def test_wind_prints_the_planned_and_the_raw_profile(self):
        r = run("wind", "--wind-profile", SOUNDING, "--step-m", "1000")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        self.assertEqual(lines[0], "altitude_m,wind_east_mps,wind_north_mps,dwind_east_dh,dwind_north_dh,"
                                   "raw_wind_east_mps,raw_wind_north_mps,raw_dwind_east_dh,raw_dwind_north_dh")
        rows = [list(map(float, l.split(","))) for l in lines[1:]]
        self.assertEqual(rows[0][0], 0.0)  # altitudes above the station (88 m)
        self.assertGreater(rows[-1][0], 33000.0 - 88.0 - 1000.0)
        self.assertTrue(any(abs(r[1] - r[5]) > 0.1 for r in rows))  # smoothed differs from raw
        self.assertIn("site 88 m", r.stderr)

    def test_environment_prints_the_sounding_and_the_isa_and_honours_the_site(self):
        r = run("environment", "--wind-profile", SOUNDING, "--altitude-m", "12000")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = json.loads(r.stdout)
        self.assertEqual(d["site_elevation_m"], 88.0)
        self.assertIn("sounding:", d["atmosphere_model"])
        self.assertLess(d["density_kgpm3"], d["isa"]["density_kgpm3"])  # the day is warmer than the ISA there
        self.assertAlmostEqual(d["density_vs_isa_percent"],
                               100 * (d["density_kgpm3"] / d["isa"]["density_kgpm3"] - 1), places=9)
        low = json.loads(run("environment", "--altitude-m", "0", "--site-elevation-m", "1300").stdout)
        sea = json.loads(run("environment", "--altitude-m", "1300").stdout)
        self.assertEqual(low["density_kgpm3"], sea["density_kgpm3"])
        self.assertEqual(low["altitude_asl_m"], 1300.0)
        r = run("environment", "--step-m", "2000", "--wind-profile", SOUNDING)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(r.stdout.startswith("altitude_m,altitude_asl_m,density_kgpm3,temperature_k,pressure_pa,"
                                            "isa_density_kgpm3,isa_temperature_k,isa_pressure_pa\n"))
        for args in (["environment"], ["environment", "--altitude-m", "0", "--step-m", "100"],
                     ["environment", "--altitude-m", "0", "--site-elevation-m", "1e300"]):
            r = run(*args)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertTrue(r.stderr.strip(), args)

    def test_trim_at_a_site_is_the_trim_at_the_altitude_above_sea_level(self):
        site = json.loads(run("trim", "--altitude-m", "18700", "--gamma-deg", "0", "--site-elevation-m", "1300").stdout)
        sea = json.loads(run("trim", "--altitude-m", "20000", "--gamma-deg", "0").stdout)
        self.assertEqual(site["altitude_asl_m"], 20000.0)
        self.assertAlmostEqual(site["speed_mps"], sea["speed_mps"], places=9)

    def test_plot_wind_draws_winds_and_atmospheres(self):
        with tempfile.TemporaryDirectory() as d:
            wind, air = os.path.join(d, "w.csv"), os.path.join(d, "a.csv")
            with open(wind, "w") as f:
                f.write(run("wind", "--wind-profile", SOUNDING, "--step-m", "500").stdout)
            with open(air, "w") as f:
                f.write(run("environment", "--wind-profile", SOUNDING, "--step-m", "500").stdout)
            for args in ([wind + ":Camborne"], ["--density", air + ":Camborne"]):
                out = os.path.join(d, "f.png")
                r = subprocess.run([PY, os.path.join(ROOT, "scripts/plot_wind"), "--out", out, *args],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertGreater(os.path.getsize(out), 1000)
            r = subprocess.run([PY, os.path.join(ROOT, "scripts/plot_wind"), "--density", "--out",
                                os.path.join(d, "g.png"), wind], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("missing column", r.stderr)


class SoundingVariant(unittest.TestCase):
    """scripts/sounding_variant: a sounding's winds scaled and turned, everything else as read."""

    ROWS = [  # a Wyoming TEXT:LIST table, CRLF as downloaded: two rows with a wind, one without
        "-----------------------------------------------------------------------------",
        "   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV",
        "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K ",
        "-----------------------------------------------------------------------------",
        " 1005.0     88   14.6   11.6     82   8.60    280     17  287.3  311.6  288.8",
        "  250.0  10350  -47.7  -66.7      9   0.02    350     53  335.0  335.1  335.0",
        "   14.0  29366  -40.0",
        "Station elevation: 88.0",
    ]

    def run_script(self, *args, text=None):
        with tempfile.TemporaryDirectory() as d:
            src, out = os.path.join(d, "in.txt"), os.path.join(d, "out.txt")
            with open(src, "w", newline="") as f:
                f.write("\r\n".join(self.ROWS) + "\r\n" if text is None else text)
            r = subprocess.run([PY, os.path.join(ROOT, "scripts", "sounding_variant"), *args, src, out],
                               capture_output=True, text=True)
            written = None
            if os.path.exists(out):
                with open(out, newline="") as f:
                    written = f.read()
        return r, written

    def test_each_wind_is_scaled_and_turned_and_every_other_column_kept(self):
        r, written = self.run_script("--scale", "1.5", "--rotate-deg", "20")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 rows", r.stdout)
        lines = written.split("\r\n")  # the line endings kept
        self.assertEqual(lines[:4], self.ROWS[:4])
        self.assertEqual(lines[4], " 1005.0     88   14.6   11.6     82   8.60    300   25.5  287.3  311.6  288.8")
        self.assertEqual(lines[5], "  250.0  10350  -47.7  -66.7      9   0.02     10   79.5  335.0  335.1  335.0")
        self.assertEqual(lines[6:8], self.ROWS[6:8])  # no wind, and the station's lines: as read

    def test_the_planner_reads_the_wind_it_wrote(self):
        # Twice the wind from the opposite direction: every level's wind vector times -2, and so
        # are both interpolants (the monotone cubic and the smoothing spline are homogeneous).
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "v.txt")
            r = subprocess.run([PY, os.path.join(ROOT, "scripts", "sounding_variant"), "--scale", "2",
                                "--rotate-deg", "180", SOUNDING, out], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            rows = [[list(map(float, l.split(","))) for l in run("wind", "--wind-profile", f, "--step-m",
                                                                  "500").stdout.splitlines()[1:]]
                    for f in (SOUNDING, out)]
        self.assertEqual(len(rows[0]), len(rows[1]))
        for a, b in zip(*rows):
            self.assertEqual(a[0], b[0])
            for k in range(1, 9):
                self.assertAlmostEqual(b[k], -2.0 * a[k], delta=1e-5)

    def test_bad_input_fails_with_a_message(self):
        for args, text, message in [
                (("--scale", "-1"), None, "--scale must be finite and >= 0"),
                (("--rotate-deg", "nan"), None, "--rotate-deg must be finite"),
                ((), "no table here\n", "has no sounding rows with a wind"),
                (("--scale", "1e9"), None, "does not fit a 7-character column")]:
            r, _ = self.run_script(*args, text=text)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn(message, r.stderr, args)


if __name__ == "__main__":
    import junit_runner

    sys.exit(junit_runner.run(sys.modules[__name__], "test_scripts"))
