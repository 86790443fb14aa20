"""By default the suite is reachable from this machine only (docs/reliability.md, "Who may
command the arms").

Nodes are started from a clean environment through ``source setup.bash``, as a user would
start them, and every socket they own (the inodes of /proc/<pid>/fd, looked up in
/proc/<pid>/net/{udp,udp6,tcp,tcp6,raw,raw6}) must be bound to a loopback address once they
have discovered each other. The opening recipe of the docs must bind beyond loopback, which
shows that the measurement sees such sockets.
"""

from __future__ import annotations

import ipaddress
import os
import pathlib
import signal
import subprocess
import time

import pytest

from ros.harness import PARAMS, REPO, executable, wait_for

INET_TABLES = ("udp", "udp6", "tcp", "tcp6", "raw", "raw6")

# Waits until every node named on the command line is in the graph, says so, then spins on.
PROBE = """
import sys, time, rclpy
rclpy.init()
node = rclpy.create_node("loopback_probe")
deadline = time.monotonic() + 60
while not set(sys.argv[1:]) <= set(node.get_node_names()):
    assert time.monotonic() < deadline, f"not discovered: {set(sys.argv[1:]) - set(node.get_node_names())}"
    rclpy.spin_once(node, timeout_sec=0.1)
print("discovered", flush=True)
while True:
    rclpy.spin_once(node, timeout_sec=0.1)
"""


def _address(hex_address: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address:
    """An address of /proc/net/{udp,tcp}[6]: 32-bit words in host (little-endian) order."""
    raw = bytes.fromhex(hex_address)
    return ipaddress.ip_address(b"".join(raw[i : i + 4][::-1] for i in range(0, len(raw), 4)))


def open_files(pid: int) -> list[str]:
    """What the file descriptors of a process point to (``socket:[inode]``, paths, ...)."""
    targets = []
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            targets.append(os.readlink(f"/proc/{pid}/fd/{fd}"))
        except OSError:  # closed meanwhile
            pass
    return targets


def inet_sockets(pid: int) -> list[tuple[str, ipaddress.IPv4Address | ipaddress.IPv6Address, int]]:
    """The IP sockets a process holds open, as (table, local address, local port).

    Args:
        pid: the process.

    Returns:
        One entry per socket of the process found in the IP tables of its network namespace
        (its other sockets are unix or netlink ones, local by nature).
    """
    inodes = {target[len("socket:[") : -1] for target in open_files(pid) if target.startswith("socket:[")}
    found = []
    for table in INET_TABLES:
        lines = pathlib.Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]
        for line in lines:
            fields = line.split()
            local, inode = fields[1], fields[9]
            if inode in inodes:
                address, port = local.split(":")
                found.append((table, _address(address), int(port, 16)))
    return found


def _clean_env(domain: int, **extra: str) -> dict[str, str]:
    """What a fresh login shell has: no ROS, DDS or venv variables."""
    env = {key: os.environ[key] for key in ("HOME", "LANG", "TERM", "USER") if key in os.environ}
    env.update(PATH="/usr/local/bin:/usr/bin:/bin", ROS_DOMAIN_ID=str(domain), PYTHONUNBUFFERED="1", **extra)
    return env


