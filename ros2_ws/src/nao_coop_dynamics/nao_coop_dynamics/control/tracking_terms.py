"""The two terms computed torque needs on a plant with joint losses (a physics engine, a real
robot), shared by NAO's controller and any described pair's (control/pair_computed_torque.py).

- :func:`friction_feedforward`: each joint's friction, added to the tree's torques so that a
  passive joint's share reaches the motors through the CLIDM's projection: viscous d qd at the
  measured rate, and the dry part f tanh(qd_ref / FRICTION_SPEED) in the reference's direction
  (the measured rate's sign flickers near rest, and a flickering feed-forward shakes the chain:
  Talos' 1 N m on every joint tracked at 202 mrad rms that way, 22 mrad this way).
- :class:`JointIntegral`: dry friction at rest cannot be fed forward (the tanh is 0 there): an
  integral of every joint's error, z = integral of (q_ref - q) dt, added as Ki z to the actuated
  joints' commanded accelerations. Over every joint, it does not depend on the scheme and
  carries across a switch as it is; it is clamped at its limit (anti-windup), it does not grow
  while a torque is clamped, and ``reset`` empties it (a recovery's new reference).

Pure: times are passed in.
"""

from __future__ import annotations

import numpy as np

FRICTION_SPEED = 0.01  # [rad/s] the dry friction's feed-forward reaches 76 % of f at this speed


def friction_feedforward(viscous: np.ndarray, dry: np.ndarray, qd: np.ndarray, qd_ref: np.ndarray) -> np.ndarray:
    """The friction torques to add to the tree's [N m].

    Args:
        viscous: each joint's viscous coefficient [N m s/rad].
        dry: each joint's dry friction [N m].
        qd: the measured rates [rad/s].
        qd_ref: the reference's rates [rad/s]: the dry part's direction.
    """
    return viscous * qd + dry * np.tanh(qd_ref / FRICTION_SPEED)


class JointIntegral:
    """z = integral of (q_ref - q) dt over every joint, clamped at ``limit`` [rad s] each.

    Args:
        n: the number of joints.
        limit: the clamp of each joint's integral [rad s].
    """

    def __init__(self, n: int, limit: float):
        self.z = np.zeros(n)
        self.limit = float(limit)

    def grow(self, error: np.ndarray, dt: float, hold: bool = False) -> np.ndarray:
        """Add ``error`` dt (nothing when ``hold``: a torque was clamped, or dt <= 0); z."""
        if not hold and dt > 0.0:
            self.z = np.clip(self.z + np.asarray(error, float) * dt, -self.limit, self.limit)
        return self.z

    def reset(self) -> None:
        """Empty it (a recovery's new reference: the old error says nothing of the new one)."""
        self.z[:] = 0.0


class IntegralAction:
    """The controller's integral over its cycles: each cycle's reference with Ki z added to its
    accelerations (qdd_cmd then carries Ki z on the actuated joints).

    Args:
        n: the number of joints.
        limit: :class:`JointIntegral`'s clamp [rad s].
        gap: a pause between cycles longer than this (stale input, then control resumes) starts
            z again from zero [s].
    """

    def __init__(self, n: int, limit: float, gap: float):
        self.integral, self.gap = JointIntegral(n, limit), gap
        self.last: float | None = None
        self.saturated = False  # the last cycle's: z holds while a torque is clamped

    def reference(self, t: float, q: np.ndarray, reference, ki: float):
        """(q_ref, qd_ref, qdd_ref + Ki z) at cycle time ``t`` [s] for measured ``q``; the
        reference as it is when ``ki`` is 0."""
        dt = 0.0 if self.last is None else t - self.last
        self.last = t
        if ki <= 0.0:
            return reference
        if dt > self.gap:  # the pause is no time of tracking: z starts from zero at this cycle
            self.integral.reset()
            dt = 0.0
        q_ref, qd_ref, qdd_ref = reference
        z = self.integral.grow(q_ref - q, dt, hold=self.saturated)
        return q_ref, qd_ref, qdd_ref + ki * z
