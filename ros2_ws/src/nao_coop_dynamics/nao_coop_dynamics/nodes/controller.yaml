# The controller's parameters (nodes/controller.py), in generate_parameter_library's format;
# `__include` takes shared ones from nao_coop_kinematics/nodes/shared.yaml. The gains and the
# tolerance apply at the next cycle; the rest is fixed at start (read-only).
controller:
  kp:
    type: double
    default_value: 400.0
    description: "position gain [1/s^2]"
    validation:
      bounds<>: [0.0, 1.0e+5]
  kd:
    type: double
    default_value: 40.0
    description: "velocity gain [1/s]"
    validation:
      bounds<>: [0.0, 1.0e+4]
  ki:
    type: double
    default_value: 0.0
    description: "integral gain on every joint's error, added to the actuated joints' commanded accelerations [1/s^3]; 0: none (control/tracking_terms.py)"
    validation:
      bounds<>: [0.0, 1.0e+6]
  integral_limit:
    type: double
    default_value: 0.01
    description: "the clamp of each joint's error integral (anti-windup) [rad s]"
    read_only: true
    validation:
      bounds<>: [0.0, 10.0]
  friction_feedforward:
    type: bool
    default_value: false
    description: "feed the description's joint losses forward (damping at the measured rate, dry friction in the reference's direction): on for a plant that has them (MuJoCo, the arms)"
    read_only: true
  rate:
    type: double
    default_value: 100.0
    description: "control rate, for the joint_states watchdog [Hz]"
    read_only: true
    validation:
      bounds<>: [1.0, 5000.0]
  stale_cycles:
    type: int
    default_value: 3
    description: "joint_states missing for this many cycles: stale input"
    read_only: true
    validation:
      bounds<>: [1, 1000]
  reference_tolerance:
    type: double
    default_value: 0.006
    description: "largest gap between a joint_states stamp and the last reference sample, when no later one has come [s]"
    validation:
      bounds<>: [0.0, 1.0]
  internal_target:
    type: string
    default_value: none
    description: "redundant schemes: none (least power), squeeze or wrench (internal_wrench_target)"
    validation:
      one_of<>: [[none, squeeze, wrench]]
  squeeze:
    type: double
    default_value: 0.0
    description: "redundant schemes: the squeeze between the hands [N]"
    validation:
      bounds<>: [-100.0, 100.0]
  internal_wrench_target:
    type: double_array
    default_value: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    description: "redundant schemes: the left hand's internal wrench [N; N m], object frame"
    validation:
      fixed_size<>: [6]
      element_bounds<>: [-100.0, 100.0]
  motor_weights:
    type: double_array
    default_value: {fill: 1.0, size: n_joints}
    description: "redundant schemes: power-loss weight of each joint"
    validation:
      fixed_size<>: [n_joints]
      element_bounds<>: [1.0e-6, 1.0e+6]
  fault_detection:
    type: bool
    default_value: true
    description: "find a lost or weak motor from the model each cycle (runtime/fault_detector.py); false: motor_health reports only"
    read_only: true
  fault_threshold:
    type: double
    default_value: 0.15
    description: "constrained residual above which a cycle is abnormal [N m] (the MuJoCo plant's model error leaves 0.05 on the demo)"
    read_only: true
    validation:
      bounds<>: [1.0e-6, 100.0]
  fallback_margin:
    type: double
    default_value: 0.01
    description: "least singularity margin (unit-free) of a fault's fallback scheme; none keeps it: fatal, hold what it can"
    validation:
      bounds<>: [0.0, 1.0]
  fallback_period:
    type: double
    default_value: 5.0
    description: "the fallback table is computed again for the reference ahead this often, off the cycle (and at each scheme or health change) [s]"
    read_only: true
    validation:
      bounds<>: [0.05, 3600.0]
  thermal_file:
    type: string
    default_value: ""
    description: "the motors' thermal parameters (config/thermal/*.yaml) of the temperatures estimated on /diagnostics; empty: the robot's own, config/thermal/nao_t14.yaml through the config lookup"
    read_only: true
  thermal_warning_margin:
    type: double
    default_value: 10.0
    description: "/diagnostics is WARN from this far below a motor's limit (ERROR at it) [K]"
    validation:
      bounds<>: [0.0, 200.0]
  __include:
    - robot
    - niceness
    - realtime_priority
    - executor
    - grasp_nao
    - object_mass
    - object_sides
    - max_input_age
    - initial_scheme
    - model_armature
