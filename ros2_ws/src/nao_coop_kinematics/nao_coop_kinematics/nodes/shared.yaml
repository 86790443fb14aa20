# The parameters several nodes share, in generate_parameter_library's format
# (runtime/parameter_schema.py). A node's schema takes them by name with `__include`, and may
# override a default or a range there; a size or a bound may name a robot quantity (n_joints,
# arm_joints, dof), resolved from the robot's config when the node declares its parameters.
shared:
  robot:
    type: string
    default_value: ""
    description: "the robot: a description's name (config/robots/NAME.yaml, e.g. so101_pair) or file, the URDF's joints on every message; empty or nao_t14: the paper's NAO T14 (config/nao_t14.yaml)"
    read_only: true
  grasp_nao:
    type: double_array
    default_value: [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]
    description: "grasp configuration, NAO's joint angles [rad]: defines the object frame 11"
    read_only: true
    validation:
      fixed_size<>: [n_joints]
      element_bounds<>: [-3.2, 3.2]
  object_mass:
    type: double
    default_value: 0.2
    description: "mass of the grasped box [kg]"
    read_only: true
    validation:
      bounds<>: [0.0, 5.0]
  object_sides:
    type: double_array
    default_value: [0.1, 0.05, 0.05]
    description: "sides of the grasped box [m]"
    read_only: true
    validation:
      fixed_size<>: [3]
      element_bounds<>: [0.0, 1.0]
  max_input_age:
    type: double
    default_value: 0.25
    description: "joint_states further than this from the node's clock (either way) are dropped as stale [s]"
    read_only: true
    validation:
      bounds<>: [1.0e-3, 3600.0]
  initial_scheme:
    type: string
    default_value: "11100-00100"
    description: "scheme at start (mask or Table 2 number)"
    read_only: true
    validation:
      nao_coop::actuation_scheme: []
  model_armature:
    type: bool
    default_value: true
    description: "the controller's model includes the motors' rotor inertia (armature, config/nao_t14.yaml); false: armature unmodelled"
    read_only: true
  niceness:
    type: int
    default_value: 0
    description: "nice value of the node's threads (ros/realtime.py), for nodes off the critical path: the scheduler serves the driver and controller first; 0: unchanged"
    read_only: true
    validation:
      bounds<>: [0, 19]
  realtime_priority:
    type: int
    default_value: 0
    description: "SCHED_FIFO priority of the node's threads, with memory locked (ros/realtime.py); 0: off"
    read_only: true
    validation:
      bounds<>: [0, 99]
  executor:
    type: string
    default_value: events
    description: "the rclpy executor: events (less CPU per message) or single_threaded (the classic one, to compare)"
    read_only: true
    validation:
      one_of<>: [[events, single_threaded]]
  batch_period:
    type: double
    default_value: 0.0
    description: "take the watched streams in one batch every this many seconds (steady time); 0: at each message [s]"
    read_only: true
    validation:
      bounds<>: [0.0, 0.0]
  publish_robot_description:
    type: bool
    default_value: true
    description: "publish the URDF on robot_description (false where robot_state_publisher does)"
    read_only: true
