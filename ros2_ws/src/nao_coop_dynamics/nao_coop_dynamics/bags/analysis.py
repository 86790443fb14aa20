"""What a recorded run says: tracking, closure, power loss per scheme, switch timing, loop
rate, latency; and the controller's torques recomputed from the recorded inputs. Pure:
takes decoded messages (see bags.reader.read_messages)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from nao_coop_dynamics.control.control import computed_torque, reference_sample
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.runtime.joint_states import measured_state, order_by_name
from nao_coop_kinematics.schemes import SchemeTable


def seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


KNOWN = (
    "joint_states",
    "passive_joint_states",
    "reference",
    "controller/commands",
    "controller/status",
    "actuation_scheme",
    "sim_driver/applied_scheme",
    "kinematics/status",
    "motor_health",
    "clock",
)


def topic_key(topic: str) -> str | None:
    """The suite's relative name of a recorded topic, whatever the namespace."""
    return next((k for k in KNOWN if topic.endswith("/" + k)), None)


@dataclass
class RunSummary:
    duration_s: float = 0.0
    joint_states: int = 0
    loop_rate_hz: float = 0.0
    commands: int = 0
    on_time_share: float = float("nan")  # commands out before the next step
    answered_share: float = float("nan")  # states from the first answered one on that got a command
    latency_p50_ms: float = float("nan")
    latency_p99_ms: float = float("nan")
    tracking_error_max: float = float("nan")
    tracking_error_rms: float = float("nan")
    closure_residual_max: float = float("nan")  # the solved closure (reference, passive joints)
    passive_disagreement_max: float = float("nan")  # measured passive joints vs the rigid closure, rad
    eta_by_scheme: dict[str, float] = field(default_factory=dict)
    switches: list[dict] = field(default_factory=list)
    saturated_cycles: int = 0
    stale_cycles: int = 0


def answered_share(state_stamps: list, commands: list) -> float:
    """The share of the states, from the first one a command answers on, that a command answers
    (the stamps compared exactly: a command carries its state's stamp)."""
    key = lambda stamp: (stamp.sec, stamp.nanosec)  # noqa: E731
    answered = {key(c.joint_states_stamp) for c in commands}
    states = sorted({key(s) for s in state_stamps})
    first = next((i for i, s in enumerate(states) if s in answered), None)
    if first is None:
        return 0.0
    later = states[first:]
    return sum(s in answered for s in later) / len(later)


def summarize(messages: list[tuple[str, int, object]], rate_hz: float) -> RunSummary:
    by_topic: dict[str, list[tuple[int, object]]] = {}
    for topic, log_time, msg in messages:
        by_topic.setdefault(topic_key(topic), []).append((log_time, msg))
    summary = RunSummary()
    joints = by_topic.get("joint_states", [])
    commands = by_topic.get("controller/commands", [])
    status = by_topic.get("controller/status", [])
    summary.joint_states, summary.commands = len(joints), len(commands)
    if len(joints) > 1:
        # a lock-step driver offers a state again while it waits: count each step once
        stamps = np.unique([seconds(m.header.stamp) for _, m in joints])
        summary.duration_s = float(stamps[-1] - stamps[0])
        summary.loop_rate_hz = (len(stamps) - 1) / summary.duration_s if summary.duration_s > 0 else 0.0
        summary.joint_states = len(stamps)
    if commands:
        latency = np.array([seconds(m.stamp) - seconds(m.joint_states_stamp) for _, m in commands])
        summary.latency_p50_ms = float(np.percentile(latency, 50) * 1e3)
        summary.latency_p99_ms = float(np.percentile(latency, 99) * 1e3)
        summary.on_time_share = float(np.mean(latency < 1.0 / rate_hz))
        summary.answered_share = answered_share([m.header.stamp for _, m in joints], [m for _, m in commands])
        taus = {}
        for _, m in commands:
            taus.setdefault(m.scheme_sequence, []).append((seconds(m.joint_states_stamp), np.array(m.effort)))
        schemes = {m.sequence: m.mask for _, m in by_topic.get("actuation_scheme", [])}
        for sequence, samples in sorted(taus.items()):
            t = np.array([s[0] for s in samples])
            tau = np.array([s[1] for s in samples])
            eta = float(np.trapezoid(np.sum(tau**2, axis=1), t)) if len(t) > 1 else 0.0
            summary.eta_by_scheme[f"{sequence}:{schemes.get(sequence, '?')}"] = eta
    live = [m for _, m in status if not m.stale_input]
    if live:
        errors = np.array([m.tracking_error for m in live])
        summary.tracking_error_max = float(errors.max())
        summary.tracking_error_rms = float(np.sqrt(np.mean(errors**2)))
        summary.saturated_cycles = sum(m.saturated for m in live)
    summary.stale_cycles = sum(m.stale_input for _, m in status)
    residuals = [m.closure_residual for _, m in by_topic.get("kinematics/status", []) if m.valid]
    residuals += [m.closure_residual for _, m in by_topic.get("reference", [])]
    if residuals:
        summary.closure_residual_max = float(max(residuals))
    # the plant's own closure: none to rounding on the exact engine, MuJoCo's soft welds give way a little
    disagreement = [m.passive_disagreement for _, m in by_topic.get("kinematics/status", []) if m.valid]
    if disagreement:
        summary.passive_disagreement_max = float(max(disagreement))
    announced = {m.sequence: (t, m.mask) for t, m in by_topic.get("actuation_scheme", [])}
    for t, m in by_topic.get("sim_driver/applied_scheme", []):
        if m.sequence in announced and m.sequence > 0:
            summary.switches.append(
                {
                    "sequence": m.sequence,
                    "mask": m.mask,
                    "announced_to_applied_ms": (t - announced[m.sequence][0]) * 1e-6,
                }
            )
    return summary


