# Feed-forward control schedule at the plan's control nodes (linear in time between nodes).
float64[] time_from_start   # s since the plan start
float64[] throttle          # Tr in [0, 1]
float64[] thrust            # N, Tr * T_max(h, gamma) on the planned trajectory
float64[] alpha             # angle of attack, rad
float64[] bank              # bank angle phi, rad
