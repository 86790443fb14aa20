"""The scheme census: wall time for all 210 schemes (default 100 random closed
configurations, as `nao-coop schemes` uses). Goal: under 10 s."""

from __future__ import annotations

import time

from common import write

from nao_coop_kinematics.analysis.census import census, sample_closed_configurations
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.schemes import all_schemes

SAMPLES = 100


def main() -> None:
    start = time.perf_counter()
    config = load_robot_config()
    model = build_model(config)
    configurations = sample_closed_configurations(model, config.lower_mdh, config.upper_mdh, SAMPLES, seed=0)
    verdicts = census(configurations, all_schemes())
    wall = time.perf_counter() - start
    admissible = [v for v in verdicts if v.admissible]
    result = {
        "schemes": len(verdicts),
        "samples": SAMPLES,
        "wall_s": wall,
        "goal_s": 10.0,
        "admissible": len(admissible),
        "inadmissible": len(verdicts) - len(admissible),
        "smallest_max_min_sigma_admissible": min(v.max_min_sigma_wrench for v in admissible),
        "largest_max_min_sigma_inadmissible": max(v.max_min_sigma_wrench for v in verdicts if not v.admissible),
    }
    print(
        f"census: {len(verdicts)} schemes x {SAMPLES} configurations in {wall:.2f} s (goal < 10 s); "
        f"{result['admissible']} admissible; separation: admissible schemes reach a smallest singular value "
        f"of at least {result['smallest_max_min_sigma_admissible']:.2e}, inadmissible ones at most "
        f"{result['largest_max_min_sigma_inadmissible']:.2e}"
    )
    print(f"wrote {write('census', result)}")


if __name__ == "__main__":
    main()
