"""The scene node's cost per publish, both ways in one run (issue 26: the scene node used 12 %
of a core at 30 Hz). The suite's scene at the grasp (22 markers): the markers themselves
(viz/scene.py: forward kinematics and the marker descriptions), then either the Python messages
serialized by rclpy (scene_markers.marker_array + serialize_message, what the node did) or the
bytes written directly (ros/marker_cdr.py, what it does). Medians of REPEAT rounds of CALLS
calls each; the ratio is against the old path in the same run.

    python bench/bench_scene.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from common import write

REPEAT, CALLS, RATE = 7, 200, 30.0  # the scene node's default rate [Hz]


def per_call(function) -> float:
    rounds = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        for _ in range(CALLS):
            function()
        rounds.append((time.perf_counter() - start) / CALLS)
    return statistics.median(rounds)


def main() -> int:
    from builtin_interfaces.msg import Time
    from rclpy.serialization import serialize_message

    from nao_coop_kinematics.model.config_io import load_robot_config
    from nao_coop_kinematics.model.model import build_model
    from nao_coop_kinematics.model.object_box import grasped_box
    from nao_coop_kinematics.ros.marker_cdr import marker_array_cdr
    from nao_coop_kinematics.ros.scene_markers import marker_array
    from nao_coop_kinematics.schemes import parse_mask
    from nao_coop_kinematics.viz.scene import Scene, SceneInputs

    config = load_robot_config()
    model = build_model(config)
    q = config.from_nao(np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]))
    scene = Scene(config, model, grasped_box(model, q, [0.1, 0.05, 0.05], 0.2))
    inputs = SceneInputs(q=q, scheme=parse_mask("11100-00100"), paper_number=4, eta=1.5, tracking_error=1e-3, sigma=0.3)
    markers = scene.markers(inputs)
    stamp = Time(sec=1, nanosec=2)
    result = {
        "markers": len(markers),
        "markers_ms": 1e3 * per_call(lambda: scene.markers(inputs)),
        "messages_and_serialize_ms": 1e3 * per_call(lambda: serialize_message(marker_array(markers, stamp))),
        "direct_cdr_ms": 1e3 * per_call(lambda: marker_array_cdr(markers, 1, 2)),
    }
    result["ratio"] = result["direct_cdr_ms"] / result["messages_and_serialize_ms"]
    for path in ("messages_and_serialize", "direct_cdr"):
        publish = result["markers_ms"] + result[f"{path}_ms"]
        # CPU per 10 ms control cycle at the scene's rate (the unit)
        result[f"{path}_per_cycle_ms"] = publish * RATE / 100.0
    for key, value in result.items():
        print(f"{key}: {value:.4g}" if isinstance(value, float) else f"{key}: {value}")
    print(f"wrote {write('scene', result)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
