# Planner defaults: the one source of these values for `ascent_plan solve` and `bench`
# (--nodes, --steps, --refine, --max-time-s), the ROS node (~solver, ~nodes, ~steps, ~refine,
# ~max_solve_time override them when set) and launch/ascent_planner.launch (its args override
# them only when given). Every key is required; an unknown key is an error.
solver: ipopt          # NLP backend: ipopt | slsqp (docs/BENCHMARKS.md: why ipopt)
hessian: exact         # ipopt: exact (the Newton Hessian of the Lagrangian) | limited-memory
nodes: 41              # control nodes of the final grid, in [3, 401]
steps: 1000            # RK4 steps of the optimization, at least; in [nodes - 1, 100000]
refine: 8              # the converged plan is polished and returned on refine x steps RK4 steps; [1, 64], 1: off
max_solve_time: 180    # wall-clock limit of one plan, s, in (0, 3600]
