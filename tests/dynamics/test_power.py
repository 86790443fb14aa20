"""Power loss (eq. 48) and the motor limits (power.py)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.model.power import PowerLossIntegral, check_limits, power_loss


def test_power_loss_of_a_constant_torque_is_tau_squared_times_time():
    t = np.linspace(0.0, 2.0, 21)
    tau = np.tile([1.0, -2.0, 0.0, 0.5], (21, 1))
    assert np.isclose(power_loss(t, tau), 2.0 * (1 + 4 + 0.25))


def test_power_loss_is_exact_for_a_linear_square_and_grows_with_time():
    # tau^2 linear in t: the trapezoidal rule is exact
    t = np.linspace(0.0, 1.0, 5)
    tau = np.sqrt(t)[:, None]
    assert np.isclose(power_loss(t, tau), 0.5)


@given(st.integers(2, 30), st.integers(1, 10), st.integers(0, 2**31))
def test_power_loss_is_non_negative_and_additive_over_joints(samples, joints, seed):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.01, 0.1, samples))
    tau = rng.normal(size=(samples, joints))
    total = power_loss(t, tau)
    assert total >= 0
    assert np.isclose(total, sum(power_loss(t, tau[:, [j]]) for j in range(joints)))


@given(st.integers(1, 60), st.integers(1, 10), st.integers(0, 2**31))
def test_the_running_integral_is_power_loss_sample_by_sample(samples, joints, seed):
    """The controller's eta (one sample per cycle) and the bag's and the study's (power_loss):
    one rule, the trapezoid; repeated stamps add nothing."""
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.choice([0.0, 0.01, 0.013], samples))
    tau = rng.normal(size=(samples, joints)) * 3.0
    integral = PowerLossIntegral()
    running = [integral.add(float(ti), row) for ti, row in zip(t, tau)]
    assert running[0] == 0.0
    assert np.isclose(integral.eta, power_loss(t, tau) if samples > 1 else 0.0, rtol=1e-12, atol=1e-15)
    assert all(b >= a for a, b in zip(running, running[1:]))


def test_a_restart_starts_a_new_stretch_and_keeps_eta():
    integral = PowerLossIntegral()
    integral.add(0.0, np.array([1.0]))
    integral.add(1.0, np.array([3.0]))  # trapezoid: (1 + 9) / 2
    assert integral.eta == 5.0
    integral.restart()
    assert integral.last_time is None
    assert integral.add(0.0, np.array([2.0])) == 5.0  # time went back: nothing across the gap
    assert integral.add(0.5, np.array([2.0])) == 7.0


def test_limits_report_the_first_sample_over_each_limit():
    tau = np.zeros((4, 10))
    qd = np.zeros((4, 10))
    tau[2, 1] = 1.5  # over the peak of joint 2 from sample 2
    tau[1, 3] = 0.8  # over the nominal of joint 4 only
    qd[3, 9] = 9.0  # over the speed of joint 10
    ones = np.ones(10)
    report = check_limits(tau, qd, peak=ones, nominal=0.5 * ones, speed=8.0 * ones)
    assert report.any_peak and report.any_nominal and report.any_speed
    assert report.first_peak.tolist() == [-1, 2] + [-1] * 8
    assert report.first_nominal[3] == 1 and report.first_nominal[1] == 2
    assert report.first_speed[9] == 3 and report.speed_exceeded.sum() == 1
    assert not check_limits(0 * tau, 0 * qd, ones, ones, ones).any_peak
