"""The motors' temperatures and the thermal rotation in the running suite, lock-step on the exact
engine, with scaled thermal constants (a 40 s time constant: a hold of some 30 s of simulated
time heats no. 4's RShoulderPitch towards its limit, 3.8 W there): the controller's estimate on
/diagnostics (WARN near a limit), and the manager rotating the scheme by the normal protocol
before any motor reaches its limit."""

from __future__ import annotations

import numpy as np
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState

from nao_coop_dynamics.model.thermal_config import load_thermal_config
from nao_coop_dynamics.runtime.motor_temperatures import parse_temperatures
from nao_coop_kinematics.model.config_io import config_dir
from nao_coop_msgs.msg import ActuationScheme

NODES = ("kinematics", "controller", "scheme_manager")
LATCHED = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# [s] instead of the shipped 300 s. The temperatures come on /diagnostics once a second of steady
# time, several seconds of simulated time apart in lock-step: with 10 s a motor once went from
# below the rotation's due level to its limit between two reports (a fresh clone, a fast minute)
TIME_CONSTANT = 40.0
WARNING_MARGIN = 20.0  # [K]


def scaled_thermal_file(tmp_path):
    data = yaml.safe_load((config_dir() / "thermal" / "nao_t14.yaml").read_text())
    for motor in data["motors"]:
        motor["time_constant"] = TIME_CONSTANT
    path = tmp_path / "thermal_fast.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_manager_rotates_schemes_in_a_hold_and_every_motor_stays_under_its_limit(suite, config, tmp_path):
    thermal = scaled_thermal_file(tmp_path)
    t_max = load_thermal_config(thermal).joint_model().t_max
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED)
    diagnostics = suite.record(DiagnosticArray, "/diagnostics", 1000)
    suite.record(JointState, "joint_states", 5000)  # the driver's first step waits for the probe too
    # a margin of 15 K: near the limit the motor heats some 2 K per second of simulated time, and the
    # reports (a second of steady time apart) are up to 2.5 s of simulated time apart in lock-step on
    # a quiet machine: the default 5 K could be crossed, due level to limit, between two reports
    args = (f"thermal_file:={thermal}", "thermal_rotation:=true", "thermal_dwell:=1.0", "thermal_margin:=15.0")
    args += (f"thermal_warning_margin:={WARNING_MARGIN}",)
    # one short move, then the reference holds: a hold for the manager
    suite.lockstep(*NODES, node_args=(*args, "demo_moves:=1", "demo_duration:=0.5", "default_timeout:=10.0"))

    def controller_statuses():
        return [s for d in list(diagnostics) for s in d.status if s.name.endswith("/controller")]

    suite.wait_for(lambda: any(a.sequence >= 1 for a in applied), 120, "a switch of the thermal rotation")
    suite.wait_for(lambda: "thermal rotation (" in suite.log("scheme_manager"), 30, "the manager's line")
    switched = next(a for a in applied if a.sequence >= 1)
    line = suite.log("scheme_manager").split("thermal rotation (")[1].splitlines()[0]
    rotated = line.startswith("rotate): 11100-00100 ->") and "switched to" in line
    assert switched.mask != "11100-00100" and rotated, suite.log("scheme_manager")
    # two more reports after the switch: no motor reaches its limit under the new scheme either
    count = len(controller_statuses())
    suite.wait_for(lambda: len(controller_statuses()) >= count + 2, 30, "the controller's reports after it")
    statuses = controller_statuses()
    temperatures = [parse_temperatures(config.joint_names, {kv.key: kv.value for kv in s.values}) for s in statuses]
    assert all(t is not None for t in temperatures)
    hottest = np.max(temperatures, axis=0)
    assert hottest[0] > 50.0 and np.all(hottest < t_max), hottest  # RShoulderPitch heated, no motor at a limit
    for status, temperature in zip(statuses, temperatures):  # WARN within 20 K of a limit, named
        if np.any(np.abs(temperature - (t_max - WARNING_MARGIN)) <= 0.005):
            continue  # written to 0.01 K: at the edge the level was decided on the unrounded value
        near = bool(np.any(temperature >= t_max - WARNING_MARGIN))
        assert (status.level == DiagnosticStatus.WARN) == near, (status.level, status.message, temperature)
        assert not near or f"{config.joint_names[int(np.argmax(temperature - t_max))]}'s motor" in status.message
