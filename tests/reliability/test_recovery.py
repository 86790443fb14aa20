"""Off the happy path: the loop recovers by itself from wherever the arms were left, and a
BEST_EFFORT switch never goes into a singularity (issue 13). The two recovery routes (a
saturating BEST_EFFORT switch, a controller outage) run on NAO and on Baxter, 7 joints an arm
(issue 25)."""

from __future__ import annotations

import functools
import signal
import time

import numpy as np
import pytest
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile
from ros.real_time import assert_tracked, late_steps, overload_lines
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.closure.pair_constraint import motion_basis, scaled
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.planning.reference import plan_path
from nao_coop_kinematics.runtime.suite_robot import holding_schemes, load_described_robot
from nao_coop_msgs.msg import ActuationScheme, ControllerStatus
from nao_coop_msgs.srv import SetScheme

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
CONFIG, TABLE = load_suite()
MODEL, Q_GRASP = grasped_suite_model(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05])
LONG_DEMO = ("demo_moves:=40",)  # the reference keeps moving for the whole test
# The paper's NAO (config/suite.yaml) and a described pair, 7 joints an arm. Baxter's way back
# takes 0.1 to 0.5 s to plan: in real time off the callback, the reference holding at the
# measured pose meanwhile (runtime/plan_worker.py); on simulated time in it, the lock-step loop
# waiting (docs/reliability.md, "Found and fixed: Baxter's recovery").
ROBOTS = ["nao", "baxter"]


def robot_args(name: str) -> tuple[str, ...]:
    """The nodes' arguments for ``name`` (NAO: none; a described robot's nodes start without
    config/suite.yaml, whose values are NAO's)."""
    return () if name == "nao" else (f"robot:={name}",)


def seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def demo_path():
    """The demo's first move under the initial scheme (no. 4), as the kinematics node plans it."""
    dynamics = ClosedLoopDynamics(MODEL)
    initial = TABLE.parse("4")
    offsets = np.array([0.2, 0.1, 0.1, 0.1]) * CONFIG.nao_sign[initial.actuated]
    path = plan_path(
        ClosureKernel(MODEL),
        initial,
        Q_GRASP,
        Q_GRASP[initial.actuated] + offsets,
        1.5,
        0.01,
        CONFIG.lower_mdh,
        CONFIG.upper_mdh,
        1e-2,
    )
    return dynamics, path


@functools.cache
def nearby_jacobians(name: str, walks: int = 20, steps: int = 40, step: float = 0.12) -> np.ndarray:
    """J_c (linear rows scaled by the characteristic length) at closed configurations up to
    about 0.7 rad from the initial one: random walks along the chain's closed motions, each
    step closed again by Newton's steps. Seeded: the same every run."""
    robot = load_described_robot(name)
    pair, rng = robot.pair, np.random.default_rng(0)
    closure, data = PairClosure(pair), pair.model.createData()
    jacobians = []
    for _ in range(walks):
        q = pair.q_initial.copy()
        for _ in range(steps):
            basis = motion_basis(pair, data, q, robot.m)
            q = q + basis @ rng.normal(size=basis.shape[1]) * step / np.sqrt(basis.shape[1])
            for _ in range(10):
                error, jacobian = closure.local_error(q)
                if np.linalg.norm(error) < 1e-10:
                    break
                q = q + np.linalg.lstsq(jacobian, -error, rcond=None)[0]
            jacobians.append(scaled(closure.jacobian(q), pair.length_scale))
    return np.array(jacobians)


@functools.cache
def regular_nearby(name: str, low: float, high: float) -> str:
    """The cooperative scheme, among those needing ``low`` to ``high`` times the peaks to hold
    the arms at the initial configuration, that keeps furthest from a singularity near it: the
    largest smallest sigma of J_c,D over :func:`nearby_jacobians`. Near matters, not at: the
    easiest scheme to hold Baxter (the default, 0110100-1101011, sigma 0.20 there) comes to
    sigma 0.002 within 0.7 rad, where a saturating switch can leave the arms, and a way back
    under it then met singular poses, the driver's runaway guard and no plan (4 of 12 runs on a
    machine loaded by three busy loops, 2026-12-22); 0110011-1111000 keeps above 0.2."""
    robot = load_described_robot(name)
    jacobians, n = nearby_jacobians(name), robot.n
    best, best_sigma = None, -1.0
    for scheme, ratio in holding_schemes(robot):
        if not (low < ratio < high and robot.joint_set(scheme).cooperative):
            continue
        dependent = [j for j in range(n) if j not in scheme]
        sigma = float(np.linalg.svd(jacobians[:, :, dependent], compute_uv=False)[:, -1].min())
        if sigma > best_sigma:
            best, best_sigma = robot.joint_set(scheme).mask, sigma
    assert best is not None and best_sigma > 5e-2, (best, best_sigma)
    return best


