"""Bags recorded before a message gained fields still read (bags/reader.py's Decoder)."""

from __future__ import annotations

import math
import pathlib

from rclpy.serialization import serialize_message

from nao_coop_dynamics.bags.format import message_definition
from nao_coop_dynamics.bags.reader import Decoder, iter_raw, mcap_file, read_messages, verify
from nao_coop_msgs.msg import ControllerStatus

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"
STATUS = "nao_coop_msgs/msg/ControllerStatus"


def test_the_sample_bag_recorded_before_the_internal_wrench_still_reads():
    recorded = next(d for _, t, _, _, d in iter_raw(mcap_file(SAMPLE), with_schema=True) if t == STATUS)
    assert "internal_wrench" not in recorded and "internal_wrench" in message_definition(STATUS)
    assert verify(SAMPLE).counts["/controller/status"] > 0
    statuses = [m for _, _, m in read_messages(SAMPLE, {"/controller/status"})]
    live = [s for s in statuses if not s.stale_input]
    assert live and all(b.eta >= a.eta for a, b in zip(live, live[1:]))  # the recorded values
    assert any(s.tracking_error > 0 for s in live) and all(s.stamp.sec >= 0 for s in statuses)
    assert all(s.qp_status == "" and not any(s.internal_wrench) for s in statuses)  # new fields: defaults


def test_a_message_of_the_installed_definition_decodes_directly_and_an_old_one_by_its_own():
    status = ControllerStatus(eta=2.5, saturated_joints=["LWristYaw"], qp_status="solved", message="x")
    status.internal_wrench = [1.0, 2.0, 3.0, 0.1, 0.2, math.nan]
    decoder = Decoder()
    back = decoder(STATUS, message_definition(STATUS), serialize_message(status))
    assert decoder.current[(STATUS, message_definition(STATUS))] is True
    assert back.qp_status == "solved" and back.saturated_joints == ["LWristYaw"]
    assert list(back.internal_wrench[:5]) == [1.0, 2.0, 3.0, 0.1, 0.2] and math.isnan(back.internal_wrench[5])
    # the same data under a definition with comments changed only: still the direct path
    commented = message_definition(STATUS).replace("# The controller's state", "# edited comment")
    assert decoder(STATUS, commented, serialize_message(status)).eta == 2.5
    assert decoder.current[(STATUS, commented)] is True


def test_replayed_data_is_reencoded_for_the_installed_definition():
    from rclpy.serialization import deserialize_message

    from nao_coop_dynamics.bags.reader import upgraded

    records = [r for r in iter_raw(mcap_file(SAMPLE), with_schema=True) if r[1] == STATUS][:20]
    out = list(upgraded(records))
    assert [r[:3] for r in out] == [r[:3] for r in records]
    decoded = [deserialize_message(data, ControllerStatus) for *_, data in out]
    assert [m.eta for m in decoded] == [m.eta for m in (Decoder()(STATUS, r[4], r[3]) for r in records)]
