# NAO T14 dual-arm closed chain (Long, Khalil, Caro, Robotica 2014): the one source
# of truth for the robot, its motors and its inertias. Everything else (the Pinocchio
# model, the limits, the joint-name mapping) is built from this file by
# nao_coop_kinematics.model.robot_config.
#
# Units: SI (m, kg, rad, s) unless a block says otherwise in its own `units:` entry,
# which the loader converts (known units: m, mm, kg, g, rad, deg, s, rpm, Nm, mNm,
# kg m^2, g mm^2, g mm). Angles may be written as multiples of pi: "pi/2", "-pi/2".
schema_version: 1

# Which inertial data the dynamic model uses:
#   nao_urdf       NAO's description, per arm, transformed into the MDH frames (default)
#   paper_literal  Table 5 exactly as printed (see the block's notes; comparison only)
inertia_source: nao_urdf

gravity: [0.0, 0.0, -9.81]   # m/s^2 in frame 0, i.e. along -z0

# Named values that Table 1 refers to.
named_values:
  b1: 0.100   # m; height of the shoulder pitch axes above the torso origin
              # (URDF: shoulder pitch joints at (0, -+0.098, 0.100))

# Table 1: MDH parameters (Khalil-Kleinfinger), eq. 1:
#   a(j)T_j = rot_z(gamma) trans_z(b) rot_x(alpha) trans_x(d) rot_z(theta_j) trans_z(r)
# theta_j = q_j. Frame 0 is NAO's torso frame (x forward, y left, z up).
# Joints 1-5: right arm, joints 6-10: left arm. Frame 11 (grasp) is not here: it is
# defined by the grasp configuration (see nao_coop_kinematics.model.model).
mdh:
  units: {length: m, angle: rad}
  joints:
    - {j: 1,  antecedent: 0, gamma: 0, b: b1, alpha: -pi/2, d: 0.0,    r: -0.098}
    - {j: 2,  antecedent: 1, gamma: 0, b: 0,  alpha: pi/2,  d: 0.0,    r: 0.0}
    - {j: 3,  antecedent: 2, gamma: 0, b: 0,  alpha: pi/2,  d: -0.015, r: 0.105}
    - {j: 4,  antecedent: 3, gamma: 0, b: 0,  alpha: -pi/2, d: 0.0,    r: 0.0}
    - {j: 5,  antecedent: 4, gamma: 0, b: 0,  alpha: pi/2,  d: 0.0,    r: 0.05595}
    - {j: 6,  antecedent: 0, gamma: 0, b: b1, alpha: -pi/2, d: 0.0,    r: 0.098}
    - {j: 7,  antecedent: 6, gamma: 0, b: 0,  alpha: pi/2,  d: 0.0,    r: 0.0}
    - {j: 8,  antecedent: 7, gamma: 0, b: 0,  alpha: pi/2,  d: 0.015,  r: 0.105}
    - {j: 9,  antecedent: 8, gamma: 0, b: 0,  alpha: -pi/2, d: 0.0,    r: 0.0}
    - {j: 10, antecedent: 9, gamma: 0, b: 0,  alpha: pi/2,  d: 0.0,    r: 0.05595}

# Table 4 (Appendix A): the motors, as printed, in the paper's units. The left arm's
# joint 5+k uses the motor of joint k. Joint-side limits are derived by the loader:
#   peak torque    = stall torque x reduction     (joint 1: 15.1 mNm x 150.27 = 2.269 Nm)
#   nominal torque = nominal torque x reduction   (joint 1: 3.4 mNm x 150.27 = 0.511 Nm)
#   speed limit    = no-load speed / reduction    (joint 5: 11900 rpm / 50.64 = 24.61 rad/s)
#   armature       = rotor inertia x reduction^2 (joint 1: 1e-7 kg m^2 x 150.27^2 = 2.26e-3 kg m^2)
# Table 4 gives no rotor inertia: rotor_inertia is NOT from the paper but an assumption,
# 1 g cm^2 = 1e-7 kg m^2, typical of the coreless 17 mm motors of this size and no-load
# speed (docs/model.md, "Joint friction and rotor inertia").
motors:
  units: {no_load_speed: rpm, stall_torque: mNm, nominal_torque: mNm, rotor_inertia: kg m^2}
  left_arm_mirrors_right: true
  joints:
    - {j: 1, no_load_speed: 11900, stall_torque: 15.1, nominal_torque: 3.4, reduction: 150.27, rotor_inertia: 1.0e-7}
    - {j: 2, no_load_speed: 11900, stall_torque: 15.1, nominal_torque: 3.4, reduction: 173.21, rotor_inertia: 1.0e-7}
    - {j: 3, no_load_speed: 11900, stall_torque: 15.1, nominal_torque: 3.4, reduction: 150.27, rotor_inertia: 1.0e-7}
    - {j: 4, no_load_speed: 11900, stall_torque: 15.1, nominal_torque: 3.4, reduction: 173.21, rotor_inertia: 1.0e-7}
    - {j: 5, no_load_speed: 11900, stall_torque: 15.1, nominal_torque: 3.4, reduction: 50.64,  rotor_inertia: 1.0e-7}

