# A command for the airship (tracking_controller_node ~command, read by airship_sim_node).
# The simulator saturates it to the control bounds of Eq. 26 and holds it until the next one.
std_msgs/Header header   # stamp = the stamp of the AirshipState it answers (lockstep matches on it)
float64 throttle         # Tr in [0, 1]
float64 alpha            # angle of attack, rad, |alpha| <= 16 deg
float64 bank             # bank angle phi, rad, |phi| <= 5 deg
bool final               # the controller's plan has ended: the simulator ends the flight at this state
