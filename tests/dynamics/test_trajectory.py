"""The study's paths (trajectory.py): random cases end closed and in range; a path's figures follow its samples.

The compiled evaluate against evaluate_reference, path by path, is tests/dynamics/test_kernel.py's.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.path_status import PathStatus
from nao_coop_dynamics.model.power import power_loss
from nao_coop_dynamics.study.trajectory import PathEvaluator, random_case
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.sampling import within
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask

from .strategies import ADMISSIBLE

SCHEMES = [parse_mask(m) for m in ADMISSIBLE]
seeds = st.integers(0, 2**32 - 1)


def case_of(config, model, seed):
    rng = np.random.default_rng(seed)
    return random_case(model, config.lower_mdh, config.upper_mdh, SCHEMES, (0.05, 0.5), (0.03, 0.15), 0.3, rng, 7)


@settings(max_examples=10, deadline=None)
@given(seed=seeds)
def test_a_case_is_closed_in_range_and_reproducible(config, model, seed):
    case = case_of(config, model, seed)
    chain = ClosedChain(with_grasp(model, case.q_start, None))
    assert case.index == 7 and case.end_scheme in SCHEMES
    assert chain.residual(case.q_start) < 1e-12 and chain.residual(case.q_end) < 1e-10
    assert within(case.q_end, config.lower_mdh, config.upper_mdh)
    np.testing.assert_array_equal(case.q_end, case_of(config, model, seed).q_end)


@pytest.fixture(scope="module")
def evaluated(config, model):
    evaluator = PathEvaluator(
        model, config.lower_mdh, config.upper_mdh, config.peak_torque, config.nominal_torque, config.speed_limit
    )
    case = case_of(config, model, 4)
    return evaluator, case, evaluator.evaluate(case, case.end_scheme, 2.0, 50, keep_samples=True)


def test_a_path_under_the_end_scheme_ends_at_q_end(evaluated):
    _, case, result = evaluated
    assert result.status == PathStatus.OK and result.reason == ""
    np.testing.assert_allclose(result.q[0], case.q_start, atol=1e-9)
    np.testing.assert_allclose(result.q[-1], case.q_end, atol=1e-6)
    assert result.t[-1] == 2.0 and result.tau.shape == (50, 10)


def test_a_path_s_figures_are_those_of_its_samples(evaluated, config):
    _, _, result = evaluated
    act = result.scheme.actuated
    assert result.eta == pytest.approx(power_loss(result.t, result.tau), rel=1e-12)
    assert np.all(result.tau[:, result.scheme.dependent] == 0.0)  # passive joints carry no motor
    ratio = np.max(np.abs(result.tau[:, act]) / config.peak_torque[act])
    assert result.max_torque_ratio == pytest.approx(ratio, rel=1e-12)
    assert result.peak_exceeded == (ratio > 1.0)


def test_keeping_the_samples_changes_no_figure(evaluated):
    evaluator, case, result = evaluated
    lean = evaluator.evaluate(case, case.end_scheme, 2.0, 50)
    assert lean.q is None and (lean.eta, lean.min_sigma, lean.status) == (result.eta, result.min_sigma, result.status)
