"""The compiled closure against its Python reference along a 200-sample trajectory.

What it measures: the speed-up of the compiled closure (ClosureKernel.solve_path, the whole
path in one call) over the Python reference (ClosedChain.solve_positions, one call per
sample), both warm-started by linear extrapolation of the last two solutions, and the Newton
iterations per sample of each. The closure's figure against a floor (the goal of <= 4x) is
bench_kernel.py's "closure per sample ... in a path": this benchmark has no floor of its own.

    python bench/bench_closure.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from common import timed, write

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.closure.sampling import nearby_closed_configuration, random_grasp
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.schemes import parse_mask

SAMPLES = 200


def main() -> None:
    config = load_robot_config()
    rng = np.random.default_rng(0)
    scheme = parse_mask("10100-10001")
    q0 = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    model = with_grasp(build_model(config), q0, None)
    chain = ClosedChain(model)
    end = nearby_closed_configuration(chain, scheme, q0, rng, 0.4)
    act = list(scheme.actuated)
    s = np.linspace(0.0, 1.0, SAMPLES)
    r = 10 * s**3 - 15 * s**4 + 6 * s**5  # the quintic of Appendix C
    path = q0[act] + r[:, None] * (end.q[act] - q0[act])

    per_sample, iterations = [], []
    for _ in range(5):
        previous = current = q0.copy()
        for q_act in path:
            warm = 2.0 * current - previous  # linear extrapolation of the last two solutions
            start = time.perf_counter()
            result = chain.solve_positions(scheme, q_act, warm)
            per_sample.append(time.perf_counter() - start)
            assert result.ok, result.status
            iterations.append(result.iterations)
            previous, current = current, result.q

    kernel = ClosureKernel(model)
    dt = 1.0 / (SAMPLES - 1)
    solved = kernel.solve_path(scheme, path, q0, dt)
    assert solved.ok
    kernel_times = []
    for _ in range(20):
        kernel_times += [t / SAMPLES for t in timed(lambda: kernel.solve_path(scheme, path, q0, dt), 5)]
    median_us = statistics.median(per_sample) * 1e6
    kernel_us = statistics.median(kernel_times) * 1e6
    result = {
        "samples": SAMPLES,
        "repeats": 5,
        "kernel_us_per_sample": kernel_us,
        "kernel_mean_iterations": float(solved.iterations.mean()),
        "python_us_per_sample": median_us,
        "median_iterations": statistics.median(iterations),
        "mean_iterations": statistics.mean(iterations),
        "speedup_over_python": median_us / kernel_us,
    }
    print(
        f"closure along a path: compiled {kernel_us:.2f} us/sample ({result['kernel_mean_iterations']:.2f} Newton "
        f"iterations), Python reference {median_us:.1f} us/sample ({result['mean_iterations']:.2f}): "
        f"{result['speedup_over_python']:.0f}x faster (the figure against a floor: bench_kernel.py)"
    )
    print(f"wrote {write('closure', result)}")


if __name__ == "__main__":
    main()
