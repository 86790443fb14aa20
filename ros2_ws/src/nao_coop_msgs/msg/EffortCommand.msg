# Torques commanded by the controller for one control cycle.

# When the command was computed.
builtin_interfaces/Time stamp
# The stamp of the joint_states message it was computed from (for latency, and so that a
# lock-step driver knows which step it belongs to).
builtin_interfaces/Time joint_states_stamp
# ActuationScheme.sequence of the scheme these torques are for: the driver never applies
# them to the joints of another scheme.
uint32 scheme_sequence
# NAO joint names (the actuated ones carry torque; passive ones are listed with 0).
string[] name
# Joint torques [N m], NAO's sign convention.
float64[] effort