def saturating_scheme(name: str = "nao") -> str:
    """The admissible cooperative scheme, regular along the demo (sigma above the margin),
    that needs the most torque on it: a BEST_EFFORT switch to it saturates the motors (its mask).
    A described robot's (its demo moves 0.15 rad at most from the initial configuration): of
    those needing 2 to 4 times the peaks to hold the arms, the one furthest from a singularity
    near the initial configuration (:func:`regular_nearby`)."""
    if name != "nao":
        return regular_nearby(name, 2.0, 4.0)
    dynamics, path = demo_path()
    verdicts = admissibility(build_model(CONFIG), CONFIG.lower_mdh, CONFIG.upper_mdh)
    best, best_ratio = None, 1.0
    for scheme in sorted(s for s, v in verdicts.items() if v.admissible and s.cooperative):
        results = [dynamics.inverse(path.q[k], path.qd[k], path.qdd[k], scheme) for k in range(0, len(path.t), 5)]
        if any(r.status == "singular" or r.min_sigma < 2e-2 for r in results):
            continue
        ratio = max(float(np.max(np.abs(r.tau) / CONFIG.peak_torque)) for r in results)
        if ratio > best_ratio:
            best, best_ratio = scheme, ratio
    assert best is not None and best_ratio > 2.0, best_ratio
    return best.mask


def regular_scheme(name: str) -> str:
    """The scheme a switch back goes to: NAO's no. 41; a described robot's, of those holding the
    arms under 80 % of the peaks, the one furthest from a singularity near the initial
    configuration (:func:`regular_nearby`)."""
    return "41" if name == "nao" else regular_nearby(name, 0.0, 0.8)


def outage_args(name: str) -> tuple[str, ...]:
    """The nodes' arguments for an outage: a described robot's start under :func:`regular_scheme`.
    Its default scheme comes to sigma 0.002 within the 0.7 rad its arms can sag, and Baxter's
    lock-step outage then failed in 2 of 3 runs beside a busy loop (2026-12-22): the new
    controller saturated at a pose near-singular for it, and the hold there was never tracked."""
    return robot_args(name) + (() if name == "nao" else (f"initial_scheme:='{regular_scheme(name)}'",))


def start_lockstep(suite, name: str = "nao", driver: tuple[str, ...] = (), args: tuple[str, ...] | None = None):
    """The lock-step suite on ``name`` (``args``: the nodes' arguments, robot_args by default)."""
    status = suite.record(ControllerStatus, "controller/status", 20000)
    suite.record(JointState, "joint_states", 10)  # the lock-step driver waits for every listener, this probe too
    applied = suite.record(
        ActuationScheme, "sim_driver/applied_scheme", QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    )
    args = robot_args(name) if args is None else args
    nodes = ("kinematics", "controller", "scheme_manager")
    suite.lockstep(*nodes, node_args=LONG_DEMO + args, driver_args=args + driver, params_file=name == "nao")
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 30, 90, "the loop under control")
    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    return status, applied, client


def switch(suite, client, scheme: str, strictness: int):
    request = SetScheme.Request(scheme=scheme, strictness=strictness, activate_asap=True)
    return suite.call_when_ready(client, request)  # "no joint_states yet" until the manager's first one


def tracking_after(status, t_from: float) -> list[ControllerStatus]:
    return [s for s in status if not s.stale_input and seconds(s.stamp) >= t_from]


def test_best_effort_never_switches_into_a_singularity(suite):
    """No. 14 is singular at the grasp, where every move of the demo returns, though regular
    mid-move: BEST_EFFORT refuses it (the whole plan is checked), nothing changes."""
    status, applied, client = start_lockstep(suite)
    response = switch(suite, client, "14", SetScheme.Request.BEST_EFFORT)
    assert not response.ok and "singular" in response.message, response.message
    assert "14" not in [str(a.paper_number) for a in applied]
    assert "set_scheme '14': refused" in suite.log("scheme_manager")  # visible in the log
    t_now = seconds(status[-1].stamp)
    suite.wait_for(lambda: len(tracking_after(status, t_now + 0.5)) > 20, 60, "control after the refusal")
    assert max(s.tracking_error for s in tracking_after(status, t_now)) < 0.02


