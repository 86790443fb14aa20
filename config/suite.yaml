# Parameters of the node suite (ros__parameters), for any robot: NAO (the default) or a described
# pair (`robot:=so101_pair` on every node, `nao-coop up robot:=so101_pair`). Pass with
# --ros-args --params-file config/suite.yaml. The node entries are /**/name so that they apply
# in any namespace (-r __ns:=/x).
#
# NAO's own values are the nodes' defaults (nodes/shared.yaml, nodes/kinematics.yaml): the grasp
# grasp_nao [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0] (NAO's angles, rad), which
# defines the object frame 11; the box object_mass 0.2 kg, object_sides [0.1, 0.05, 0.05] m;
# initial_scheme 11100-00100 (Table 2 no. 4); demo_offsets [0.2, 0.1, 0.1, 0.1] rad; max_motors 4.
# To change one for NAO, give it here, under /**: (or the node's own section). A described robot
# takes them from its description and refuses them in one line (docs/nodes.md, "Other robots").

/**/sim_driver:
  ros__parameters:
    engine: exact               # exact (KKT, exact closure) or mujoco (independent engine; make demo uses it)
    rate: 100.0                 # Hz, NAO's own control rate (and the other robots')
    passive_viscous_friction: 0.0
    stale_damping: 0.05         # N m s / rad when no command arrives
    command_timeout: 0.05       # s
    lockstep_timeout: 1.0       # s of wall time

/**/controller:
  ros__parameters:
    kp: 400.0                   # 1/s^2: 20 rad/s natural frequency, well under the 50 Hz Nyquist rate
    kd: 40.0                    # 1/s: critical damping, 2 sqrt(kp)
    reference_tolerance: 0.006  # s
    internal_target: none       # redundant schemes (5-10 motors): none (least power), squeeze or wrench
    squeeze: 0.0                # N, with internal_target: squeeze

/**/kinematics:
  ros__parameters:
    rate: 100.0
    lookahead: 10
    singularity_margin: 0.01
    demo_duration: 1.5
    demo_moves: 4
    niceness: 10                # its reference runs lookahead steps ahead: a late cycle delays no command

/**/scheme_manager:
  ros__parameters:
    default_strictness: 2       # STRICT
    default_timeout: 2.0        # s
    singularity_margin: 0.01
    rest_velocity: 1.0e-6
    batch_period: 0.02          # s: joint_states and the reference taken in one batch (0: at each message)
    niceness: 10

# Off the critical path: a higher nice value, so that when the driver's
# joint_states wake every node at once the scheduler serves the driver and the controller first
# (taking a higher nice value needs no privileges; 0 leaves it unchanged). Not taken on simulated
# time: a lock-step run waits for every node.
/**/recorder:
  ros__parameters:
    niceness: 10
    batch_period: 0.05          # s: every topic taken in one batch, each message at its DDS reception time

/**/scene:
  ros__parameters:
    niceness: 10
    batch_inputs: true          # its inputs taken when it publishes (rate), the newest of each
