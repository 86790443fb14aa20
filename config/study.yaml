# The actuation-scheme study (Section 8.2, Fig. 14-15, Appendix C): the distributions the
# random objects and trajectories are drawn from, and the study's defaults. SI units.
# Loaded by nao_coop_dynamics.study.study_config; every value can be overridden on the CLI
# where it has an option.
schema_version: 1

object:
  mass: [0.05, 0.5]            # kg, uniform
  box_sides: [0.03, 0.15]      # m, each side uniform: a solid box
  # centre of mass uniform on the segment between the two hands (frame 5 and frame 10
  # origins at the grasp); orientation of the box uniform on SO(3)

trajectory:
  # t_final is not given in the paper. 1 s: the quintic's peak speed 1.875 |dq| / t_final
  # stays under NAO's joint speed limits (7.2-24.6 rad/s) for any move within the ranges,
  # and the torques are then dominated by gravity with a dynamic part of the same order,
  # which is what the paper's bands for scheme 1 (most trajectories at eta 0.5-10 N^2 m^2 s)
  # suggest. docs/study.md shows how the bands move with t_final.
  t_final: 1.0                 # s
  samples: 200                 # samples along the path, both ends included
  # the second end configuration: the actuated joints of a randomly chosen admissible
  # scheme moved by up to this much (uniform), the others followed by continuation, within
  # the ranges. Larger moves cross more singularities of the other schemes: with 0.6 rad,
  # 23 % of the (trajectory, scheme) paths end on another closure branch or fail to close
  # against 12 % with 0.3 rad (20 trajectories x 71 schemes); docs/study.md.
  end_spread: 0.3              # rad
  # a sample-to-sample jump of any joint larger than this (rad), or an end that is not
  # the second configuration, is a jump to another closure branch
  branch_jump: 0.2             # rad

# A sample whose J_s,dep has a smallest singular value (linear rows / 0.1 m) below this is
# near-singular for the scheme: the path is marked, its torques are large but computed.
near_singular_sigma: 1.0e-3

# Fig. 14's bands of eta [N^2 m^2 s]: < 0.5, 0.5-2, 2-10, 10-100, > 100
bands: [0.5, 2.0, 10.0, 100.0]

# Optional friction on the passive joints (zero by default): tau = -(viscous qd + coulomb sign(qd))
passive_friction:
  viscous: 0.0                 # N m s / rad
  coulomb: 0.0                 # N m
