# Rethink Baxter's two 7-joint arms on its torso, holding a box between the grippers; the head
# pan and the fingers held. The schema: docs/robots.md.
name: baxter
description: Baxter's two arms, right first
licence: BSD (Rethink Robotics' baxter_description, shipped in example-robot-data)
source:
  urdf: example-robot-data:baxter_description/urdf/baxter.urdf
  base: torso
  tips: [right_gripper, left_gripper]
held:
  head_pan: 0.0
grasp:
  object: [0.0, 0.0, 0.1, 0.0, 0.0, 0.0]
  second: initial
object:
  mass: 1.0
  com: [0.0, 0.0, 0.0]
  inertia: [0.005, 0.0, 0.0, 0.005, 0.0, 0.005]
length_scale: 0.3
motors:
  default: {peak_torque: 50.0, nominal_torque: 15.0}
placeholders:
  - "the motors' nominal torques are assumed (about a third of the URDF's efforts)"
study:
  object_mass: [0.2, 2.0]
  object_size: [0.1, 0.3]
  t_final: 3.0
  end_spread: 0.4
  eta_bands: [1.0e+4, 3.0e+4, 1.0e+5, 1.0e+6]  # N^2 m^2 s: about the 1st, 25th, 50th and 75th percentiles of the schemes' median eta (a 6-trajectory shared study)