# Joint-side losses of the gear trains (not in the paper; assumptions justified in
# docs/model.md): viscous damping [N m s/rad] and dry friction ("friction loss", the torque
# that must be exceeded before the joint moves) [Nm], per joint of the right arm; the left
# arm mirrors it. They act on every joint of the physics-engine plant, actuated or passive.
joint_losses:
  units: {damping: N m s/rad, friction_loss: Nm}
  left_arm_mirrors_right: true
  joints:
    - {j: 1, damping: 0.01, friction_loss: 0.02}
    - {j: 2, damping: 0.01, friction_loss: 0.02}
    - {j: 3, damping: 0.01, friction_loss: 0.02}
    - {j: 4, damping: 0.01, friction_loss: 0.02}
    - {j: 5, damping: 0.005, friction_loss: 0.007}

# NAO's own description of the arms: ros-naoqi/nao_robot,
# nao_description/urdf/naoV33_generated_urdf/nao_arms.xacro (NAO V3.3).
# For joint j: its NAO name; its origin in the parent link frame (all rpy are zero in
# the file); its axis in its own link frame; its range in NAO's angle convention and
# its velocity limit (rad/s; used only to cross-check Table 4's derived speeds).
# The MDH angle and NAO's angle differ by a sign and an offset per joint:
#   q_nao = nao_offset + nao_sign * q_mdh
# found by matching the MDH forward kinematics with this description (tools/
# match_nao_convention.py prints them; tests/kinematics/test_model.py checks them at
# random configurations).
nao_description:
  source: "ros-naoqi/nao_robot: nao_description/urdf/naoV33_generated_urdf/nao_arms.xacro"
  units: {length: m, angle: rad, mass: kg, inertia: kg m^2}
  joints:
    - {j: 1,  name: RShoulderPitch, origin: [0.0, -0.098, 0.1], axis: [0, 1, 0], lower: -2.08567,  upper: 2.08567,    velocity: 8.26797,  nao_sign: 1,  nao_offset: 0}
    - {j: 2,  name: RShoulderRoll,  origin: [0.0, 0.0, 0.0],    axis: [0, 0, 1], lower: -1.32645,  upper: 0.314159,   velocity: 7.19407,  nao_sign: 1,  nao_offset: -pi/2}
    - {j: 3,  name: RElbowYaw,      origin: [0.105, -0.015, 0], axis: [1, 0, 0], lower: -2.08567,  upper: 2.08567,    velocity: 8.26797,  nao_sign: 1,  nao_offset: 0}
    - {j: 4,  name: RElbowRoll,     origin: [0.0, 0.0, 0.0],    axis: [0, 0, 1], lower: 0.0349066, upper: 1.54462,    velocity: 7.19407,  nao_sign: 1,  nao_offset: 0}
    - {j: 5,  name: RWristYaw,      origin: [0.05595, 0.0, 0],  axis: [1, 0, 0], lower: -1.82387,  upper: 1.82387,    velocity: 24.6229,  nao_sign: 1,  nao_offset: 0}
    - {j: 6,  name: LShoulderPitch, origin: [0.0, 0.098, 0.1],  axis: [0, 1, 0], lower: -2.08567,  upper: 2.08567,    velocity: 8.26797,  nao_sign: 1,  nao_offset: 0}
    - {j: 7,  name: LShoulderRoll,  origin: [0.0, 0.0, 0.0],    axis: [0, 0, 1], lower: -0.314159, upper: 1.32645,    velocity: 7.19407,  nao_sign: 1,  nao_offset: -pi/2}
    - {j: 8,  name: LElbowYaw,      origin: [0.105, 0.015, 0],  axis: [1, 0, 0], lower: -2.08567,  upper: 2.08567,    velocity: 8.26797,  nao_sign: 1,  nao_offset: 0}
    - {j: 9,  name: LElbowRoll,     origin: [0.0, 0.0, 0.0],    axis: [0, 0, 1], lower: -1.54462,  upper: -0.0349066, velocity: 7.19407,  nao_sign: 1,  nao_offset: 0}
    - {j: 10, name: LWristYaw,      origin: [0.05595, 0.0, 0],  axis: [1, 0, 0], lower: -1.82387,  upper: 1.82387,    velocity: 24.6229,  nao_sign: 1,  nao_offset: 0}
  # Inertial data of each link, in NAO's link axes: mass, centre of mass, and the
  # inertia about the centre of mass [ixx, ixy, ixz, iyy, iyz, izz]. Link 5 and 10 are
  # the wrists (r_wrist, l_wrist). Right and left are not copies (signs differ).
  links:
    - {j: 1,  name: RShoulder, mass: 0.06996, com: [-0.00178, 0.02496, 0.00018],  inertia: [2.74375e-05, -1.08357e-06, -5.19518e-09, 1.38341e-05, 3.05906e-07, 2.93591e-05]}
    - {j: 2,  name: RBicep,    mass: 0.12309, com: [0.01885, -0.00577, 0.00065],  inertia: [7.81341e-05, 2.63927e-05, -6.01785e-06, 0.000246226, 1.0678e-06, 0.000220589]}
    - {j: 3,  name: RElbow,    mass: 0.05971, com: [-0.0256, 1.0e-05, -0.00019],  inertia: [5.50103e-06, 7.14424e-09, 3.05769e-07, 2.31203e-05, -5.70345e-09, 2.41197e-05]}
    - {j: 4,  name: RForeArm,  mass: 0.07724, com: [0.02556, -0.00273, 0.00096],  inertia: [2.4548e-05, -3.22678e-06, 1.17682e-06, 3.837e-05, -9.43406e-08, 3.58311e-05]}
    - {j: 5,  name: r_wrist,   mass: 0.16653, com: [0.0318, -0.00083, 0.00477],   inertia: [5.7153e-05, 6.41007e-07, -1.36934e-05, 0.000107283, 2.27145e-06, 0.000111471]}
    - {j: 6,  name: LShoulder, mass: 0.06996, com: [-0.00178, -0.02496, 0.00018], inertia: [2.74375e-05, 1.08357e-06, -5.19518e-09, 1.38341e-05, -3.05906e-07, 2.93591e-05]}
    - {j: 7,  name: LBicep,    mass: 0.12309, com: [0.01885, 0.00577, 0.00065],   inertia: [7.81341e-05, -2.63927e-05, -6.01785e-06, 0.000246226, -1.0678e-06, 0.000220589]}
    - {j: 8,  name: LElbow,    mass: 0.05971, com: [-0.0256, -1.0e-05, -0.00019], inertia: [5.50103e-06, -7.14424e-09, 3.05769e-07, 2.31203e-05, 5.70345e-09, 2.41197e-05]}
    - {j: 9,  name: LForeArm,  mass: 0.07724, com: [0.02556, 0.00273, 0.00096],   inertia: [2.4548e-05, 3.22678e-06, 1.17682e-06, 3.837e-05, 9.43406e-08, 3.58311e-05]}
    - {j: 10, name: l_wrist,   mass: 0.16653, com: [0.0318, 0.00083, 0.00477],    inertia: [5.7153e-05, -6.41007e-07, -1.36934e-05, 0.000107283, -2.27145e-06, 0.000111471]}

