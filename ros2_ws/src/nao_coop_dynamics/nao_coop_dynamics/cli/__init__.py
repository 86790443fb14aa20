"""The ``nao-coop`` command line: the kinematics commands plus study, trajectory, demo, bag."""
