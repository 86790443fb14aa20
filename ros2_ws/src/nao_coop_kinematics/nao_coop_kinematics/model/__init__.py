"""The robot's model: its typed description and how it is loaded from config/, the MDH table as a
Pinocchio model, the grasp, the inertias, the joint limits and the URDF it is exported to."""
