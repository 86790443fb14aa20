"""Faults injected into the running suite (issue 6): a controller killed with SIGKILL, a
recorder whose disk fills up. (The killed driver is in tests/ros/test_suite.py, the killed
recorder and SIGINT in tests/ros/test_bags.py.)"""

from __future__ import annotations

import resource
import signal

import numpy as np
from sensor_msgs.msg import JointState

from nao_coop_dynamics.bags.reader import verify
from nao_coop_dynamics.cli.main import main
from nao_coop_msgs.msg import ControllerStatus


def stamp(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def test_a_killed_controller_leaves_the_arms_damped_at_rest(suite):
    """Real time: once the commands stop, the driver applies zero motor torque with joint
    damping and says so; the arms sag under gravity, their velocities stay bounded."""
    status = suite.record(ControllerStatus, "controller/status", 2000)
    joints = suite.record(JointState, "joint_states", 5000)
    suite.start("nao_coop_kinematics", "kinematics")
    suite.start("nao_coop_dynamics", "controller")
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=3")
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 100, 90, "the loop under control")
    suite.stop("controller", signal.SIGKILL)
    killed = stamp(joints[-1])
    suite.wait_for(
        lambda: "no command from the controller: zero torque with joint damping" in suite.log("sim_driver"),
        30,
        "the driver saying so",
    )
    suite.wait_for(lambda: stamp(joints[-1]) > killed + 4.0, 60, "4 s without a controller")
    after = [m for m in joints if stamp(m) > killed]
    velocity = np.array([m.velocity for m in after])
    position = np.array([m.position for m in after])
    effort = np.array([m.effort for m in after[10:]])  # a few steps of the last command first
    assert np.all(np.isfinite(velocity)) and np.all(np.isfinite(position))
    assert np.abs(velocity).max() < 10.0  # bounded: NAO's own joint speed limits are 5.5-8.3 rad/s
    # the applied torque is the damping alone, -c qd, nothing the controller last asked for
    damping = 0.05
    assert np.abs(effort + damping * velocity[10:]).max() < 1e-9
    # it runs down, not away: the last second moves no faster than the first after the kill
    rate = 1.0 / np.median(np.diff([stamp(m) for m in after]))
    first, last = np.abs(velocity[: int(rate)]).max(), np.abs(velocity[-int(rate) :]).max()
    assert last <= first + 0.5, (first, last)
    print(
        f"killed controller: sag {np.abs(position - position[0]).max():.3f} rad, "
        f"max speed {np.abs(velocity).max():.3f} rad/s (first s {first:.3f}, last s {last:.3f})"
    )


def test_a_full_disk_stops_the_recording_with_a_clear_error_and_the_loop_goes_on(suite, tmp_path):
    """A disk that fills up, simulated by a file-size limit on the recorder (writes then fail
    with EFBIG as they would with ENOSPC): the recorder says so, keeps what it had written
    (repairable), and the loop it records keeps running."""
    limit = 300_000

    def small_disk():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    bag = tmp_path / "full"
    joints = suite.record(JointState, "joint_states", 5000)
    suite.start(
        "nao_coop_dynamics", "recorder", f"output:={bag}", "flush_period:=0.1", params_file=False, preexec=small_disk
    )
    suite.wait_for_nodes("recorder")
    suite.start("nao_coop_kinematics", "kinematics")
    suite.start("nao_coop_dynamics", "controller")
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=4")
    suite.wait_for(lambda: "recording stopped" in suite.log("recorder"), 90, "the recorder's error")
    assert "File too large" in suite.log("recorder") or "No space left" in suite.log("recorder")
    failed_at = stamp(joints[-1])
    suite.wait_for(lambda: stamp(joints[-1]) > failed_at + 1.0, 30, "the loop running on")
    assert suite.stop("recorder") == 0
    assert "could not finish the bag" in suite.log("recorder") and "bag repair" in suite.log("recorder")
    assert main(["bag", "repair", str(bag)]) == 0
    contents = verify(bag)
    assert contents.counts.get("/joint_states", 0) > 50  # what was written before the disk filled up
