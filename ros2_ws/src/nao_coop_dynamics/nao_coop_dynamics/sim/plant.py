"""The simulated arms behind one interface, whichever engine integrates them. Pure (no ROS).

A plant holds the state of the 10 joints in MDH angles (q, qd), knows which joints have a
live motor (the applied scheme) and steps under the commanded torques. Two engines:

- ``exact``: the project's own KKT dynamics (:class:`~nao_coop_dynamics.model.direct.ClosedChainDynamics`,
  RK4 + projection onto the closure), the model the controller is derived from; closure
  residual ~1e-12;
- ``mujoco``: an independent engine (:mod:`nao_coop_dynamics.sim.mujoco.mujoco_plant`), soft welds at
  the grasp, joint limits, friction and rotor inertia; closure residual 1e-5 to 1e-3.

The driver selects one with :func:`~nao_coop_dynamics.sim.engines.make_plant` and checks each step
with :func:`step_verdict`. This module holds the types every engine shares; the engines are in
:mod:`~nao_coop_dynamics.sim.exact` and :mod:`~nao_coop_dynamics.sim.mujoco`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from nao_coop_dynamics.sim.faults import MotorFault, apply_faults
from nao_coop_kinematics.model.model import GraspedObject
from nao_coop_kinematics.model.robot_config import N_JOINTS

ENGINES = ("exact", "mujoco")
# closure residual (m, rad) of the exact engine: a warning above, a failed step above
EXACT_CLOSURE_WARN, EXACT_CLOSURE_FAIL = 1e-9, 1e-6


@dataclass(frozen=True)
class PlantStep:
    """The state after a step, the torque the motors really applied (MDH signs, zero on
    joints without a live motor unless damping was asked for) and the hands' closure residual."""

    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    residual: float


@dataclass(frozen=True)
class Push:
    """An external wrench on the object, [force (N); moment (N m)] in world axes at its centre
    of mass, from ``time`` for ``duration`` seconds of plant time."""

    time: float
    duration: float
    wrench: np.ndarray  # (6,)

    def active(self, t: float) -> bool:
        return self.time <= t < self.time + self.duration


@dataclass(frozen=True)
class PlantMismatch:
    """Plant-only parameters the controller is not told about.

    Args:
        object_mass: the object's true mass [kg] (None: the nominal one); its inertia scales with it.
        com_offset: the true centre of mass minus the nominal one, in frame 5 [m].
        link_mass_scale: a factor on every link's mass and inertia.
        push: an external wrench on the object, or None.
        faults: motors that stop producing torque, or saturate lower, from a time on (none by default).
    """

    object_mass: float | None = None
    com_offset: np.ndarray | None = None
    link_mass_scale: float = 1.0
    push: Push | None = None
    faults: tuple[MotorFault, ...] = ()

    def __post_init__(self) -> None:
        if self.object_mass is not None and not self.object_mass > 0:
            raise ValueError(f"object_mass must be positive, got {self.object_mass}")
        if not self.link_mass_scale > 0:
            raise ValueError(f"link_mass_scale must be positive, got {self.link_mass_scale}")
        if self.push is not None and (not self.push.duration > 0 or np.shape(self.push.wrench) != (6,)):
            raise ValueError("push: duration must be positive and wrench 6 values [force; moment]")
        object.__setattr__(self, "faults", tuple(self.faults))  # frozen: a list given stays unshared
        if any(not isinstance(f, MotorFault) or f.joint >= N_JOINTS for f in self.faults):
            raise ValueError(f"faults: MotorFault values on joints 0-{N_JOINTS - 1}, got {self.faults!r}")

    def true_object(self, nominal: GraspedObject | None) -> GraspedObject | None:
        """The object as the plant has it."""
        if nominal is None:
            return None
        mass = nominal.mass if self.object_mass is None else float(self.object_mass)
        offset = np.zeros(3) if self.com_offset is None else np.asarray(self.com_offset, float)
        return GraspedObject(
            mass=mass,
            com=np.asarray(nominal.com, float) + offset,
            inertia_com=np.asarray(nominal.inertia_com, float) * (mass / nominal.mass),
        )


