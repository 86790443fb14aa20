"""The compiled path of a described pair (``nao_coop_native.PairPath``, C++ at run-time sizes:
``src/core/pair_path.hpp``): :func:`study.pair_trajectory.evaluate`'s numbers, the readable
reference it is tested against (tests/dynamics/test_pair_path_kernel.py: 1e-10 for every
shipped robot), for the per-scheme study. Its model is the case's ``pin.Model`` itself, carried
across by ``saveToString``.
"""

from __future__ import annotations

import nao_coop_native
import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.path_status import PathStatus
from nao_coop_dynamics.study.pair_trajectory import BRANCH_JUMP, END_TOL, RANGE_TOL, PairCase, PairPath
from nao_coop_kinematics.closure.closure_kernel import status_table
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.planning.reference import quintic

PATH_STATUS = status_table(nao_coop_native.PathStatus, PathStatus)


class PairPathKernel:
    """The paths of one case (its object and grasp), any scheme.

    Args:
        pair: the arms.
        case: the case whose model (with its box, closed at q_start) the paths run on.
        peaks: each joint's peak torque [N m], description order (the paths' ``peak_ratio``).
        weights: eta's w_j (model/eta_weights.py); None: ones, the paper's eta.
    """

    def __init__(self, pair: ArmPair, case: PairCase, peaks: np.ndarray, weights: np.ndarray | None = None):
        self.case = case
        self.native = nao_coop_native.PairPath(
            case.model.saveToString(),
            [int(i) for i in pair.q_index],
            [int(i) for i in pair.v_index],
            int(pair.tip_frames[1]),
            int(pair.grasp_frame),
            pin.neutral(case.model),
            pair.length_scale,
            pair.lower,
            pair.upper,
            np.asarray(peaks, dtype=float),
            np.ones(pair.n) if weights is None else np.asarray(weights, dtype=float),
        )

    def evaluate(
        self, actuated: tuple[int, ...], t_final: float, samples: int, keep_samples: bool = False
    ) -> tuple[PairPath, float]:
        """The path under ``actuated`` and its largest |tau_j| / peak_j (NaN unless ok); the
        path's samples only with ``keep_samples`` (else empty arrays)."""
        t = np.linspace(0.0, t_final, samples)
        profile = np.column_stack([t, *quintic(t, t_final)])
        outcome = self.native.evaluate(
            self.case.q_start, self.case.q_end, list(actuated), profile, BRANCH_JUMP, END_TOL, RANGE_TOL, keep_samples
        )
        empty = np.zeros((0, len(self.case.q_start)))
        arrays = [getattr(outcome, k) if keep_samples else empty for k in ("q", "qd", "qdd", "tau")]
        flags = frozenset({"out_of_range"} if outcome.out_of_range else ())
        status = PATH_STATUS[int(outcome.status)]
        path = PairPath(tuple(actuated), str(status), outcome.eta, flags, t, *arrays)
        return path, outcome.peak_ratio
