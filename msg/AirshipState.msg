# The simulated airship at one instant (airship_sim_node ~state), paper frame (MODEL-NOTES
# "Frames"): north, east, altitude up above the launch site; heading from north toward east.
std_msgs/Header header   # stamp = simulated time of the state; frame_id = the launch-site frame
float64 speed            # V, air-relative speed, m/s
float64 gamma            # flight path angle, rad
float64 heading          # psi, rad
float64 north            # m
float64 east             # m
float64 altitude         # m
float64 wind_north       # the simulated wind at the airship, m/s toward the north
float64 wind_east        # m/s toward the east
float64 throttle         # the command applied since the previous state, after saturation
float64 alpha            # rad
float64 bank             # rad
float64 thrust           # N
bool flight_ended        # the flight is over (a command with `final` was applied); the state no longer changes