# Table 5 (Appendix B) exactly as printed, for comparison with the paper's figures.
# The paper labels it: inertia about the origin of MDH frame j (XX..ZZ, g mm^2), first
# moments M*S_j (MX..MZ, g mm), mass (g), "identical for each arm"; link 5 is the
# "extended link 5". docs/paper-data.md shows that it really is NAO's URDF data
# (MX..MZ are centres of mass in mm, in NAO's link axes; link 5 is both wrists summed).
# Read literally: links 1-4 and 6-9 take columns 1-4 in their MDH frames, link 5 takes
# column 5 and link 10 is massless (its mass is already in column 5).
paper_table5:
  units: {mass: g, first_moment: g mm, inertia: g mm^2}
  columns:   # [XX, XY, XZ, YY, YZ, ZZ], [MX, MY, MZ], M
    - {link: 1, inertia: [71025.99, -2024.58, -17.22, 14057.99, 8.41, 73166],            first_moment: [-1.78, 24.96, 0.18],  mass: 69.96}
    - {link: 2, inertia: [82285.13, -39780.57, 7526.01, 290014.459, -1529.45, 268423.31], first_moment: [18.85, -5.77, 0.65],  mass: 123.09}
    - {link: 3, inertia: [5503.19, -22.43, -15.34, 62254.05, 5.59, 63251.24],            first_moment: [-25.6, 0.01, -0.19],  mass: 59.71}
    - {link: 4, inertia: [25194.83, -2162.93, 718.46, 88903.15, -108.09, 86868.67],      first_moment: [25.56, -2.73, 0.96],  mass: 77.24}
    - {link: 5, inertia: [122113.5, 10072.8, 77907.38, 558947.02, 5861.52, 559976.06],   first_moment: [63.6, 1.66, 9.54],    mass: 333.06}