@pytest.mark.parametrize("name", ROBOTS)
def test_a_saturating_switch_then_a_regular_one_recovers_within_2_s(suite, name):
    """The stuck-switch sequence: a BEST_EFFORT switch to a scheme that saturates mid-move
    drives the arms off the reference; a switch back to a regular scheme (NAO's no. 41)
    brings the loop back to tracking by itself within 2 s (the reference is re-planned from the
    measured state), with no restart."""
    scheme = saturating_scheme(name)
    status, applied, client = start_lockstep(suite, name)
    response = switch(suite, client, scheme, SetScheme.Request.BEST_EFFORT)
    assert response.ok, response.message
    suite.wait_for(lambda: sum(s.saturated for s in status) > 20, 60, "the motors saturating")
    assert "peak torque reached" in suite.log("controller")
    response = switch(suite, client, regular_scheme(name), SetScheme.Request.BEST_EFFORT)
    assert response.ok, response.message
    t_switch = seconds(status[-1].stamp)
    suite.wait_for(lambda: len(tracking_after(status, t_switch + 3.0)) > 10, 120, "3 s after the switch back")
    settled = [s for s in tracking_after(status, t_switch + 2.0) if seconds(s.stamp) <= t_switch + 3.0]
    assert settled and max(s.tracking_error for s in settled) < 0.02, max(s.tracking_error for s in settled)
    assert not any(s.saturated for s in settled)
    assert "re-planned from the measured state" in suite.log("kinematics") or "holds at" in suite.log("kinematics")


def test_hold_brings_the_arms_to_rest_at_the_measured_pose(suite):
    status, _, _ = start_lockstep(suite)
    hold = suite.probe.create_client(Trigger, "kinematics/hold")
    response = suite.call(hold, Trigger.Request())
    assert response.success, response.message
    t_hold = seconds(status[-1].stamp)
    suite.wait_for(lambda: len(tracking_after(status, t_hold + 2.0)) > 10, 60, "2 s after the hold")
    joints = suite.record(JointState, "joint_states", 100)
    suite.wait_for(lambda: len(joints) > 20, 30, "joint states after the hold")
    assert np.abs(np.array([m.velocity for m in joints[-10:]])).max() < 1e-3  # at rest
    assert max(s.tracking_error for s in tracking_after(status, t_hold + 0.5)) < 0.02


def test_a_controller_outage_recovers_within_2_s_of_the_restart(suite, name="nao"):
    """Real time: kill -9 the controller, the arms sag under damping; a new controller brings
    the loop back to tracking by itself within 2 s (the kinematics node re-plans from the
    measured state)."""
    status = suite.record(ControllerStatus, "controller/status", 20000)
    suite.record(JointState, "joint_states", 10)  # the third listener the driver waits for
    args, nao = robot_args(name), name == "nao"
    suite.start("nao_coop_kinematics", "kinematics", *LONG_DEMO, *args, params_file=nao)
    suite.start("nao_coop_dynamics", "controller", *args, params_file=nao)
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=3", *args, params_file=nao)
    suite.wait_for(lambda: sum(not s.stale_input for s in status) > 100, 90, "the loop under control")
    suite.stop("controller", signal.SIGKILL)
    suite.wait_for(lambda: "zero torque with joint damping" in suite.log("sim_driver"), 30, "the driver damping")
    # kept: the outage is the behaviour under test, 2 s of real time in which the arms sag
    time.sleep(2.0)
    count = len(status)
    suite.start("nao_coop_dynamics", "controller", *args, label="controller_2", params_file=nao)
    suite.wait_for(lambda: any(not s.stale_input for s in status[count:]), 60, "the new controller commanding")
    t_back = next(seconds(s.stamp) for s in status[count:] if not s.stale_input)
    suite.wait_for(lambda: len(tracking_after(status[count:], t_back + 3.0)) > 10, 60, "3 s of the new controller")
    settled = [s for s in tracking_after(status[count:], t_back + 2.0) if seconds(s.stamp) <= t_back + 3.0]
    # real time on a shared machine: a late command lets the arms sag for a step, so the bound is
    # the demo's on a busy machine (55 mrad), against the 2 rad the arms sagged; judged only
    # when the loop kept real time from 1 s after the restart on (ros/real_time.py: the outage
    # itself logs stale inputs by design)
    window = [s for s in status[count:] if t_back + 1.0 <= seconds(s.stamp) <= t_back + 3.0]
    shortfalls = late_steps([seconds(s.stamp) for s in window], 0.01)
    shortfalls += [f"{sum(s.stale_input for s in window)} stale cycles"] * any(s.stale_input for s in window)
    logs = [suite.log(label) for label in ("kinematics", "controller_2", "sim_driver")]
    shortfalls += overload_lines(logs, since=t_back + 1.0)
    assert settled, "no cycle on a fresh input 2 to 3 s after the restart"
    assert_tracked(max(s.tracking_error for s in settled), 0.05, shortfalls, "worst")


