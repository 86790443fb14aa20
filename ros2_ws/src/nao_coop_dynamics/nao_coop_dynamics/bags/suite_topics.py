"""The suite's topics, as the recorder subscribes to them: declarations only."""

# The suite's topics and their types: subscribed to at start, before any publisher exists,
# so that nothing published after the recorder is up is missed. Other topics are found by
# discovery.
SUITE_TYPES = {
    "joint_states": "sensor_msgs/msg/JointState",
    "reference": "nao_coop_msgs/msg/ClosedChainState",
    "passive_joint_states": "sensor_msgs/msg/JointState",
    "controller/commands": "nao_coop_msgs/msg/EffortCommand",
    "controller/status": "nao_coop_msgs/msg/ControllerStatus",
    "actuation_scheme": "nao_coop_msgs/msg/ActuationScheme",
    "sim_driver/applied_scheme": "nao_coop_msgs/msg/ActuationScheme",
    "kinematics/status": "nao_coop_msgs/msg/KinematicsStatus",
    "kinematics/plan": "trajectory_msgs/msg/JointTrajectory",
    "motor_health": "nao_coop_msgs/msg/MotorHealth",  # operators' reports and the detector's
    # every node's counters and the controller's estimated motor temperatures (about 1 Hz a node)
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/clock": "rosgraph_msgs/msg/Clock",
    "nao_coop/scene": "visualization_msgs/msg/MarkerArray",
    "robot_description": "std_msgs/msg/String",
}
# offered transient-local: subscribed so too, so that a late match still gets the history
LATCHED_TOPICS = {"actuation_scheme", "sim_driver/applied_scheme", "reference", "robot_description", "kinematics/plan"}
SUITE_TOPICS = list(SUITE_TYPES)
