"""The hold study: how long each scheme holds the object still before a motor reaches its limit,
and how long the rotation of schemes holds it. Pure computation (the command prints it).

At a static configuration (rates and accelerations zero) the CLIDM gives each admissible scheme's
torques, constant for the hold, and each motor's heat (:mod:`nao_coop_dynamics.control.hold_torques`);
:mod:`nao_coop_dynamics.model.thermal` turns the heat into temperatures, in closed form from a
cold start. The rotation (:mod:`nao_coop_dynamics.control.thermal_rotation`) is run as the suite
would run it: it looks at the temperatures every ``RotationSettings.period`` seconds, and between
two looks the temperatures follow the model exactly; the hold ends the moment a motor reaches
its limit.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from nao_coop_dynamics.control.hold_torques import hold_torques
from nao_coop_dynamics.control.thermal_rotation import RotationSettings, SchemeRotation
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.thermal import (
    ThermalModel,
    ThermalState,
    advance,
    ambient_state,
    steady_temperature,
    time_to_limit,
)
from nao_coop_dynamics.model.thermal_config import ThermalConfig, motor_of_joint
from nao_coop_kinematics.schemes import Scheme, SchemeTable


@dataclass(frozen=True)
class HoldScheme:
    """A candidate of the hold: the scheme, its Table 2 number, its torques [N m] and heat [W] (10,)."""

    scheme: Scheme
    number: int
    tau: np.ndarray
    power: np.ndarray


def hold_schemes(
    dynamics: ClosedLoopDynamics, q: np.ndarray, schemes: list[Scheme], table: SchemeTable, coefficients: np.ndarray
) -> tuple[list[HoldScheme], list[tuple[Scheme, str]]]:
    """The schemes that hold the object still at ``q``, with their torques and heat.

    Args:
        dynamics: the CLIDM of the grasped model.
        q: the closed configuration held [rad, MDH], (10,).
        schemes: the admissible schemes.
        table: Table 2, for the numbers.
        coefficients: :func:`motor_heat.heat_coefficients` of the robot's motors.

    Returns:
        The candidates, and the schemes left out with their status at ``q`` (singular or
        near-singular there: torques without bound, or none).
    """
    kept, skipped = [], []
    for held in hold_torques(dynamics, q, schemes, coefficients):
        if not held.ok:
            skipped.append((held.scheme, str(held.status)))
            continue
        kept.append(HoldScheme(held.scheme, table.number(held.scheme), held.tau, held.heat))
    return kept, skipped


@dataclass(frozen=True)
class FixedHold:
    """One scheme held from a cold start: when and where a motor first reaches its limit.

    Attributes:
        time_to_limit: s, inf when no motor ever does.
        first_motor: the joint index (0-based) of that motor, None when none does.
        steady: each motor's steady temperature [deg C], (10,).
    """

    time_to_limit: float
    first_motor: int | None
    steady: np.ndarray


def fixed_hold(model: ThermalModel, power: np.ndarray) -> FixedHold:
    """:class:`FixedHold` of a scheme of heat ``power`` [W] (motors,): closed form."""
    times = time_to_limit(model, model.t_ambient, power)
    first = int(np.argmin(times))
    finite = math.isfinite(times[first])
    return FixedHold(float(times[first]), first if finite else None, steady_temperature(model, power))


@dataclass(frozen=True)
class Segment:
    """A stretch of the rotation's hold under one candidate: [start, end) s and why it began."""

    start: float
    end: float
    candidate: int
    reason: str


@dataclass(frozen=True)
class RotationHold:
    """The rotation's hold over a horizon.

    Attributes:
        held: s until a motor reached its limit, or the horizon.
        limit_motor: the joint index of that motor, None when none did within the horizon.
        segments: the schedule.
        peak: each motor's highest temperature over the hold [deg C], (motors,).
        final: the temperatures at the end [deg C].
    """

    held: float
    limit_motor: int | None
    segments: tuple[Segment, ...]
    peak: np.ndarray
    final: np.ndarray


def rotation_hold(
    model: ThermalModel,
    power: np.ndarray,
    horizon: float,
    start: int | None = None,
    settings: RotationSettings | None = None,
) -> RotationHold:
    """The rotation from a cold start, looking every ``settings.period`` s, until a limit or the horizon.

    Args:
        model: the motors.
        power: each candidate's heat per motor [W], (candidates, motors).
        horizon: s.
        start: the candidate to begin with (None: the rotation's own choice).
        settings: the rotation's levels, dwell and period.
    """
    rotation = SchemeRotation(model, power, settings)
    period = rotation.settings.period
    if not (horizon > 0 and period > 0):
        raise ValueError(f"horizon and period must be positive, got {horizon}, {period}")
    state: ThermalState = ambient_state(model)
    decision = rotation.start(0.0, state.temperature, start)
    entered = [(0.0, decision.state.scheme, str(decision.reason))]  # (when, candidate, why)
    peak = state.temperature.copy()
    limit_motor = None
    t, steps = 0.0, math.ceil(horizon / period - 1e-9)
    for k in range(steps):
        decision = rotation.decide(t, decision.state, state.temperature)
        if decision.switched:
            entered.append((t, decision.state.scheme, str(decision.reason)))
        heat = power[decision.state.scheme]
        end = min(horizon, (k + 1) * period)
        times = time_to_limit(model, state.temperature, heat)
        first = int(np.argmin(times))
        if t + times[first] <= end:  # a limit before the next look: the hold ends there
            t += float(times[first])
            state = advance(model, state, heat, t)
            peak = np.maximum(peak, state.temperature)
            limit_motor = first
            break
        # under constant heat each motor moves monotonically: its extremes are at the looks
        state = advance(model, state, heat, end)
        peak = np.maximum(peak, state.temperature)
        t = end
    ends = [when for when, _, _ in entered[1:]] + [t]
    segments = tuple(
        Segment(when, until, candidate, why) for (when, candidate, why), until in zip(entered, ends) if until > when
    )
    return RotationHold(t, limit_motor, segments, peak, state.temperature.copy())


