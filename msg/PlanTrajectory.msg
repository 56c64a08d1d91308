# State and control histories of a plan, one entry per RK4 integration step.
# Paper frame (MODEL-NOTES "Frames"): north, east, altitude up; heading from north toward east.
std_msgs/Header header      # stamp = plan start, frame_id = the launch-site frame
string scenario
float64[] time_from_start   # s
float64[] speed             # V, relative (air) speed, m/s
float64[] gamma             # flight path angle, rad
float64[] heading           # psi, rad
float64[] north             # m
float64[] east              # m
float64[] altitude          # m
float64[] climb_rate        # hdot = V sin(gamma), m/s
float64[] wind_north        # w_N, m/s (toward the north)
float64[] wind_east         # w_E, m/s (toward the east)
float64[] wind_variation_x  # wdot_wx of Eq. 7, m/s^2
float64[] wind_variation_y  # wdot_wy
float64[] wind_variation_z  # wdot_wz
float64[] throttle
float64[] thrust            # N
float64[] alpha             # rad
float64[] bank              # rad
