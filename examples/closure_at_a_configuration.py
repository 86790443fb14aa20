"""Closure: given the 4 actuated joints of a scheme, solve the 6 others (eq. 2, 7-15)."""

import numpy as np

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.schemes import SchemeTable

config = load_robot_config()  # config/nao_t14.yaml: the one source of truth
table = SchemeTable(load_table2())  # the paper's Table 2 numbering

# The grasp defines the object: frame 11 on the right hand coincides with the left hand.
q_grasp = config.from_nao(np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]))
chain = ClosedChain(with_grasp(build_model(config), q_grasp, None))

scheme = table.parse("41")  # Table 2 no. 41
q_actuated = q_grasp[scheme.actuated] + 0.05  # move the 4 motors a little
solved = chain.solve_positions(scheme, q_actuated, q_grasp)

print(f"scheme {scheme} (no. {table.number(scheme)}): actuated joints {scheme.joint_numbers}")
print(f"status {solved.status}, closure residual {solved.residual:.1e}, sigma {solved.min_sigma:.3f}")
print("passive joints [rad]:", np.round(solved.q[scheme.dependent], 4))
