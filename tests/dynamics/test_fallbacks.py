"""The precomputed fallbacks (control/fallbacks.py): a table of cases (switch, redistribute, fatal),
and properties over schemes and margins: a fallback never actuates the lost joint, is admissible
with the margin and within the peaks, and is the argmin of the predicted eta over the candidates."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.control.fallbacks import FallbackKind, fallback_table, predict, remainder
from nao_coop_dynamics.control.switching import is_admissible
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, suite_dynamics, suite_object
from nao_coop_dynamics.sim.closed_loop import demo_timeline
from nao_coop_kinematics.actuation import ActuatedSet, parse_actuated
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.schemes import Scheme, parse_mask

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
SIDES = [0.1, 0.05, 0.05]
MARGIN = 0.05


class Setup:
    def __init__(self, config):
        self.config = config
        self.census = AdmissibleSchemes(admissibility(build_model(config), config.lower_mdh, config.upper_mdh))
        self.dynamics = suite_dynamics(config, GRASP_NAO, 0.2, SIDES, armature_modelled=True)
        grasped, _ = suite_object(config, GRASP_NAO, 0.2, SIDES)
        self.redundant = RedundantDynamics(self.dynamics.model, grasped, self.dynamics.friction)
        model, q = grasped_suite_model(config, GRASP_NAO, 0.2, SIDES)
        first = parse_mask("11100-00100")
        timeline = demo_timeline(config, ClosureKernel(model), first, q, [0.1] * 4, 0.5, 1, 0.01, 1e-3)
        self.reference = [(t, timeline.sample(t)) for t in np.linspace(0.0, 0.5, 4)]  # the move ahead
        self.predictions: dict = {}

    def table(self, current, margin=MARGIN, avoid=(), peak=None):
        peak = self.config.peak_torque if peak is None else peak
        return fallback_table(
            self.dynamics,
            current,
            self.census.cooperative,
            self.census.admissible,
            self.reference,
            margin,
            peak,
            self.redundant,
            avoid,
            self.config.joint_names,
        )

    def predicted(self, scheme):
        """The oracle's prediction of a candidate (cached across examples)."""
        if scheme not in self.predictions:
            peak = self.config.peak_torque
            self.predictions[scheme] = predict(self.dynamics, scheme, self.reference, peak, self.redundant)
        return self.predictions[scheme]


@pytest.fixture(scope="module")
def setup(config):
    return Setup(config)


# (current, margin, joints already lost) -> the kind of each actuated joint's fallback
CASES = [
    ("11100-00100", MARGIN, (), {j: FallbackKind.SWITCH for j in (0, 1, 2, 7)}),
    ("10100-10001", MARGIN, (), {j: FallbackKind.SWITCH for j in (0, 2, 5, 9)}),
    ("11100-10100", MARGIN, (), {j: FallbackKind.REDISTRIBUTE for j in (0, 1, 2, 5, 7)}),  # k = 5 > m = 4
    ("11100-00100", 0.99, (), {j: FallbackKind.FATAL for j in (0, 1, 2, 7)}),  # no scheme that far from singular
    # only joint 7 left on the left arm: losing it, or joint 0 (every such scheme needs joint 0 or 5),
    # leaves no admissible cooperative scheme at all
    ("11100-00100", MARGIN, (5, 6, 8, 9), {0: FallbackKind.FATAL, 1: FallbackKind.SWITCH, 7: FallbackKind.FATAL}),
]


@pytest.mark.parametrize("mask, margin, avoid, kinds", CASES)
def test_the_table_of_cases(setup, mask, margin, avoid, kinds):
    current = parse_actuated(mask)
    current = current.as_scheme() if current.k == 4 else current
    table = setup.table(current, margin, avoid)
    assert table.current == current and [e.lost for e in table.entries] == list(current.joints)
    for joint, kind in kinds.items():
        entry = table.for_joint(joint)
        assert entry.kind == kind, entry.message
        name = setup.config.joint_names[joint]
        if kind == FallbackKind.FATAL:
            assert (
                entry.scheme is None
                and entry.message.startswith(f"fatal: {name} lost")
                and "hold what it can" in entry.message
            )
            assert entry.best_effort is None or joint not in entry.best_effort.joints
        else:
            assert joint not in entry.scheme.joints and not set(avoid) & set(entry.scheme.joints)
            assert entry.prediction.feasible(margin) and name in entry.message
        if kind == FallbackKind.REDISTRIBUTE:
            assert entry.scheme == remainder(current, joint)
    assert table.for_joint(4) is None  # a joint not actuated now has no fallback
    assert table.fatal == [j for j, k in kinds.items() if k == FallbackKind.FATAL]


def test_a_fatal_loss_says_whether_any_scheme_avoids_the_joint(setup):
    table = setup.table(parse_mask("11100-00100"), MARGIN, (5, 6, 8, 9))
    assert "no admissible scheme avoids it" in table.for_joint(7).message
    assert table.for_joint(7).best_effort is None
    far = setup.table(parse_mask("11100-00100"), 0.99).for_joint(0)
    assert "keeps the margin 0.99" in far.message and far.best_effort is not None


def test_a_weak_motor_elsewhere_changes_the_choice_through_the_peaks(setup):
    peak = np.array(setup.config.peak_torque, float)
    first = setup.table(parse_mask("11100-00100")).for_joint(1).scheme
    for j in first.joints:
        peak[j] = 1e-3  # every motor of the first choice too weak to hold the object
    second = setup.table(parse_mask("11100-00100"), peak=peak).for_joint(1)
    assert second.scheme != first and (second.scheme is None or second.prediction.torque_ratio <= 1.0)


def test_a_table_needs_a_reference_ahead(setup):
    with pytest.raises(ValueError, match="two reference samples"):
        fallback_table(
            setup.dynamics, parse_mask("11100-00100"), [], set(), setup.reference[:1], MARGIN, setup.config.peak_torque
        )


@settings(max_examples=12)
@given(index=st.integers(0, 200), margin=st.floats(0.0, 0.3))
def test_a_fallback_avoids_the_lost_joint_is_admissible_and_the_argmin(setup, index, margin):
    census = setup.census
    current = census.cooperative[index % len(census.cooperative)]
    table = setup.table(current, margin)
    for entry in table.entries:
        lost = entry.lost
        without = [
            s
            for s in census.cooperative
            if lost not in s.joints and s != current and is_admissible(s, census.admissible)
        ]
        feasible = [s for s in without if setup.predicted(s).feasible(margin)]
        if entry.kind == FallbackKind.FATAL:
            assert not feasible and entry.scheme is None
            continue
        scheme = entry.scheme
        assert lost not in scheme.joints and scheme != current
        assert isinstance(scheme, Scheme | ActuatedSet) and is_admissible(scheme, census.admissible)
        assert entry.prediction.feasible(margin)
        assert entry.prediction.eta == min(setup.predicted(s).eta for s in feasible)
