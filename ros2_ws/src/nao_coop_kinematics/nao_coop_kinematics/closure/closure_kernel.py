"""The compiled loop closure: closure, rates and whole paths, one Python call each.

:class:`ClosureKernel` wraps ``nao_coop_native.Closure`` (C++, the colcon package
``nao_coop_native``: ``src/core/closure.cpp``, against Pinocchio's C++ API). Its model is the
caller's ``pin.Model`` itself, carried across by ``saveToString`` / ``loadFromString``; its
results come back as bound structs with named fields (``nao_coop_native.ClosureSolution``, ...),
which this module turns into the typed results below.
The Python :class:`~nao_coop_kinematics.closure.closure.ClosedChain` is the readable reference it
is tested against (tests/kinematics/test_closure_kernel.py), not a second path for users:

- :meth:`ClosureKernel.solve_positions`: ``ClosedChain.solve_positions``;
- :meth:`ClosureKernel.rates`: ``ClosedChain.velocities`` and ``accelerations``;
- :meth:`ClosureKernel.closure_state`: the kinematics node's cycle (closure, then rates);
- :meth:`ClosureKernel.solve_path`: the closure (and rates) along a whole path, as
  ``reference.plan_path`` steps it.

Singularity measure: sigma, the smallest singular value of J_s,dep (linear rows divided by
LENGTH_SCALE), comes from the eigenvalues of its 6x6 Gram matrix (relative error about
eps kappa^2, below 1e-10) and from a full SVD where that could matter (kappa > 1e3 or
sigma < 2e-3, which covers both thresholds, 1e-7 and 1e-3).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import IntEnum
from typing import TypeVar

import nao_coop_native
import numpy as np
import pinocchio as pin

from nao_coop_kinematics.closure.closure import SINGULAR_SIGMA, ClosureError, ClosureResult, ClosureStatus
from nao_coop_kinematics.model.model import GRASP_FRAME
from nao_coop_kinematics.model.units import LENGTH_SCALE
from nao_coop_kinematics.schemes import Scheme

FRAME_10 = "mdh_10"
Status = TypeVar("Status")


def status_table(native_enum: type[IntEnum], members: Mapping[str, Status]) -> tuple[Status, ...]:
    """The Python status of each native code, indexed by the code: the member of the same name.

    Args:
        native_enum: a status enum of ``nao_coop_native`` (codes 0, 1, ...).
        members: the Python core's statuses by name (an enum class, or a dict of names).

    Returns:
        ``table[code]`` is the Python status of ``native_enum(code)``.
    """
    return tuple(members[native_enum(code).name] for code in range(len(native_enum)))


CLOSURE_STATUS = status_table(nao_coop_native.ClosureStatus, ClosureStatus)


@dataclass(frozen=True)
class ClosureState:
    """The kinematics node's cycle: all 10 positions and rates (rates NaN unless status is "ok")."""

    q: np.ndarray
    qd: np.ndarray
    residual: float
    iterations: int
    status: ClosureStatus
    sigma: float


@dataclass(frozen=True)
class PathClosure:
    """The closure along a path, one row per sample; rows after ``solved`` are NaN.

    ``qd`` and ``qdd`` are None when the rates were not asked for.
    """

    q: np.ndarray
    qd: np.ndarray | None
    qdd: np.ndarray | None
    residual: np.ndarray
    sigma: np.ndarray
    iterations: np.ndarray
    status: tuple[ClosureStatus, ...]
    solved: int

    @property
    def ok(self) -> bool:
        return self.solved == len(self.q)


