"""The redundant study: the shortcut on a minimal path equals the generalized CLIDM; the summary; the command."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.internal_wrench import squeeze_wrench
from nao_coop_dynamics.model.power import power_loss
from nao_coop_dynamics.model.redundant import DistributionSettings, RedundantDynamics
from nao_coop_dynamics.study.redundant_study import (
    containing_sets,
    distribute_on_path,
    distribute_sets_on_path,
    path_arrays,
    path_arrays_reference,
    squeeze_on_path,
    summarize,
)
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_dynamics.study.trajectory import PathEvaluator, random_case
from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.schemes import parse_mask


@pytest.fixture(scope="module")
def minimal_path(config, model):
    study = load_study_config()
    scheme = parse_mask("10100-10001")
    evaluator = PathEvaluator(
        model, config.lower_mdh, config.upper_mdh, config.peak_torque, config.nominal_torque, config.speed_limit
    )
    for index in range(20):
        case = random_case(
            model,
            config.lower_mdh,
            config.upper_mdh,
            [scheme],
            study.mass_range,
            study.side_range,
            study.end_spread,
            np.random.default_rng([0, index]),
            index=index,
        )
        grasped = evaluator.grasped_model(case)
        path = evaluator.evaluate(case, scheme, 1.0, 25, model=grasped, keep_samples=True)
        if path.status == "ok" and np.all(np.isfinite(path.tau)):
            return case, grasped, scheme, path
    pytest.fail("no regular path in 20 cases")


@pytest.mark.parametrize("with_object", [True, False])
def test_the_kernel_s_path_arrays_equal_the_reference(minimal_path, with_object):
    case, grasped, scheme, path = minimal_path
    obj = case.grasped if with_object else None
    args = (scheme, path.t, path.q, path.qd, path.qdd, path.tau, True)
    mine = path_arrays(Kernel(grasped), obj, *args)
    theirs = path_arrays_reference(grasped, obj, *args)
    np.testing.assert_allclose(mine.basis, theirs.basis, rtol=0, atol=1e-11 * np.abs(theirs.basis).max())
    np.testing.assert_allclose(mine.internal_offset, theirs.internal_offset, rtol=0, atol=1e-10)
    np.testing.assert_allclose(mine.internal_full_map, theirs.internal_full_map, rtol=0, atol=1e-10)
    # the basis spans the admissible motions: J_s N = 0 at every sample, identity on the scheme's joints
    np.testing.assert_array_equal(
        mine.basis[:, list(scheme.actuated), :], np.broadcast_to(np.eye(4), (len(path.t), 4, 4))
    )
    without = path_arrays(Kernel(grasped), obj, scheme, path.t, path.q, path.qd, path.qdd, path.tau, False)
    assert without.internal_offset is None and without.internal_full_map is None
    np.testing.assert_array_equal(without.basis, mine.basis)


@pytest.mark.parametrize("with_internal", [True, False])
def test_the_path_s_own_pass_gives_the_path_arrays(config, model, minimal_path, with_internal):
    """evaluate(keep_redundant=True) fills the arrays from the path's own per-sample work (J_s, W,
    the RNEA): the same as the separate pass over its samples (Kernel.redundant_path_arrays)."""
    case, grasped, scheme, _ = minimal_path
    evaluator = PathEvaluator(
        model, config.lower_mdh, config.upper_mdh, config.peak_torque, config.nominal_torque, config.speed_limit
    )
    kernel = Kernel(grasped)
    path = evaluator.evaluate(
        case, scheme, 1.0, 25, kernel=kernel, keep_samples=True, keep_redundant=True, with_internal=with_internal
    )
    basis, offset, left_map = path.redundant
    separate = path_arrays(kernel, case.grasped, scheme, path.t, path.q, path.qd, path.qdd, path.tau, with_internal)
    np.testing.assert_allclose(basis, separate.basis, rtol=0, atol=1e-12 * np.abs(separate.basis).max())
    if with_internal:
        np.testing.assert_allclose(offset, separate.internal_offset, rtol=0, atol=1e-10)
        np.testing.assert_allclose(left_map, separate.internal_full_map, rtol=0, atol=1e-10)
    else:
        assert offset is None and left_map is None


@pytest.mark.parametrize("extra", [(1,), (6,), (3, 8)])
def test_distribution_on_the_minimal_path_is_the_generalized_clidm(config, minimal_path, extra):
    case, grasped, scheme, path = minimal_path
    actuated = ActuatedSet(tuple(sorted(set(scheme.actuated) | set(extra))))
    target = squeeze_wrench(grasped, 2.0)
    arrays = path_arrays(Kernel(grasped), case.grasped, scheme, path.t, path.q, path.qd, path.qdd, path.tau, True)
    peak = config.peak_torque * 100  # bounds that never bind: the comparison is of the distributions
    row = distribute_on_path(arrays, scheme, actuated, peak, load_study_config().friction, None)
    squeezed = distribute_on_path(arrays, scheme, actuated, peak, load_study_config().friction, target)
    dynamics = RedundantDynamics(grasped, case.grasped)
    tau, tau_squeezed = np.zeros((len(path.t), 10)), np.zeros((len(path.t), 10))
    for i in range(len(path.t)):
        tau[i] = dynamics.inverse(path.q[i], path.qd[i], path.qdd[i], actuated).tau
        tau_squeezed[i] = dynamics.inverse(
            path.q[i], path.qd[i], path.qdd[i], actuated, DistributionSettings(internal_target=target)
        ).tau
    assert row["eta"] == pytest.approx(power_loss(path.t, tau), rel=1e-9)
    assert row["eta_free"] == pytest.approx(row["eta"], rel=1e-12)
    assert squeezed["eta"] == pytest.approx(power_loss(path.t, tau_squeezed), rel=1e-7)
    # least power: never above the minimal scheme's, and a squeeze costs power
    assert row["eta"] <= path.eta * (1 + 1e-12)
    assert squeezed["eta"] >= row["eta"] * (1 - 1e-12)
    assert squeezed["missing_max"] >= 0.0


def test_passive_friction_on_the_path(config, model):
    """With friction, the joints a set adds stop being passive: the shortcut corrects the force
    and the internal-wrench offset, and still equals the generalized CLIDM with friction."""
    from nao_coop_dynamics.model.clidm import PassiveFriction

    friction = PassiveFriction(viscous=0.05, coulomb=0.02)
    study = load_study_config()
    scheme = parse_mask("10100-10001")
    evaluator = PathEvaluator(
        model,
        config.lower_mdh,
        config.upper_mdh,
        config.peak_torque,
        config.nominal_torque,
        config.speed_limit,
        friction=friction,
    )
    for index in range(20):
        case = random_case(
            model,
            config.lower_mdh,
            config.upper_mdh,
            [scheme],
            study.mass_range,
            study.side_range,
            study.end_spread,
            np.random.default_rng([1, index]),
            index=index,
        )
        grasped = evaluator.grasped_model(case)
        path = evaluator.evaluate(case, scheme, 1.0, 15, model=grasped, keep_samples=True)
        if path.status == "ok" and np.all(np.isfinite(path.tau)):
            break
    actuated = ActuatedSet((0, 1, 2, 5, 9))
    target = squeeze_wrench(grasped, 1.0)
    arrays = path_arrays(Kernel(grasped), case.grasped, scheme, path.t, path.q, path.qd, path.qdd, path.tau, True)
    peak = config.peak_torque * 100
    row = distribute_on_path(arrays, scheme, actuated, peak, friction, None)
    squeezed = distribute_on_path(arrays, scheme, actuated, peak, friction, target)
    dynamics = RedundantDynamics(grasped, case.grasped, friction=friction)
    tau = np.array([dynamics.inverse(path.q[i], path.qd[i], path.qdd[i], actuated).tau for i in range(len(path.t))])
    tau_squeezed = np.array(
        [
            dynamics.inverse(
                path.q[i], path.qd[i], path.qdd[i], actuated, DistributionSettings(internal_target=target)
            ).tau
            for i in range(len(path.t))
        ]
    )
    assert row["eta"] == pytest.approx(power_loss(path.t, tau), rel=1e-9)
    assert squeezed["eta"] == pytest.approx(power_loss(path.t, tau_squeezed), rel=1e-7)


@pytest.mark.parametrize("mixed", [False, True])
def test_the_squeeze_skips_only_what_cannot_be_served(config, minimal_path, mixed):
    """A set over the peak without the squeeze is over it with the squeeze (same constraints):
    the shortcut reports it so, and every other set as the full distribution does."""
    case, grasped, scheme, path = minimal_path
    sets = containing_sets([scheme], 5)[scheme]
    arrays = path_arrays(Kernel(grasped), case.grasped, scheme, path.t, path.q, path.qd, path.qdd, path.tau, True)
    study = load_study_config()
    target = squeeze_wrench(grasped, 2.0)
    # mixed: peaks low enough that some sets cannot serve the path and others can
    for scale in (0.5, 0.3, 0.2, 0.15, 0.1, 0.07, 0.05, 0.03) if mixed else (1.0,):
        peak = config.peak_torque * scale
        plain = distribute_sets_on_path(arrays, scheme, sets, peak, study.friction, None)
        over = sum(r["peak_exceeded"] for r in plain)
        if not mixed or 0 < over < len(sets):
            break
    else:
        pytest.fail("no peak scale gives a mix of served and unserved sets")
    full = distribute_sets_on_path(arrays, scheme, sets, peak, study.friction, target)
    short = squeeze_on_path(arrays, scheme, sets, plain, peak, study.friction, target)
    for p, f, s in zip(plain, full, short):
        assert s["peak_exceeded"] == p["peak_exceeded"] == f["peak_exceeded"]
        if p["peak_exceeded"]:
            assert np.isnan(s["eta"]) and np.isnan(f["eta"])
        else:  # the same QPs, warm-started from other samples: equal to ProxQP's tolerance
            assert s.keys() == f.keys()
            assert all(s[key] == pytest.approx(f[key], rel=1e-6) for key in s)


def test_containing_sets(config):
    minimal = [parse_mask("10100-10001"), parse_mask("11100-00100")]
    for k in (5, 6):
        sets = containing_sets(minimal, k)
        for scheme, supersets in sets.items():
            assert len(supersets) == {5: 6, 6: 15}[k]
            assert all(set(scheme.actuated) <= set(r.actuated) and r.k == k for r in supersets)


def study_row(trajectory, minimal, mask, eta_minimal, eta, over_min, over, added="1"):
    return {
        "trajectory": trajectory,
        "minimal_mask": minimal,
        "status": "ok",
        "eta_minimal": eta_minimal,
        "minimal_peak_exceeded": over_min,
        "object_mass": 0.1,
        "mask": mask,
        "added": added if mask else "",
        "eta_free": eta,
        "eta": eta if not over else np.nan,
        "peak_exceeded": over,
        "free_peak_exceeded": over,
    }


def test_summary_counts_and_ratios():
    rows = [
        study_row(0, "a", "", 2.0, np.nan, True, False),
        study_row(0, "a", "A", 2.0, 1.0, True, False),
        study_row(0, "b", "", 4.0, np.nan, False, False),
        study_row(0, "b", "B", 4.0, 3.0, False, False, "2"),
        study_row(1, "a", "", 1.0, np.nan, True, False),
        study_row(1, "a", "A", 1.0, 0.9, True, True),
    ]
    summary = summarize(rows)
    assert summary["best_vs_best"]["n"] == 1 and summary["best_vs_best"]["median"] == pytest.approx(0.5)
    assert summary["violations"]["minimal_paths_over_peak"] == 2
    assert summary["violations"]["pairs_fixed"] == 1 and summary["violations"]["pairs_over_peak"] == 2
    assert summary["by_added"]["1"]["fixed"] == 1 and summary["by_added"]["2"]["minimal_over_peak"] == 0
    assert summary["pair_ratio"]["n"] == 2
    assert summary["helps_most"]["eta"] == "1" and summary["helps_most"]["peak"] == "1"


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--actuated", "11"], "--actuated must be 4 to 10, got 11"),
        (["--actuated", "5", "--squeeze", "-1"], "--squeeze"),
        (["--actuated", "5", "--schemes", "all"], "--schemes"),
    ],
)
def test_bad_input(tmp_path, capsys, argv, fragment):
    from nao_coop_dynamics.cli.main import main

    assert main(["study", "--out", str(tmp_path), "--trajectories", "1", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1
