"""Power loss (eq. 48) and the motor limits of Table 4 on the joint side."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def power_loss(t: np.ndarray, tau: np.ndarray) -> float:
    """eta = integral of tau^T tau dt (eq. 48), trapezoidal rule; tau is (samples, joints)."""
    squared = np.sum(np.asarray(tau) ** 2, axis=1)
    return float(np.trapezoid(squared, t))


class PowerLossIntegral:
    """eta accumulated one sample at a time by :func:`power_loss`'s trapezoidal rule: what the
    controller reports so far. A sample at or before the last one adds nothing."""

    __slots__ = ("eta", "last_time", "last_squared")

    def __init__(self) -> None:
        self.eta = 0.0
        self.last_time: float | None = None  # None: the next sample starts a stretch
        self.last_squared = 0.0

    def add(self, t: float, tau: np.ndarray) -> float:
        """The torques ``tau`` at time ``t`` [s]; eta so far [N^2 m^2 s]."""
        squared = float(tau @ tau)
        if self.last_time is not None:
            self.eta += 0.5 * (self.last_squared + squared) * max(0.0, t - self.last_time)
        self.last_time, self.last_squared = t, squared
        return self.eta

    def restart(self) -> None:
        """A new stretch (time went back): its first sample adds nothing; eta carries on."""
        self.last_time = None


@dataclass(frozen=True)
class LimitReport:
    """Per joint: whether and where (first sample index, -1 if never) each limit is exceeded."""

    peak_exceeded: np.ndarray  # bool (joints,)
    nominal_exceeded: np.ndarray
    speed_exceeded: np.ndarray
    first_peak: np.ndarray  # int (joints,)
    first_nominal: np.ndarray
    first_speed: np.ndarray

    @property
    def any_peak(self) -> bool:
        return bool(self.peak_exceeded.any())

    @property
    def any_nominal(self) -> bool:
        return bool(self.nominal_exceeded.any())

    @property
    def any_speed(self) -> bool:
        return bool(self.speed_exceeded.any())


def _first(mask: np.ndarray) -> np.ndarray:
    return np.where(mask.any(axis=0), mask.argmax(axis=0), -1)


def check_limits(
    tau: np.ndarray, qd: np.ndarray, peak: np.ndarray, nominal: np.ndarray, speed: np.ndarray
) -> LimitReport:
    """tau, qd: (samples, 10); limits: (10,). Only actuated joints carry torque; a passive
    joint's motor is off, yet its speed limit still applies (the gearbox turns)."""
    over_peak = np.abs(tau) > peak
    over_nominal = np.abs(tau) > nominal
    over_speed = np.abs(qd) > speed
    return LimitReport(
        peak_exceeded=over_peak.any(axis=0),
        nominal_exceeded=over_nominal.any(axis=0),
        speed_exceeded=over_speed.any(axis=0),
        first_peak=_first(over_peak),
        first_nominal=_first(over_nominal),
        first_speed=_first(over_speed),
    )
