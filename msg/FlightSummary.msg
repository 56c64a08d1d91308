# How the simulated flight ended (airship_sim_node ~flight_summary, latched, once per flight).
std_msgs/Header header            # stamp = the simulated time of the last state
float64 final_time                # s
float64 final_position_error      # horizontal distance to the target, m
float64 final_altitude_error      # |h - target altitude|, m
float64 final_heading_error       # |psi - target heading| wrapped, deg
float64 max_airspace_excursion    # largest distance outside the airspace box of Eq. 26, m (0: inside)
float64 wall_time                 # s of wall clock from the first command to the end
string csv                        # the trajectory CSV written (empty: none)