class ClosureKernel:
    """The compiled closure of one grasped model (frames ``mdh_10`` and ``mdh_11``).

    Args:
        model: a grasped model (``nao_coop_kinematics.model.model.with_grasp``).
        closure: the compiled closure of ``model`` (nao_coop_dynamics' kernel passes its chain's,
            which shares the chain's workspace); by default a new ``nao_coop_native.Closure``.
    """

    def __init__(self, model: pin.Model, closure: nao_coop_native.Closure | None = None):
        if not model.existFrame(GRASP_FRAME):
            raise ValueError(f"the model has no frame {GRASP_FRAME}: build it with model.with_grasp")
        self.model = model
        self._closure = closure or nao_coop_native.Closure(
            model.saveToString(), FRAME_10, GRASP_FRAME, LENGTH_SCALE, SINGULAR_SIGMA
        )

    @property
    def native(self):
        """The compiled closure (for tests and benchmarks)."""
        return self._closure

    def solve_positions(
        self, scheme: Scheme, q_act: np.ndarray, q_warm: np.ndarray, tol: float = 1e-12, max_iterations: int = 50
    ) -> ClosureResult:
        """Eq. 2 for the dependent joints by damped Newton from ``q_warm``.

        Args:
            scheme: the actuation scheme.
            q_act: the 4 actuated positions.
            q_warm: the start (10 values); its actuated entries are replaced by ``q_act``.
            tol: residual tolerance (norm of log6, m and rad).
            max_iterations: Newton / Levenberg-Marquardt steps at most.

        Returns:
            The solution, with its residual, iterations, status and sigma.
        """
        return _result(self._closure.solve_positions(scheme.actuated, q_act, q_warm, tol, max_iterations))

    def rates(
        self, q: np.ndarray, scheme: Scheme, qd_act: np.ndarray, qdd_act: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """All 10 joint rates and accelerations by closure (eq. 9-11) at a closed q.

        Returns:
            (qd, qdd, sigma). Raises ClosureError where J_s,dep is singular.
        """
        rates = self._closure.rates(q, scheme.actuated, qd_act, qdd_act)
        if not rates.ok:
            raise ClosureError(f"J_s,dep singular for {scheme} (smallest singular value {rates.sigma:.2e})")
        return rates.qd, rates.qdd, rates.sigma

    def sigma(self, q: np.ndarray, scheme: Scheme) -> float:
        """sigma of J_s,dep at q (the hot-path measure; see the module docstring)."""
        return self._closure.dependent_sigma(self._closure.constraint_jacobian(q), scheme.actuated)

    def residual(self, q: np.ndarray) -> float:
        """Norm of the closure error log6 at q (m and rad), as ``ClosedChain.residual``."""
        return float(np.linalg.norm(self._closure.closure_error(q)))

    def closure_state(
        self,
        scheme: Scheme,
        q_act: np.ndarray,
        qd_act: np.ndarray,
        q_warm: np.ndarray,
        tol: float = 1e-12,
        max_iterations: int = 50,
    ) -> ClosureState:
        """The kinematics node's cycle in one call: dependent positions by closure, then all rates.

        Args:
            scheme: the actuation scheme.
            q_act, qd_act: measured actuated positions and rates (4 each).
            q_warm: the last solution (10), the Newton start.

        Returns:
            A ClosureState (qd NaN unless the status is "ok").
        """
        state = self._closure.closure_state(scheme.actuated, q_act, qd_act, q_warm, tol, max_iterations)
        solved = state.solution
        return ClosureState(
            q=solved.q,
            qd=state.qd,
            residual=solved.residual,
            iterations=solved.iterations,
            status=CLOSURE_STATUS[solved.status],
            sigma=solved.sigma,
        )

    def solve_path(
        self,
        scheme: Scheme,
        q_act: np.ndarray,
        q_start: np.ndarray,
        dt: float,
        qd_act: np.ndarray | None = None,
        qdd_act: np.ndarray | None = None,
        tol: float = 1e-12,
        max_iterations: int = 50,
    ) -> PathClosure:
        """The closure at every sample of a path of actuated positions, in one call.

        Args:
            scheme: the actuation scheme.
            q_act: (samples, 4) actuated positions at a constant step ``dt``.
            q_start: the closed configuration the path starts from (the first warm start).
            dt: the step (s), for the predictor of the next warm start.
            qd_act, qdd_act: (samples, 4) actuated rates and accelerations: then all rates
                are solved too (eq. 9-11) and a singular sample ends the path.
            tol, max_iterations: as :meth:`solve_positions`.

        Returns:
            A PathClosure; it ends at the first unreachable sample (or singular, with rates).
        """
        if (qd_act is None) != (qdd_act is None):
            raise ValueError("qd_act and qdd_act: give both or neither")
        path = self._closure.solve_path(
            scheme.actuated,
            np.asarray(q_act, float),
            None if qd_act is None else np.asarray(qd_act, float),
            None if qdd_act is None else np.asarray(qdd_act, float),
            q_start,
            float(dt),
            tol,
            max_iterations,
        )
        return PathClosure(
            q=path.q,
            qd=path.qd,
            qdd=path.qdd,
            residual=path.residual,
            sigma=path.sigma,
            iterations=path.iterations,
            status=tuple(CLOSURE_STATUS[code] for code in path.status),
            solved=path.solved,
        )


def _result(solved: nao_coop_native.ClosureSolution) -> ClosureResult:
    """A compiled position solve as the Python reference's result."""
    return ClosureResult(
        q=solved.q,
        residual=solved.residual,
        iterations=solved.iterations,
        status=CLOSURE_STATUS[solved.status],
        min_sigma=solved.sigma,
    )
