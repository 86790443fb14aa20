"""analysis/pair_singularities.py: the margins are those of N_A and of J_obj N at the worst
configuration found; a threshold of 1 counts every sample near; the serial margin does not
depend on the scheme; an inadmissible scheme is not judged."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.analysis.pair_singularities import pair_singularities
from nao_coop_kinematics.closure.pair_constraint import frame_jacobian, motion_basis, scaled

from .robots import pair


@pytest.mark.parametrize("name", ["so101_pair", "ur5_pair"])
def test_the_worst_margins_are_recomputed_at_their_configurations(name):
    p = pair(name)
    census = pair_census(p)
    found = pair_singularities(p, census, samples=30)
    assert found.samples == 30 and set(found.parallel) == {v.actuated for v in census.admissible}
    data = p.model.createData()
    for actuated, near in list(found.parallel.items())[:: max(1, len(found.parallel) // 10)]:
        basis = motion_basis(p, data, near.worst_q, census.mobility.m)
        assert np.linalg.svd(basis[list(actuated)], compute_uv=False)[-1] == pytest.approx(near.worst_sigma, rel=1e-9)
        assert 0.0 <= near.share <= 1.0
    basis = motion_basis(p, data, found.serial.worst_q, census.mobility.m)
    twists = scaled(frame_jacobian(p, data, p.object_frame) @ basis, p.length_scale)
    assert np.linalg.svd(twists, compute_uv=False)[-1] == pytest.approx(found.serial.worst_sigma, rel=1e-9)


def test_a_threshold_above_every_margin_counts_every_sample():
    p = pair("so101_pair")
    found = pair_singularities(p, pair_census(p), samples=10, threshold=1.0 + 1e-9)
    assert all(near.share == 1.0 for near in found.parallel.values())
