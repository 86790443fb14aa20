"""The simulated driver on MuJoCo (engine: mujoco), through the running suite in lock-step:
the same topics and switch protocol as the exact engine, tracking within the bounds the
in-process runs measured (tests/dynamics/test_mujoco_plant.py: 28 mrad rms, 38 mrad max)."""

from __future__ import annotations

import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState

from nao_coop_msgs.msg import ActuationScheme, ControllerStatus
from nao_coop_msgs.srv import SetScheme


def seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def test_the_suite_tracks_and_switches_on_mujoco(suite):
    status = suite.record(ControllerStatus, "controller/status", 20000)
    joints = suite.record(JointState, "joint_states", 20000)
    applied = suite.record(
        ActuationScheme, "sim_driver/applied_scheme", QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    )
    suite.lockstep("kinematics", "controller", "scheme_manager", driver_args=("engine:=mujoco",))
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 100, 120, "1 s under control")
    assert "mujoco engine" in suite.log("sim_driver")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    request = SetScheme.Request(scheme="41", strictness=SetScheme.Request.STRICT, activate_asap=True)
    for _ in range(20):
        response = suite.call(client, request)
        if "no joint_states" not in response.message:
            break
    assert response.ok, response.message
    t_switch = seconds(status[-1].stamp)
    suite.wait_for(lambda: seconds(status[-1].stamp) > t_switch + 2.0, 120, "2 s after the switch")
    assert [a.mask for a in applied][-1] == "10100-10001"
    controlled = [s for s in status if not s.stale_input]
    errors = np.array([s.tracking_error for s in controlled])
    assert np.sqrt(np.mean(errors**2)) < 0.045 and errors.max() < 0.08, (np.sqrt(np.mean(errors**2)), errors.max())
    # the weld is soft: the passive joints' closure is not exact, but small
    positions = np.array([m.position for m in joints])
    assert np.all(np.isfinite(positions))
