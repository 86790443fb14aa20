"""``nao-coop set-scheme S``: call ``scheme_manager/set_scheme`` and print the answer."""

from __future__ import annotations

import os
import time

STRICTNESS = {"default": "STRICTNESS_DEFAULT", "best-effort": "BEST_EFFORT", "strict": "STRICT"}  # SetScheme.srv
SERVICE = "scheme_manager/set_scheme"


def scheme_label(paper_number: int, mask: str) -> str:
    """ "no. 41 10100-10001", or for a redundant scheme (Table 2 numbers none) "10110-10001 (5 motors)"."""
    return f"no. {paper_number} {mask}" if paper_number else f"{mask} ({mask.count('1')} motors)"


def describe(response) -> str:
    """One line from a SetScheme response."""
    active = response.active
    scheme = f"{scheme_label(active.paper_number, active.mask)} (sequence {active.sequence})" if active.mask else "none"
    head = "ok" if response.ok else "refused"
    return f"{head}: active scheme {scheme}" + (f"; {response.message}" if response.message else "")


def call(
    scheme: str, strictness: str, asap: bool, timeout: float, switch_timeout: float, service: str = SERVICE
) -> tuple[int, str, bool]:
    """Call the service once.

    Args:
        scheme: a mask, a Table 2 number or joint names (checked by the scheme manager).
        strictness: a key of STRICTNESS.
        asap: switch at the next cycle rather than at rest.
        timeout: how long to wait for the service to appear [s].
        switch_timeout: how long the manager may wait for the driver (0: its default) [s].
        service: the service name (relative names follow the node's namespace).

    Returns:
        (exit code, line, answered): 0 switched, 1 refused or no service within ``timeout``;
        ``answered``: the line is the service's answer.
    """
    import rclpy
    from rclpy.node import Node

    from nao_coop_msgs.srv import SetScheme

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = Node(f"nao_coop_set_scheme_{os.getpid()}", context=context)
        client = node.create_client(SetScheme, service)
        if not client.wait_for_service(timeout_sec=timeout):
            return 1, f"no service {service} within {timeout:g} s (is the scheme_manager running?)", False
        request = SetScheme.Request(
            scheme=scheme, strictness=getattr(SetScheme.Request, STRICTNESS[strictness]), activate_asap=asap
        )
        request.timeout.sec = int(switch_timeout)
        request.timeout.nanosec = int(round((switch_timeout - int(switch_timeout)) * 1e9))
        future = client.call_async(request)
        from rclpy.executors import SingleThreadedExecutor

        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        # the manager may wait for the driver up to its own switch timeout: give it that and more
        deadline = time.monotonic() + timeout + max(switch_timeout, 10.0)
        while not future.done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        if not future.done():
            return 1, f"no answer from {service} in time", False
        response = future.result()
        return (0 if response.ok else 1), describe(response), True
    finally:
        rclpy.try_shutdown(context=context)
