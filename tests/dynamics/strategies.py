"""Shared test strategies and helpers of the dynamics tests: random grasps, objects, closed states."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.objects import random_object
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

ADMISSIBLE = [
    "10100-10001",
    "11100-00100",
    "11000-10100",
    "10011-01000",
    "00001-11100",
    "10001-10001",
    "11110-00000",
    "01000-10011",
]
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def grasped_model(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    return with_grasp(model, q, grasped), q, rng


def regular_state(dynamics, q, scheme, rng, sigma=1e-2):
    from nao_coop_kinematics.closure.closure import dependent_sigma

    if dependent_sigma(dynamics.chain.constraint_jacobian(q), scheme.dependent) < sigma:
        return None
    qd, qdd, result = dynamics.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
    return qd, qdd, result


def random_regular_state(config, model, seed, mask):
    """A random object, scheme and closed state (q, qd, qdd) with its CLIDM; None near a singularity."""
    grasped, q, rng = grasped_model(config, model, seed)
    scheme = parse_mask(mask)
    dynamics = ClosedLoopDynamics(grasped)
    state = regular_state(dynamics, q, scheme, rng)
    return None if state is None else (grasped, dynamics, scheme, q, *state)


def distribution_problem(seed: int, k: int, batch: tuple = ()):
    """A random torque-distribution problem: (rng, N_A (..., k, 4), force (..., 4), internal model)."""
    from nao_coop_dynamics.distribution.torque_distribution import InternalModel

    rng = np.random.default_rng(seed)
    n_act = rng.normal(size=batch + (k, 4))
    force = rng.normal(size=batch + (4,))
    internal = InternalModel(offset=rng.normal(size=batch + (6,)), map=rng.normal(size=batch + (6, k)))
    return rng, n_act, force, internal
