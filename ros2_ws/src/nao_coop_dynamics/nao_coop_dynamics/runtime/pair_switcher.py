"""The scheme manager's switcher (runtime/scheme_switcher.py) for a described robot
(runtime/suite_robot.DescribedRobot), as :func:`scheme_switcher.suite_switcher` is NAO's.

What differs from NAO's, and why:

- schemes are read by the robot's parse (masks of N_first + N_second digits or joint names; a
  Table 2 number refused in one line) and name m motors exactly: the generalized CLIDM of a
  redundant set (model/redundant.py) is NAO's so far, so a set of more motors is refused;
- the census is the pair's (analysis/pair_census.py), its reasons said in a refusal;
- the torque checks are the pair's CLIDM (control/pair_switch_dynamics.py) at the description's
  peak torques (model/arm_pair.peak_torques);
- the automatic mode is control/pair_auto_choice.py over every admissible scheme;
- no thermal rotation: a described robot has no heat model yet.

Pure: the values at start and the live parameters (``setting``) are passed in.
"""

from __future__ import annotations

from collections.abc import Callable

from nao_coop_dynamics.control.pair_auto_choice import PairAutoChoice
from nao_coop_dynamics.control.pair_switch_dynamics import PairSwitchDynamics
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.runtime.scheme_switcher import SchemeSwitcher
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.analysis.pair_mirror import pair_mirror
from nao_coop_kinematics.model.arm_pair import peak_torques
from nao_coop_kinematics.runtime.pair_admissible_schemes import PairAdmissibleSchemes
from nao_coop_kinematics.schemes import SchemeError


def minimal_words(robot, joint_set) -> str | None:
    """Why ``joint_set`` cannot be switched to for its number of motors; None when it has m."""
    k = len(joint_set.joints)
    if k == robot.m:
        return None
    return f"{joint_set} actuates {k} joints: {robot.name} takes {robot.m} motors exactly so far"


def minimal_parse(robot) -> Callable[[str], object]:
    """The robot's parse (runtime/suite_robot.DescribedRobot.parse) of a scheme of m motors.

    Returns:
        text -> the joint set; SchemeError (one line) for a text the robot cannot read or a set
        of another number of motors.
    """

    def parse(text: str):
        joint_set = robot.parse(text)
        if (words := minimal_words(robot, joint_set)) is not None:
            raise SchemeError(words)
        return joint_set

    return parse


def refusals(robot) -> dict[str, Callable[[object], str | None]]:
    """The parameters a described robot takes one value of so far: name -> its check, the one
    line refusing another value (None: accepted), as Parameters.checks holds them, so that a later
    ``ros2 param set`` is refused with the words a start is."""
    return {
        "max_motors": lambda k: (
            None if k == robot.m else f"max_motors: {robot.name} takes {robot.m} motors exactly so far"
        ),
        "thermal_rotation": lambda on: f"thermal_rotation: {robot.name} has no heat model yet" if on else None,
    }


class PairChoose:
    """control/pair_auto_choice.py as the switcher's automatic choice (scheme_switcher.Choose).

    Args:
        robot: the described robot (its joint sets).
        choice: the pair's automatic choice over its admissible schemes.
    """

    def __init__(self, robot, choice: PairAutoChoice):
        self.robot, self.choice = robot, choice

    def __call__(self, current, candidates, reference, margin, peak, threshold, max_motors):
        """The choice over ``reference`` [(t, (q, qd, qdd))]: (joint set or None, its prediction).

        ``candidates`` (the cooperative schemes without a failed motor), ``peak`` and
        ``max_motors`` are NAO's choice's: here every admissible scheme is ranked at the
        description's peaks (the switcher drops a choice that actuates a failed motor), m motors.
        """
        del candidates, peak, max_motors
        samples = [(t, q, qd, qdd) for t, (q, qd, qdd) in reference]
        try:
            found = self.choice.choose(tuple(current.joints), samples, margin, threshold)
        except ValueError:  # a special configuration ahead (no basis there): nothing to predict on
            return None, {"current_eta": float("nan"), "best_eta": float("nan"), "saving": 0.0}
        scheme = None if found.scheme is None else self.robot.joint_set(found.scheme)
        return scheme, {"current_eta": found.current_eta, "best_eta": found.best_eta, "saving": found.saving}


def pair_switcher(robot, values, active, setting: Callable[[str], object]) -> SchemeSwitcher:
    """The described robot's switcher as the scheme manager's parameters say.

    Args:
        robot: the described robot.
        values: the manager's parameters at start (census_samples, max_motors, thermal_rotation).
        active: the scheme at start (robot.parse of ``initial_scheme``).
        setting: the live parameters (see :class:`SchemeSwitcher`).

    Raises:
        ValueError: one line: the initial scheme of another number of motors than m, or
            inadmissible; ``max_motors`` above m; ``thermal_rotation`` on.
    """
    if (words := minimal_words(robot, active)) is not None:
        raise ValueError(f"initial_scheme: {words}")
    for name, check in refusals(robot).items():
        if (problem := check(getattr(values, name))) is not None:
            raise ValueError(f"parameter {problem}")
    pair = robot.pair
    census = PairAdmissibleSchemes(robot, pair_census(pair, samples=values.census_samples), pair_mirror(pair))
    peaks, dynamics = peak_torques(pair), PairDynamics(pair)
    if not census.admissible:
        raise ValueError(f"robot {robot.name}: no admissible scheme")
    choose = PairChoose(
        robot, PairAutoChoice(dynamics, [s.joints for s in census.schemes if s in census.admissible], peaks)
    )
    args = (None, robot.joint_names, peaks, PairSwitchDynamics(dynamics, robot.m), None, census, active, setting)
    return SchemeSwitcher(*args, None, parse=minimal_parse(robot), choose=choose, why_inadmissible=census.reason)
