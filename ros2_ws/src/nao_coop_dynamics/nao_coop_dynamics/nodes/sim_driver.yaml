# The simulated driver's parameters (nodes/sim_driver.py), in generate_parameter_library's
# format; `__include` takes shared ones from nao_coop_kinematics/nodes/shared.yaml.
sim_driver:
  rate:
    type: double
    default_value: 100.0
    description: "simulation and joint_states rate [Hz]"
    read_only: true
    validation:
      bounds<>: [1.0, 5000.0]
  mode:
    type: string
    default_value: realtime
    description: "realtime or lockstep"
    read_only: true
    validation:
      one_of<>: [[realtime, lockstep]]
  passive_viscous_friction:
    type: double
    default_value: 0.0
    description: "exact engine: viscous friction of passive joints [N m s/rad]"
    read_only: true
    validation:
      bounds<>: [0.0, 10.0]
  stale_damping:
    type: double
    default_value: 0.05
    description: "joint damping when no command arrives [N m s/rad]"
    validation:
      bounds<>: [0.0, 10.0]
  command_timeout:
    type: double
    default_value: 0.05
    description: "realtime: a command older than this is stale [s]"
    validation:
      bounds<>: [0.001, 10.0]
  lockstep_timeout:
    type: double
    default_value: 1.0
    description: "lockstep: wall time to wait for a command before stepping without one [s]"
    validation:
      bounds<>: [0.01, 60.0]
  free_substep:
    type: double
    default_value: 0.001
    description: "longest integration step while no command arrives [s]: with every joint free the chain has a fast mode (the light wrist links) that RK4 at 10 ms cannot follow"
    validation:
      bounds<>: [1.0e-5, 0.1]
  runaway_speed:
    type: double
    default_value: 20.0
    description: "a joint faster than this is a failed step: the state is held [rad/s]"
    validation:
      bounds<>: [0.1, 1000.0]
  start_commands:
    type: int
    default_value: 5
    description: "realtime: steps under a fresh command before a missing command means zero torque (before that the arms are held)"
    validation:
      bounds<>: [1, 1000]
  joint_stops:
    type: bool
    default_value: true
    description: "NAO's joint ranges are stops: a joint is held at the end of its range"
  start_subscribers:
    type: int
    default_value: 0
    description: "wait for this many joint_states subscribers before the first step (all participants, a recorder among them, connected)"
    read_only: true
    validation:
      bounds<>: [0, 100]
  engine:
    type: string
    default_value: exact
    description: "the plant: exact (the project's KKT dynamics, exact closure) or mujoco (an independent engine: soft welds, joint limits, friction)"
    read_only: true
    validation:
      one_of<>: [[exact, mujoco]]
  # plant-only parameters: what the arms really are, not what the controller is told
  plant_object_mass:
    type: double
    default_value: 0.0
    description: "the object's true mass [kg]; 0: as object_mass"
    read_only: true
    validation:
      bounds<>: [0.0, 10.0]
  plant_com_offset:
    type: double_array
    default_value: [0.0, 0.0, 0.0]
    description: "the object's true centre of mass minus the nominal one, in frame 5 [m]"
    read_only: true
    validation:
      fixed_size<>: [3]
      element_bounds<>: [-0.5, 0.5]
  plant_link_mass_scale:
    type: double
    default_value: 1.0
    description: "a factor on every link's mass and inertia"
    read_only: true
    validation:
      bounds<>: [0.1, 10.0]
  push_time:
    type: double
    default_value: -1.0
    description: "mujoco: an external wrench on the object from this plant time [s]; negative: none"
    read_only: true
    validation:
      bounds<>: [-1.0, 1.0e+6]
  push_duration:
    type: double
    default_value: 0.1
    description: "mujoco: its duration [s]"
    read_only: true
    validation:
      bounds<>: [1.0e-3, 100.0]
  push_wrench:
    type: double_array
    default_value: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    description: "mujoco: the wrench [force N; moment N m], world axes"
    read_only: true
    validation:
      fixed_size<>: [6]
      element_bounds<>: [-100.0, 100.0]
  motor_faults:
    type: string_array
    default_value: [""]
    description: "motor faults the plant injects (sim/faults.py), each JOINT:T (the motor cut at T s of plant time) or JOINT:T:PEAK (saturating at PEAK N m from T), JOINT a name or 1-based index; empty: none"
    read_only: true
  __include:
    - robot
    - initial_scheme
    - niceness
    - realtime_priority
    - executor
    - grasp_nao
    - object_mass
    - object_sides
