"""closure/pair_closure_kernel.py: a described pair's closure as the kinematics node calls it.
On every shipped pair: a cycle's solve closes the loop and its rates keep it closed (J_c qd = 0);
a path's samples are closed, their rates match the positions' finite differences and their
accelerations the rates'; a path that leaves the reachable set ends at its first unsolved
sample with NaN rows after it; sigma is the pair closure's own measure."""

from __future__ import annotations

import functools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics.robots import SHIPPED, pair
from nao_coop_kinematics.closure.closure import ClosureStatus
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.closure.pair_closure_kernel import PairClosureKernel
from nao_coop_kinematics.planning.pair_demo_path import demo_step
from nao_coop_kinematics.planning.reference import quintic
from nao_coop_kinematics.runtime.suite_robot import DescribedRobot, holding_schemes


@functools.cache
def setup(name: str):
    robot = DescribedRobot(closed_initial(pair(name)), pair(name).n - 6)
    return robot, PairClosureKernel(robot.pair), [robot.joint_set(s) for s, _ in holding_schemes(robot)[:5]]


@settings(max_examples=10, deadline=None)
@given(name=st.sampled_from(SHIPPED), pick=st.integers(0, 4), r=st.floats(-1.0, 1.0), rate=st.floats(-1.0, 1.0))
def test_a_cycle_closes_the_loop_and_its_rates_keep_it_closed(name, pick, r, rate):
    robot, kernel, schemes = setup(name)
    scheme, q0 = schemes[pick % len(schemes)], robot.pair.q_initial
    step = demo_step(robot.pair, scheme.joints, 0.05)
    state = kernel.closure_state(scheme, q0[scheme.actuated] + r * step, rate * step, q0)
    assert state.status == ClosureStatus.OK and state.residual < 1e-10
    assert kernel.residual(state.q) < 1e-10
    np.testing.assert_allclose(state.q[scheme.actuated], q0[scheme.actuated] + r * step, atol=1e-12)
    assert np.abs(kernel.closure.jacobian(state.q) @ state.qd).max() < 1e-9
    dependent_sigma = kernel.closure.dependent_sigma(kernel.closure.jacobian(state.q), scheme.dependent)
    assert state.sigma == kernel.sigma(state.q, scheme) == dependent_sigma


@settings(max_examples=6, deadline=None)
@given(name=st.sampled_from(SHIPPED), pick=st.integers(0, 4))
def test_a_path_is_closed_and_its_rates_are_its_derivatives(name, pick):
    robot, kernel, schemes = setup(name)
    scheme, q0 = schemes[pick % len(schemes)], robot.pair.q_initial
    step, dt = demo_step(robot.pair, scheme.joints, 0.05), 1e-3
    t = np.arange(0.0, 0.2 + dt / 2, dt)
    r, rd, rdd = quintic(t, 0.2)
    path = kernel.solve_path(
        scheme, q0[scheme.actuated] + np.outer(r, step), q0, dt, np.outer(rd, step), np.outer(rdd, step)
    )
    assert path.ok and path.status == (ClosureStatus.OK,) * len(t)
    assert max(kernel.residual(q) for q in path.q) < 1e-10
    # central differences err by dt^2/6 times the next derivative: 1e-3 of the peak here
    for value, rate in ((path.q, path.qd), (path.qd, path.qdd)):
        error = np.abs(np.gradient(value, dt, axis=0)[1:-1] - rate[1:-1]).max()
        assert error < 1e-3 * np.abs(rate).max(), error


def test_a_path_out_of_reach_ends_at_its_first_unsolved_sample():
    robot, kernel, schemes = setup("so101_pair")
    scheme, q0 = schemes[0], robot.pair.q_initial
    far = q0[scheme.actuated] + np.outer(np.linspace(0.0, 40.0, 30), np.ones(len(scheme.actuated)))
    path = kernel.solve_path(scheme, far, q0, 0.01)
    assert 0 < path.solved < 30 and not path.ok
    assert path.status[path.solved] != ClosureStatus.OK
    assert np.isnan(path.q[path.solved :]).all() and not np.isnan(path.q[: path.solved]).any()
    assert path.qd is None and path.qdd is None
