# What the paper says about its actuation-scheme study (Section 8.2 and 9, Fig. 14-15), as
# numbers: the study report (`nao-coop report`, nao_coop_dynamics.study.findings) checks our
# results against each of them. Joints are numbered 1-10 as in the paper; schemes by their
# Table 2 number. Counts are out of the paper's `trajectories`.
schema_version: 1
trajectories: 300

# "taking actuation scheme 1 ... eta < 0.5 in 32 cases, 0.5-2 in 140, 2-10 in 69, 10-100 in
# 30 and > 100 in 29" (Fig. 14), and "43 require a torque greater than the peak torque" (Fig. 15)
scheme_1:
  number: 1
  bands: [32, 140, 69, 30, 29]
  above_peak: 43

# "the best performing schemes actuate both joint 1 and joint 6", e.g. no. 6 and no. 22
base_joints: [1, 6]
base_examples: [6, 22]

# "no 60 ... and no 61 ...: increasing the number of trajectories where eta > 100 from 16 to
# 235 ... a large decrease in the trajectories that have a very good performance from 81 to 0"
pair_60_61:
  good: 60
  bad: 61
  above_100: [16, 235]
  below_first_band: [81, 0]

# "a similar phenomenon can be seen for schemes no 11 ... and no 12": a large disparity for
# one changed actuator; "large" is read here as a ratio of the median eta of at least:
pair_11_12:
  schemes: [11, 12]
  large_ratio: 2.0

# "schemes that actuate either joint 5 or joint 10 should be avoided" (Fig. 15)
avoid_joints: [5, 10]

# "actuation scheme 41 has a good dynamic performance ... relative to the other schemes the
# percentage of peak torque violations is low"; "good" is read as within this best share
# of the schemes by median eta:
recommended:
  number: 41
  good_share: 0.25

# "the two schemes [a scheme and its mirror] will have the same performance when tested over
# many random trajectories" (Section 8.2)
mirrors_same: true
