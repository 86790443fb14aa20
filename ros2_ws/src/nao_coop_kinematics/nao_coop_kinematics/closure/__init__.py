"""The loop closure (eq. 2, 7-15): the solve, its branches and warm starts, the compiled kernel."""
