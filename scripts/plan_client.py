#!/usr/bin/env python3
"""Calls /plan_ascent, prints a short summary and writes the trajectory CSV.

Usage: plan_client.py [--scenario case2] [--csv out.csv] [--nodes 41] [--max-solve-time 60]
Needs a running ascent_planner node (scripts/demo starts one) and the package's devel space.
"""
import argparse
import sys

import rospy
from ascent_planner.srv import PlanAscent, PlanAscentRequest

HEADER = ("time_s,speed_mps,gamma_rad,heading_rad,north_m,east_m,altitude_m,throttle,thrust_n,"
          "alpha_rad,bank_rad,wind_north_mps,wind_east_mps")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="case2")
    ap.add_argument("--csv", default="")
    ap.add_argument("--nodes", type=int, default=-1)
    ap.add_argument("--max-solve-time", type=float, default=0.0)
    args = ap.parse_args()
    rospy.init_node("plan_client", anonymous=True)
    rospy.wait_for_service("plan_ascent", timeout=60.0)
    plan = rospy.ServiceProxy("plan_ascent", PlanAscent)
    req = PlanAscentRequest(scenario=args.scenario, nodes=args.nodes, max_solve_time=args.max_solve_time)
    res = plan(req)
    t = res.trajectory
    print(f"scenario        {args.scenario}")
    print(f"success         {res.success} ({res.status_text})")
    print(f"message         {res.message}")
    if t.time_from_start:
        print(f"final time      {res.final_time / 3600.0:.3f} h")
        print(f"drift east      max {max(t.east) / 1000.0:.1f} km, min {min(t.east) / 1000.0:.1f} km")
        print(f"drift north     max {max(t.north) / 1000.0:.1f} km, min {min(t.north) / 1000.0:.1f} km")
        print(f"energy          {res.energy:.1f} s")
        print(f"max violation   {res.max_violation:.3g}")
    print(f"solve time      {res.solve_time:.2f} s ({res.iterations} iterations)")
    if args.csv and t.time_from_start:
        with open(args.csv, "w") as f:
            f.write(HEADER + "\n")
            for k in range(len(t.time_from_start)):
                f.write(",".join(repr(v) for v in (
                    t.time_from_start[k], t.speed[k], t.gamma[k], t.heading[k], t.north[k], t.east[k],
                    t.altitude[k], t.throttle[k], t.thrust[k], t.alpha[k], t.bank[k], t.wind_north[k],
                    t.wind_east[k])) + "\n")
        print(f"trajectory CSV  {args.csv} ({len(t.time_from_start)} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
