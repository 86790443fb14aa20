# The controller's state, once per control cycle.
builtin_interfaces/Time stamp
uint32 scheme_sequence
# Power loss (eq. 48) integrated since the controller started [N^2 m^2 s].
float64 eta
# A torque was clamped at the motor's peak torque in this cycle.
bool saturated
string[] saturated_joints
# No valid joint_states (or no reference) recently: no torque is commanded.
bool stale_input
# Norm of the actuated joints' position error q_ref - q [rad].
float64 tracking_error
# Why the cycle was degraded, empty when all is well.
string message
