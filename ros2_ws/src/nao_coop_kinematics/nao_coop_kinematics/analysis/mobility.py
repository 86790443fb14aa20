"""Mobility of the closed chain (Section 3): by rank and by counting."""

from __future__ import annotations

import numpy as np


def dof_from_constraint_jacobian(constraint_jacobian: np.ndarray, tol: float = 1e-8) -> int:
    """DOF = number of joints - rank(J_s): the dimension of the joint rates compatible
    with the closure at this configuration (generic configurations give the mobility)."""
    sigma = np.linalg.svd(constraint_jacobian, compute_uv=False)
    return constraint_jacobian.shape[1] - int(np.sum(sigma > tol * max(1.0, sigma[0])))


def chebychev_grubler_kutzbach(moving_bodies: int, joint_freedoms: list[int], space: int = 6) -> int:
    """M = space (n - j) + sum f_i for n moving bodies and j joints (the base fixed)."""
    return space * (moving_bodies - len(joint_freedoms)) + sum(joint_freedoms)


def nao_closed_chain_cgk() -> int:
    """NAO's two arms holding an object: links 1-4 and 6-9, plus link 5, the object and
    link 10 as one body (the grasps are rigid), that is 9 moving bodies; 10 revolute joints."""
    return chebychev_grubler_kutzbach(moving_bodies=9, joint_freedoms=[1] * 10)
