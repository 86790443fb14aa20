"""``nao-coop watch``: the live suite in the terminal, refreshed in place.

:class:`WatchState` gathers the last messages of ``actuation_scheme``, ``controller/status``,
``kinematics/status`` and ``joint_states`` with their arrival times; :func:`render` turns it
into lines (pure, tested alone); :func:`watch` subscribes and redraws.
"""

from __future__ import annotations

import collections
import sys
import time
from dataclasses import dataclass, field

from nao_coop_dynamics.tools.set_scheme import scheme_label

RATE_WINDOW = 2.0  # s: rates are counted over the last this much


@dataclass
class WatchState:
    """The last message of each topic, and when messages arrived (monotonic seconds)."""

    scheme: object | None = None
    controller: object | None = None
    kinematics: object | None = None
    joints: object | None = None
    arrivals: dict[str, collections.deque] = field(
        default_factory=lambda: collections.defaultdict(lambda: collections.deque(maxlen=4000))
    )

    def note(self, topic: str, message, now: float) -> None:
        setattr(
            self,
            {
                "actuation_scheme": "scheme",
                "controller/status": "controller",
                "kinematics/status": "kinematics",
                "joint_states": "joints",
            }[topic],
            message,
        )
        self.arrivals[topic].append(now)

    def rate(self, topic: str, now: float) -> float:
        """Messages per second over the last RATE_WINDOW."""
        times = [t for t in self.arrivals.get(topic, ()) if now - t <= RATE_WINDOW]
        return (len(times) - 1) / (times[-1] - times[0]) if len(times) > 1 and times[-1] > times[0] else 0.0

    @property
    def received(self) -> bool:
        return any(self.arrivals.values())


def _age(state: WatchState, topic: str, now: float) -> str:
    times = state.arrivals.get(topic)
    return f"{now - times[-1]:.1f} s ago" if times else "nothing yet"


def render(state: WatchState, now: float, margin_warning: float = 1e-2) -> list[str]:
    """The screen.

    Args:
        state: what was received.
        now: the current monotonic time [s].
        margin_warning: below this singularity margin the line says WARNING.

    Returns:
        The lines to show.
    """
    lines = ["nao-coop watch (Ctrl-C to quit)", ""]
    s = state.scheme
    lines.append(
        f"active scheme       {scheme_label(s.paper_number, s.mask)} ({', '.join(s.actuated_joint_names)}), "
        f"switch {s.sequence}"
        if s is not None
        else "active scheme       (no actuation_scheme yet)"
    )
    c = state.controller
    if c is not None:
        saturation = ("SATURATED: " + ", ".join(c.saturated_joints)) if c.saturated else "none"
        lines += [
            f"loop rate           {state.rate('controller/status', now):7.1f} Hz (controller/status, "
            f"{_age(state, 'controller/status', now)})",
            f"tracking error      {c.tracking_error:10.3e} rad (norm over the actuated joints)",
            f"eta                 {c.eta:10.4g} N^2 m^2 s (power loss so far)",
            f"saturation          {saturation}",
        ]
        if c.qp_status and c.qp_status != "not_used":  # a redundant scheme: the distribution
            wrench = ", ".join(f"{v:.3g}" for v in c.internal_wrench)
            missed = [abs(v) for v in c.internal_wrench_missing if v == v]  # NaN: no target
            target = f"target missed by {max(missed):.2g}" if missed else "no target"
            lines.append(f"internal wrench     [{wrench}] N, N m (QP {c.qp_status}; {target})")
        if c.stale_input or c.message:
            lines.append(f"controller          {'STALE INPUT; ' if c.stale_input else ''}{c.message}")
    else:
        lines.append("controller          (no controller/status yet)")
    k = state.kinematics
    if k is not None:
        flag = "WARNING: near a singularity" if k.min_singular_value < margin_warning else "ok"
        lines += [
            f"singularity margin  {k.min_singular_value:10.3g} ({flag}; nearest: {k.nearest_singularity})",
            f"closure residual    {k.closure_residual:10.2e} (valid: {'yes' if k.valid else 'no'})",
        ]
    else:
        lines.append("singularity margin  (no kinematics/status yet)")
    j = state.joints
    if j is not None:
        lines.append(
            f"joint_states        {state.rate('joint_states', now):7.1f} Hz, {_age(state, 'joint_states', now)}"
        )
        lines += [
            f"  {name:16s} {position:8.4f} rad  {effort:8.4f} N m"
            for name, position, effort in zip(j.name, j.position, list(j.effort) + [0.0] * len(j.name))
        ]
    elif state.scheme is not None:
        # the manager is up, the loop is not: the driver's first step waits until every node of
        # the suite listens to joint_states (a start-up of about 3 s, bench/bench_watch.py)
        lines.append("joint_states        (none yet: the driver starts once every node of the suite listens)")
    else:
        lines.append("joint_states        (none yet)")
    return lines


def watch(
    duration: float | None, refresh: float, plain: bool, stream=sys.stdout, state: WatchState | None = None
) -> int:
    """Subscribe and redraw until Ctrl-C (or ``duration`` seconds).

    Args:
        duration: stop after this long [s]; None: until Ctrl-C.
        refresh: seconds between redraws.
        plain: print each screen after the last instead of redrawing in place (for a pipe).
        stream: where to draw.
        state: what is received goes here (default: a new one; a benchmark reads its arrivals).

    Returns:
        0 when something was received, 1 when the suite was silent.
    """
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from nao_coop_kinematics.ros.qos import LATCHED_IN, STREAM
    from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, KinematicsStatus

    state = WatchState() if state is None else state
    context = rclpy.Context()
    rclpy.init(context=context)
    node = Node(f"nao_coop_watch_{__import__('os').getpid()}", context=context)
    for msg_type, topic, qos in (
        (ActuationScheme, "actuation_scheme", LATCHED_IN),
        (ControllerStatus, "controller/status", STREAM),
        (KinematicsStatus, "kinematics/status", STREAM),
        (JointState, "joint_states", STREAM),
    ):
        node.create_subscription(msg_type, topic, lambda m, t=topic: state.note(t, m, time.monotonic()), qos)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    start = time.monotonic()
    next_draw = start
    drawn = 0
    try:
        while duration is None or time.monotonic() - start < duration:
            executor.spin_once(timeout_sec=0.02)
            now = time.monotonic()
            if now >= next_draw:
                lines = render(state, now)
                if plain:
                    stream.write("\n".join(lines) + "\n\n")
                else:  # back to the top of what was drawn, clear below, draw again
                    stream.write((f"\x1b[{drawn}F" if drawn else "") + "\x1b[J" + "\n".join(lines) + "\n")
                    drawn = len(lines)
                stream.flush()
                next_draw = now + refresh
    except KeyboardInterrupt:
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    return 0 if state.received else 1
