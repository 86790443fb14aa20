"""The MuJoCo plant: its settings, its model built from the robot, and the plant itself."""
