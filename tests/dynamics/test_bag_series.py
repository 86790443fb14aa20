"""A run's series from its decoded messages (bags/series.py), on messages made here (the
committed sample's: tests/dynamics/test_run_series.py): each stamp once, times from the first
joint_states, arrays in the given name order, scheme segments back to back over the run."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sensor_msgs.msg import JointState

from nao_coop_dynamics.bags.series import run_series
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus, KinematicsStatus

NAMES = ["j0", "j1", "j2"]


def stamped(msg, t: float, header: bool = True):
    stamp = msg.header.stamp if header else msg.stamp
    stamp.sec, stamp.nanosec = int(t), int(round((t - int(t)) * 1e9))
    return msg


def joint_state(t: float, order=(0, 1, 2), effort=True):
    position = [10 * t + j for j in order]
    msg = JointState(name=[NAMES[j] for j in order], position=position, velocity=[0.0] * 3)
    if effort:
        msg.effort = [-p for p in position]
    return stamped(msg, t)


@settings(max_examples=50)
@given(
    stamps=st.lists(st.integers(0, 10_000), min_size=1, max_size=30),
    orders=st.lists(st.permutations(range(3)), min_size=30, max_size=30),
    namespace=st.sampled_from(["/", "/robot/"]),
)
def test_each_stamp_once_in_time_order_from_the_first(stamps, orders, namespace):
    times = [100.0 + s * 0.01 for s in stamps]  # repeated and out of order, as a lock-step driver may offer them
    messages = [(f"{namespace}joint_states", k, joint_state(t, orders[k])) for k, t in enumerate(times)]
    series = run_series(messages, NAMES)
    unique = sorted(set(times))
    assert series.t[0] == 0.0 and np.all(np.diff(series.t) > 0) and len(series.t) == len(unique)
    assert series.t == pytest.approx(np.array(unique) - unique[0], abs=1e-8)
    # whatever the name order of each message, the columns are NAMES'
    expected = np.array([[10 * t + j for j in range(3)] for t in unique])
    assert series.q == pytest.approx(expected, abs=1e-6) and series.tau == pytest.approx(-expected, abs=1e-6)


def test_every_stream_and_the_segments():
    messages = [("/joint_states", 0, joint_state(10.0 + 0.1 * k, effort=k != 2)) for k in range(11)]
    messages += [
        ("/reference", 0, stamped(ClosedChainState(name=NAMES[::-1], position=[3.0, 2.0, 1.0]), 10.5, header=False)),
        ("/controller/status", 0, stamped(ControllerStatus(eta=2.0, tracking_error=1e-3), 10.6, header=False)),
        (
            "/controller/status",
            0,
            stamped(ControllerStatus(eta=1.0, tracking_error=5.0, stale_input=True), 10.2, False),
        ),
        ("/kinematics/status", 0, stamped(KinematicsStatus(min_singular_value=0.3), 10.4, header=False)),
        # applied twice (a latched message seen again), announced out of order
        (
            "/sim_driver/applied_scheme",
            0,
            stamped(ActuationScheme(mask="10100-10001", paper_number=41, sequence=1), 10.3, False),
        ),
        (
            "/sim_driver/applied_scheme",
            0,
            stamped(ActuationScheme(mask="11100-00100", paper_number=4, sequence=0), 9.0, False),
        ),
        (
            "/sim_driver/applied_scheme",
            0,
            stamped(ActuationScheme(mask="10100-10001", paper_number=41, sequence=1), 10.3, False),
        ),
        # the manager's announcements: not used while the driver's applied ones are there
        ("/actuation_scheme", 0, stamped(ActuationScheme(mask="11110-00000", paper_number=1, sequence=7), 10.0, False)),
    ]
    series = run_series(messages, NAMES)
    assert series.t[-1] == pytest.approx(1.0) and all(math.isnan(v) for v in series.tau[2])
    assert series.ref_t == pytest.approx([0.5]) and series.ref_q.tolist() == [[1.0, 2.0, 3.0]]
    assert series.status_t == pytest.approx([0.2, 0.6]) and series.eta.tolist() == [1.0, 2.0]
    assert math.isnan(series.tracking_error[0]) and series.tracking_error[1] == 1e-3  # stale: no error
    assert series.sigma_t == pytest.approx([0.4]) and series.sigma.tolist() == [0.3]
    assert [(s.mask, s.sequence) for s in series.segments] == [("11100-00100", 0), ("10100-10001", 1)]
    # the first applied before the run starts: from 0; the last to the run's end
    assert series.segments[0].start == 0.0 and series.segments[0].end == pytest.approx(0.3)
    assert series.segments[1].start == pytest.approx(0.3) and series.segments[1].end == pytest.approx(1.0)


def test_without_the_driver_s_schemes_the_announced_ones_are_the_segments():
    messages = [("/joint_states", 0, joint_state(float(k))) for k in range(3)]
    messages.append(("/actuation_scheme", 0, stamped(ActuationScheme(mask="11100-00100", sequence=0), 0.0, False)))
    (segment,) = run_series(messages, NAMES).segments
    assert (segment.mask, segment.start, segment.end) == ("11100-00100", 0.0, 2.0)


def test_a_run_without_joint_states_or_with_bad_names_is_refused():
    with pytest.raises(ValueError, match="the bag has no joint_states"):
        run_series([("/reference", 0, ClosedChainState())], NAMES)
    bad = JointState(name=["j0", "j1", "nope"], position=[0.0] * 3)
    with pytest.raises(ValueError, match=r"unknown joint names \['nope'\]"):
        run_series([("/joint_states", 0, bad)], NAMES)
