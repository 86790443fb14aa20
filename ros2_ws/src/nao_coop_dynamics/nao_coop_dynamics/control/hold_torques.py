"""The torques and the motors' heat of holding the object still under each scheme: the CLIDM at a
held configuration with the rates and accelerations zero (constant for the hold). One copy for the
hold study (study/thermal_hold.py) and the scheme manager's thermal rotation (runtime/hold_rotation.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics, DynamicsStatus
from nao_coop_dynamics.model.motor_heat import joule_heat
from nao_coop_kinematics.schemes import Scheme


@dataclass(frozen=True)
class HeldStill:
    """One scheme holding still: its CLIDM status, torques [N m] (n,) and heat per motor [W] (n,;
    None unless the status is OK: singular or near-singular, the torques have no bound)."""

    scheme: Scheme
    status: DynamicsStatus
    tau: np.ndarray
    heat: np.ndarray | None

    @property
    def ok(self) -> bool:
        return self.status == DynamicsStatus.OK


def hold_torques(
    dynamics: ClosedLoopDynamics, q: np.ndarray, schemes: Sequence[Scheme], coefficients: np.ndarray
) -> list[HeldStill]:
    """Each scheme's torques and heat holding the object still at ``q``.

    Args:
        dynamics: the CLIDM of the grasped model.
        q: the held configuration [rad, MDH] (n,).
        schemes: the schemes.
        coefficients: motor_heat.heat_coefficients of the joints' motors (n,).

    Returns:
        One :class:`HeldStill` per scheme, in their order.
    """
    rest = np.zeros(len(q))
    held = []
    for scheme in schemes:
        result = dynamics.inverse(q, rest, rest, scheme)
        ok = result.status == DynamicsStatus.OK
        held.append(HeldStill(scheme, result.status, result.tau, joule_heat(result.tau, coefficients) if ok else None))
    return held
