# The kinematics node's view of the measured closed chain.
builtin_interfaces/Time stamp
uint32 scheme_sequence
# The passive joints solved from the measured actuated ones are valid.
bool valid
# Closure residual of the solve, and the smallest singular value of J_s,dep (unit-free).
float64 closure_residual
float64 min_singular_value
# "none", "serial", "constraint", "actuation" (the nearest singularity type when near one).
string nearest_singularity
# Largest disagreement between the solved and the measured passive joints [rad].
float64 passive_disagreement
string message
