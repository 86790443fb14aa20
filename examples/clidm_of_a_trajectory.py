"""The closed-loop inverse dynamics (eq. 44-47) along one move, and its power loss (eq. 48)."""

import numpy as np

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.power import power_loss
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.planning.reference import plan_path

config, table = load_suite()
grasp_nao = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]
model, q_grasp = grasped_suite_model(config, grasp_nao, mass=0.2, sides=[0.1, 0.05, 0.05])  # a 200 g box
dynamics = ClosedLoopDynamics(model)

for number in ("4", "41"):
    scheme = table.parse(number)
    # a quintic move of the actuated joints over 1.5 s; the others follow by closure
    path = plan_path(
        ClosureKernel(model),  # the compiled closure plans the whole path in one call
        scheme,
        q_grasp,
        q_grasp[scheme.actuated] + 0.1,
        1.5,
        0.01,
        config.lower_mdh,
        config.upper_mdh,
        min_sigma=1e-2,
    )
    tau = np.array([dynamics.inverse(q, qd, qdd, scheme).tau for q, qd, qdd in zip(path.q, path.qd, path.qdd)])
    ratio = np.abs(tau).max(axis=0) / config.peak_torque
    print(
        f"no. {number:>2} {scheme}: eta {power_loss(path.t, tau):.4f} N^2 m^2 s, "
        f"largest torque {ratio.max():.0%} of a peak"
    )
