"""sim/pair_exact.py: the exact plant of a described pair stays closed to rounding, conserves
energy with no torque (no losses: the model's own dynamics), moves as the direct dynamics say,
takes torque on the live motors only within the peaks, and the law tracks on it within issue
25's 5 mrad."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, pair

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque
from nao_coop_dynamics.model.pair_direct_dynamics import PairDirectDynamics
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.sim.faults import MotorFault
from nao_coop_dynamics.sim.pair_exact import PairExactPlant
from nao_coop_dynamics.sim.pair_tracking import track
from nao_coop_dynamics.study.pair_study import motion_within_peaks
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.model.arm_pair import peak_torques


def moving(name: str, seed: int):
    p = closed_initial(pair(name))
    rng = np.random.default_rng(seed)
    m = p.n - 6
    qd = PairDynamics(p).basis(p.q_initial, m) @ rng.normal(size=m)
    return p, p.q_initial, qd, m


def energy(p, q, qd) -> float:
    model, data = p.model, p.model.createData()
    v = np.zeros(model.nv)
    v[p.v_index] = qd
    qp = p.to_pinocchio(q)
    return float(pin.computeKineticEnergy(model, data, qp, v) + pin.computePotentialEnergy(model, data, qp))


@settings(max_examples=8, deadline=None)
@given(name=st.sampled_from(SHIPPED), seed=st.integers(0, 10**6))
def test_with_no_torque_the_loop_stays_closed_and_energy_is_kept(name, seed):
    p, q, qd, _ = moving(name, seed)
    plant = PairExactPlant(p, p.model, np.full(p.n, 1e3), ())
    plant.set_state(q, 0.3 * qd / max(1.0, np.abs(qd).max()))
    before = energy(p, plant.q, plant.qd)
    for _ in range(20):
        step = plant.step(np.zeros(p.n), 0.01)
        assert step.residual < 1e-11
        jacobian = PairClosure(p).jacobian(step.q)
        assert np.abs(jacobian @ step.qd).max() < 1e-10  # the rates respect the loop
    after = energy(p, plant.q, plant.qd)
    assert abs(after - before) <= 1e-5 * max(1.0, abs(before))
    assert plant.t == pytest.approx(0.2)


def test_the_energy_drift_is_rk4s_it_falls_as_the_fourth_power_of_the_substep():
    p, q, qd, _ = moving("so101_pair", 0)
    drift = []
    for h in (1e-3, 5e-4):
        plant = PairExactPlant(p, p.model, np.full(p.n, 1e3), (), max_substep=h)
        plant.set_state(q, 0.3 * qd / max(1.0, np.abs(qd).max()))
        before = energy(p, plant.q, plant.qd)
        for _ in range(20):
            plant.step(np.zeros(p.n), 0.01)
        drift.append(abs(energy(p, plant.q, plant.qd) - before))
    assert drift[0] / drift[1] > 8.0  # 2^4 = 16 for a fourth-order method; measured 14


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_one_substep_follows_the_direct_dynamics(name):
    p, q, qd, m = moving(name, 1)
    actuated = tuple(v.actuated for v in pair_census(p).admissible)[0]
    tau = np.zeros(p.n)
    tau[list(actuated)] = 0.1
    plant = PairExactPlant(p, p.model, np.full(p.n, 1e3), actuated)
    plant.set_state(q, qd)
    h = 1e-5
    step = plant.step(tau, h)
    qdd = PairDirectDynamics(p).accelerations(q, qd, tau).qdd
    np.testing.assert_allclose((step.qd - qd) / h, qdd, atol=1e-3 * max(1.0, np.abs(qdd).max()))


def test_only_live_motors_within_their_peaks_and_the_faults_apply():
    p, q, _, _ = moving("so101_pair", 2)
    plant = PairExactPlant(p, p.model, np.full(p.n, 0.5), (2, 3, 4, 8), faults=(MotorFault(3, 0.0, 0.0),))
    plant.set_state(q, np.zeros(p.n))
    step = plant.step(np.full(p.n, 2.0), 0.01)
    assert np.array_equal(np.flatnonzero(step.tau), [2, 4, 8]) and np.all(step.tau[[2, 4, 8]] == 0.5)
    free = plant.step_free(0.01, 1.0, 0.005)
    assert free.residual < 1e-11 and np.array_equal(free.tau, -plant.qd * np.where(np.arange(p.n) == 3, 0.0, 1.0))
    for dt in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="dt must be positive"):
            plant.step(np.zeros(p.n), dt)


@pytest.mark.parametrize("name", ["so101_pair", "ur5_pair", "baxter"])
def test_the_law_tracks_its_reference_on_the_exact_plant(name):
    p = closed_initial(pair(name))
    motion = motion_within_peaks(p, [v.actuated for v in pair_census(p).admissible], 100.0)
    model, path, scheme = motion.case.model, motion.path, motion.case.end_scheme
    plant = PairExactPlant(p, model, peak_torques(p), scheme)
    law = PairComputedTorque(PairDynamics(p, model), PairClosure(p, model), 400.0, 40.0, peak_torques(p), len(scheme),
                             compiled=True)  # fmt: skip
    result = track(plant, law, scheme, path.t, path.q, path.qd, path.qdd)
    # the torque held over each 10 ms period is the only error left: 0.1-1.1 mrad rms measured
    assert result.rms < 5e-3 and result.residual < 1e-11 and result.saturated == 0
