"""Singularities of a scheme at a configuration (Section 6) and the numeric status of
Table 3 (Section 7).

The detector, for any scheme and any configuration:
- J_s,dep's smallest singular value and condition number, its linear rows divided by
  ``units.LENGTH_SCALE`` (0.1 m) so that the figures do not depend on the unit of length;
- rank(J_act) (eq. 15), by a least-squares solve where J_s,dep is singular;
- rank(G_p) in the paper's cut-joint convention: G_p is J_s,dep without the cut joint's
  row and column, and G_c = 1, so rank(G_p) = rank(J_s,dep) - 1 (defined for every scheme);
- the paper's test J_p N(G_p): "{}" when J_s,dep has no null space, "=0" when its null
  motions leave the object still (inner motion), "!=0" when they move it (loss of
  stiffness). The object's motion under a null motion n of the dependent joints is J_obj,dep n.
- which arms are at a serial singularity (their twist system below rank 5), whether the
  constraint wrench system degenerates, the motion type.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from nao_coop_kinematics.analysis.screws import motion_type, screw_system, smallest_singular_value
from nao_coop_kinematics.analysis.screws import rank as screw_rank
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.units import LENGTH_SCALE
from nao_coop_kinematics.schemes import Scheme

RANK_TOL = 1e-8  # relative, on scaled matrices


def _scaled_rows(matrix: np.ndarray) -> np.ndarray:
    """Pinocchio order [linear; angular]: divide the linear rows by the length scale."""
    out = np.array(matrix, dtype=float, copy=True)
    out[:3] /= LENGTH_SCALE
    return out


def numeric_rank(matrix: np.ndarray, tol: float = RANK_TOL) -> int:
    sigma = np.linalg.svd(matrix, compute_uv=False)
    return int(np.sum(sigma > tol * max(1.0, sigma[0] if sigma.size else 1.0)))


@dataclass(frozen=True)
class SingularityStatus:
    scheme: str
    min_sigma_dep: float
    condition_dep: float
    rank_J_s: int
    rank_J_s_dep: int
    rank_G_p: int
    rank_J_act: int
    J_act_by_least_squares: bool
    Jp_NGp: str
    serial_singular_arms: list[str] = field(default_factory=list)
    constraint_singular: bool = False
    rank_global_wrenches: int = 6
    motion_type: str = ""
    kind: str = "regular"

    @property
    def dof(self) -> int:
        return 10 - self.rank_J_s


def analyze(chain: ClosedChain, q: np.ndarray, scheme: Scheme) -> SingularityStatus:
    """The numeric status of ``scheme`` at the closed configuration ``q``."""
    constraint = chain.constraint_jacobian(q)
    j_obj = chain.object_jacobian(q)
    act, dep = list(scheme.actuated), list(scheme.dependent)
    scaled = _scaled_rows(constraint)
    sigma = np.linalg.svd(scaled[:, dep], compute_uv=False)
    rank_dep = numeric_rank(scaled[:, dep])
    least_squares = rank_dep < 6
    if least_squares:
        w = -np.linalg.lstsq(scaled[:, dep], scaled[:, act], rcond=None)[0]
    else:
        w = -np.linalg.solve(scaled[:, dep], scaled[:, act])
    j_act = j_obj[:, act] + j_obj[:, dep] @ w
    rank_act = numeric_rank(_scaled_rows(j_act))
    if not least_squares:
        jp_ngp = "{}"
    else:
        _, _, vt = np.linalg.svd(scaled[:, dep])
        null = vt[rank_dep:].T
        motion = _scaled_rows(j_obj[:, dep] @ null)
        jp_ngp = "=0" if np.abs(motion).max() < 1e-7 else "!=0"

    axes, points, named, origin = chain.joint_axes(q)
    system = screw_system(axes, points, origin, named)
    serial = [arm for k, arm in enumerate(("right", "left")) if screw_rank(system.arm_twists(k)) < 5]
    constraint_wrenches = system.all_constraint_wrenches()
    constraint_singular = screw_rank(constraint_wrenches) < 2 + len(serial)
    global_rank = screw_rank(system.global_wrenches(tuple(act)))
    if constraint_singular:
        kind = "constraint"
    elif serial:
        kind = "serial"
    elif least_squares or global_rank < 6:
        kind = "actuation"
    else:
        kind = "regular"
    return SingularityStatus(
        scheme=scheme.mask,
        min_sigma_dep=float(sigma[-1]),
        condition_dep=float(sigma[0] / max(sigma[-1], 1e-300)),
        rank_J_s=numeric_rank(scaled),
        rank_J_s_dep=rank_dep,
        rank_G_p=rank_dep - 1,
        rank_J_act=rank_act,
        J_act_by_least_squares=least_squares,
        Jp_NGp=jp_ngp,
        serial_singular_arms=serial,
        constraint_singular=constraint_singular,
        rank_global_wrenches=global_rank,
        motion_type=motion_type(system.object_twists()),
        kind=kind,
    )


def wrench_margin(chain: ClosedChain, q: np.ndarray, scheme: Scheme) -> float:
    """Smallest singular value of the scheme's global wrench system at q (0: degenerate)."""
    axes, points, named, origin = chain.joint_axes(q)
    return smallest_singular_value(screw_system(axes, points, origin, named).global_wrenches(scheme.actuated))


def s_joint_on_base_axis_angle(d: float, r: float) -> float:
    """theta_2 (theta_7) that puts the S-joint centre on the axis of joint 1 (6).

    With frame 2 at A, B - A = d x_2 + r z_3 and z_3 = -y_2; B lies on z_1 when that vector
    is along z_1, i.e. when tan(theta_2) = -d / r (and theta_2 + pi, the other side).
    The paper prints theta_2 = atan(-r_3/d_3), the complement: see docs/kinematics.md.
    """
    return float(np.arctan2(-d, r))
