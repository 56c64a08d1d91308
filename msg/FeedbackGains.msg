# The time-varying LQR of a plan (tracking_controller_node ~feedback_gains, latched, one message
# per adopted plan): u = u_ff(t) - K_k (x - x_ref(t)) for t_k <= t < t_k+1, where the state error
# is (V, gamma, psi, north, east, altitude) - the plan's, with the heading difference wrapped to
# [-pi, pi), and u = (throttle, alpha, bank). SI units and radians.
std_msgs/Header header       # stamp = the plan's start (t = 0) on the simulated clock
string scenario
float64[] time_from_start    # t_k, s (the plan's grid without its last sample)
float64[] gains              # K_k row-major, 3 x 6 = 18 values per t_k
float64[] state_scale        # Bryson scales of the cost: V, gamma, psi, north, east, altitude
float64[] control_scale      # throttle, alpha, bank
float64 terminal_weight_s    # Q_N = terminal_weight_s Q
