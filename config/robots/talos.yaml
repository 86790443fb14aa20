# PAL Talos: its two 7-joint arms; the torso's two joints, the head, the grippers and the legs held.
# The schema: docs/robots.md.
name: talos
description: Talos's arms, right first, the torso held
licence: Apache-2.0 (PAL Robotics' talos_data, shipped in example-robot-data)
source:
  urdf: example-robot-data:talos_data/robots/talos_reduced.urdf
  base: base_link
  tips: [arm_right_7_link, arm_left_7_link]
held:
  torso_1_joint: 0.0
  torso_2_joint: 0.0
grasp:
  object: [0.0, 0.0, -0.15, 0.0, 0.0, 0.0]
  second: initial
object:
  mass: 1.0
  com: [0.0, 0.0, 0.0]
  inertia: [0.005, 0.0, 0.0, 0.005, 0.0, 0.005]
length_scale: 0.3
motors:
  default: {peak_torque: 100.0, nominal_torque: 30.0}
placeholders:
  - "the motors' nominal torques are assumed"
study:
  object_mass: [0.2, 3.0]
  object_size: [0.1, 0.35]
  t_final: 3.0
  end_spread: 0.4
  eta_bands: [2000.0, 10000.0, 50000.0, 200000.0]  # N^2 m^2 s: about the 1st, 25th, 50th and 75th percentiles of the schemes' median eta (a 6-trajectory shared study)
