"""The closed-loop dynamics: CLIDM (eq. 44-47), the direct dynamics, the redundant CLIDM, the
internal wrench, the power loss (eq. 48), the controller's model and the grasped objects."""
