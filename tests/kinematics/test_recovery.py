"""Lost tracking and the way back (recovery.py)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.planning.recovery import TrackingMonitor, recovery_path
from nao_coop_kinematics.schemes import SchemeTable

GRASP_NAO = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])  # config/suite.yaml


@given(st.lists(st.floats(0.0, 1.0), max_size=60))
def test_lost_only_after_enough_bad_cycles_in_a_row(errors):
    monitor, run = TrackingMonitor(threshold=0.5, cycles=3), 0
    for error in errors:
        run = run + 1 if error > 0.5 else 0
        lost = monitor.update(error)
        assert lost == (run == 3)
        if lost:
            run = 0


def test_the_way_back_starts_at_the_measured_state_and_ends_at_the_goal(config, model):
    table = SchemeTable(load_table2())
    scheme = table.parse("4")
    q_grasp = config.from_nao(GRASP_NAO)
    chain = ClosedChain(with_grasp(model, q_grasp, None))
    # a measured state off the reference: the actuated joints moved, the chain closed
    q_off = chain.solve_positions(scheme, q_grasp[scheme.actuated] + 0.15, q_grasp).q
    path = recovery_path(
        ClosureKernel(chain.model), scheme, q_off, q_grasp, 0.01, config.lower_mdh, config.upper_mdh, 1e-2, speed=0.5
    )
    assert path is not None
    assert np.allclose(path.q[0], q_off, atol=1e-9) and np.allclose(path.q[-1], q_grasp, atol=1e-6)
    assert np.abs(path.qd[:, scheme.actuated]).max() <= 0.5 + 1e-6  # the speed bound holds
    assert path.duration >= 1.0
    assert max(chain.residual(q) for q in path.q) < 1e-9


def test_no_way_back_under_a_singular_scheme_is_none(config, model):
    table = SchemeTable(load_table2())
    singular = table.parse("14")  # singular at the grasp
    q_grasp = config.from_nao(GRASP_NAO)
    chain = ClosedChain(with_grasp(model, q_grasp, None))
    assert (
        recovery_path(
            ClosureKernel(chain.model),
            singular,
            q_grasp,
            q_grasp,
            0.01,
            config.lower_mdh,
            config.upper_mdh,
            1e-2,
            speed=0.5,
        )
        is None
    )
