# The planned state at the current time since the plan start, for a tracking controller.
std_msgs/Header header              # stamp = now, frame_id = the launch-site frame
float64 time_from_start             # s since the stream's start
float64 speed                       # m/s (air-relative)
float64 gamma                       # rad
float64 heading                     # rad, from north toward east
geometry_msgs/Point position        # ENU (REP 103): x east, y north, z up, m
geometry_msgs/Quaternion orientation  # ENU: yaw = pi/2 - heading (from east), pitch = gamma nose up, roll 0
geometry_msgs/Vector3 inertial_velocity  # ENU, m/s (air speed plus wind)
float64 throttle                    # feed-forward controls
float64 thrust                      # N
float64 alpha                       # rad
float64 bank                        # rad
bool final                          # true on the last sample of the plan
