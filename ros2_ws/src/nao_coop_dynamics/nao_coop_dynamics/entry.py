"""Console-script entry points that import the node only when called, so that a SIGINT
arriving while the heavy modules load (numpy, Pinocchio, rclpy) is a clean exit too."""
from __future__ import annotations

import importlib


def _run(module: str) -> int:
    try:
        main = importlib.import_module(f"nao_coop_dynamics.{module}").main
    except KeyboardInterrupt:
        return 0
    return main()


def controller() -> int:
    return _run("controller_node")


def scheme_manager() -> int:
    return _run("scheme_manager_node")


def sim_driver() -> int:
    return _run("sim_driver_node")


def recorder() -> int:
    return _run("recorder_node")


def replay() -> int:
    return _run("replay_node")
