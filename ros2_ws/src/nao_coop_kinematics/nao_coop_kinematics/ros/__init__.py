"""The ROS side of nao-coop's kinematics package: the node plumbing every nao-coop node
shares (one concern a module) and the kinematics node. The mathematics is in the core,
one level up; nothing in the core imports from here."""
