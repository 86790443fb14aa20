"""Redundant actuation at run time, lock-step: a live switch from no. 41 to a 5-motor scheme and
back with no mixed cycle, and a squeeze held with all 10 motors while the object moves."""

from __future__ import annotations

import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState

from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, EffortCommand, KinematicsStatus
from nao_coop_msgs.srv import SetScheme

NODES = ("kinematics", "controller", "scheme_manager")
LATCHED = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
FIVE = "10110-10001"  # no. 41 (10100-10001) and RElbowRoll


def stamp(msg_stamp) -> int:
    return msg_stamp.sec * 1_000_000_000 + msg_stamp.nanosec


def switch(suite, client, scheme: str):
    request = SetScheme.Request(scheme=scheme, activate_asap=True)
    request.timeout.sec = 10
    return suite.call_when_ready(client, request)  # the manager may not have its first joint_states yet


def joints_of(mask: str, names) -> set[str]:
    bits = mask.replace("-", "")
    return {n for n, b in zip(names, bits) if b == "1"}


class Progress:
    """Steps the probe has seen answered under each sequence: the stamps of that sequence's
    commands the driver has stepped past (a later state recorded). Incremental and cheap, for
    waiting (the probe's spinning thread shares the interpreter)."""

    def __init__(self, commands: list, joints: list):
        self.commands, self.joints = commands, joints
        self.seen_commands = 0
        self.answered: dict[int, set[int]] = {}
        self.latest = -1

    def steps(self, sequence: int) -> int:
        for command in self.commands[self.seen_commands :]:
            self.answered.setdefault(command.scheme_sequence, set()).add(stamp(command.joint_states_stamp))
            self.seen_commands += 1
        if self.joints:
            self.latest = stamp(self.joints[-1].header.stamp)
        return sum(t < self.latest for t in self.answered.get(sequence, ()))


def steps_driven(commands: list, joints: list, peak: dict[str, float]) -> list:
    """The lock-step steps the probe saw whole, each with the command that drove it.

    The joint_states of stamp t + period carry the efforts the driver applied over the step
    from t: a step driven by a command carries exactly that command's torques (clipped at the
    peak), so the step is matched to its command by its efforts, not by the order of arrival
    (a state the driver offered again can have commands of two sequences, and the driver
    steps on the first one it can take). Only steps before the last recorded command's stamp:
    the controller's commands arrive in order, so every command for those stamps is recorded.

    Returns:
        (t [ns], the sequence of the command whose torques the step carries or None when no
        recorded command's do, the joint_states after the step, the commands for t), by t.
    """
    commands, joints = list(commands), list(joints)
    states = {stamp(m.header.stamp): m for m in joints}
    if not commands or len(states) < 2:
        return []
    period = min(np.diff(sorted(states)))
    by_stamp: dict[int, list] = {}
    for command in commands:
        by_stamp.setdefault(stamp(command.joint_states_stamp), []).append(command)
    last = max(by_stamp)
    steps = []
    for t, answers in sorted(by_stamp.items()):
        after = states.get(t + period)
        if after is None or t >= last:
            continue
        carried = dict(zip(after.name, after.effort))
        matched = set()
        for c in answers:
            bound = np.array([peak[n] for n in c.name])
            if np.array_equal([carried[n] for n in c.name], np.clip(c.effort, -bound, bound)):
                matched.add(c.scheme_sequence)
        assert len(matched) <= 1, (t, matched)  # the same torques from two schemes' commands: never
        steps.append((t, matched.pop() if matched else None, after, answers))
    return steps


def loaded_joints(names, efforts) -> set[str]:
    return {n for n, e in zip(names, efforts) if e != 0.0}


