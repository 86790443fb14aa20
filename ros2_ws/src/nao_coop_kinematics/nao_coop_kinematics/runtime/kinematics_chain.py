"""The closed chain as the kinematics node plans and solves on it, for NAO or a described pair:
the closure (NAO's compiled kernel, or a pair's, closure/pair_closure_kernel.py), how the
nearest singularity is named, the admissible schemes, where the reference rests and the joint
ranges. Pure: built once at the node's start (runtime/kinematics_core.py takes it).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.analysis.singularities import analyze
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.closure.pair_closure_kernel import PairClosureKernel
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes


@dataclass(frozen=True)
class KinematicsChain:
    """What the kinematics node's cycle and planner work on.

    Attributes:
        kernel: the closure (``residual``, ``sigma``, ``closure_state``, ``solve_path``).
        nearest: the kind of singularity nearest to q under a scheme (a solve found not valid).
        cooperative: the admissible schemes with motors on both arms (a crossing's candidates).
        census: NAO's admissible schemes, which pick a redundant set's stand-in; None for a
            described pair, whose sets stand for themselves (runtime/scheme_follower.py).
        q_rest: where the reference rests at start (model angles).
        lower, upper: the joint ranges (model angles) a plan must keep within.
        planner: a second closure of the same chain, for the recovery plans computed off the
            cycle (runtime/plan_worker.py): a kernel's workspace is not shared between threads.
    """

    kernel: ClosureKernel | PairClosureKernel
    nearest: Callable[[np.ndarray, object], str]
    cooperative: Sequence
    census: AdmissibleSchemes | None
    q_rest: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    planner: ClosureKernel | PairClosureKernel


def nao_chain(config: RobotConfig, grasp_nao: Sequence[float]) -> KinematicsChain:
    """NAO's chain at the grasp ``grasp_nao`` (NAO angles): the compiled closure, the census of
    the model (analysis/census.py) and the Python chain, which names singularities off the
    regular path."""
    q_grasp = config.from_nao(np.asarray(grasp_nao, float))
    base = build_model(config)
    grasped = with_grasp(base, q_grasp, None)
    chain = ClosedChain(grasped)
    census = AdmissibleSchemes(admissibility(base, config.lower_mdh, config.upper_mdh))
    nearest = lambda q, scheme: analyze(chain, q, scheme).kind  # noqa: E731
    return KinematicsChain(
        ClosureKernel(grasped), nearest, census.cooperative, census, q_grasp, config.lower_mdh, config.upper_mdh,
        ClosureKernel(grasped),
    )  # fmt: skip


def pair_chain(robot) -> KinematicsChain:
    """A described pair's chain (runtime/suite_robot.DescribedRobot) at its description's grasp,
    resting at its closed initial configuration; its census is analysis/pair_census.py's, its
    singularities named by analysis/pair_status.py."""
    from nao_coop_kinematics.analysis.pair_census import pair_census
    from nao_coop_kinematics.analysis.pair_status import pair_status

    pair = robot.pair
    admissible = [robot.joint_set(v.actuated) for v in pair_census(pair).admissible]
    cooperative = [s for s in admissible if s.cooperative]
    nearest = lambda q, scheme: pair_status(pair, q, tuple(scheme.actuated), robot.m).kind  # noqa: E731
    return KinematicsChain(
        PairClosureKernel(pair), nearest, cooperative, None, pair.q_initial.copy(), pair.lower, pair.upper,
        PairClosureKernel(pair),
    )  # fmt: skip
