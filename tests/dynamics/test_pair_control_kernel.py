"""control/pair_control_kernel.py: the compiled cycle gives the readable law's torques, clamps
and statuses (control/pair_computed_torque.py, ``compiled=False``) for every shipped pair, any
admissible scheme, off the reference, with the friction fed forward and an integral; a singular
set gives zero torque and says so; a redundant set stays on the reference."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, pair

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque
from nao_coop_dynamics.control.pair_control_kernel import PairControlKernel
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.planning.pair_demo_path import demo_path
from nao_coop_kinematics.runtime.suite_robot import DescribedRobot, holding_schemes


@functools.cache
def setup(name: str):
    p = closed_initial(pair(name))
    census = pair_census(p)
    admissible = [v.actuated for v in census.admissible]
    singular = [v.actuated for v in census.verdicts if not v.admissible]
    return p, PairDynamics(p), PairClosure(p), admissible, singular


def laws(name: str, peaks=None, friction=None, ki: float = 0.0):
    p, dynamics, closure, _, _ = setup(name)
    peaks = np.full(p.n, 1e6) if peaks is None else peaks
    args = (dynamics, closure, 400.0, 40.0, peaks, p.n - 6, friction)
    return PairComputedTorque(*args, ki=ki), PairComputedTorque(*args, ki=ki, compiled=True)


@functools.cache
def moving(name: str):
    """The pair's demo motion (planning/pair_demo_path.py): closed states away from the initial one."""
    p = setup(name)[0]
    robot = DescribedRobot(p, p.n - 6)
    return demo_path(p, holding_schemes(robot)[0][0], 2.0, 0.08, 50.0)


def state(name: str, seed: int):
    """A closed measured state along the demo motion and a reference near it (not closed: the
    law does not need it)."""
    p = setup(name)[0]
    rng = np.random.default_rng(seed)
    path = moving(name)
    k = int(rng.integers(len(path.t)))
    q, qd = path.q[k], path.qd[k] + PairDynamics(p).basis(path.q[k], p.n - 6) @ rng.normal(size=p.n - 6)
    return q, qd, q + 0.01 * rng.normal(size=p.n), qd + 0.1 * rng.normal(size=p.n), rng.normal(size=p.n)


def same(reference, compiled):
    # 1e-8 of the largest torque: near a singular pose the torques reach 1e5 N m and the two
    # factorizations part at the condition number times the rounding (1.1e-9 seen)
    scale = max(1.0, float(np.abs(reference.tau).max()))
    np.testing.assert_allclose(compiled.tau, reference.tau, rtol=0, atol=1e-8 * scale)
    assert (compiled.saturated, compiled.status) == (reference.saturated, reference.status)


@settings(max_examples=25, deadline=None)
@given(name=st.sampled_from(SHIPPED), pick=st.integers(0, 10**6), seed=st.integers(0, 10**6))
def test_the_compiled_cycle_is_the_reference_law(name, pick, seed):
    _, _, _, admissible, _ = setup(name)
    scheme = admissible[pick % len(admissible)]
    q, qd, q_ref, qd_ref, qdd_ref = state(name, seed)
    p = setup(name)[0]
    friction = (np.full(p.n, 0.3), np.full(p.n, 0.2))
    reference, compiled = laws(name, friction=friction, ki=50.0)
    for dt in (0.0, 0.01, 0.01):  # the integral grows in both alike
        same(reference.command(scheme, q, qd, q_ref, qd_ref, qdd_ref, dt),
             compiled.command(scheme, q, qd, q_ref, qd_ref, qdd_ref, dt))  # fmt: skip


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_the_peaks_clamp_alike(name):
    p, _, _, admissible, _ = setup(name)
    q, qd, q_ref, qd_ref, qdd_ref = state(name, 3)
    reference, compiled = laws(name, peaks=np.full(p.n, 1e-2))
    a, b = (law.command(admissible[0], q, qd, q_ref, qd_ref, qdd_ref) for law in (reference, compiled))
    assert b.saturated and np.all(np.abs(b.tau) <= 1e-2)
    same(a, b)


@settings(max_examples=25, deadline=None)
@given(name=st.sampled_from(SHIPPED), pick=st.integers(0, 10**6), seed=st.integers(0, 10**6))
def test_the_outcome_names_the_clamped_joints_and_the_tracking_error(name, pick, seed):
    """What the node's status carries, computed in the compiled call: the clamp's joints and
    |q_ref - q| over the actuated joints, also where the set is singular."""
    p, _, _, admissible, singular = setup(name)
    scheme = (admissible + singular)[pick % (len(admissible) + len(singular))]
    q, qd, q_ref, qd_ref, qdd_ref = state(name, seed)
    unclamped = laws(name)[1].kernel.outcome(list(scheme), q, qd, q_ref, qd_ref, qdd_ref, 400.0, 40.0)
    peaks = np.full(p.n, 0.5 * np.median(np.abs(unclamped.tau[list(scheme)])) or 1.0)
    out = laws(name, peaks=peaks)[1].kernel.outcome(list(scheme), q, qd, q_ref, qd_ref, qdd_ref, 400.0, 40.0)
    a = list(scheme)
    assert out.tracking_error == pytest.approx(np.linalg.norm(q_ref[a] - q[a]), rel=1e-12)
    np.testing.assert_array_equal(out.clamped, np.abs(unclamped.tau) > peaks)
    assert out.saturated == bool(out.clamped.any()) and out.clamped.dtype == bool and len(out.clamped) == p.n


def test_a_singular_set_gives_zero_and_says_so():
    _, _, _, _, singular = setup("so101_pair")
    q, qd, q_ref, qd_ref, qdd_ref = state("so101_pair", 4)
    _, compiled = laws("so101_pair")
    command = compiled.command(singular[0], q, qd, q_ref, qd_ref, qdd_ref)
    assert command.status == "singular" and np.all(command.tau == 0.0) and not command.saturated


def test_a_redundant_set_stays_on_the_reference():
    p, dynamics, _, admissible, _ = setup("so101_pair")
    q, qd, q_ref, qd_ref, qdd_ref = state("so101_pair", 5)
    extra = next(j for j in range(p.n) if j not in admissible[0])
    redundant = tuple(sorted((*admissible[0], extra)))
    reference, compiled = laws("so101_pair")
    same(reference.command(redundant, q, qd, q_ref, qd_ref, qdd_ref),
         compiled.command(redundant, q, qd, q_ref, qd_ref, qdd_ref))  # fmt: skip


def test_bad_sizes_are_refused_in_one_line():
    _, compiled = laws("so101_pair")
    q, qd, q_ref, qd_ref, qdd_ref = state("so101_pair", 6)
    with pytest.raises(ValueError, match="^q: one value per joint"):
        compiled.kernel.command([0, 1, 2, 3], q[:-1], qd, q_ref, qd_ref, qdd_ref, 1.0, 1.0)
    with pytest.raises(ValueError, match="^qdd_ref: one value per joint"):
        compiled.kernel.command([0, 1, 2, 3], q, qd, q_ref, qd_ref, qdd_ref[:-1], 1.0, 1.0)
    p, dynamics = setup("so101_pair")[:2]
    for peaks, words in ((np.full(p.n, -1.0), "peak: finite, >= 0"), (np.full(p.n, np.nan), "peak: finite, >= 0")):
        with pytest.raises(ValueError, match=words):
            PairControlKernel(p, dynamics.model, peaks)
    with pytest.raises(ValueError, match="distinct joints"):
        compiled.kernel.command([3, 1, 2, 0], q, qd, q_ref, qd_ref, qdd_ref, 1.0, 1.0)