def test_live_switch_to_five_motors_and_back_never_mixes_schemes(suite, config):
    commands = suite.record(EffortCommand, "controller/commands", 2000)
    joints = suite.record(JointState, "joint_states", 2000)
    status = suite.record(ControllerStatus, "controller/status", 2000)
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED)
    kinematic = suite.record(KinematicsStatus, "kinematics/status", 2000)
    reference = suite.record(ClosedChainState, "reference", 2000)
    suite.lockstep(*NODES, node_args=("max_motors:=5",))
    # 40 steps under each scheme before the next switch: counted in steps, not in commands
    # (until its subscribers are all there the driver offers its first state again and again,
    # and every offer is answered)
    progress = Progress(commands, joints)
    suite.wait_for(lambda: progress.steps(0) > 40, 60, "40 steps under the first scheme")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    masks = {}
    for sequence, scheme in enumerate(("41", FIVE, "41"), start=1):
        response = switch(suite, client, scheme)
        assert response.ok, response.message
        assert response.active.sequence == sequence
        masks[sequence] = response.active.mask
        suite.wait_for(lambda s=sequence: progress.steps(s) > 40, 60, f"40 steps under sequence {sequence}")
    assert masks == {1: "10100-10001", 2: FIVE, 3: "10100-10001"}
    five = next(a for a in applied if a.sequence == 2)
    assert five.paper_number == 0 and len(five.actuated_joint_names) == 5
    masks[0] = "11100-00100"
    names = list(joints[0].name)
    sequences = [c.scheme_sequence for c in commands]
    assert sequences == sorted(sequences) and set(sequences) == {0, 1, 2, 3}
    for command in commands:  # every command loads only its scheme's joints
        loaded = loaded_joints(command.name, command.effort)
        assert loaded <= joints_of(masks[command.scheme_sequence], names), (command.scheme_sequence, loaded)

    # every step applies one whole command, under the scheme the driver announced for it: its
    # efforts are that command's torques, on that command's scheme's joints only. A mixed step
    # (one scheme's torques on another's joints, or torques of two commands) matches no command
    starts = sorted((stamp(a.stamp), a.sequence) for a in applied)  # in force from the step at its stamp
    peak = dict(zip(config.joint_names, config.peak_torque))
    damping = 0.05  # the driver's stale_damping (default): a step taken without any command
    checked = {0: 0, 1: 0, 2: 0, 3: 0}
    all_five = damped = 0
    for t, sequence, after, answers in steps_driven(commands, joints, peak):
        carried = loaded_joints(after.name, after.effort)
        if sequence is None and np.array_equal(after.effort, -damping * np.asarray(after.velocity)):
            damped += 1  # the lock-step timeout: no command reached the driver, no scheme's torques
            continue
        sent = [(c.scheme_sequence, sorted(loaded_joints(c.name, c.effort))) for c in answers]
        assert sequence is not None, f"the step from {t * 1e-9:.2f} s carries {sorted(carried)}: commands {sent}"
        announced = max(s for start, s in starts if start <= t)
        assert sequence == announced, (t * 1e-9, sequence, announced)
        allowed = joints_of(masks[sequence], names)
        assert carried <= allowed, (sequence, carried)
        checked[sequence] += 1
        all_five += sequence == 2 and carried == allowed
    assert all(count > 10 for count in checked.values()), (checked, damped)
    assert all_five > 10  # the fifth motor really carries torque
    # the redundant cycles ran the distribution; the minimal ones the compiled kernel
    by_sequence = {}
    for s in status:
        if not s.stale_input:
            by_sequence.setdefault(s.scheme_sequence, set()).add(s.qp_status)
    assert by_sequence[1] == by_sequence[3] == {"not_used"}
    assert by_sequence[2] <= {"unbounded", "solved"} and by_sequence[2]
    live = [s for s in status if not s.stale_input and s.scheme_sequence == 2]
    assert max(s.tracking_error for s in live) < 5e-2  # tracking survives both switches
    assert all(np.all(np.isfinite(s.internal_wrench)) for s in live)
    # the kinematics node keeps solving the passive joints under a 4-joint scheme of the set,
    # and flags the five actuated joints on the reference
    solved = [k for k in kinematic if k.scheme_sequence == 2]
    assert solved and all(k.valid for k in solved) and max(k.closure_residual for k in solved) < 1e-10
    flagged = [r for r in reference if r.scheme_sequence == 2]
    assert flagged and all({n for n, a in zip(r.name, r.actuated) if a} == joints_of(FIVE, names) for r in flagged)


def test_a_squeeze_is_held_with_ten_motors_while_the_object_moves(suite):
    """All 10 joints actuated: the internal directions span every internal wrench, so the
    controller's distribution reaches the squeeze at every cycle the peak torques allow. The
    tolerance, 1e-6 N and 1e-7 N m, is the distribution's (a least-squares solve), stated in
    docs/nodes.md."""
    squeeze = 1.0
    joints = suite.record(JointState, "joint_states", 3000)
    status = suite.record(ControllerStatus, "controller/status", 3000)
    suite.lockstep(
        *NODES, node_args=("max_motors:=10", "internal_target:=squeeze", f"squeeze:={squeeze}", "demo_moves:=10")
    )  # demo_moves: the object keeps moving for the whole test (lock-step runs faster than real time)
    suite.wait_for(lambda: joints, 60, "joint_states")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    response = switch(suite, client, "11111-11111")
    assert response.ok, response.message
    start = len(joints)
    suite.wait_for(lambda: len(joints) > start + 150, 120, "150 steps under 10 motors")
    held = [s for s in status if s.scheme_sequence == 1 and not s.stale_input]
    assert len(held) > 100
    assert {s.qp_status for s in held} <= {"unbounded", "solved"}
    target = np.array(held[0].internal_wrench_target)
    # a squeeze: equal and opposite forces along the line between the grasp points, no moment
    assert abs(np.linalg.norm(target[:3]) - squeeze) < 1e-12 and not target[3:].any()
    reached = [s for s in held if s.qp_status == "unbounded"]
    assert len(reached) > 0.9 * len(held)
    missing = np.array([s.internal_wrench_missing for s in reached])
    assert np.abs(missing[:, :3]).max() < 1e-6 and np.abs(missing[:, 3:]).max() < 1e-7
    wrench = np.array([s.internal_wrench for s in reached])
    np.testing.assert_allclose(wrench, np.tile(target, (len(reached), 1)), atol=1e-6)
    # while the object moves: the joints do, along the demo reference
    moving = [m for m in joints[start:] if np.abs(m.velocity).max() > 1e-2]
    assert len(moving) > 50


