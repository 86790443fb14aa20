# The scheme manager's parameters (nodes/scheme_manager.py), in generate_parameter_library's
# format; `__include` takes shared ones from nao_coop_kinematics/nodes/shared.yaml.
scheme_manager:
  default_strictness:
    type: int
    default_value: 2
    description: "strictness when a request gives 0 (SetScheme.srv: 1 BEST_EFFORT, 2 STRICT)"
    validation:
      bounds<>: [1, 2]
  default_timeout:
    type: double
    default_value: 2.0
    description: "wait for the driver when a request gives 0 [s]"
    validation:
      bounds<>: [0.01, 600.0]
  singularity_margin:
    type: double
    default_value: 1.0e-2
    description: "unit-free sigma of J_s,dep a switch must keep"
    validation:
      bounds<>: [0.0, 1.0]
  rest_velocity:
    type: double
    default_value: 1.0e-6
    description: "the reference is at rest below this joint rate [rad/s]"
    validation:
      bounds<>: [0.0, 10.0]
  max_motors:
    type: int
    default_value: dof
    description: "most actuated joints a set_scheme request or the automatic mode may choose (dof: the paper's minimal schemes only)"
    validation:
      bounds<>: [dof, n_joints]
  census_samples:
    type: int
    default_value: 30
    description: "random configurations of the admissibility census"
    read_only: true
    validation:
      bounds<>: [1, 10000]
  auto:
    type: bool
    default_value: false
    description: "automatic mode: switch to the scheme predicted to lose the least power"
  auto_threshold:
    type: double
    default_value: 0.1
    description: "automatic mode: the smallest saving of eta worth a switch (fraction)"
    validation:
      bounds<>: [0.0, 1.0]
  auto_dwell:
    type: double
    default_value: 2.0
    description: "automatic mode: least time between two switches [s]"
    validation:
      bounds<>: [0.0, 3600.0]
  auto_period:
    type: double
    default_value: 0.5
    description: "automatic mode: how often the schemes are compared [s]"
    read_only: true
    validation:
      bounds<>: [0.01, 60.0]
  thermal_rotation:
    type: bool
    default_value: false
    description: "thermal rotation: during a hold (the reference at rest), rotate schemes on the controller's estimated temperatures (/diagnostics) to keep every motor under its limit"
  thermal_file:
    type: string
    default_value: ""
    description: "the motors' thermal parameters (config/thermal/*.yaml); empty: the robot's own, config/thermal/nao_t14.yaml through the config lookup"
    read_only: true
  thermal_margin:
    type: double
    default_value: 5.0
    description: "thermal rotation: a scheme is due this far below a motor's limit [K] (the hold study's, RotationSettings)"
    validation:
      bounds<>: [0.0, 100.0]
  thermal_hysteresis:
    type: double
    default_value: 5.0
    description: "thermal rotation: a scheme is entered only if it keeps its motors this much further below [K]"
    validation:
      bounds<>: [0.0, 100.0]
  thermal_dwell:
    type: double
    default_value: 10.0
    description: "thermal rotation: the least time a scheme is held before the next rotation [s]"
    validation:
      bounds<>: [0.0, 3600.0]
  __include:
    - robot
    - niceness
    - realtime_priority
    - executor
    # at most 20 ms: the readers' depth (200) holds a batch at 5 kHz twice over
    - batch_period: {default_value: 0.02, validation: {bounds<>: [0.0, 0.02]}}
    - grasp_nao
    - object_mass
    - object_sides
    - max_input_age
    - initial_scheme
    - model_armature
