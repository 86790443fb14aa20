"""rosbag2 (MCAP) bags of the suite: format (metadata.yaml), writer, reader, repair, and the
analysis that recomputes a bag's torques. ROS side: messages are (de)serialized with rclpy."""
