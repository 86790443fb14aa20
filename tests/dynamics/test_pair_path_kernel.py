"""study/pair_path_kernel.py: the compiled path of a described pair gives its Python
reference's numbers (study/pair_trajectory.evaluate) to 1e-10 for every shipped robot with
study draws: the status, eta, and every sample's q, qd, qdd and tau; its CLIDM alone
(``inverse_path``) is PairDynamics.inverse at the path's states; and a bad argument is a
ValueError naming it."""

from __future__ import annotations

import nao_coop_native
import numpy as np
import pytest
from kinematics.robots import SHIPPED, description, pair

from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.study.pair_path_kernel import PairPathKernel
from nao_coop_dynamics.study.pair_trajectory import evaluate, pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.model.arm_pair import peak_torques

STUDIED = [name for name in SHIPPED if description(name).study is not None]
SAMPLES = 40


@pytest.mark.parametrize("name", STUDIED)
def test_the_kernel_gives_the_references_paths(name):
    p = pair(name)
    admissible = [v.actuated for v in pair_census(p).admissible]
    draws = p.description.study
    rng = np.random.default_rng(11)
    case = pair_case(p, admissible, draws, rng)
    kernel = PairPathKernel(p, case, peak_torques(p))
    schemes = [case.end_scheme] + [admissible[i] for i in rng.choice(len(admissible), 8, replace=False)]
    compared = 0
    for scheme in schemes:
        reference = evaluate(p, case, scheme, draws.t_final, SAMPLES)
        path, ratio = kernel.evaluate(scheme, draws.t_final, SAMPLES, keep_samples=True)
        assert path.status == reference.status, scheme
        assert path.flags == reference.flags
        if reference.status != "ok":
            assert np.isnan(path.eta) and np.isnan(ratio)
            continue
        compared += 1
        assert path.eta == pytest.approx(reference.eta, rel=1e-10)
        for ours, theirs in ((path.q, reference.q), (path.qd, reference.qd), (path.qdd, reference.qdd)):
            np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-10 * max(1.0, np.abs(theirs).max()))
        np.testing.assert_allclose(path.tau, reference.tau, rtol=0, atol=1e-10 * max(1.0, np.abs(reference.tau).max()))
        assert ratio == pytest.approx(np.max(np.abs(reference.tau) / peak_torques(p)), rel=1e-10)
    assert compared >= 1  # the end scheme's own path at least (pair_case reached q_end under it)


@pytest.mark.parametrize("name", STUDIED)
def test_the_clidm_alone_is_the_references_at_closed_states(name):
    p = pair(name)
    admissible = [v.actuated for v in pair_census(p).admissible]
    case = pair_case(p, admissible, p.description.study, np.random.default_rng(5))
    kernel = PairPathKernel(p, case, peak_torques(p))
    path, _ = kernel.evaluate(case.end_scheme, p.description.study.t_final, SAMPLES, keep_samples=True)
    assert path.status == "ok"
    dynamics = PairDynamics(p, case.model)
    rng = np.random.default_rng(6)
    for scheme in [case.end_scheme] + [admissible[i] for i in rng.choice(len(admissible), 4, replace=False)]:
        tau = kernel.native.inverse_path(path.q, path.qd, path.qdd, list(scheme))
        for k in range(0, SAMPLES, 7):
            reference = dynamics.inverse(path.q[k], path.qd[k], path.qdd[k], scheme).tau
            if np.isnan(reference).any():
                assert np.isnan(tau[k]).all()
                continue
            np.testing.assert_allclose(tau[k], reference, rtol=0, atol=1e-10 * max(1.0, np.abs(reference).max()))
    with pytest.raises(ValueError, match="q"):
        kernel.native.inverse_path(path.q[:, :3], path.qd, path.qdd, list(case.end_scheme))


def test_bad_arguments_are_value_errors_naming_them():
    p = pair("so101_pair")
    admissible = [v.actuated for v in pair_census(p).admissible]
    case = pair_case(p, admissible, p.description.study, np.random.default_rng(0))
    kernel = PairPathKernel(p, case, peak_torques(p))
    profile = np.zeros((5, 4))
    with pytest.raises(ValueError, match="actuated"):
        kernel.native.evaluate(case.q_start, case.q_end, [3, 1, 2, 4], profile, 0.2, 1e-6, 1e-9)
    with pytest.raises(ValueError, match="q_start"):
        kernel.native.evaluate(case.q_start[:3], case.q_end, [0, 1, 2, 3], profile, 0.2, 1e-6, 1e-9)
    with pytest.raises(ValueError, match="profile"):
        kernel.native.evaluate(case.q_start, case.q_end, [0, 1, 2, 3], np.zeros((5, 3)), 0.2, 1e-6, 1e-9)
    with pytest.raises(ValueError, match="one value per joint"):
        nao_coop_native.PairPath(
            case.model.saveToString(),
            [int(i) for i in p.q_index],
            [int(i) for i in p.v_index],
            1,
            1,
            np.zeros(case.model.nq),
            0.1,
            p.lower[:2],
            p.upper,
            p.lower,
            np.ones(p.n),
        )


def test_weights_weigh_each_joints_squared_torque():
    p = pair("ur5_pair")
    admissible = [v.actuated for v in pair_census(p).admissible]
    draws = p.description.study
    case = pair_case(p, admissible, draws, np.random.default_rng(3))
    weights = np.random.default_rng(4).uniform(0.1, 3.0, p.n)
    reference = evaluate(p, case, case.end_scheme, draws.t_final, SAMPLES, weights=weights)
    plain = evaluate(p, case, case.end_scheme, draws.t_final, SAMPLES)
    path, _ = PairPathKernel(p, case, peak_torques(p), weights).evaluate(case.end_scheme, draws.t_final, SAMPLES)
    assert reference.status == path.status == "ok"
    assert path.eta == pytest.approx(reference.eta, rel=1e-10) and reference.eta != pytest.approx(plain.eta)
    squared = np.sum(weights * plain.tau**2, axis=1)
    assert reference.eta == pytest.approx(float(np.trapezoid(squared, plain.t)), rel=1e-12)
