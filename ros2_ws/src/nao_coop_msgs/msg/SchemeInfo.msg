# One actuation scheme, as listed by ListSchemes.

# Paper's notation, for example "11000-10100".
string mask
# Table 2 number of the paper (1-110), of this mask or of its mirror.
int32 paper_number
# The mirror mask (joint i <-> i+5); equal to mask when self-symmetric.
string mirror_mask
bool self_symmetric
# Whether the global wrench system can reach rank 6 (the object is controllable).
bool admissible
# Empty when admissible; otherwise names the free motion, e.g. "free rotation about A1A2".
string reason
# Both arms carry at least one actuator.
bool cooperative
