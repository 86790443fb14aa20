"""control/hold_torques.py: each scheme's torques and heat holding the object still, the CLIDM at rest."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.control.hold_torques import hold_torques
from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.motor_heat import heat_coefficients, joule_heat
from nao_coop_dynamics.model.suite import suite_dynamics
from nao_coop_dynamics.study.study import admissible_schemes

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml


@pytest.fixture(scope="module")
def held(config, model):
    dynamics = suite_dynamics(config, GRASP, 0.2, [0.1, 0.05, 0.05], True)
    q = config.from_nao(np.asarray(GRASP))
    schemes = admissible_schemes(model, config)
    return dynamics, q, schemes, hold_torques(dynamics, q, schemes, heat_coefficients(config.motors))


def test_one_entry_per_scheme_in_order_with_the_clidm_at_rest(held):
    dynamics, q, schemes, out = held
    assert [h.scheme for h in out] == list(schemes)
    rest = np.zeros(len(q))
    for h in out[:: max(1, len(out) // 12)]:  # a sample of them: one CLIDM each
        result = dynamics.inverse(q, rest, rest, h.scheme)
        assert h.status == result.status
        np.testing.assert_array_equal(h.tau, result.tau)


def test_the_heat_is_each_motors_joule_heat_and_only_where_the_torques_are_bounded(config, held):
    _, _, _, out = held
    coefficients = heat_coefficients(config.motors)
    assert any(h.ok for h in out) and any(not h.ok for h in out)  # the suite's grasp has both
    for h in out:
        assert h.ok == (h.status == DynamicsStatus.OK)
        if h.ok:
            np.testing.assert_array_equal(h.heat, joule_heat(h.tau, coefficients))
            assert np.all(h.heat >= 0.0) and np.all(h.heat[h.scheme.dependent] == 0.0)
        else:
            assert h.heat is None
