"""Whether the robot a running node loaded at its start is still the robot around it (issue 25's
bad input): a ``robot_description`` received is compared with it by the chain's kinematics and
inertias (model/robot_fingerprint.urdf_chain_numbers), not by names or files, and another robot's
is refused; the description's files (its YAML and its URDF) are watched, and a change under the
running node is said once, the node keeping the robot it loaded. Pure: the files are read when
asked, the lines returned.
"""

from __future__ import annotations

import hashlib
import pathlib
from collections.abc import Sequence

from nao_coop_kinematics.model.robot_fingerprint import urdf_chain_numbers, urdf_difference
from nao_coop_kinematics.runtime.log_line import LogLine, Severity

WARN = Severity.WARN


def description_files(robot) -> list[pathlib.Path]:
    """A described robot's files: its description (when read from one) and the URDF it names."""
    description = robot.pair.description
    source = description.source
    urdf = getattr(source, "urdf", None) or getattr(source, "arm_urdf", None)
    return [pathlib.Path(p) for p in (description.path, urdf) if p is not None]


def digest(files: Sequence[pathlib.Path]) -> str:
    """The files' contents as one hash (a missing or unreadable file counts as such)."""
    h = hashlib.sha256()
    for path in files:
        try:
            h.update(pathlib.Path(path).read_bytes())
        except OSError as error:
            h.update(f"unreadable: {error.strerror}".encode())
        h.update(b"\0")
    return h.hexdigest()


class DescriptionGuard:
    """The robot a node runs, against what arrives or changes around it.

    Args:
        robot: the described robot (runtime/suite_robot.DescribedRobot) loaded at start.
        files: the files watched (default: :func:`description_files`).
    """

    def __init__(self, robot, files: Sequence[pathlib.Path] | None = None):
        self.robot = robot
        self.ours = urdf_chain_numbers(robot.pair.reduced.urdf, robot.joint_names)
        self.files = list(files) if files is not None else description_files(robot)
        self.at_start = self.seen = digest(self.files)

    def received(self, urdf: str) -> LogLine:
        """A ``robot_description``: a plain line when it is this robot, a WARN refusal naming why not."""
        robot = self.robot
        try:
            why = urdf_difference(self.ours, urdf_chain_numbers(urdf, robot.joint_names), robot.joint_names)
        except ValueError as error:
            why = str(error)
        if why is None:
            return LogLine(f"robot_description: {robot.name} ({robot.fingerprint}), the robot this node runs")
        text = f"robot_description ignored: not {robot.name}, the robot this node runs ({why})"
        return LogLine(text, "robot_description/other_robot", WARN)

    def files_changed(self) -> LogLine | None:
        """The files looked at now: a line when they changed since the last look (None: as before)."""
        now = digest(self.files)
        if now == self.seen:
            return None
        self.seen, robot = now, self.robot
        if now == self.at_start:
            return LogLine(f"{self.files[0]}: back as at start ({robot.name}, {robot.fingerprint})")
        text = (
            f"{self.files[0]} changed under the running node: it keeps {robot.name} as loaded at start "
            f"({robot.fingerprint}); restart the suite to take the change"
        )
        return LogLine(text, "description/changed", WARN)
