"""A described pair's census (analysis/pair_census.py) as the scheme manager uses it: the admissible
schemes, the cooperative ones, why an inadmissible one is, and the rows of ``list_schemes``;
the interface of runtime/admissible_schemes.py (NAO's), over the robot's own joint sets
(runtime/suite_robot.DescribedJointSet). Pure: the census is passed in.

Where the arms are each other's image (analysis/pair_mirror.py, found from the model: two
SO-101s, Baxter, NAO's URDF...), a scheme's image is the same joints of the other arm:
``distinct`` lists one scheme per image pair (the first of the two in the census' order), and a
row says its ``mirror_mask`` and whether it is ``self_symmetric``. Where they are not (Talos),
``distinct`` lists every scheme, as all of them does, with an empty ``mirror_mask``.
``paper_number`` is 0 (Table 2 is NAO's).
"""

from __future__ import annotations

from collections.abc import Iterable

from nao_coop_kinematics.analysis.pair_census import PairCensus
from nao_coop_kinematics.analysis.pair_mirror import PairMirror
from nao_coop_kinematics.runtime.admissible_schemes import SchemeRow


class PairAdmissibleSchemes:
    """The census of ``robot``, its verdicts by joint set.

    Args:
        robot: the described robot (runtime/suite_robot.DescribedRobot: ``joint_set``, ``n_first``).
        census: its census (pair_census(robot.pair)).
        mirror: the arms' symmetry (analysis/pair_mirror.pair_mirror), None where there is none.
    """

    def __init__(self, robot, census: PairCensus, mirror: PairMirror | None = None):
        self.n_first, self.mirror = robot.n_first, mirror
        self.verdicts = {robot.joint_set(v.actuated): v for v in census.verdicts}
        # each scheme's image (None without a symmetry)
        self.images = {s: robot.joint_set(mirror.scheme(s.joints)) for s in self.verdicts} if mirror else {}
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
        """The schemes ``list_schemes`` answers about: every one, or with ``distinct`` one per
        image pair where the arms are images (the module docstring); ``table`` is NAO's, None here."""
        del table
        if not distinct or self.mirror is None:
            return self.schemes
        seen, out = set(), []
        for scheme in self.schemes:
            if scheme not in seen:
                out.append(scheme)
                seen.update((scheme, self.images[scheme]))
        return out

    def rows(self, table: None, schemes: Iterable, admissible_only: bool) -> list[SchemeRow]:
        """The ListSchemes answer over ``schemes``, in their order (paper_number 0; the image's mask
        where the arms are images).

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
            image = self.images.get(scheme)
            mirror, symmetric = ("", False) if image is None else (image.mask, image == scheme)
            rows.append(SchemeRow(scheme.mask, 0, mirror, symmetric, verdict.admissible, verdict.reason, cooperative))
        return rows
