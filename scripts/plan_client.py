#!/usr/bin/env python3
"""Plans through the running ascent_planner node, prints a short summary, writes the trajectory CSV.

Usage: plan_client.py [--scenario case2] [--csv out.csv] [--nodes N] [--steps N] [--max-solve-time S]
                      [--solver slsqp|ipopt] [--plan-only] [--action]
Fields left out keep the node's defaults. --action sends the ~plan_ascent action goal (progress
on stderr, Ctrl-C cancels it) instead of calling the /plan_ascent service. Exits 0 only for a
verified plan. Needs a running node (scripts/demo starts one) and the package's devel or install
space (rosrun ascent_planner plan_client.py from an install space).
"""
import argparse
import sys

import rospy
from ascent_planner.srv import PlanAscent, PlanAscentRequest

HEADER = ("time_s,speed_mps,gamma_rad,heading_rad,north_m,east_m,altitude_m,throttle,thrust_n,"
          "alpha_rad,bank_rad,wind_north_mps,wind_east_mps")


def fields(args):
    return dict(scenario=args.scenario, nodes=args.nodes, steps=args.steps, max_solve_time=args.max_solve_time,
                solver=args.solver, plan_only=args.plan_only)


def by_service(args):
    rospy.wait_for_service("plan_ascent", timeout=60.0)
    return rospy.ServiceProxy("plan_ascent", PlanAscent)(PlanAscentRequest(**fields(args)))


def by_action(args):
    import actionlib
    from ascent_planner.msg import PlanAscentAction, PlanAscentGoal

    client = actionlib.SimpleActionClient("ascent_planner/plan_ascent", PlanAscentAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        raise RuntimeError("no ascent_planner/plan_ascent action server")

    def feedback(f):
        print(f"  {f.stage} iteration {f.iteration} cost {f.cost:.6g} violation {f.max_violation:.3g} "
              f"({f.elapsed:.1f} s)", file=sys.stderr)

    client.send_goal(PlanAscentGoal(**fields(args)), feedback_cb=feedback)
    try:
        while not client.wait_for_result(rospy.Duration(0.2)):
            if rospy.is_shutdown():
                raise KeyboardInterrupt
    except KeyboardInterrupt:
        client.cancel_goal()
        client.wait_for_result(rospy.Duration(5.0))
    print(f"goal state      {actionlib.GoalStatus.to_string(client.get_state())}")
    return client.get_result()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="case2")
    ap.add_argument("--csv", default="")
    ap.add_argument("--nodes", type=int, default=0, help="0: the node's default")
    ap.add_argument("--steps", type=int, default=0, help="0: the node's default")
    ap.add_argument("--max-solve-time", type=float, default=0.0, help="s; 0: the node's default")
    ap.add_argument("--solver", default="", help="slsqp | ipopt; empty: the node's default")
    ap.add_argument("--plan-only", action="store_true", help="a what-if plan: the published plan stays")
    ap.add_argument("--action", action="store_true", help="use the ~plan_ascent action (feedback, Ctrl-C cancels)")
    args = ap.parse_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("plan_client", anonymous=True, disable_signals=args.action)
    res = by_action(args) if args.action else by_service(args)
    if res is None:
        print("no result", file=sys.stderr)
        return 1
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
    return 0 if res.success else 1


if __name__ == "__main__":
    sys.exit(main())