@dataclass
class Recomputation:
    compared: int
    max_abs_difference: float
    skipped: int


def recompute_torques(
    messages: list[tuple[str, int, object]],
    config: RobotConfig,
    table: SchemeTable,
    dynamics: ClosedLoopDynamics,
    kp: float,
    kd: float,
    initial_scheme: str,
    tolerance: float,
) -> Recomputation:
    """Replay the controller's law on the recorded joint_states and reference; compare with
    the recorded commands (the reference as the controller takes it: control.reference_sample)."""
    names = config.joint_names
    schemes = {0: table.parse(initial_scheme, names)}
    states: dict[float, object] = {}
    references: dict[float, tuple] = {}
    commands = []
    # the recorder may log a reference sample after the command that used it (two publishers,
    # one subscriber): index everything by stamp first; a later sample for the same stamp (a
    # re-planned reference) replaces the earlier one, as in the controller's buffer
    for topic, _, msg in messages:
        key = topic_key(topic)
        if key == "actuation_scheme":
            schemes[msg.sequence] = table.parse(msg.mask)
        elif key == "joint_states":
            states[round(seconds(msg.header.stamp), 6)] = msg
        elif key == "reference":
            q, qd, qdd = (
                order_by_name(list(msg.name), list(v), names, "reference")
                for v in (msg.position, msg.velocity, msg.acceleration)
            )
            references[seconds(msg.stamp)] = (config.from_nao(q), config.rate_from_nao(qd), config.rate_from_nao(qdd))
        elif key == "controller/commands":
            commands.append(msg)
    ref_times = sorted(references)
    ref_samples = [references[t] for t in ref_times]
    compared, skipped, worst = 0, 0, 0.0
    for msg in commands:
        t = seconds(msg.joint_states_stamp)
        state = states.get(round(t, 6))
        reference = reference_sample(ref_times, ref_samples, t, tolerance)
        if state is None or reference is None or msg.scheme_sequence not in schemes:
            skipped += 1
            continue
        q, qd = measured_state(config, list(state.name), list(state.position), list(state.velocity))
        out = computed_torque(dynamics, schemes[msg.scheme_sequence], q, qd, *reference, kp, kd, config.peak_torque)
        recorded = config.rate_from_nao(order_by_name(list(msg.name), list(msg.effort), names, "effort"))
        worst = max(worst, float(np.abs(out.tau - recorded).max()))
        compared += 1
    return Recomputation(compared=compared, max_abs_difference=worst, skipped=skipped)
