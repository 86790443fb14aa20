"""The census: which of the 210 actuation schemes can control the object (Section 4)."""

from collections import Counter

from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model

config = load_robot_config()
# each scheme checked at 30 random closed configurations within NAO's joint ranges
verdicts = admissibility(build_model(config), config.lower_mdh, config.upper_mdh, 30)

admissible = [s for s, v in verdicts.items() if v.admissible]
print(
    f"{len(verdicts)} schemes, {len(admissible)} admissible, "
    f"{sum(s.cooperative for s in admissible)} of them with a motor on each arm"
)
for reason, count in Counter(v.reason for v in verdicts.values() if not v.admissible).most_common():
    print(f"  inadmissible, {reason}: {count}")
