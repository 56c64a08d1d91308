# What the tracking controller is doing (tracking_controller_node ~status, one per command).
std_msgs/Header header       # stamp = the state's stamp
string controller            # open_loop | lqr | lqr_replan
float64 plan_time            # s since the current plan's start
float64 plan_duration        # s
float64 position_error       # horizontal distance to the plan's state, m
float64 altitude_error       # altitude minus the plan's, m
float64 heading_error        # psi minus the plan's, wrapped, rad
bool saturated               # the command was clipped to the control bounds
bool blending                # the command is blending from the previous plan's
bool replan_pending          # a plan has been requested and not answered yet
uint32 plans                 # plans adopted, the first included
uint32 replans               # plans adopted after the first
uint32 replan_failures       # requests answered without a usable plan
bool finished                # the plan has ended
string message               # the last event (plan adopted, replan requested or failed, ...)
