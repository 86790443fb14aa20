"""The simulated arms behind one interface: the shared types, the exact engine, MuJoCo, and the
controller run against them in-process."""
