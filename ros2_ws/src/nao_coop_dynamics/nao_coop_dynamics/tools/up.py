"""``nao-coop up``: the whole suite in one command, as ``ros2 launch`` would run the suite's
launch file (launch/suite.launch.xml, read by tools/launch_file.py); one Ctrl-C stops it all.

Each node is a process of its own session: the terminal's Ctrl-C reaches ``up`` alone, which
then gives every node exactly one SIGINT (the recorder last, so that it records the others'
stop) and waits for each. A node dies with ``up`` (PR_SET_PDEATHSIG) even if ``up`` is
killed. Each output line is prefixed with its node's name, as launch prints them. A node that
exits on its own is one line; the others keep running.
"""

from __future__ import annotations

import ctypes
import os
import pathlib
import signal
import subprocess
import sys
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field

from nao_coop_dynamics.tools.launch_file import LaunchPlan, NodeAction
from nao_coop_dynamics.tools.launcher import find_executable

STOP_TIMEOUT = 20.0  # s a node gets to stop cleanly before it is killed
STOPPED_LAST = ("recorder",)  # executables stopped once the others have exited


def _die_with_parent() -> None:  # pragma: no cover - runs in the child before exec
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


@dataclass
class Running:
    """A started node: its label, process, and whether its end was already reported."""

    label: str
    action: NodeAction
    process: subprocess.Popen
    reported: bool = False
    reader: threading.Thread | None = field(default=None, repr=False)


def labels(nodes: Sequence[NodeAction]) -> list[str]:
    """Each node's label: its name, or its executable, numbered when one repeats."""
    base = [n.name or n.executable for n in nodes]
    return [b if base.count(b) == 1 else f"{b}-{base[: k + 1].count(b)}" for k, b in enumerate(base)]


class Suite:
    """The plan's nodes started, their output copied to ``stream``.

    Args:
        plan: the launch file read.
        prefix_path: AMENT_PREFIX_PATH, where the executables are looked up.
        stream: where the prefixed output goes.
    """

    def __init__(self, plan: LaunchPlan, prefix_path: str, stream=sys.stdout):
        self.stream, self.lock = stream, threading.Lock()
        # every executable first: a missing one starts nothing
        paths = [find_executable(n.package, n.executable, prefix_path) for n in plan.nodes]
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        self.running: list[Running] = []
        for label, action, path in zip(labels(plan.nodes), plan.nodes, paths):
            process = subprocess.Popen(
                [str(path), *action.ros_args()],
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                env=env,
                start_new_session=True,
                preexec_fn=_die_with_parent,
            )
            node = Running(label, action, process)
            node.reader = threading.Thread(target=self._copy, args=(node,), daemon=True)
            node.reader.start()
            self.running.append(node)
            self.say(f"started {label} (pid {process.pid}): {path.name} {' '.join(action.ros_args())}")

    def say(self, line: str, label: str = "up") -> None:
        with self.lock:
            self.stream.write(f"[{label}] {line}\n")
            self.stream.flush()

    def _copy(self, node: Running) -> None:
        for line in node.process.stdout:
            self.say(line.rstrip("\n"), node.label)

    def report_exits(self) -> bool:
        """One line for each node that exited since the last call; True while any runs."""
        for node in self.running:
            code = node.process.poll()
            if code is not None and not node.reported:
                node.reported = True
                self.say(f"{node.label} exited with code {code}")
        return any(n.process.poll() is None for n in self.running)

    def stop(self) -> dict[str, int]:
        """One SIGINT to each node still running (the recorder last); the exit codes by label."""
        first = [n for n in self.running if n.action.executable not in STOPPED_LAST]
        last = [n for n in self.running if n.action.executable in STOPPED_LAST]
        for group in (first, last):
            for node in reversed(group):
                if node.process.poll() is None:
                    node.process.send_signal(signal.SIGINT)
            for node in group:
                try:
                    node.process.wait(timeout=STOP_TIMEOUT)
                except subprocess.TimeoutExpired:
                    self.say(f"{node.label} did not stop within {STOP_TIMEOUT:g} s of SIGINT: killed")
                    node.process.kill()
                    node.process.wait()
            self.report_exits()
        for node in self.running:
            if node.reader is not None:
                node.reader.join(timeout=2.0)
        self.report_exits()
        return {n.label: n.process.returncode for n in self.running}


def up(plan: LaunchPlan, prefix_path: str, stream=sys.stdout, stop: threading.Event | None = None) -> int:
    """Run the plan until SIGINT or SIGTERM (or ``stop`` is set), or until every node has exited.

    Returns:
        0 when every node exited with 0, else 1 (a line names each that did not).
    """
    stop = stop or threading.Event()
    previous = {s: signal.signal(s, lambda *_: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        suite = Suite(plan, prefix_path, stream)
        suite.say(f"{len(suite.running)} nodes running; Ctrl-C stops them all")
        while not stop.wait(0.1):
            if not suite.report_exits():
                suite.say("every node has exited")
                break
        codes = suite.stop()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    failed = {label: code for label, code in codes.items() if code != 0}
    for label, code in failed.items():
        suite.say(f"{label} ended with code {code}")
    if not failed:
        suite.say("every node stopped cleanly")
    return 1 if failed else 0


def default_launch_file(prefix_path: str) -> pathlib.Path:
    """The installed suite.launch.xml of nao_coop_dynamics."""
    from nao_coop_dynamics.tools.launcher import package_prefix

    share = package_prefix("nao_coop_dynamics", prefix_path) / "share" / "nao_coop_dynamics"
    return share / "launch" / "suite.launch.xml"


def package_share(prefix_path: str):
    """``$(find-pkg-share PKG)`` over ``prefix_path``."""
    from nao_coop_dynamics.tools.launcher import package_prefix

    return lambda package: str(package_prefix(package, prefix_path) / "share" / package)
