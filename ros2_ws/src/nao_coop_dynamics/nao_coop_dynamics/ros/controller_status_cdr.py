"""nao_coop_msgs/ControllerStatus written straight into its CDR bytes for the steady cycle: the
controller's status at every cycle, which is almost always the same message but for its stamp,
scheme sequence, eta and tracking error. rclpy lays that message out once; each cycle of that
shape writes the four in place, so that the publish sends bytes and no Python message is
converted (rclpy's publish of the message costs about twice the publish of its bytes).

Any other status (saturated, stale, with a message, from a redundant cycle) is published as the
message, the normal way. The four fields' places are found in rclpy's own bytes (distinct
values, each found once) and checked by a round trip, so that no CDR offset is typed here.
"""

from __future__ import annotations

import math
import struct

from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message

from nao_coop_dynamics.ros.joint_state_cdr import STAMP
from nao_coop_msgs.msg import ControllerStatus

DOUBLE = struct.Struct("<d")
UINT = struct.Struct("<I")
NAN6 = [math.nan] * 6


class SteadyStatusWriter:
    """The CDR bytes of a steady ControllerStatus (not saturated, not stale, no message, the
    given ``qp_status`` and NaN internal wrenches), for :meth:`Publisher.publish`.

    Args:
        qp_status: the distribution's status of a steady cycle (the 4-motor cycle's "not_used").
    """

    def __init__(self, qp_status: str):
        self.qp_status = qp_status
        probe = self._steady(ControllerStatus(stamp=Time(sec=1234567, nanosec=7654321), scheme_sequence=97531))
        probe.eta, probe.tracking_error = 1.2345678901234567e-3, 7.654321098765432e-5
        self.buffer = bytearray(serialize_message(probe))
        self.at_stamp = self._find(STAMP.pack(1234567, 7654321))
        self.at_sequence = self._find(UINT.pack(97531))
        self.at_eta = self._find(DOUBLE.pack(probe.eta))
        self.at_error = self._find(DOUBLE.pack(probe.tracking_error))
        # the layout checked once, by rclpy itself: other values read back in their places
        check = self._steady(ControllerStatus(stamp=Time(sec=-5, nanosec=3), scheme_sequence=11))
        check.eta, check.tracking_error = 2.5, 0.125
        read = deserialize_message(self.write(check), ControllerStatus)
        # NaN is not equal to itself: the wrenches are compared as NaN, the rest as values
        wrenches = (read.internal_wrench, read.internal_wrench_target, read.internal_wrench_missing)
        if not all(math.isnan(v) for w in wrenches for v in w) or not self._same_but_wrenches(read, check):
            raise ValueError("unexpected ControllerStatus layout")

    @staticmethod
    def begin(status: ControllerStatus, stamp: Time, sequence: int) -> None:
        """The (reused) ``status`` made a cycle's: its stamp and scheme sequence, nothing of the
        last cycle's message, stale input or saturation (a field is reset only when set: setters
        check types)."""
        status.stamp, status.scheme_sequence, status.tracking_error = stamp, sequence, 0.0
        if status.message:
            status.message = ""
        if status.stale_input:
            status.stale_input = False
        if status.saturated:
            status.saturated, status.saturated_joints = False, []

    def fill_redundant(self, status: ControllerStatus, out) -> None:
        """A cycle's internal wrench and distribution status onto the (reused) ``status``: NaN and
        the steady ``qp_status`` for a cycle that has none (the compiled 4-motor one)."""
        qp_status = getattr(out, "qp_status", self.qp_status)
        if qp_status == self.qp_status:
            # reset only after a redundant cycle (an array setter costs microseconds)
            if status.qp_status != self.qp_status:
                status.internal_wrench = status.internal_wrench_target = status.internal_wrench_missing = NAN6
                status.qp_status = self.qp_status
            return
        status.qp_status = qp_status
        status.internal_wrench = out.internal.tolist()
        status.internal_wrench_target = out.target.tolist()
        status.internal_wrench_missing = out.missing.tolist()

    @staticmethod
    def _same_but_wrenches(a: ControllerStatus, b: ControllerStatus) -> bool:
        names = [n for n in ControllerStatus.get_fields_and_field_types() if not n.startswith("internal_wrench")]
        return all(getattr(a, n) == getattr(b, n) for n in names)

    def _steady(self, status: ControllerStatus) -> ControllerStatus:
        status.qp_status = self.qp_status
        status.internal_wrench = status.internal_wrench_target = status.internal_wrench_missing = NAN6
        return status

    def _find(self, value: bytes) -> int:
        at = self.buffer.find(value)
        if at < 0 or self.buffer.find(value, at + 1) >= 0:
            raise ValueError("unexpected ControllerStatus layout")
        return at

    def steady(self, status: ControllerStatus) -> bool:
        """Whether ``status`` has the steady shape, but for its internal wrenches, which the
        caller keeps NaN whenever ``qp_status`` is the steady one (they are not compared here:
        an array's getter costs microseconds)."""
        return (
            not status.saturated
            and not status.stale_input
            and not status.message
            and status.qp_status == self.qp_status
            and not status.saturated_joints
        )

    def write(self, status: ControllerStatus) -> bytes:
        """The bytes of a steady ``status`` (:meth:`steady`).

        Args:
            status: its stamp, scheme sequence, eta and tracking error are written.

        Returns:
            What rclpy deserializes into that ControllerStatus.
        """
        stamp = status.stamp
        STAMP.pack_into(self.buffer, self.at_stamp, stamp.sec, stamp.nanosec)
        UINT.pack_into(self.buffer, self.at_sequence, status.scheme_sequence)
        DOUBLE.pack_into(self.buffer, self.at_eta, status.eta)
        DOUBLE.pack_into(self.buffer, self.at_error, status.tracking_error)
        return bytes(self.buffer)
