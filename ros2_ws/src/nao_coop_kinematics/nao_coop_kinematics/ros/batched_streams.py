"""Streams taken in batches: for nodes off the control path, one wake-up per period instead of
one per message.

Every joint_states wakes each of its subscribers' executors at once, on the same cores as the
driver and the controller. A node that only watches (the recorder, the scene node, the scheme
manager) does not need its messages the moment they arrive: its subscriptions live on a
second node of the process that no executor spins, so that Fast DDS keeps their samples in the
reader's history (on its own threads, no Python), and the watching node takes them all at
once when it calls :meth:`BatchedStreams.take_all`, from a timer of its own (``batch_period``).
A stream that needs only its newest message is taken serialized and only that one is
deserialized. Not batched, the streams are subscribed on the node itself, a callback per message.

Nothing is lost as long as a reader's QoS depth holds a batch; the recorder takes each message's
reception time from DDS, so a batch does not move its log time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message


@dataclass
class _Stream:
    subscription: Any
    msg_type: Any
    callback: Callable
    latest_only: bool
    deserialize: bool  # taken serialized for a caller who wants the message
    with_info: bool


class BatchedStreams:
    """Subscriptions of ``node`` whose messages are taken in batches.

    Args:
        node: the watching node; the batches are taken on its executor.
        batched: take the messages in batches (:meth:`take_all`); False for a callback per message.
        report: ``report(kind, line)`` when a message cannot be taken or read (it is skipped).
    """

    def __init__(self, node: Node, batched: bool, report: Callable[[str, str], None]):
        self.node, self.report = node, report
        self.streams: list[_Stream] = []
        self.holder: Node | None = None
        if batched:
            # no executor spins this node: its readers only fill their histories
            # not the command line's arguments: a `__node:=` remap would give it the watching
            # node's name, `use_sim_time` a /clock reader; its topics come resolved
            self.holder = Node(
                f"{node.get_name()}_streams",
                namespace=node.get_namespace(),
                context=node.context,
                start_parameter_services=False,
                enable_rosout=False,
                use_global_arguments=False,
            )

    @property
    def batched(self) -> bool:
        return self.holder is not None

    def subscribe(
        self,
        msg_type: Any,
        topic: str,
        callback: Callable,
        qos: QoSProfile,
        *,
        raw: bool = False,
        latest_only: bool = False,
        with_info: bool = False,
    ) -> None:
        """Subscribe ``callback`` to ``topic`` (resolved by the watching node: its remappings hold).

        Args:
            msg_type: the message class.
            topic: the topic name, relative to the watching node.
            callback: called with each message (its bytes when ``raw``), and when ``with_info``
                with its MessageInfo as a second argument (``received_timestamp``: when DDS
                received it, ns of system time), or None when not batched (the message has just
                arrived).
            qos: the reader's QoS; its depth must hold a batch.
            raw: pass the serialized bytes.
            latest_only: of a batch, only the newest message reaches the callback.
            with_info: pass the MessageInfo too.
        """
        if self.holder is None:
            # no MessageInfo: the EventsExecutor of rclpy 7.1.6 fails on a callback that takes one
            # (SystemError), and rclpy tells the two kinds apart by the callback's signature
            plain = (lambda msg: callback(msg, None)) if with_info else (lambda msg: callback(msg))
            self.node.create_subscription(msg_type, topic, plain, qos, raw=raw)
            return
        full = self.node.resolve_topic_name(topic)
        serialized = raw or latest_only
        subscription = self.holder.create_subscription(msg_type, full, callback, qos, raw=serialized)
        self.streams.append(_Stream(subscription, msg_type, callback, latest_only, serialized and not raw, with_info))

    def take_all(self) -> None:
        """Every message waiting in every stream, in order per stream (nothing when per message)."""
        for stream in self.streams:
            last = None
            for taken in self._taken(stream):
                if stream.latest_only:
                    last = taken
                else:
                    self._deliver(stream, taken)
            if last is not None:
                self._deliver(stream, last)

    def _taken(self, stream: _Stream):
        subscription = stream.subscription
        while True:
            try:
                with subscription.handle:
                    taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
            except Exception as error:  # noqa: BLE001 - one failed take is reported, never raised
                # the rest of this stream waits for the next batch: a take that keeps failing
                # (a destroyed reader) must not spin here
                self.report(f"{subscription.topic_name.lstrip('/')}/take", f"a message could not be taken: {error}")
                return
            if taken is None:
                return
            yield taken

    def _deliver(self, stream: _Stream, taken: tuple) -> None:
        msg = taken[0]
        if stream.deserialize:
            try:
                msg = deserialize_message(msg, stream.msg_type)
            except Exception as error:  # noqa: BLE001 - a malformed sample is reported, never raised
                self.report(f"{stream.subscription.topic_name.lstrip('/')}/malformed", f"message ignored: {error}")
                return
        if stream.with_info:
            stream.callback(msg, taken[1])
        else:
            stream.callback(msg)

    def close(self) -> None:
        """Destroy the holding node (the watching node's close calls this)."""
        if self.holder is not None:
            self.holder.destroy_node()
            self.holder = None
