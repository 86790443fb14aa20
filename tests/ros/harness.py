"""Launch-free integration harness: the suite's executables as subprocesses.

Each test gets its own ROS_DOMAIN_ID (on this machine only), waits on the ROS graph rather than
sleeping, and stops the processes with SIGINT, keeping their logs for the assertions.
"""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import threading
import time
from collections.abc import Callable

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from nao_coop_dynamics.cli.demo import node_yaml

REPO = pathlib.Path(__file__).resolve().parents[2]
INSTALL = REPO / "ros2_ws" / "install"
PARAMS = REPO / "config" / "suite.yaml"
_domain = [int(os.environ.get("ROS_DOMAIN_ID", "100"))]


def wait_for(
    predicate: Callable[[], bool],
    timeout: float = 30.0,
    what: str | Callable[[], str] = "",
    period: float = 0.01,
    check: Callable[[], None] | None = None,
) -> None:
    """Return once ``predicate()`` is true; fail after ``timeout`` seconds (steady time).

    Args:
        predicate: the condition, polled every ``period`` seconds.
        timeout: the deadline [s].
        what: what is awaited, for the failure's message (or a function that says it then).
        period: the pause between two polls [s].
        check: called at each poll; raises when waiting longer is pointless (a process exited).

    Raises:
        AssertionError: naming ``what`` once the deadline has passed.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        if check is not None:
            check()
        time.sleep(period)
    if predicate():
        return
    what = what() if callable(what) else what
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what or predicate}")


def executable(package: str, name: str) -> pathlib.Path:
    path = INSTALL / package / "lib" / package / name
    assert path.is_file(), f"{path} not built: run make build"
    return path


class Suite:
    """Processes started with a private domain; ``probe`` is an rclpy node in this process."""

    def __init__(self, tmp_path: pathlib.Path):
        _domain[0] = _domain[0] % 101 + 1  # 1-101: higher domains use ephemeral ports on Linux
        # the discovery range and Fast DDS profile of setup.bash (loopback only) are inherited:
        # forcing LOCALHOST here would make rmw_fastrtps add a UDPv4 transport on every interface
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(_domain[0]), PYTHONUNBUFFERED="1")
        self.env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        self.tmp = tmp_path
        self.processes: dict[str, tuple[subprocess.Popen, pathlib.Path]] = {}
        self.recorded_topics: list[str] = []
        self.stopped: set[str] = set()
        self.node_names: dict[str, str] = {}
        os.environ["ROS_DOMAIN_ID"] = self.env["ROS_DOMAIN_ID"]
        rclpy.init()
        self.probe = Node("test_probe")
        # the probe spins in its own thread, so that no message is missed while a test waits
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.probe)
        self.spinner = threading.Thread(target=self._spin, daemon=True)
        self.spinner.start()

    def _spin(self) -> None:
        # spin_once in a loop rebuilds the wait set often, so that subscriptions a test
        # creates while this thread spins are picked up at once
        try:
            while rclpy.ok():
                self.executor.spin_once(timeout_sec=0.05)
        except Exception:  # shutdown while spinning
            pass

    def start(
        self,
        package: str,
        name: str,
        *ros_args: str,
        params_file: bool = True,
        label: str | None = None,
        extra: tuple[str, ...] = (),
        preexec: Callable[[], None] | None = None,
    ) -> subprocess.Popen:
        label = label or name
        log = self.tmp / f"{label}.log"
        args = [str(executable(package, name)), *extra, "--ros-args"]
        overrides = [item for item in ros_args if ":=" in item and not item.startswith("_")]
        others = [item for item in ros_args if item not in overrides]
        if params_file:
            args += ["--params-file", str(PARAMS)]
        if overrides:
            # a node-specific entry of a params file wins over -p (which is global), so the
            # test's values go in a second file, under the node's name, read last
            override_file = self.tmp / f"{label}.params.yaml"
            override_file.write_text(node_yaml(name, dict(item.split(":=", 1) for item in overrides)))
            args += ["--params-file", str(override_file)]
        args += others
        process = subprocess.Popen(
            args, env=self.env, stdout=open(log, "w"), stderr=subprocess.STDOUT, preexec_fn=preexec
        )
        self.processes[label] = (process, log)
        self.node_names[label] = name  # each executable's node is named after it
        return process

    def record(self, msg_type, topic: str, depth: int = 500) -> list:
        """Messages of ``topic`` as this probe receives them."""
        box: list = []
        self.probe.create_subscription(msg_type, topic, box.append, depth)
        self.recorded_topics.append(topic)
        return box

    def lockstep(
        self,
        *extra_nodes: str,
        driver_args: tuple[str, ...] = (),
        node_args: tuple[str, ...] = (),
        composed: bool = False,
        params_file: bool = True,
    ):
        """The nodes on simulated time, then the driver in lock-step once the probe sees every
        publisher it listens to (a lock-step run is faster than real time: a late match would
        miss its start). ``composed``: the controller and the driver in one process
        (``control_loop``, label ``sim_driver``). ``params_file``: config/suite.yaml first (NAO's;
        False for a described robot, whose schemes its values do not name)."""
        for name in extra_nodes:
            if composed and name == "controller":
                continue
            package = "nao_coop_kinematics" if name == "kinematics" else "nao_coop_dynamics"
            self.start(package, name, "use_sim_time:=true", *node_args, params_file=params_file)
        driven = [t for t in self.recorded_topics if t not in ("joint_states", "/clock", "sim_driver/applied_scheme")]
        if composed:  # the controller starts with the driver
            driven = [t for t in driven if not t.startswith("controller/")]
        self.wait_for(lambda: all(self.probe.count_publishers(t) > 0 for t in driven), 60, f"publishers of {driven}")
        # the first step waits for every subscriber of joint_states: the nodes and this probe
        subscribers = len([n for n in extra_nodes if n in ("kinematics", "controller", "scheme_manager")]) + 1
        settings = {"mode": "lockstep", "start_subscribers": str(subscribers)}
        settings.update(dict(item.split(":=", 1) for item in driver_args))  # the test's values win
        if not composed:
            driver = (f"{k}:={v}" for k, v in settings.items())
            self.start("nao_coop_dynamics", "sim_driver", *driver, params_file=params_file)
            return
        controller = dict(item.split(":=", 1) for item in ("use_sim_time:=true", *node_args))
        both = self.tmp / "control_loop.params.yaml"
        both.write_text(node_yaml("controller", controller) + node_yaml("sim_driver", settings))
        self.start(
            "nao_coop_dynamics", "control_loop", "--params-file", str(both), label="sim_driver", params_file=params_file
        )
        self.node_names["sim_driver"] = "sim_driver"  # and the controller

    def automatic_switch(self, applied: list, *manager_args: str) -> None:
        """The scheme manager in automatic mode on simulated time (label ``manager``), deciding
        quickly; returns once it has switched (``applied``: the recorded applied_scheme) and said so."""
        self.start(
            "nao_coop_dynamics",
            "scheme_manager",
            "use_sim_time:=true",
            "auto:=true",
            "auto_dwell:=0.5",
            "auto_period:=0.2",
            # the switch's wait for the driver is steady time: a lock-step run on a loaded machine
            # can take more than the default 2 s to apply it, and the manager would revert it
            "default_timeout:=10.0",
            *manager_args,
            label="manager",
        )
        self.wait_for(lambda: any(a.sequence >= 1 for a in applied), 120, "an automatic switch")
        self.wait_for(lambda: "auto:" in self.log("manager"), 30, "the manager's report of it")

    def log(self, label: str) -> str:
        return self.processes[label][1].read_text()

    def wait_for(
        self, predicate: Callable[[], bool], timeout: float = 30.0, what: str | Callable[[], str] = "", period=0.01
    ) -> None:
        """:func:`wait_for`, failing at once when a process of the suite exits with an error, and
        with the processes' last log lines on a timeout."""
        try:
            wait_for(predicate, timeout, what, period, check=self._check_processes)
        except AssertionError as error:
            if "timed out" not in str(error):
                raise
            raise AssertionError(
                f"{error}\n" + "\n".join(f"--- {k}\n{self.log(k)[-1500:]}" for k in self.processes)
            ) from None

    def _check_processes(self) -> None:
        for label, (process, _) in self.processes.items():
            if label in self.stopped:
                continue
            if process.poll() is not None and process.returncode not in (0, None):
                raise AssertionError(f"{label} exited with {process.returncode}:\n{self.log(label)[-3000:]}")

    def call_when_ready(self, client, request, timeout: float = 30.0, before: Callable[[], None] | None = None):
        """:meth:`call`, asked again while the scheme manager answers that it has no joint_states
        yet (its first one may still be on its way); the last answer.

        Args:
            client, request: as for :meth:`call`.
            timeout: the deadline for an answer about the request itself [s].
            before: called before each ask (e.g. a fresh joint state for the manager).
        """
        answers: list = []

        def answered() -> bool:
            if before is not None:
                before()
            answers.append(self.call(client, request))
            return "no joint_states" not in answers[-1].message

        self.wait_for(answered, timeout, lambda: f"the manager's first joint_states ({answers[-1].message})", 0.05)
        return answers[-1]

    def wait_for_nodes(self, *names: str, timeout: float = 30.0) -> None:
        self.wait_for(lambda: set(names) <= set(self.probe.get_node_names()), timeout, f"nodes {names}")

    def call(self, client, request, timeout: float = 30.0):
        assert client.wait_for_service(timeout_sec=timeout), f"service {client.srv_name} not available"
        future = client.call_async(request)
        self.wait_for(future.done, timeout, f"answer of {client.srv_name}")
        return future.result()

    def stop(self, label: str, sig=signal.SIGINT, timeout: float = 15.0) -> int:
        process, _ = self.processes[label]
        self.stopped.add(label)
        if process.poll() is None:
            process.send_signal(sig)
            try:
                process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
                raise AssertionError(f"{label} did not stop on {sig!r}:\n{self.log(label)[-2000:]}") from None
        return process.returncode

    def close(self) -> dict[str, int]:
        """Stop what still runs with SIGINT; the exit codes of those (others exited on their own)."""
        codes = {}
        # a node is stopped only once it is up (in the graph): a SIGINT while the interpreter
        # is still starting would kill it before it could install its handlers
        names = {label: self.node_names.get(label) for label in self.processes}
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            running = {n for label, n in names.items() if n and self.processes[label][0].poll() is None}
            if running <= set(self.probe.get_node_names()):
                break
            time.sleep(0.05)
        for label, (process, _) in list(self.processes.items()):
            if process.poll() is not None:
                continue
            try:
                codes[label] = self.stop(label)
            except AssertionError:
                codes[label] = -9
        self.executor.shutdown(timeout_sec=1.0)
        self.probe.destroy_node()
        rclpy.try_shutdown()
        self.spinner.join(timeout=5)
        return codes