def test_the_driver_holds_the_arms_until_control_is_established(suite):
    """Real time: no integration before the controller commands (no sag, no jump at start)."""
    joints = suite.record(JointState, "joint_states", 5000)
    suite.start("nao_coop_dynamics", "sim_driver", "start_subscribers:=1")
    suite.wait_for(lambda: len(joints) > 100, 60, "1 s of joint states without a controller")
    positions = np.array([m.position for m in joints])
    assert np.abs(positions - positions[0]).max() == 0.0  # held exactly: nothing integrated
    assert np.abs(np.array([m.velocity for m in joints])).max() == 0.0


@pytest.mark.parametrize("name", ROBOTS)
def test_a_controller_outage_in_lockstep_recovers_within_2_s_of_the_restart(suite, name):
    """Lock-step: kill -9 the controller; the driver steps on without commands (one step per
    lockstep_timeout, 20 ms of wall time here), the arms sagging under damping for 1 s of
    simulated time; a new controller brings the loop back to tracking by itself within 2 s of
    simulated time (the kinematics node re-plans from the measured state, or holds there)."""
    args = outage_args(name)
    status, _, _ = start_lockstep(suite, name, driver=("lockstep_timeout:=0.02",), args=args)
    # stepping: before its first step the driver only offers the state at time 0 again (a kill
    # then would leave it waiting for every listener, and simulated time at 0)
    suite.wait_for(lambda: seconds(status[-1].stamp) >= 0.5, 120, "0.5 s of simulated time")
    suite.stop("controller", signal.SIGKILL)
    joints = suite.record(JointState, "joint_states", 5000)
    suite.wait_for(lambda: joints, 60, "joint_states after the kill")
    t_kill = seconds(joints[0].header.stamp)
    sagging = lambda: seconds(joints[-1].header.stamp) >= t_kill + 1.0  # noqa: E731
    suite.wait_for(sagging, 120, "1 s of simulated time without a controller")
    sagged = float(np.abs(np.array(joints[-1].position) - np.array(joints[0].position)).max())
    count = len(status)
    nao = name == "nao"
    # one free step per 0.5 s of wall time from now on: the sag stays near 1 s of simulated time
    # however long a loaded machine takes to start the new controller (Baxter has no joint stops
    # to end a fall); the steps go on, with /clock, for the new controller to join
    waiting = SetParameters.Request(parameters=[Parameter("lockstep_timeout", value=0.5).to_parameter_msg()])
    answer = suite.call(suite.probe.create_client(SetParameters, "sim_driver/set_parameters"), waiting)
    assert answer.results[0].successful, answer.results[0].reason
    suite.start("nao_coop_dynamics", "controller", "use_sim_time:=true", *args, label="controller_2",
                params_file=nao)  # fmt: skip
    suite.wait_for(lambda: any(not s.stale_input for s in status[count:]), 60, "the new controller commanding")
    t_back = next(seconds(s.stamp) for s in status[count:] if not s.stale_input)
    suite.wait_for(lambda: len(tracking_after(status[count:], t_back + 3.0)) > 10, 120, "3 s of the new controller")
    settled = [s for s in tracking_after(status[count:], t_back + 2.0) if seconds(s.stamp) <= t_back + 3.0]
    worst = max(s.tracking_error for s in settled)
    log = suite.log("kinematics")
    recovery = [line for line in log.splitlines() if "recovery/" in line]
    assert sagged > 0.05 and worst < 0.02, (sagged, worst, t_back, recovery[-12:])
    assert "re-planned from the measured state" in log or "holds at" in log
