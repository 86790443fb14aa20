"""Reference paths (reference.py): the quintic of Appendix C, and planned paths that close and hold."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.planning.reference import PlanningError, ReferencePath, plan_path, quintic
from nao_coop_kinematics.schemes import parse_mask

durations = st.floats(min_value=0.1, max_value=10.0)
fractions = st.floats(min_value=0.0, max_value=1.0)
GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # the grasp of config/suite.yaml
SCHEME = parse_mask("11100-00100")  # Table 2 no. 4


@given(t_final=durations, s=fractions)
def test_the_quintic_is_monotone_symmetric_and_clipped(t_final, s):
    r, rd, _ = quintic(np.array([s * t_final, (1 - s) * t_final, -1.0, 2 * t_final]), t_final)
    assert 0.0 <= r[0] <= 1.0 and rd[0] >= 0.0
    assert r[0] + r[1] == pytest.approx(1.0, abs=1e-12)  # point-symmetric about the middle
    assert (r[2], r[3]) == (0.0, 1.0)  # held before the start and after the end


@given(t_final=durations)
def test_the_quintic_derivatives_match_finite_differences(t_final):
    t = np.linspace(0.05, 0.95, 7) * t_final
    h = 1e-6 * t_final
    r, rd, rdd = quintic(t, t_final)
    np.testing.assert_allclose(
        rd, (quintic(t + h, t_final)[0] - quintic(t - h, t_final)[0]) / (2 * h), rtol=1e-6, atol=1e-8 / t_final
    )
    np.testing.assert_allclose(
        rdd, (quintic(t + h, t_final)[1] - quintic(t - h, t_final)[1]) / (2 * h), rtol=1e-5, atol=1e-6 / t_final**2
    )
    ends = quintic(np.array([0.0, t_final]), t_final)
    np.testing.assert_allclose(np.concatenate(ends[1:]), 0.0, atol=1e-12)


def test_sample_takes_the_nearest_and_holds_at_the_end():
    t = np.array([0.0, 0.1, 0.2])
    q = np.outer(t, np.ones(10))
    path = ReferencePath(t=t, q=q, qd=np.ones((3, 10)), qdd=np.ones((3, 10)), min_sigma=0.5)
    assert path.duration == 0.2
    np.testing.assert_array_equal(path.sample(0.1)[0], q[1])
    q_end, qd_end, qdd_end = path.sample(5.0)
    np.testing.assert_array_equal(q_end, q[-1])
    assert not qd_end.any() and not qdd_end.any()


@pytest.fixture(scope="module")
def grasp(config):
    return config.from_nao(GRASP_NAO)


@pytest.fixture(scope="module")
def kernel(model, grasp):
    return ClosureKernel(with_grasp(model, grasp, None))


def test_a_planned_path_closes_and_reaches_the_goal(config, kernel, grasp):
    goal = grasp[SCHEME.actuated] + 0.1
    path = plan_path(kernel, SCHEME, grasp, goal, 1.0, 0.01, config.lower_mdh, config.upper_mdh, 1e-3)
    assert path.t[0] == 0.0 and path.duration == pytest.approx(1.0) and len(path.t) == 101
    np.testing.assert_allclose(path.q[0], grasp, atol=1e-9)
    np.testing.assert_allclose(path.q[-1][SCHEME.actuated], goal, atol=1e-12)
    assert max(kernel.residual(q) for q in path.q[::10]) < 1e-9
    # the rates are the derivative of the positions
    np.testing.assert_allclose(np.gradient(path.q, path.t, axis=0)[1:-1], path.qd[1:-1], atol=2e-3)
    assert path.min_sigma >= 1e-3


def test_paths_that_cannot_be_followed_say_why(config, kernel, grasp):
    args = (0.01, config.lower_mdh, config.upper_mdh)
    goal = grasp[SCHEME.actuated] + 0.1
    with pytest.raises(PlanningError, match="duration and dt must be positive"):
        plan_path(kernel, SCHEME, grasp, goal, 0.0, *args, 1e-3)
    with pytest.raises(PlanningError, match="of a singularity of 11100-00100"):
        plan_path(kernel, SCHEME, grasp, goal, 1.0, *args, 1e3)  # any margin is below 1e3
    with pytest.raises(PlanningError, match=r"leaves the joint ranges at t = [0-9.]+ s \(joints \[\d+(, \d+)*\]\)$"):
        plan_path(kernel, SCHEME, grasp, goal, 1.0, 0.01, grasp - 1e-3, grasp + 1e-3, 1e-3, stop_margin=0.0)


def test_a_path_keeps_off_the_joint_stops_but_may_leave_one(config, kernel, grasp):
    """A path toward a stop is refused once it comes within the margin; a path from a pose at a
    stop that leads away from it is planned (the recovery from wherever the arms were left)."""
    path = plan_path(
        kernel, SCHEME, grasp, grasp[SCHEME.actuated] + 0.1, 1.0, 0.01, config.lower_mdh, config.upper_mdh, 1e-3
    )
    moved = path.q[-1] - grasp  # every joint's move on it
    j = int(np.argmax(np.abs(moved)))
    lower, upper = config.lower_mdh.copy(), config.upper_mdh.copy()
    end = grasp[j] + moved[j]
    if moved[j] > 0:
        upper[j] = end + 0.005  # the goal 5 mrad from the stop
    else:
        lower[j] = end - 0.005
    with pytest.raises(
        PlanningError, match=rf"comes within 0.01 rad of a joint stop at t = [0-9.]+ s \(joints \[{j + 1}\]\)"
    ):
        plan_path(kernel, SCHEME, grasp, grasp[SCHEME.actuated] + 0.1, 1.0, 0.01, lower, upper, 1e-3)
    back = plan_path(kernel, SCHEME, path.q[-1], grasp[SCHEME.actuated], 1.0, 0.01, lower, upper, 1e-3)
    np.testing.assert_allclose(back.q[-1], grasp, atol=1e-6)  # from within the margin, away: planned
