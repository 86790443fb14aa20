"""control/pair_switch_dynamics.py: a described pair's CLIDM as check_switch reads it: the pair's
torques, the margin the smallest singular value of N_A, SINGULAR with NaN torques where N_A
loses rank or no basis exists (a special configuration), and check_switch's verdicts on it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.control.pair_switch_dynamics import PairSwitchDynamics
from nao_coop_dynamics.control.switching import check_switch
from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.model.arm_pair import peak_torques
from nao_coop_kinematics.runtime.suite_robot import load_described_robot

ROBOT = load_described_robot("so101_pair")
PAIR = ROBOT.pair
CENSUS = pair_census(PAIR)
ADMISSIBLE = [ROBOT.joint_set(v.actuated) for v in CENSUS.admissible]
(BAD,) = [ROBOT.joint_set(v.actuated) for v in CENSUS.verdicts if not v.admissible]
DYNAMICS = PairDynamics(PAIR)
SWITCH = PairSwitchDynamics(DYNAMICS, ROBOT.m)
Q, Z = PAIR.q_initial, np.zeros(PAIR.n)
PEAK = peak_torques(PAIR)


@settings(max_examples=25)
@given(st.sampled_from(ADMISSIBLE))
def test_the_torques_are_the_pairs_and_the_margin_the_sigma_of_n_a(scheme):
    result = SWITCH.inverse(Q, Z, Z, scheme)
    direct = DYNAMICS.inverse(Q, Z, Z, scheme.joints)
    np.testing.assert_array_equal(result.tau, direct.tau)
    assert result.status == direct.status
    basis = DYNAMICS.basis(Q, ROBOT.m)
    sigma = np.linalg.svd(basis[scheme.actuated], compute_uv=False)[-1]
    assert result.min_sigma == pytest.approx(sigma, rel=1e-12)


def test_an_inadmissible_scheme_is_singular_with_no_finite_torque():
    result = SWITCH.inverse(Q, Z, Z, BAD)
    assert result.status == DynamicsStatus.SINGULAR and np.isnan(result.tau[BAD.actuated]).all()
    assert result.min_sigma < 1e-6


class SpecialEverywhere:
    """A pair's CLIDM at a special configuration: PairDynamics.basis raises there."""

    pair = PAIR

    def inverse(self, *args):
        raise ValueError("J_c's rank here is not 6: a special configuration")


def test_a_special_configuration_is_singular_not_an_error():
    result = PairSwitchDynamics(SpecialEverywhere(), ROBOT.m).inverse(Q, Z, Z, ADMISSIBLE[0])
    assert result.status == DynamicsStatus.SINGULAR and result.min_sigma == 0.0 and np.isnan(result.tau).all()


def test_check_switch_on_the_pair_holds_the_pose_within_the_peaks():
    scheme = ADMISSIBLE[0]
    held = SWITCH.inverse(Q, Z, Z, scheme)
    check = check_switch(SWITCH, scheme, set(ADMISSIBLE), Q, [(Q, Z, Z)], 1e-3, PEAK)
    assert not check.failures and not check.fatal
    assert check.sigma == held.min_sigma
    assert check.torque_ratio == pytest.approx(np.max(np.abs(held.tau) / PEAK))


def test_check_switch_on_the_pair_says_over_the_peak_and_too_near_a_singularity():
    scheme = ADMISSIBLE[0]
    held = SWITCH.inverse(Q, Z, Z, scheme)
    check = check_switch(SWITCH, scheme, set(ADMISSIBLE), Q, [], held.min_sigma * 2, PEAK * 1e-3)
    assert len(check.failures) == 2 and check.refused(2) and not check.refused(1)
    assert "from a singularity of" in check.failures[0] and "x the peak torque" in check.failures[1]


def test_check_switch_refuses_an_inadmissible_pair_scheme():
    check = check_switch(SWITCH, BAD, set(ADMISSIBLE), Q, [], 1e-3, PEAK)
    assert check.fatal == [f"{BAD} is inadmissible: the object would not be controllable"]
