"""Pictures of the model: the drawing and the scene geometry (ROS-free)."""
