"""The scheme manager's thermal rotation during a long hold, without ROS: which switch to ask
for at each temperature report (docs/nodes.md, "The thermal rotation"). Pure: times passed in.

A hold begins when the reference is at rest (the manager's ``rest_velocity``). Its candidates
are the cooperative admissible schemes that actuate no failed joint and hold the object still
at the held pose within the peak torques; each one's heat is the Joule heat of its CLIDM torques
there (control/hold_torques.py, constant while the arms are still). At each report of the motors'
temperatures (the controller's estimate on /diagnostics, or hotter ones reported HOT on
``motor_health``) control/thermal_rotation.py's :class:`SchemeRotation` decides; a switch it
decides is asked for by the normal protocol: STRICT for a rotation, BEST_EFFORT when a motor needs
relief or is at its limit (leaving it matters more than the checks). A refused candidate is left
out for the rest of the hold. The rotation looks once per report: its period is the time
between the last two reports. It sits a hold out when the scheme in force is no candidate (a
redundant set).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np

from nao_coop_dynamics.control.hold_torques import hold_torques
from nao_coop_dynamics.control.switching import BEST_EFFORT, STRICT, Strictness
from nao_coop_dynamics.control.thermal_rotation import Reason, RotationSettings, RotationState, SchemeRotation
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.thermal import ThermalModel
from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.schemes import Scheme

RELIEVING = (Reason.RELIEF, Reason.LIMIT)  # switches asked for BEST_EFFORT


class RotationRequest(NamedTuple):
    """A switch the rotation asks for: the scheme, how strictly, and why (for the log)."""

    scheme: Scheme
    strictness: Strictness
    reason: Reason


class Look(NamedTuple):
    """What one look at the temperatures leads to: a switch to ask for, a line to log (or neither)."""

    request: RotationRequest | None = None
    line: str | None = None


NOTHING = Look()


def hold_heat(
    dynamics: ClosedLoopDynamics, q: np.ndarray, schemes: Sequence[Scheme], coefficients: np.ndarray, peak: np.ndarray
) -> tuple[list[Scheme], np.ndarray]:
    """The schemes that hold the object still at ``q`` within ``peak``, and each one's heat.

    Args:
        dynamics: the CLIDM of the grasped model.
        q: the held configuration [rad, MDH] (n,).
        schemes: the candidates.
        coefficients: motor_heat.heat_coefficients of the joints' motors (n,).
        peak: the peak torques now [N m] (n,).

    Returns:
        The schemes kept (regular at ``q``, within the peaks) and their heat per motor [W], (kept, n).
    """
    kept = [h for h in hold_torques(dynamics, q, schemes, coefficients) if h.ok and np.all(np.abs(h.tau) <= peak)]
    return [h.scheme for h in kept], np.array([h.heat for h in kept]).reshape(len(kept), len(q))


class HoldRotation:
    """The rotation of the hold under way, if any, and the last report.

    Args:
        model: the joints' motors' thermal model.
        coefficients: their heat per squared joint torque (motor_heat.heat_coefficients).
        dynamics: the CLIDM of the suite's grasped model.
    """

    def __init__(self, model: ThermalModel, coefficients: np.ndarray, dynamics: ClosedLoopDynamics):
        self.model, self.coefficients, self.dynamics = model, coefficients, dynamics
        self.last_report: float | None = None  # the last temperatures' time [s]
        self.rotation: SchemeRotation | None = None  # the hold's; None: no hold under way
        self.candidates: list[Scheme] = []
        self.state: RotationState | None = None
        self.asked: RotationRequest | None = None  # a switch asked for, not answered yet
        self.next_state: RotationState | None = None  # the state once it is in force
        self.sat_out: Scheme | ActuatedSet | None = None  # the scheme in force this hold sits out under
        self.left_out: set[Scheme] = set()  # refused in this hold
        self.exhausted = False  # said once per hold

    @property
    def holding(self) -> bool:
        """A hold's rotation is under way (the power-saving automatic mode yields to it)."""
        return self.rotation is not None

    def end_hold(self) -> None:
        self.rotation, self.state, self.asked, self.sat_out, self.exhausted = None, None, None, None, False
        self.left_out.clear()

    def look(
        self,
        t: float,
        temperature: np.ndarray,
        active: Scheme | ActuatedSet,
        schemes: Sequence[Scheme],
        q_hold: np.ndarray | None,
        peak: np.ndarray,
        settings: RotationSettings,
        hot: Mapping[int, float] | None = None,
    ) -> Look:
        """A temperature report: the switch the rotation asks for now, if any.

        Args:
            t: the temperatures' time [s] (the node's clock).
            temperature: the motors' estimated temperatures [deg C] (n,).
            active: the scheme in force.
            schemes: the candidates allowed (cooperative, admissible, no failed joint actuated).
            q_hold: the held pose (the reference at rest), or None: no hold (it ends).
            peak: the peak torques now [N m].
            settings: the levels and the dwell (its ``period`` is replaced by the reports' interval).
            hot: temperatures reported HOT on motor_health [deg C] by joint: the hotter one counts.

        Returns:
            The request (None while a switch asked for is unanswered, or none is due) and a line.
        """
        interval = None if self.last_report is None else t - self.last_report
        self.last_report = t
        if q_hold is None:
            self.end_hold()
            return NOTHING
        if self.asked is not None or interval is None or not interval > 0.0:
            return NOTHING
        temperature = np.array(temperature, dtype=float)
        for j, reported in (hot or {}).items():
            temperature[j] = max(temperature[j], reported)
        if self.rotation is None and self.sat_out == active:
            return NOTHING  # said once: nothing to rotate from it
        if self.rotation is None or self.state is None or self.candidates[self.state.scheme] != active:
            line = self._start(t, temperature, active, schemes, q_hold, peak, settings, interval)
            if self.rotation is None:
                return Look(line=line)
        decision = self.rotation.decide(t, self.state, temperature)
        if decision.reason == Reason.EXHAUSTED and not self.exhausted:
            self.exhausted = True
            return Look(line=f"thermal rotation: every scheme has a motor at its limit under {active}")
        if not decision.switched:
            return NOTHING
        strictness = BEST_EFFORT if decision.reason in RELIEVING else STRICT
        self.asked = RotationRequest(self.candidates[decision.state.scheme], strictness, decision.reason)
        self.next_state = decision.state
        return Look(self.asked)

    def _start(self, t, temperature, active, schemes, q_hold, peak, settings, interval) -> str | None:
        """The hold's rotation from ``active``; a line when it sits the hold out (no rotation then)."""
        allowed = [s for s in schemes if s not in self.left_out or s == active]
        self.candidates, heat = hold_heat(self.dynamics, q_hold, allowed, self.coefficients, peak)
        self.rotation = self.state = None
        if active not in self.candidates or len(self.candidates) < 2:
            self.sat_out = active
            return f"thermal rotation: nothing to rotate from {active} ({len(self.candidates)} candidates at this hold)"
        period_settings = RotationSettings(settings.margin, settings.hysteresis, settings.min_dwell, interval)
        self.rotation = SchemeRotation(self.model, heat, period_settings)
        # the scheme in force was not entered by this rotation: no dwell holds it
        self.state = self.rotation.start(t - settings.min_dwell, temperature, self.candidates.index(active)).state
        return None

    def answered(self, ok: bool) -> None:
        """The switch asked for ended: in force (``ok``), or refused: left out for the rest of the hold."""
        asked, self.asked = self.asked, None
        if asked is None or self.rotation is None:
            return
        if ok:
            self.state = self.next_state
        else:
            self.left_out.add(asked.scheme)
            self.rotation = None  # the next look starts again without it
