"""sim/pair_stepper.py: a described robot's driver plant starts at the closed initial
configuration at rest on the engine asked for, a command's torques reach the actuated joints
only, within the peaks, the holding torques keep it at rest, and a plant-only parameter it does
not have is refused in one line."""

from __future__ import annotations

import types

import numpy as np
import pytest

from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.sim.pair_stepper import pair_stepper
from nao_coop_kinematics.model.arm_pair import peak_torques
from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_described_robot


def values(**changes):
    v = dict(
        engine="exact",
        rate=100.0,
        motor_faults=(),
        plant_object_mass=0.0,
        plant_com_offset=(0.0, 0.0, 0.0),
        plant_link_mass_scale=1.0,
        push_time=-1.0,
    )
    return types.SimpleNamespace(**{**v, **changes})


@pytest.mark.parametrize("engine", ["exact", "mujoco"])
def test_it_starts_closed_at_rest_and_holds_there_under_the_holding_torques(engine):
    robot = load_described_robot("so101_pair")
    p = robot.pair
    scheme = robot.parse(default_scheme(robot))
    stepper = pair_stepper(robot, values(engine=engine), scheme.actuated)
    assert stepper.plant.engine == engine
    np.testing.assert_allclose(stepper.q, p.q_initial)
    assert np.all(stepper.qd == 0.0)
    z = np.zeros(p.n)
    hold = PairDynamics(p).inverse(p.q_initial, z, z, scheme.joints).tau
    for _ in range(20):
        report = stepper.step(stepper.motor_torque(hold, scheme.actuated), 0.05, 1e-3, 20.0, True)
        assert report.verdict == "ok"
    assert np.abs(stepper.q - p.q_initial).max() < (1e-9 if engine == "exact" else 1e-3)
    assert stepper.t == pytest.approx(0.2)


def test_a_command_reaches_the_actuated_joints_only_within_the_peaks():
    robot = load_described_robot("baxter")
    stepper = pair_stepper(robot, values(), robot.parse(default_scheme(robot)).actuated)
    actuated = [0, 3, 5, 7, 8, 9, 10, 12]
    tau = stepper.motor_torque(np.full(robot.n, 1e4), actuated)
    assert np.array_equal(np.flatnonzero(tau), actuated)
    np.testing.assert_array_equal(tau[actuated], peak_torques(robot.pair)[actuated])


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"plant_object_mass": 0.3}, "plant_object_mass"),
        ({"plant_com_offset": (0.0, 0.01, 0.0)}, "plant_com_offset"),
        ({"plant_link_mass_scale": 1.1}, "plant_link_mass_scale"),
        ({"push_time": 0.5}, "push_time"),
    ],
)
def test_a_plant_only_parameter_it_does_not_have_is_one_line(change, name):
    robot = load_described_robot("so101_pair")
    with pytest.raises(ValueError, match=f"^{name}: not available for a described robot \\(so101_pair\\) yet"):
        pair_stepper(robot, values(**change), (0, 1, 2, 3))


def test_a_motor_fault_names_the_urdf_joint():
    robot = load_described_robot("so101_pair")
    scheme = robot.parse(default_scheme(robot))
    cut = robot.joint_names[scheme.actuated[0]]
    stepper = pair_stepper(robot, values(motor_faults=(f"{cut}:0.0",)), scheme.actuated)
    step = stepper.plant.step(np.ones(robot.n), 0.01)
    assert step.tau[scheme.actuated[0]] == 0.0 and np.all(step.tau[scheme.actuated[1:]] == 1.0)
    with pytest.raises(ValueError, match="nao_elbow"):
        pair_stepper(robot, values(motor_faults=("nao_elbow:1.0",)), scheme.actuated)
