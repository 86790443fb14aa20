"""The kinematics package's ROS 2 nodes: adapters that convert messages and call the core."""
