# A cell of two UR5 arms, 1 m apart and facing each other, holding a box between their tool
# flanges. The schema: docs/robots.md.
name: ur5_pair
description: two UR5 arms on a table, 1 m apart, facing each other
licence: BSD (Universal Robots' ur_description, shipped in example-robot-data)
source:
  arm_urdf: example-robot-data:ur_description/urdf/ur5_robot.urdf
  tip: tool0
  bases:
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [1.0, 0.0, 0.0, 0.0, 0.0, pi]
grasp:
  object: [0.0, 0.0, 0.1, 0.0, 0.0, 0.0]
  second: initial
object:
  mass: 2.0
  com: [0.0, 0.0, 0.0]
  inertia: [0.01, 0.0, 0.0, 0.01, 0.0, 0.01]
length_scale: 0.4
motors:
  default: {peak_torque: 150.0, nominal_torque: 50.0}
  left_wrist_1_joint: {peak_torque: 28.0, nominal_torque: 12.0}
  left_wrist_2_joint: {peak_torque: 28.0, nominal_torque: 12.0}
  left_wrist_3_joint: {peak_torque: 28.0, nominal_torque: 12.0}
  right_wrist_1_joint: {peak_torque: 28.0, nominal_torque: 12.0}
  right_wrist_2_joint: {peak_torque: 28.0, nominal_torque: 12.0}
  right_wrist_3_joint: {peak_torque: 28.0, nominal_torque: 12.0}
placeholders:
  - "the nominal torques are assumed (a third of the URDF's efforts for the base joints)"
study:
  object_mass: [0.5, 4.0]
  object_size: [0.1, 0.4]
  t_final: 3.0
  end_spread: 0.4
  eta_bands: [1.0e+4, 1.0e+5, 1.0e+6, 1.0e+7]  # N^2 m^2 s: about the 1st, 25th, 50th and 75th percentiles of the schemes' median eta (a 6-trajectory shared study)
