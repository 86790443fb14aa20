"""``nao-coop set-scheme`` (tools/set_scheme.py): one call of the manager's service, the request
as the options say, the answer as one line and an exit code; no service in time is exit 1."""

from __future__ import annotations

import os
import threading

import pytest
import rclpy
from hypothesis import given
from hypothesis import strategies as st
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from nao_coop_dynamics.tools.set_scheme import STRICTNESS, call, describe, scheme_label
from nao_coop_msgs.msg import ActuationScheme
from nao_coop_msgs.srv import SetScheme


@given(st.integers(1, 110), st.sampled_from(["11100-00100", "10100-10001"]))
def test_a_table_2_scheme_is_labelled_by_its_number(number, mask):
    assert scheme_label(number, mask) == f"no. {number} {mask}"


@pytest.mark.parametrize("mask, motors", [("10110-10001", 5), ("11111-11111", 10)])
def test_a_redundant_scheme_is_labelled_by_its_motors(mask, motors):
    assert scheme_label(0, mask) == f"{mask} ({motors} motors)"


def test_the_answer_in_one_line():
    active = ActuationScheme(mask="10100-10001", paper_number=41, sequence=2)
    assert describe(SetScheme.Response(ok=True, active=active)) == "ok: active scheme no. 41 10100-10001 (sequence 2)"
    refused = SetScheme.Response(ok=False, active=active, message="did not apply within 0.3 s")
    assert describe(refused) == "refused: active scheme no. 41 10100-10001 (sequence 2); did not apply within 0.3 s"
    assert describe(SetScheme.Response(ok=False, message="no joint_states yet")) == (
        "refused: active scheme none; no joint_states yet"
    )


class Manager:
    """A stand-in scheme manager: records the request, answers ``ok`` as told."""

    def __init__(self, ok: bool):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node("fake_scheme_manager", context=self.context)
        self.service = f"set_scheme_test_{os.getpid()}/set_scheme"  # apart from any suite of this domain
        self.requests: list = []
        self.ok = ok
        self.node.create_service(SetScheme, self.service, self.answer)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.spin, daemon=True)
        self.thread.start()

    def answer(self, request, response):
        self.requests.append(request)
        response.ok = self.ok
        response.active = ActuationScheme(mask=request.scheme, paper_number=41, sequence=1 if self.ok else 0)
        response.message = "" if self.ok else "did not apply"
        return response

    def spin(self):
        try:
            while self.context.ok():
                self.executor.spin_once(timeout_sec=0.05)
        except Exception:  # the context shut down while spinning
            pass

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        self.thread.join(timeout=5)


@pytest.mark.parametrize("ok", [True, False], ids=["switched", "refused"])
def test_one_call_carries_the_options_and_returns_the_answer(ok):
    manager = Manager(ok)
    try:
        code, line, answered = call("10100-10001", "strict", False, 30.0, 1.25, manager.service)
    finally:
        manager.close()
    (request,) = manager.requests
    assert request.scheme == "10100-10001" and request.strictness == SetScheme.Request.STRICT
    assert not request.activate_asap and (request.timeout.sec, request.timeout.nanosec) == (1, 250_000_000)
    assert answered and code == (0 if ok else 1)
    assert line == (
        "ok: active scheme no. 41 10100-10001 (sequence 1)"
        if ok
        else ("refused: active scheme no. 41 10100-10001 (sequence 0); did not apply")
    )


def test_every_strictness_is_a_constant_of_the_service():
    assert set(STRICTNESS) == {"default", "best-effort", "strict"}
    assert all(isinstance(getattr(SetScheme.Request, name), int) for name in STRICTNESS.values())


def test_no_service_in_time_is_exit_1_and_not_an_answer():
    service = f"absent_{os.getpid()}/set_scheme"
    assert call("41", "default", True, 0.3, 0.0, service) == (
        1,
        f"no service {service} within 0.3 s (is the scheme_manager running?)",
        False,
    )
