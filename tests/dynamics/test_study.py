"""The study: scheme sets, determinism across workers, bands, exports, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nao_coop_dynamics.cli.main import main
from nao_coop_dynamics.study.study import (
    PAPER_UNTESTED,
    StudySettings,
    admissible_schemes,
    band_counts,
    mirror_comparison,
    run_study,
    select_schemes,
    torque_violations,
)
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.planning.reference import quintic
from nao_coop_kinematics.schemes import SchemeTable, parse_mask


@pytest.fixture(scope="module")
def table():
    return SchemeTable(load_table2())


@pytest.fixture(scope="module")
def admissible(model, config):
    return admissible_schemes(model, config)


def test_scheme_sets(table, admissible):
    assert len(select_schemes("admissible", table, admissible)) == 71
    paper64 = select_schemes("paper64", table, admissible)
    assert len(paper64) == 64
    assert not {s.paper_number for s in paper64} & set(PAPER_UNTESTED)
    for s in paper64:  # the paper's cut joint 10 is never actuated
        assert 9 not in parse_mask(s.run_mask).actuated
    assert next(s for s in paper64 if s.paper_number == 2).run_mask == "00001-11100"
    assert len(select_schemes("all", table, admissible)) == 139


def test_quintic_boundary_conditions():
    r, rd, rdd = quintic(np.array([0.0, 0.5, 1.0]) * 2.0, 2.0)
    np.testing.assert_allclose(r, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(rd[[0, 2]], 0.0, atol=1e-15)
    np.testing.assert_allclose(rdd[[0, 2]], 0.0, atol=1e-15)


def test_same_result_whatever_the_number_of_workers(config, table):
    study = load_study_config().with_overrides(samples=30)
    settings = dict(trajectories=3, seed=5, schemes="admissible", samples=30, t_final=1.0)
    _, one = run_study(config, study, table, StudySettings(workers=1, **settings))
    _, two = run_study(config, study, table, StudySettings(workers=2, **settings))
    assert len(one) == 3 * 71
    for a, b in zip(one, two):
        assert a["mask"] == b["mask"] and a["status"] == b["status"]
        assert (np.isnan(a["eta"]) and np.isnan(b["eta"])) or a["eta"] == b["eta"]


def test_bands_add_up_to_the_trajectories(config, table):
    study = load_study_config().with_overrides(samples=30)
    schemes, rows = run_study(
        config,
        study,
        table,
        StudySettings(trajectories=4, seed=1, schemes="paper64", samples=30, t_final=1.0, workers=1),
    )
    bands = band_counts(rows, schemes, study.bands)
    for record in bands:
        assert sum(record[k] for k in ("<0.5", "0.5-2", "2-10", "10-100", ">100", "failed")) == 4
        assert record["failed"] == record["closure_failure"] + record["branch_jump"]
    for record in torque_violations(rows, schemes):
        assert record["peak"] <= record["nominal"] <= record["evaluated"] <= 4


def test_mirror_comparison_pairs(config, table):
    study = load_study_config().with_overrides(samples=20)
    schemes, rows = run_study(
        config, study, table, StudySettings(trajectories=3, seed=2, schemes="all", samples=20, t_final=1.0, workers=2)
    )
    pairs = mirror_comparison(rows, schemes)
    assert len(pairs) == (139 - 3) // 2  # nos. 43, 56, 72 are self-symmetric and admissible
    assert all(0.0 <= p["ks_pvalue"] <= 1.0 for p in pairs if np.isfinite(p["ks_pvalue"]))


def test_study_command_writes_its_files(tmp_path, capsys):
    code = main(["study", "--trajectories", "2", "--samples", "20", "--workers", "1", "--out", str(tmp_path)])
    assert code == 0
    for name in ("power_loss.csv", "bands.csv", "torque_violations.csv", "fig14.png", "fig15.png", "summary.json"):
        assert (tmp_path / name).stat().st_size > 0, name
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["settings"]["seed"] == 0 and summary["settings"]["samples"] == 20
    assert "pinocchio" in summary["versions"] and summary["wall_time_s"] > 0
    assert summary["ranking"] and len(summary["ranking"]) == 71


def test_trajectory_export_recomputes_independently(capsys):
    """Rebuild the torques from the exported bodies with a tree made here (Pinocchio from
    the exported numbers only): RNEA then the closure projection must give tau."""
    import pinocchio as pin

    from nao_coop_kinematics.model.config_io import load_robot_config
    from nao_coop_kinematics.model.mdh import mdh_placement

    code = main(["trajectory", "--scheme", "41", "--seed", "3", "--samples", "25"])
    out, _ = capsys.readouterr()
    assert code == 0
    record = json.loads(out)
    assert record["scheme"] == {"mask": "10100-10001", "actuated": [1, 3, 6, 10], "paper_number": 41}
    config = load_robot_config()
    model = pin.Model()
    model.gravity = pin.Motion(np.array(record["gravity"]), np.zeros(3))
    parents = {0: 0}
    for row, body in zip(config.mdh, record["bodies"][:10]):
        jid = model.addJoint(parents[row.antecedent], pin.JointModelRZ(), pin.SE3(mdh_placement(row)), f"j{row.j}")
        parents[row.j] = jid
        i = np.array(body["inertia_origin"])
        params = [body["mass"], *body["first_moment"], i[0, 0], i[0, 1], i[1, 1], i[0, 2], i[1, 2], i[2, 2]]
        model.appendBodyToJoint(jid, pin.Inertia.FromDynamicParameters(np.array(params)), pin.SE3.Identity())
    obj = record["bodies"][10]
    i = np.array(obj["inertia_origin"])
    model.inertias[5] += pin.Inertia.FromDynamicParameters(
        np.array([obj["mass"], *obj["first_moment"], i[0, 0], i[0, 1], i[1, 1], i[0, 2], i[1, 2], i[2, 2]])
    )
    data = model.createData()
    t_5_11 = pin.SE3(np.array(record["T_5_11"]))
    act = [j - 1 for j in record["scheme"]["actuated"]]
    dep = [j for j in range(10) if j not in act]
    for sample in record["samples"][1:-1:5]:
        q, qd, qdd = (np.array(sample[k]) for k in ("q", "qd", "qdd"))
        gamma = pin.rnea(model, data, q, qd, qdd)
        pin.computeJointJacobians(model, data, q)
        lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        placement_11 = data.oMi[5] * t_5_11
        # J_s: twist of frame 10 minus twist of frame 11 (a point of link 5), world axes
        j10 = pin.getJointJacobian(model, data, 10, lwa)
        j5 = pin.getJointJacobian(model, data, 5, lwa)
        shift = placement_11.translation - data.oMi[5].translation
        j11 = j5.copy()
        j11[:3] += np.cross(j5[3:].T, shift).T  # v_11 = v_5 + omega x r
        np.testing.assert_allclose(data.oMi[10].translation, placement_11.translation, atol=1e-9)
        constraint = j10 - j11
        w = -np.linalg.solve(constraint[:, dep], constraint[:, act])
        tau = gamma[act] + w.T @ gamma[dep]
        np.testing.assert_allclose(np.array(sample["tau"])[act], tau, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["study", "--trajectories", "0", "--out", "/tmp/x"], "--trajectories: 0 is outside [1,"),
        (["study", "--trajectories", "1", "--samples", "2", "--out", "/tmp/x"], "--samples: 2 is outside [3,"),
        (["study", "--trajectories", "1", "--t-final", "-1", "--out", "/tmp/x"], "--t-final: -1 is outside"),
        (["study", "--trajectories", "1", "--out", "/proc/nao-coop"], "cannot write"),
        (["study", "--schemes", "some", "--out", "/tmp/x"], "invalid choice"),
        (["trajectory", "--scheme", "83", "--seed", "1"], "inadmissible"),
        (["trajectory", "--scheme", "0101-1", "--seed", "1"], "not 5+5 bits"),
    ],
)
def test_bad_input(capsys, argv, fragment):
    code = main(argv)
    _, err = capsys.readouterr()
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
