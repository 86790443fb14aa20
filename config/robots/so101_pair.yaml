# Two SO-101 arms (LeRobot) facing each other across a table, 0.5 m apart, holding a light box
# between their grippers. The schema: docs/robots.md.
name: so101_pair
description: two SO-101 arms facing each other across a table
licence: Apache-2.0 (the SO-101 URDF, shipped in example-robot-data)
placeholders:
  - "the URDF's effort and velocity limits (10 N m, 10 rad/s for every joint) are placeholders, not the STS3215 servo's"
  - "the motors' peak and nominal torques are assumed (STS3215-class: 2.9 N m stall at 12 V)"
source:
  arm_urdf: example-robot-data:so_arm_description/urdf/so101.urdf
  tip: gripper_frame_link
  bases:
    - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.5, 0.0, 0.0, 0.0, 0.0, pi]
held:
  left_gripper: 0.0
  right_gripper: 0.0
initial:
  left_shoulder_pan: 0.1
  left_shoulder_lift: 0.5
  left_elbow_flex: 0.3
  left_wrist_flex: 0.4
  left_wrist_roll: 0.2
  right_shoulder_pan: -0.15
  right_shoulder_lift: 0.45
  right_elbow_flex: 0.35
  right_wrist_flex: 0.3
  right_wrist_roll: -0.1
grasp:
  object: [0.0, 0.0, 0.03, 0.0, 0.0, 0.0]  # the box's centre, 3 cm past the first gripper's frame
  second: initial
object:
  mass: 0.1
  com: [0.0, 0.0, 0.0]
  inertia: [1.0e-4, 0.0, 0.0, 1.0e-4, 0.0, 1.0e-4]
length_scale: 0.1
motors:
  default: {peak_torque: 2.9, nominal_torque: 1.0}
study:
  object_mass: [0.02, 0.2]
  object_size: [0.03, 0.1]
  t_final: 2.0
  end_spread: 0.3
  eta_bands: [1.0, 5.0, 20.0, 100.0]  # N^2 m^2 s: about the 1st, 25th, 50th and 75th percentiles of the schemes' median eta (a 6-trajectory shared study)
