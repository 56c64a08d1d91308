# A wind profile for the planner (topic ~wind_profile): replaces the node's current profile,
# which requests use with wind: 'current'.
std_msgs/Header header   # stamp = time of the observation
string source            # where it comes from, e.g. "radiosonde 03808 2012-06-22 12Z"
float64[] altitude       # m above the launch site, strictly increasing, at least two levels
float64[] wind_east      # m/s toward the east
float64[] wind_north     # m/s toward the north
