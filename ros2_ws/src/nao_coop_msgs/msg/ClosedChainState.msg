# A state of the closed chain formed by NAO's two arms and the grasped object.

# The time this state is for.
builtin_interfaces/Time stamp

# NAO's joint names of all 10 joints; the arrays below are in this order.
string[] name
# Angles in NAO's convention [rad], rates [rad/s], accelerations [rad/s^2].
float64[] position
float64[] velocity
float64[] acceleration
# True where the joint is actuated under the scheme of scheme_sequence.
bool[] actuated

# ActuationScheme.sequence of the scheme this state was computed for.
uint32 scheme_sequence

# Norm of the loop-closure error of eq. 2 (translation in m and rotation in rad,
# stacked) at this state.
float64 closure_residual

# Smallest singular value of the constraint Jacobian restricted to the six
# dependent (non-actuated) joints; near zero at a singularity of the scheme.
float64 min_singular_value
