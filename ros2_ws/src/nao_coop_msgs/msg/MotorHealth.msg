# The health of some motors, as one source reports it (on /motor_health). Joints are matched
# by name, as in sensor_msgs/JointState; a joint not named keeps its last reported state.
# A report is refused whole, with one line saying why, when a name is unknown or given twice
# with different states, the arrays' lengths differ, a value is NaN, a peak torque is
# negative or above the motor's own, or the stamp is older than the last report's.

uint8 OK = 0
# No torque at all (a cut motor, the firmware's stiffness off).
uint8 FAILED = 1
# A lower peak torque than the motor's own: the value in peak_torque.
uint8 WEAK = 2
# Hot: the temperature in temperature; the motor still produces its torque.
uint8 HOT = 3

# When the health was observed.
builtin_interfaces/Time stamp
# Who reports it, for example "operator" or "detector".
string source
# NAO joint names.
string[] name
# One of the constants above, per name.
uint8[] state
# WEAK: the peak torque the motor can still produce [N m], at least 0 and at most its own.
# Empty, or one value per name (ignored for the other states).
float64[] peak_torque
# HOT: the motor's temperature [deg C]. Empty, or one value per name (ignored for the other states).
float64[] temperature
