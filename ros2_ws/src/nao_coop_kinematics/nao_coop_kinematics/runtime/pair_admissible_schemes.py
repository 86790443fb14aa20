"""A described pair's census (analysis/pair_census.py) as the scheme manager uses it: the admissible
schemes, the cooperative ones, why an inadmissible one is, and the rows of ``list_schemes``;
the interface of runtime/admissible_schemes.py (NAO's), over the robot's own joint sets
(runtime/suite_robot.DescribedJointSet). Pure: the census is passed in.

No mirror symmetry is assumed, even for a pair of two equal arms: whether the arms are mirror
images, and which joint of one mirrors which of the other, is not in a description yet. So
``distinct`` lists every scheme, as all of them does; a row's ``mirror_mask`` is empty and
``self_symmetric`` false; ``paper_number`` is 0 (Table 2 is NAO's).
"""

from __future__ import annotations

from collections.abc import Iterable

from nao_coop_kinematics.analysis.pair_census import PairCensus
from nao_coop_kinematics.runtime.admissible_schemes import SchemeRow


class PairAdmissibleSchemes:
    """The census of ``robot``, its verdicts by joint set.

    Args:
        robot: the described robot (runtime/suite_robot.DescribedRobot: ``joint_set``, ``n_first``).
        census: its census (pair_census(robot.pair)).
    """

    def __init__(self, robot, census: PairCensus):
        self.n_first = robot.n_first
        self.verdicts = {robot.joint_set(v.actuated): v for v in census.verdicts}
        self.schemes = list(self.verdicts)  # C(N, m), lexicographic (the census' order)
        self.admissible = {s for s, v in self.verdicts.items() if v.admissible}
        self.cooperative = sorted(s for s in self.admissible if self.is_cooperative(s))

    def is_cooperative(self, scheme) -> bool:
        """Both arms carry a motor of ``scheme``."""
        return any(j < self.n_first for j in scheme.joints) and any(j >= self.n_first for j in scheme.joints)

    def reason(self, scheme) -> str:
        """Why ``scheme`` is inadmissible (the motion it leaves free); empty when it is admissible
        or not a scheme of the census (another number of motors)."""
        verdict = self.verdicts.get(scheme)
        return verdict.reason if verdict is not None else ""

    def listed(self, table: None, distinct: bool) -> list:
        """The schemes ``list_schemes`` answers about: every one, ``distinct`` or not (no mirror
        symmetry is assumed: the module docstring); ``table`` is NAO's, None here."""
        del table, distinct
        return self.schemes

    def rows(self, table: None, schemes: Iterable, admissible_only: bool) -> list[SchemeRow]:
        """The ListSchemes answer over ``schemes``, in their order (paper_number 0, no mirror).

        Args:
            table: NAO's Table 2 in AdmissibleSchemes.rows; None here (unused).
            schemes: the joint sets asked about (of :attr:`schemes`).
            admissible_only: leave the inadmissible ones out.
        """
        del table
        rows = []
        for scheme in schemes:
            verdict = self.verdicts[scheme]
            if admissible_only and not verdict.admissible:
                continue
            cooperative = self.is_cooperative(scheme)
            rows.append(SchemeRow(scheme.mask, 0, "", False, verdict.admissible, verdict.reason, cooperative))
        return rows