def _hold_time(seconds: float) -> float | None:
    return None if not math.isfinite(seconds) else round(seconds, 3)


def hold_study(
    candidates: list[HoldScheme],
    model: ThermalModel,
    joint_names: list[str],
    horizon: float,
    start: int | None,
    settings: RotationSettings | None = None,
) -> dict:
    """Every candidate held alone, then the rotation among them: a JSON-ready record.

    Args:
        candidates: :func:`hold_schemes`' schemes.
        model: the joints' motors.
        joint_names: the robot's joint names, for the motors.
        horizon: s.
        start: the candidate the rotation begins with (None: its own choice).
        settings: the rotation's levels, dwell and period.

    Returns:
        ``schemes`` (longest hold first), ``rotation`` and the settings used.
    """
    settings = settings or RotationSettings()

    def motor(j: int | None) -> dict | None:
        return None if j is None else {"joint": joint_names[j], "motor": motor_of_joint(j + 1)}

    rows = []
    for c in candidates:
        alone = fixed_hold(model, c.power)
        rows.append(
            {
                "mask": c.scheme.mask,
                "paper_number": c.number,
                "time_to_limit_s": _hold_time(alone.time_to_limit),
                "limit_within_horizon": alone.time_to_limit <= horizon,
                "first_motor": motor(alone.first_motor),
                "hottest_steady_c": round(float(alone.steady.max()), 3),
                "steady_temperature_c": [round(float(v), 3) for v in alone.steady],
                "power_w": [round(float(v), 6) for v in c.power],
                "tau_nm": [round(float(v), 6) for v in c.tau],
            }
        )
    rows.sort(key=lambda r: (-(r["time_to_limit_s"] or math.inf), r["hottest_steady_c"], r["paper_number"], r["mask"]))
    power = np.array([c.power for c in candidates])
    run = rotation_hold(model, power, horizon, start, settings)
    schedule = [
        {
            "from_s": round(s.start, 3),
            "to_s": round(s.end, 3),
            "mask": candidates[s.candidate].scheme.mask,
            "paper_number": candidates[s.candidate].number,
            "reason": s.reason,
        }
        for s in run.segments
    ]
    return {
        "horizon_s": horizon,
        "rotation_settings": asdict(settings),
        "schemes": rows,
        "whole_horizon": sum(not r["limit_within_horizon"] for r in rows),
        "rotation": {
            "start": schedule[0]["mask"],
            "held_s": round(run.held, 3),
            "reached_limit": run.limit_motor is not None,
            "limit_motor": motor(run.limit_motor),
            "switches": len(schedule) - 1,
            "schedule": schedule,
            "peak_temperature_c": [round(float(v), 3) for v in run.peak],
            "final_temperature_c": [round(float(v), 3) for v in run.final],
        },
    }


def thermal_record(thermal: ThermalConfig) -> dict:
    """The thermal data a hold used, with where they come from, for the record."""
    motors = [asdict(m) | {"time_constant": m.time_constant} for m in thermal.motors]
    assumed = list(thermal.assumed)
    return {"file": thermal.source, "provenance": thermal.provenance, "assumed": assumed, "motors": motors}


def _time_text(row: dict) -> str:
    seconds = row["time_to_limit_s"]
    if seconds is None:
        return "never"
    return f"{seconds:.0f} s" + ("" if row["limit_within_horizon"] else " (after the horizon)")


def hold_text(record: dict) -> str:
    """The study as a table and the rotation's schedule, for the terminal."""
    horizon = record["horizon_s"]
    lines = [
        f"{'no.':>4}  {'scheme':11}  {'first limit':>26}  {'motor':20}  hottest steady",
    ]
    for row in record["schemes"]:
        first = row["first_motor"]
        where = f"{first['joint']} (m{first['motor']})" if first else "-"
        lines.append(
            f"{row['paper_number']:>4}  {row['mask']:11}  {_time_text(row):>26}  {where:20}  "
            f"{row['hottest_steady_c']:.1f} C"
        )
    held = record["whole_horizon"]
    lines.append(f"{held} of {len(record['schemes'])} schemes hold alone for the whole {horizon:g} s")
    rotation = record["rotation"]
    limit = rotation["limit_motor"]
    outcome = (
        f"until {limit['joint']} (motor {limit['motor']}) reaches its limit"
        if limit
        else "for the whole horizon, every motor below its limit"
    )
    lines.append(
        f"rotation from {rotation['start']}: held {rotation['held_s']:g} s {outcome}; "
        f"{rotation['switches']} switch{'es' if rotation['switches'] != 1 else ''}, "
        f"hottest motor {max(rotation['peak_temperature_c']):.1f} C"
    )
    for segment in rotation["schedule"]:
        lines.append(
            f"  {segment['from_s']:8.1f} - {segment['to_s']:8.1f} s  no. {segment['paper_number']:>3} "
            f"{segment['mask']}  ({segment['reason']})"
        )
    return "\n".join(lines)
