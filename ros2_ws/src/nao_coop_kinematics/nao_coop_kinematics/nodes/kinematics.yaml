# The kinematics node's parameters (nodes/kinematics.py), in generate_parameter_library's
# format; `__include` takes shared ones from shared.yaml (runtime/parameter_schema.py).
kinematics:
  rate:
    type: double
    default_value: 100.0
    description: "control rate: one reference sample per step [Hz]"
    read_only: true
    validation:
      bounds<>: [1.0, 5000.0]
  lookahead:
    type: int
    default_value: 10
    description: "reference samples published ahead of the measured time"
    read_only: true
    validation:
      bounds<>: [1, 1000]
  # the passive joints are watched, not controlled: above NAO's 100 Hz they need not follow every step
  passive_rate:
    type: double
    default_value: 0.0
    description: "most passive_joint_states and kinematics/status per second of joint_states stamps; 0: every joint_states"
    read_only: true
    validation:
      bounds<>: [0.0, 5000.0]
  singularity_margin:
    type: double
    default_value: 1.0e-2
    description: "smallest singular value of J_s,dep (unit-free) below which a pose is near-singular"
    validation:
      bounds<>: [0.0, 1.0]
  demo_offsets:
    type: double_array
    default_value: [0.2, 0.1, 0.1, 0.1]
    description: "demo: moves of the initial scheme's actuated joints, the messages' angles [rad] (a described robot's default: along its first closed motion, 0.15 rad at most)"
    read_only: true
    validation:
      fixed_size<>: [dof]
      element_bounds<>: [-1.0, 1.0]
  demo_duration:
    type: double
    default_value: 1.5
    description: "demo: duration of each move [s]"
    read_only: true
    validation:
      bounds<>: [0.05, 60.0]
  demo_moves:
    type: int
    default_value: 4
    description: "demo: number of moves (out and back alternately); 0: none"
    read_only: true
    validation:
      bounds<>: [0, 1000]
  # a goal is planned whole on arrival: its length bounds the planning time and memory
  max_goal_duration:
    type: double
    default_value: 30.0
    description: "longest joint_trajectory goal accepted [s]"
    validation:
      bounds<>: [0.01, 3600.0]
  auto_scheme:
    type: bool
    default_value: false
    description: "a goal the active scheme cannot follow (a singularity on the way) is planned under another admissible cooperative scheme, switched to before the goal starts"
  auto_search_time:
    type: double
    default_value: 0.08
    description: "automatic mode: longest search for that scheme [s] (it plans in the callback: the lookahead must cover it)"
    validation:
      bounds<>: [0.0, 10.0]
  recover_threshold:
    type: double
    default_value: 0.1
    description: "tracking is lost beyond this actuated-joint error [rad]"
    validation:
      bounds<>: [1.0e-3, 10.0]
  recover_cycles:
    type: int
    default_value: 20
    description: "cycles of lost tracking before a re-plan"
    read_only: true
    validation:
      bounds<>: [1, 100000]
  recover_speed:
    type: double
    default_value: 0.5
    description: "largest joint speed of a re-planned move [rad/s]"
    validation:
      bounds<>: [0.01, 10.0]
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
    - publish_robot_description