class Plant(Protocol):
    """What the simulated driver needs from an engine."""

    engine: str
    closure_warn: float  # residual above which a step is worth a warning
    closure_fail: float  # residual above which a step failed (the driver holds the state)
    q: np.ndarray  # (10,) MDH angles
    qd: np.ndarray  # (10,)
    t: float  # plant time, s

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Put the arms (and the object with them) at a closed state."""

    def set_scheme(self, actuated: Sequence[int]) -> None:
        """Make the motors of these 0-based joints live; the others apply no torque."""

    def step(self, tau: np.ndarray, dt: float) -> PlantStep:
        """Advance dt under the motor torques ``tau`` (MDH signs), clamped at the peak torque,
        zero on joints without a live motor."""

    def step_free(self, dt: float, damping: float, max_substep: float) -> PlantStep:
        """Advance dt with no command: the motor torque of every joint is -damping * qd,
        updated at substeps of at most ``max_substep``."""


def damping_torque(damping: float, qd: np.ndarray, faults: Sequence[MotorFault], t: float) -> np.ndarray:
    """What the motors apply with no command: -damping qd on every joint, a faulty motor within
    its peak only (the faults active at ``t``)."""
    tau = -damping * np.asarray(qd, float)
    return apply_faults(tau, faults, t) if faults else tau


def motor_torque(
    tau: np.ndarray, live: np.ndarray, peak: np.ndarray, t: float, faults: Sequence[MotorFault] = ()
) -> np.ndarray:
    """What the motors apply under the command ``tau``: the one place a command enters a plant.

    Args:
        tau: the commanded torques (MDH signs, one per joint).
        live: the joints with a live motor (bool per joint).
        peak: the motors' peak torques.
        t: the plant time at the start of the step [s].
        faults: the plant's motor faults (:mod:`~nao_coop_dynamics.sim.faults`); none by default.

    Returns:
        ``tau`` clamped at the peak torque, zero on joints without a live motor, then the faults
        active at ``t`` applied.
    """
    applied = np.where(live, np.clip(np.asarray(tau, float), -peak, peak), 0.0)
    return apply_faults(applied, faults, t) if faults else applied


def step_verdict(plant: Plant, step: PlantStep, runaway_speed: float) -> str:
    """ "failed" (not finite, the closure lost, or a joint faster than ``runaway_speed``),
    "closure_warning" (the residual above the engine's warning level) or "ok"."""
    finite = bool(np.all(np.isfinite(step.q)) and np.all(np.isfinite(step.qd)))
    if not finite or not step.residual <= plant.closure_fail or np.abs(step.qd).max() > runaway_speed:
        return "failed"
    return "closure_warning" if step.residual > plant.closure_warn else "ok"


def advance(
    plant: Plant, tau: np.ndarray | None, dt: float, damping: float, free_substep: float, runaway_speed: float
) -> tuple[PlantStep, str]:
    """One driver step: under ``tau``, or with no command (``tau`` None) under joint damping
    alone in substeps of at most ``free_substep``. A failed step (see :func:`step_verdict`)
    leaves the arms where they were, at rest.

    Returns:
        (the step as it stands, its verdict "ok", "closure_warning" or "failed").
    """
    q_before = plant.q
    step = plant.step(tau, dt) if tau is not None else plant.step_free(dt, damping, free_substep)
    verdict = step_verdict(plant, step, runaway_speed)
    if verdict == "failed":
        rest = np.zeros(len(q_before))
        plant.set_state(q_before, rest)
        step = PlantStep(q=np.array(q_before, float), qd=rest, tau=step.tau, residual=step.residual)
    return step, verdict
