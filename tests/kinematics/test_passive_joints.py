"""The kinematics node's passive joints at a measured state (runtime/passive_joints.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.singularities import analyze
from nao_coop_kinematics.closure.closure import ClosedChain, ClosureStatus
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel, ClosureState
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.runtime.passive_joints import invalid_reason, solve_passive
from nao_coop_kinematics.schemes import SchemeTable

GRASP_NAO = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])  # config/suite.yaml
CONFIG = load_robot_config()
Q_GRASP = CONFIG.from_nao(GRASP_NAO)
GRASPED = with_grasp(build_model(CONFIG), Q_GRASP, None)
KERNEL, CHAIN = ClosureKernel(GRASPED), ClosedChain(GRASPED)
NEAREST = lambda q, scheme: analyze(CHAIN, q, scheme).kind  # noqa: E731 - as kinematics_chain.nao_chain names it
SCHEME = SchemeTable(load_table2()).parse("4")
SINGULARITY_KINDS = {"constraint", "serial", "actuation"}

# (closure status, sigma, margin) -> why the passive joints are not valid (None: valid)
REASONS = [
    ("converged, regular", ClosureStatus.OK, 0.5, 1e-2, None),
    ("converged at the margin", ClosureStatus.OK, 1e-2, 1e-2, None),
    ("converged below the margin", ClosureStatus.OK, 1e-3, 1e-2, "near a singularity (sigma 1.00e-03 < 1.00e-02)"),
    ("singular", ClosureStatus.SINGULAR, 0.0, 1e-2, "closure singular"),
    ("unreachable", ClosureStatus.UNREACHABLE, 0.5, 1e-2, "closure unreachable"),
]


@pytest.mark.parametrize("name, status, sigma, margin, reason", REASONS, ids=[c[0] for c in REASONS])
def test_each_solve_is_judged(name, status, sigma, margin, reason):
    assert invalid_reason(status, sigma, margin) == reason


def test_at_the_grasp_the_passive_joints_are_valid_and_agree():
    solved = solve_passive(KERNEL, NEAREST, SCHEME, Q_GRASP, np.zeros(10), Q_GRASP, 1e-2)
    assert solved.valid and solved.warning is None and solved.message == ""
    assert solved.nearest_singularity == "none" and solved.disagreement < 1e-9
    assert np.allclose(solved.state.q, Q_GRASP, atol=1e-9) and np.allclose(solved.state.qd, 0.0, atol=1e-9)


def test_below_the_margin_nothing_is_valid_and_the_nearest_singularity_is_named():
    solved = solve_passive(KERNEL, NEAREST, SCHEME, Q_GRASP, np.zeros(10), Q_GRASP, 1e9)
    assert not solved.valid and solved.disagreement == 0.0
    assert solved.nearest_singularity in SINGULARITY_KINDS
    assert solved.message.startswith("near a singularity")
    assert solved.warning == (f"passive joints not valid: {solved.message}", "singular", "warn")


class Unreachable:
    """A kernel whose solve never converges: no configuration of its own (NaN)."""

    def closure_state(self, scheme, q_act, qd_act, q_warm):
        return ClosureState(np.full(10, np.nan), np.full(10, np.nan), 1.0, 50, ClosureStatus.UNREACHABLE, 0.0)


def test_an_unreachable_solve_names_the_singularity_at_the_measured_pose():
    solved = solve_passive(Unreachable(), NEAREST, SCHEME, Q_GRASP, np.zeros(10), Q_GRASP, 1e-2)
    assert not solved.valid and solved.message == "closure unreachable"
    assert solved.nearest_singularity in SINGULARITY_KINDS  # analysed at Q_GRASP, not at NaN


@given(st.lists(st.floats(-0.2, 0.2), min_size=6, max_size=6))
def test_the_disagreement_is_the_largest_passive_joint_offset(offsets):
    q = Q_GRASP.copy()
    q[SCHEME.dependent] += offsets  # the measured passive joints off; the actuated ones as at the grasp
    solved = solve_passive(KERNEL, NEAREST, SCHEME, q, np.zeros(10), Q_GRASP, 1e-2)
    assert solved.valid
    assert solved.disagreement == pytest.approx(float(np.abs(offsets).max()), abs=1e-9)
