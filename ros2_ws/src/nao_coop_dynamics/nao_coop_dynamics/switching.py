"""The checks of a scheme switch (the scheme manager's), pure.

A switch needs: the scheme admissible (always); the measured configuration far enough
from a singularity of the new scheme (unit-free sigma of J_s,dep at least ``margin``); the
predicted torques of the new scheme over the remaining reference within the peak torque.
STRICT refuses when any check fails; BEST_EFFORT turns the last two into warnings.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from nao_coop_kinematics.closure import dependent_sigma
from nao_coop_kinematics.schemes import Scheme

from .clidm import ClosedLoopDynamics

BEST_EFFORT, STRICT = 1, 2


@dataclass
class SwitchCheck:
    failures: list[str] = field(default_factory=list)  # refuse under STRICT (admissibility: always)
    warnings: list[str] = field(default_factory=list)
    fatal: list[str] = field(default_factory=list)
    sigma: float = float("nan")
    torque_ratio: float = float("nan")

    def refused(self, strictness: int) -> bool:
        return bool(self.fatal) or (strictness == STRICT and bool(self.failures))

    def message(self, strictness: int) -> str:
        if self.refused(strictness):
            return "refused: " + "; ".join(self.fatal + self.failures)
        return "; ".join(f"warning: {w}" for w in self.failures + self.warnings)


def check_switch(dynamics: ClosedLoopDynamics, scheme: Scheme, admissible: set[Scheme], q_measured: np.ndarray,
                 reference: list[tuple[np.ndarray, np.ndarray, np.ndarray]], margin: float, peak: np.ndarray
                 ) -> SwitchCheck:
    check = SwitchCheck()
    if scheme not in admissible:
        check.fatal.append(f"{scheme} is inadmissible: the object would not be controllable")
        return check
    check.sigma = dependent_sigma(dynamics.chain.constraint_jacobian(q_measured), scheme.dependent)
    if check.sigma < margin:
        check.failures.append(f"the measured configuration is {check.sigma:.3g} from a singularity of {scheme} "
                              f"(margin {margin:.3g}, short by {margin - check.sigma:.3g})")
    worst = 0.0
    for q, qd, qdd in reference:
        result = dynamics.inverse(q, qd, qdd, scheme)
        if result.status == "singular":
            worst = np.inf
            break
        worst = max(worst, float(np.max(np.abs(result.tau) / peak)))
    check.torque_ratio = worst
    if worst > 1.0:
        check.failures.append(f"the remaining reference needs {worst:.2f} x the peak torque under {scheme} "
                              f"(over by {100 * (worst - 1):.0f} %)")
    return check
