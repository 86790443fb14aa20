# Unitree G1 (29 DoF): its two 7-joint arms from the torso; the legs, the waist and the floating
# base held. The schema: docs/robots.md.
name: g1
description: Unitree G1's arms, right first, the legs and the waist held
licence: BSD-3-Clause (Unitree's g1_description, shipped in example-robot-data)
source:
  urdf: example-robot-data:g1_description/urdf/g1_29dof_rev_1_0.urdf
  base: pelvis
  tips: [right_rubber_hand, left_rubber_hand]
held:
  waist_yaw_joint: 0.0
  waist_roll_joint: 0.0
  waist_pitch_joint: 0.0
grasp:
  object: [0.05, 0.0, 0.0, 0.0, 0.0, 0.0]
  second: initial
object:
  mass: 0.5
  com: [0.0, 0.0, 0.0]
  inertia: [0.001, 0.0, 0.0, 0.001, 0.0, 0.001]
length_scale: 0.2
motors:
  default: {peak_torque: 25.0, nominal_torque: 8.0}
placeholders:
  - "the motors' nominal torques are assumed"
study:
  object_mass: [0.1, 1.0]
  object_size: [0.05, 0.25]
  t_final: 2.5
  end_spread: 0.4
  eta_bands: [100.0, 500.0, 2000.0, 10000.0]  # N^2 m^2 s: about the 1st, 25th, 50th and 75th percentiles of the schemes' median eta (a 6-trajectory shared study)
