"""The dynamics package's ROS nodes: controller, scheme_manager, sim_driver, recorder,
replay. Each is thin: callbacks convert messages, call the core one level up, publish."""
