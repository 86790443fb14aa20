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
# Redundant actuation (more than 4 motors): the left hand's internal wrench on the object,
# [force N; moment N m] in the object frame about the left grasp point (the right hand's is
# its opposite), from the torques of this cycle; NaN under a 4-motor scheme, where the compiled
# cycle does not compute it.
float64[6] internal_wrench
# The internal wrench asked for (the controller's internal_target parameters; NaN: none), and
# what the k - 4 internal directions and the peak torques could not reach (target - reached).
float64[6] internal_wrench_target
float64[6] internal_wrench_missing
# The torque distribution: "not_used" (4 motors), "unbounded" (the closed form is within the
# peak torques), "solved" (a peak torque is active, the QP solved), "infeasible" (no torques
# within the peaks: the unbounded ones, clamped), "singular" (rank(N_A) < 4: no torque);
# empty (and the wrench fields zero) when no torque was computed (stale input, no reference).
string qp_status