def test_the_mujoco_driver_applies_five_torques(suite):
    """The same 5-motor switch on the independent engine: the five joints carry torque, the
    passive ones none, and tracking stays within the 4-motor bounds of test_mujoco_driver.py."""
    status = suite.record(ControllerStatus, "controller/status", 5000)
    joints = suite.record(JointState, "joint_states", 5000)
    suite.lockstep(*NODES, node_args=("max_motors:=5",), driver_args=("engine:=mujoco",))
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 50, 120, "0.5 s under control")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    response = switch(suite, client, FIVE)
    assert response.ok, response.message
    start = len(joints)
    suite.wait_for(lambda: len(joints) > start + 150, 120, "150 steps under 5 motors")
    names = list(joints[0].name)
    five = joints_of(FIVE, names)
    after = joints[start + 5 :]
    carried = [{n for n, e in zip(m.name, m.effort) if e != 0.0} for m in after]
    assert all(c <= five for c in carried) and sum(c == five for c in carried) > 100
    live = [s for s in status if not s.stale_input and s.scheme_sequence == 1]
    assert live and {s.qp_status for s in live} <= {"unbounded", "solved"}
    errors = np.array([s.tracking_error for s in live])
    assert np.sqrt(np.mean(errors**2)) < 0.045 and errors.max() < 0.08, (np.sqrt(np.mean(errors**2)), errors.max())


def test_the_automatic_mode_may_choose_a_redundant_scheme(suite):
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED)
    status = suite.record(ControllerStatus, "controller/status", 2000)
    suite.record(JointState, "joint_states", 100)  # a listener the lock-step driver waits for
    suite.lockstep("kinematics", "controller")
    suite.automatic_switch(applied, "max_motors:=5")
    chosen = next((a for a in applied if a.sequence == 1), None)
    assert chosen is not None, ([(a.sequence, a.mask) for a in applied], suite.log("manager")[-2000:])
    assert chosen.mask.count("1") == 5 and chosen.paper_number == 0, chosen.mask
    suite.wait_for(lambda: any(s.scheme_sequence == 1 and s.qp_status for s in status), 60, "a 5-motor cycle")
    assert {s.qp_status for s in status if s.scheme_sequence == 1 and not s.stale_input} <= {"unbounded", "solved"}


def test_an_inadmissible_redundant_scheme_from_elsewhere_is_followed_and_flagged(suite):
    """Only the scheme manager announces schemes, and never an inadmissible one; if another node
    does, the kinematics node and the controller keep running: no valid passive joints, no torque."""
    kinematic = suite.record(KinematicsStatus, "kinematics/status", 2000)
    status = suite.record(ControllerStatus, "controller/status", 2000)
    suite.lockstep("kinematics", "controller")
    suite.wait_for(lambda: any(k.valid for k in kinematic), 60, "a valid kinematics status")
    publisher = suite.probe.create_publisher(ActuationScheme, "actuation_scheme", LATCHED)
    suite.wait_for(lambda: publisher.get_subscription_count() >= 3, 30, "the scheme's subscribers")
    publisher.publish(ActuationScheme(mask="01110-01100", sequence=7))  # contains no admissible scheme
    suite.wait_for(lambda: sum(k.scheme_sequence == 7 for k in kinematic) > 10, 60, "statuses under it")
    suite.wait_for(lambda: sum(s.scheme_sequence == 7 for s in status) > 10, 60, "controller statuses under it")
    assert not any(k.valid for k in kinematic if k.scheme_sequence == 7)
    singular = [s for s in status if s.scheme_sequence == 7 and not s.stale_input]
    assert singular and all(s.qp_status == "singular" and "singular" in s.message for s in singular)
    assert "inadmissible" in suite.log("kinematics")
