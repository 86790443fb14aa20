"""The kinematics node's passive joints at one measured state: solved by closure from the
actuated ones, and valid only when the closure converged away from a singularity. Pure."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from nao_coop_kinematics.closure.closure import ClosureStatus
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel, ClosureState
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.schemes import Scheme


class PassiveJoints(NamedTuple):
    """One solve and what ``kinematics/status`` says of it.

    Attributes:
        state: the closure's solution (all 10 joints, MDH).
        valid: the passive joints may be published.
        nearest_singularity: the nearest singularity's type when not valid, else "none".
        message: why not valid ("" when valid).
        disagreement: largest distance of the solved passive joints from the measured ones [rad] (0 when not valid).
        warning: the line to log when not valid.
    """

    state: ClosureState
    valid: bool
    nearest_singularity: str = "none"
    message: str = ""
    disagreement: float = 0.0
    warning: LogLine | None = None


def invalid_reason(status: ClosureStatus, sigma: float, margin: float) -> str | None:
    """Why a solve is not valid (the closure failed, or sigma of J_s,dep is below ``margin``), or None."""
    if status != ClosureStatus.OK:
        return f"closure {status}"
    if sigma < margin:
        return f"near a singularity (sigma {sigma:.2e} < {margin:.2e})"
    return None


def solve_passive(
    kernel: ClosureKernel,
    nearest: Callable[[np.ndarray, Scheme], str],
    scheme: Scheme,
    q: np.ndarray,
    qd: np.ndarray,
    q_warm: np.ndarray,
    margin: float,
) -> PassiveJoints:
    """The passive joints from the measured actuated ones.

    Args:
        kernel: the closure of the grasped chain (the cycle's solve: closure_kernel.py, or a
            described pair's pair_closure_kernel.py).
        nearest: names the nearest singularity at q under the scheme, off the regular path
            (runtime/kinematics_chain.py).
        scheme: the m-joint scheme solved under.
        q, qd: the measured joints (all, model angles).
        q_warm: the last valid solution, the Newton start.
        margin: the singularity margin on sigma of J_s,dep.

    Returns:
        The solve and its verdict.
    """
    solved = kernel.closure_state(scheme, q[scheme.actuated], qd[scheme.actuated], q_warm)
    reason = invalid_reason(solved.status, solved.sigma, margin)
    if reason is not None:
        # an unreachable solve has no configuration of its own: the measured one is named
        kind = nearest(solved.q if solved.status != ClosureStatus.UNREACHABLE else q, scheme)
        warning = LogLine(f"passive joints not valid: {reason}", "singular", Severity.WARN)
        return PassiveJoints(solved, False, kind if kind != "regular" else "actuation", reason, warning=warning)
    disagreement = float(np.abs(solved.q[scheme.dependent] - q[scheme.dependent]).max())
    return PassiveJoints(solved, True, disagreement=disagreement)
