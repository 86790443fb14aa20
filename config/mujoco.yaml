# Settings of the MuJoCo plant (nao_coop_dynamics.sim.mujoco.mujoco_model / mujoco_plant). The robot
# itself (links, inertias, joint ranges, motors, armature, joint losses) comes from
# nao_t14.yaml; only the engine's own numerics live here. SI units. docs/model.md
# ("The MuJoCo plant") explains each choice and the closure residual it gives.
schema_version: 1

timestep: 0.001            # s: the longest substep; a 10 ms driver step is cut into >= 10 of them
integrator: implicitfast   # Euler | RK4 | implicit | implicitfast (damping integrated implicitly)
solver: {type: Newton, iterations: 50, tolerance: 1.0e-10}

# The grasp: the object is a free body held to each hand by a weld equality constraint.
# solref = [time constant (s), damping ratio]: the constraint's spring-damper response;
# the time constant must stay >= 2 timesteps. solimp = [d0, dwidth, width (m), midpoint,
# power]: impedance close to 1 = stiff.
weld:
  solref: [0.002, 1.0]
  solimp: [0.999, 0.9999, 0.001, 0.5, 2.0]

# Joint range limits (NAO's ranges of nao_t14.yaml), a soft unilateral constraint.
limit:
  solref: [0.002, 1.0]
  solimp: [0.999, 0.9999, 0.001, 0.5, 2.0]

# Closure residual (norm of log6 between the two hands' grasp frames, m and rad) above
# which the driver warns, and above which a step counts as failed (the state is held).
closure:
  warn: 1.0e-3
  fail: 1.0e-2
