"""The census of the 210 schemes (Section 4): counts, reasons, mirror symmetry."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_kinematics.analysis.census import census
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import SchemeTable, all_schemes, parse_mask


@pytest.fixture(scope="module")
def verdicts(config, model):
    rng = np.random.default_rng(0)
    samples = []
    for _ in range(30):
        q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
        samples.append((ClosedChain(with_grasp(model, q, None)), q))
    return {v.scheme: v for v in census(samples, all_schemes())}


def test_census_counts_of_section_4(verdicts):
    table = SchemeTable(load_table2())
    admissible = [s for s, v in verdicts.items() if v.admissible]
    distinct = table.distinct()
    distinct_admissible = [s for s in distinct if verdicts[s].admissible]
    assert len(verdicts) == 210 and len(distinct) == 110
    assert len(admissible) == 139
    assert len(distinct_admissible) == 71
    assert sum(s.cooperative for s in distinct_admissible) == 67
    one_arm = sorted(table.number(s) for s in distinct_admissible if not s.cooperative)
    assert one_arm == [1, 7, 13, 34]  # the paper also lists 77, which is inadmissible


def test_inadmissible_reasons(verdicts):
    reasons = {v.reason for v in verdicts.values() if not v.admissible}
    assert reasons == {"free rotation about A1A2", "free rotation about B1B2"}
    assert verdicts[parse_mask("11000-11000")].reason == "free rotation about B1B2"
    for scheme, verdict in verdicts.items():
        if not verdict.admissible and scheme != parse_mask("11000-11000"):
            assert 0 not in scheme.actuated and 5 not in scheme.actuated  # neither joint 1 nor 6
            assert verdict.reason == "free rotation about A1A2"


def test_mirror_schemes_have_the_same_verdict(verdicts):
    for scheme, verdict in verdicts.items():
        assert verdicts[scheme.mirror()].admissible == verdict.admissible


def test_admissible_schemes_are_far_from_degenerate_somewhere(verdicts):
    for verdict in verdicts.values():
        if verdict.admissible:
            assert verdict.max_min_sigma_wrench > 1e-3 and verdict.max_min_sigma_dep > 1e-3
        else:
            assert verdict.max_min_sigma_wrench < 1e-9 and verdict.max_min_sigma_dep < 1e-9
