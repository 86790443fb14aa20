# The actuation scheme in force: which of the 10 joints carry motor torque (4 for a minimal
# scheme, 5 to 10 for a redundant one).

# When this scheme was adopted (by the node that publishes it).
builtin_interfaces/Time stamp

# The paper's notation: joints 1-5 (right arm), a dash, joints 6-10 (left arm);
# 1 = actuated, 0 = passive. Example: "10100-10001" actuates joints 1, 3, 6 and 10.
string mask

# NAO's names of the actuated joints, in joint order (for example RShoulderPitch).
string[] actuated_joint_names

# Table 2 number of the paper (1-110) of this mask, or of its left/right mirror; 0 for a
# redundant scheme (Table 2 numbers the 4-joint ones only).
int32 paper_number

# Increments at every switch, so that data computed for one scheme is never
# applied under another.
uint32 sequence