class SetupBashProcesses:
    """Processes started with ``source setup.bash && exec ...`` in a clean environment."""

    def __init__(self, tmp_path: pathlib.Path, env: dict[str, str]):
        self.tmp, self.env = tmp_path, env
        self.processes: dict[str, tuple[subprocess.Popen, pathlib.Path]] = {}

    def start(self, label: str, *command: str) -> subprocess.Popen:
        log = self.tmp / f"{label}.log"
        script = 'source setup.bash >/dev/null && exec "$@"'
        with open(log, "w") as out:  # the child keeps its own copy of the descriptor
            process = subprocess.Popen(
                ["bash", "-c", script, "bash", *command],
                cwd=REPO,
                env=self.env,
                stdout=out,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        self.processes[label] = (process, log)
        return process

    def node(self, package: str, name: str) -> subprocess.Popen:
        return self.start(name, str(executable(package, name)), "--ros-args", "--params-file", str(PARAMS))

    def log(self, label: str) -> str:
        return self.processes[label][1].read_text()

    def wait_for_log(self, label: str, text: str, timeout: float = 60.0) -> None:
        process = self.processes[label][0]

        def running() -> None:
            assert process.poll() is None, f"{label} exited with {process.returncode}:\n{self.log(label)[-2000:]}"

        def what() -> str:
            return f"{text!r} in the log of {label}:\n{self.log(label)[-2000:]}"

        wait_for(lambda: text in self.log(label), timeout, what, period=0.05, check=running)

    def stop_all(self) -> dict[str, int]:
        codes = {}
        for label, (process, _) in self.processes.items():
            if process.poll() is None:
                process.send_signal(signal.SIGINT if label != "probe" else signal.SIGTERM)
        for label, (process, _) in self.processes.items():
            try:
                codes[label] = process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
                codes[label] = process.wait()
        return codes


def _domain() -> int:
    # not the harness's domains of this run (conftest's id + 1, + 2, ...): 1-101, Linux's safe range
    return (int(os.environ.get("ROS_DOMAIN_ID", "100")) + 50) % 101 + 1


def _discovered_suite(tmp_path: pathlib.Path, env: dict[str, str]) -> SetupBashProcesses:
    """A driver, a controller and a probe that has seen both in the graph."""
    run = SetupBashProcesses(tmp_path, env)
    run.node("nao_coop_dynamics", "sim_driver")
    run.node("nao_coop_dynamics", "controller")
    run.start("probe", "python", "-c", PROBE, "sim_driver", "controller")
    run.wait_for_log("probe", "discovered")
    # kept: the probe sees the nodes in its graph, but not whether their endpoints have matched
    # each other in both directions (the sockets a match opens); nothing outside them tells
    time.sleep(1.0)
    return run


@pytest.fixture
def processes():
    started: list[SetupBashProcesses] = []
    yield started
    for run in started:
        run.stop_all()


def test_every_socket_binds_to_loopback_by_default(tmp_path, processes):
    domain = _domain()
    run = _discovered_suite(tmp_path, _clean_env(domain))
    processes.append(run)
    discovery_port = 7400 + 250 * domain + 10  # participant 0's metatraffic unicast port (RTPS 9.6.1.1)
    for label, (process, _) in run.processes.items():
        sockets = inet_sockets(process.pid)
        assert sockets, f"{label}: no IP socket found (the measurement would be empty)"
        beyond = [s for s in sockets if not s[1].is_loopback]
        assert not beyond, f"{label}: sockets bound beyond loopback: {beyond}"
        # shared memory is kept as a transport (a port of its own, not only the pool): local
        # by nature, and the fast path between the nodes
        shm_ports = [target for target in open_files(process.pid) if target.startswith("/dev/shm/fastrtps_port")]
        assert shm_ports, f"{label}: no Fast DDS shared-memory port open: {open_files(process.pid)}"
    ports = {port for label, (process, _) in run.processes.items() for _, _, port in inet_sockets(process.pid)}
    assert discovery_port in ports, f"no participant on the domain's discovery port {discovery_port}: {sorted(ports)}"
    codes = run.stop_all()
    processes.remove(run)
    assert codes["sim_driver"] == 0 and codes["controller"] == 0, codes
    for label in ("sim_driver", "controller", "probe"):
        assert "XMLPARSER" not in run.log(label), run.log(label)[-2000:]  # the profile loads cleanly


def test_the_documented_opening_binds_beyond_loopback(tmp_path, processes):
    """NAO_COOP_DDS_PROFILE=none with ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET: Fast DDS's defaults,
    every interface (the same measurement that finds nothing beyond loopback by default)."""
    domain = _domain() % 101 + 1
    run = SetupBashProcesses(
        tmp_path, _clean_env(domain, NAO_COOP_DDS_PROFILE="none", ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET")
    )
    processes.append(run)
    driver = run.node("nao_coop_dynamics", "sim_driver")
    run.wait_for_log("sim_driver", "sim_driver: ")
    beyond = [s for s in inet_sockets(driver.pid) if not s[1].is_loopback]
    assert beyond, inet_sockets(driver.pid)
