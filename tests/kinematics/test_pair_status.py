"""analysis/pair_status.py: the parallel margin is N_A's, whatever basis of the closed motions is
taken; adding motors never lowers it; the census's inadmissible schemes are parallel
singularities with the census's reason; fewer than m motors are refused."""

from __future__ import annotations

import functools

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.analysis.pair_status import pair_status
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.closure.pair_constraint import constraint_jacobian, scaled

from .robots import pair

ROBOTS = ["so101_pair", "ur5_pair", "baxter", "nao_t14_urdf"]


@functools.cache
def closed(name: str):
    p = closed_initial(pair(name))
    return p, pair_census(p, samples=12)


@settings(max_examples=25, deadline=None)
@given(name=st.sampled_from(ROBOTS), data=st.data())
def test_the_parallel_margin_is_n_a_s_for_any_basis(name, data):
    p, census = closed(name)
    m = census.mobility.m
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    q = rng.uniform(p.lower, p.upper)
    actuated = tuple(sorted(rng.choice(p.n, size=m, replace=False).tolist()))
    status = pair_status(p, q, actuated, m)
    if status.kind == "special":
        return
    # another orthonormal basis of J_c's null space (scipy's, rotated at random): same singular values
    basis = scipy.linalg.null_space(scaled(constraint_jacobian(p, p.model.createData(), q), p.length_scale))
    assert basis.shape == (p.n, m)
    rotation = np.linalg.qr(rng.normal(size=(m, m)))[0]
    sigma = np.linalg.svd((basis @ rotation)[list(actuated)], compute_uv=False)[-1]
    assert status.parallel_margin == pytest.approx(sigma, abs=1e-9)
    # one more motor: the rows of a superset never lower the smallest singular value
    extra = next(j for j in range(p.n) if j not in actuated)
    more = pair_status(p, q, tuple(sorted(actuated + (extra,))), m)
    assert more.parallel_margin >= status.parallel_margin - 1e-12
    assert more.serial_margin == pytest.approx(status.serial_margin, abs=1e-12)  # the chain's, not the scheme's


@pytest.mark.parametrize("name", ["so101_pair", "nao_t14_urdf"])
def test_inadmissible_schemes_are_parallel_singularities_named_as_the_census_names_them(name):
    p, census = closed(name)
    m = census.mobility.m
    bad = [v for v in census.verdicts if not v.admissible]
    assert bad
    for verdict in bad[:: max(1, len(bad) // 5)]:
        status = pair_status(p, p.q_initial, verdict.actuated, m)
        assert status.kind == "parallel singularity" and status.parallel_margin < 1e-9
        assert status.free.startswith(("free ", "self-motion", "2 free", "3 free"))
    good = pair_status(p, p.q_initial, census.admissible[0].actuated, m)
    assert good.dof == m and good.rank_j_c == p.n - m and good.free == ""


def test_the_object_motion_counts_its_freedoms():
    p, census = closed("baxter")
    status = pair_status(p, p.q_initial, tuple(range(p.n)), census.mobility.m)
    assert status.kind == "regular" and status.motion_type == "3T3R"  # two 7-joint arms move a box freely
    p, census = closed("so101_pair")
    assert pair_status(p, p.q_initial, census.admissible[0].actuated, 4).motion_type == "1T3R"


def test_fewer_motors_than_the_mobility_are_refused():
    p, _ = closed("so101_pair")
    with pytest.raises(ValueError, match="at least 4"):
        pair_status(p, p.q_initial, (0, 1, 2), 4)
