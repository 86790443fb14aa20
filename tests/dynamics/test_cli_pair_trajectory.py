"""``nao-coop trajectory --robot R`` (cli/pair_trajectory.py): the trajectory contract: the robot's
source with absolute paths, the joints, the scheme by name, the object in a link's frame,
gravity, the study mode, and samples whose torques hold N_A^T tau_A = N^T Gamma."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pinocchio as pin
import pytest
from cli_runner import runner
from kinematics.robots import pair

from nao_coop_dynamics.cli.main import main
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census

run = runner(main)


def test_the_trajectory_contract(capsys):
    p = pair("so101_pair")
    actuated = next(v.actuated for v in pair_census(p).verdicts if v.admissible)
    names = [p.joint_names[j] for j in actuated]
    argv = ["trajectory", "--robot", "so101_pair", "--scheme", ",".join(names), "--seed", "3", "--samples", "25"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    record = json.loads(out)
    robot = record["robot"]
    assert pathlib.Path(robot["arm_urdf"]).is_absolute() and robot["tip"] == "gripper_frame_link"
    assert len(robot["bases"]) == 2 and len(robot["bases"][1]) == 6
    assert record["joints"] == list(p.joint_names) and record["scheme"]["actuated"] == names
    assert record["object"]["frame"] == "left_gripper_frame_link" and record["object"]["mass"] > 0
    assert np.allclose(np.array(record["object"]["inertia"]), np.array(record["object"]["inertia"]).T)
    assert record["gravity"] == [0.0, 0.0, -9.81] and record["mode"] == "per-scheme paths"
    assert len(record["samples"]) == 25 and all(len(s["tau"]) == 10 for s in record["samples"])
    assert record["eta"] > 0 and set(record) >= {"seed", "t_final", "flags", "eta_variant"}
    # the torques again from the record alone: the box as recorded on the first tip, the CLIDM
    tip = p.bare.frames[p.tip_frames[0]]
    body = (
        pin.Inertia(record["object"]["mass"], np.zeros(3), np.array(record["object"]["inertia"])),
        tip.placement * pin.SE3(np.eye(3), np.array(record["object"]["com"])),
    )
    first = record["samples"][0]
    dynamics = PairDynamics(p, p.with_grasp(np.array(first["q"]), body))
    for sample in record["samples"][::6]:
        q, qd, qdd = (np.array(sample[k]) for k in ("q", "qd", "qdd"))
        np.testing.assert_allclose(dynamics.inverse(q, qd, qdd, actuated).tau, sample["tau"], atol=1e-9)


def test_the_same_seed_gives_the_same_trajectory(capsys):
    p = pair("so101_pair")
    mask = "".join(
        "1" if j in next(v.actuated for v in pair_census(p).verdicts if v.admissible) else "0" for j in range(10)
    )
    argv = [
        "trajectory",
        "--robot",
        "so101_pair",
        "--scheme",
        f"{mask[:5]}-{mask[5:]}",
        "--seed",
        "4",
        "--samples",
        "10",
    ]
    first, second = (run(capsys, *argv)[1] for _ in range(2))
    assert first == second and json.loads(first)["scheme"]["mask"] == f"{mask[:5]}-{mask[5:]}"


@pytest.mark.parametrize(
    "scheme, fragment",
    [
        ("11100-00000", "actuates 3 joints; so101_pair needs m = 4"),
        ("10001-10001", "is inadmissible: free translation"),
        ("1000110001", None),
        ("111-0000000", "is not 5+5 digits"),
        ("left_shoulder_pan,nope", "no joint 'nope'"),
    ],
)
def test_a_scheme_it_cannot_take_is_one_line(capsys, scheme, fragment):
    code, out, err = run(
        capsys, "trajectory", "--robot", "so101_pair", "--scheme", scheme, "--seed", "0", "--samples", "5"
    )
    if fragment is None:  # the same inadmissible scheme without the dash
        assert code == 2 and "inadmissible" in err
        return
    assert code == 2 and out == "" and fragment in err and err.count("\n") == 1, err


def test_a_redundant_set_shares_the_torques_at_least_power(capsys):
    p = pair("so101_pair")
    names = ["left_shoulder_lift", "left_elbow_flex", "left_wrist_flex", "right_shoulder_lift", "right_elbow_flex"]
    argv = ["trajectory", "--robot", "so101_pair", "--scheme", ",".join(names), "--seed", "1", "--samples", "12"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    record = json.loads(out)
    assert record["scheme"]["actuated"] == names and len(record["motion"]) == 4
    assert set(record["motion"]) <= set(names) and record["distribution"].startswith("least power")
    tip = p.bare.frames[p.tip_frames[0]]
    body = (
        pin.Inertia(record["object"]["mass"], np.zeros(3), np.array(record["object"]["inertia"])),
        tip.placement * pin.SE3(np.eye(3), np.array(record["object"]["com"])),
    )
    dynamics = PairDynamics(p, p.with_grasp(np.array(record["samples"][0]["q"]), body))
    motors = [p.joint_names.index(n) for n in names]
    for sample in record["samples"][::4]:
        q, qd, qdd, tau = (np.array(sample[k]) for k in ("q", "qd", "qdd", "tau"))
        basis, gamma = dynamics.basis(q, 4), dynamics.tree_torques(q, qd, qdd)
        np.testing.assert_allclose(basis.T @ tau, basis.T @ gamma, atol=1e-9)  # the motors do the tree's work
        rows = basis[motors]
        # least power: tau_A lies in the range of N_A (no part along the null space of N_A^T)
        projected = rows @ np.linalg.lstsq(rows, tau[motors], rcond=None)[0]
        np.testing.assert_allclose(projected, tau[motors], atol=1e-9)
        assert np.all(tau[[j for j in range(p.n) if j not in motors]] == 0.0)
