"""The suite's executables as subprocesses for the benchmarks (launch-free), on a private
ROS domain; logs in a work directory."""

from __future__ import annotations

import os
import pathlib
import random
import signal
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]
INSTALL = ROOT / "ros2_ws" / "install"
PACKAGE = {"kinematics": "nao_coop_kinematics"}


class Processes:
    def __init__(self, work: pathlib.Path):
        self.work = work
        self.env = dict(os.environ, PYTHONUNBUFFERED="1", ROS_DOMAIN_ID=str(random.randint(1, 101)))  # above 101:
        # ephemeral ports. The discovery range as setup.bash chose it: LOCALHOST would add
        # rmw's own all-interface transports to the loopback-only profile
        self.env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        os.environ.update({k: self.env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
        self.running: dict[str, subprocess.Popen] = {}

    def start(self, name: str, *parameters: str, label: str | None = None) -> subprocess.Popen:
        package = PACKAGE.get(name, "nao_coop_dynamics")
        command = [
            str(INSTALL / package / "lib" / package / name),
            "--ros-args",
            "--params-file",
            str(ROOT / "config" / "suite.yaml"),
        ]
        for item in parameters:
            command += ["-p", item]
        label = label or name
        process = subprocess.Popen(
            command, env=self.env, stdout=open(self.log_path(label), "w"), stderr=subprocess.STDOUT
        )
        self.running[label] = process
        return process

    def log_path(self, label: str) -> pathlib.Path:
        return self.work / f"{label}.log"

    def log(self, label: str) -> str:
        return self.log_path(label).read_text()

    def stop(self, label: str, sig: int = signal.SIGINT, timeout: float = 30.0) -> int | None:
        process = self.running.get(label)
        if process is None or process.poll() is not None:
            return None if process is None else process.returncode
        process.send_signal(sig)
        try:
            return process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            return process.wait()


TICK = os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid: int) -> float:
    """utime + stime of a process (every thread, exited ones too) [s]; nan once it is gone."""
    try:
        fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / TICK  # fields 14 and 15 of proc(5)
