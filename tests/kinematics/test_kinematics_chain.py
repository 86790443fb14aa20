"""runtime/kinematics_chain.py: the chain the kinematics node works on. NAO's rests at its grasp
and its cooperative schemes are the census'; a described pair's rests at its closed initial
configuration, its candidates are its census' admissible schemes with motors on both arms, its
sets stand for themselves (no census for stand-ins), and its singularities are named by
pair_status at the scheme's own joints and the pair's mobility."""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.analysis.pair_status import pair_status
from nao_coop_kinematics.closure.pair_closure_kernel import PairClosureKernel
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.runtime.kinematics_chain import nao_chain, pair_chain
from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_described_robot
from nao_coop_kinematics.schemes import SchemeTable

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml


def test_nao_rests_at_its_grasp_with_the_census_cooperative_schemes():
    config, table = load_robot_config(), SchemeTable(load_table2())
    chain = nao_chain(config, GRASP_NAO)
    np.testing.assert_allclose(chain.q_rest, config.from_nao(np.array(GRASP_NAO)))
    assert chain.census is not None and chain.cooperative == chain.census.cooperative
    assert table.parse("4") in chain.cooperative and all(s.cooperative for s in chain.cooperative)
    assert chain.kernel.residual(chain.q_rest) < 1e-10
    assert chain.nearest(chain.q_rest, table.parse("4")) == "regular"


def test_a_described_pair_rests_closed_with_its_census_schemes():
    robot = load_described_robot("so101_pair")
    chain = pair_chain(robot)
    assert isinstance(chain.kernel, PairClosureKernel) and chain.census is None
    np.testing.assert_array_equal(chain.q_rest, robot.pair.q_initial)
    assert chain.kernel.residual(chain.q_rest) < 1e-10
    admissible = {tuple(v.actuated) for v in pair_census(robot.pair).admissible}
    expected = {s for s in admissible if min(s) < robot.n_first <= max(s)}
    assert {s.joints for s in chain.cooperative} == expected and expected
    np.testing.assert_array_equal(chain.lower, robot.pair.lower)
    regular = robot.parse(default_scheme(robot))
    assert chain.nearest(chain.q_rest, regular) == "regular"
    # off the initial configuration, where pair_status names it (a parallel singularity of the
    # scheme nearest to one there, half way to it)
    weakest = min(chain.cooperative, key=lambda s: chain.kernel.sigma(chain.q_rest, s))
    for q in (chain.q_rest, chain.q_rest + 0.3):
        assert chain.nearest(q, weakest) == pair_status(robot.pair, q, weakest.joints, robot.m).kind
