"""The census as the nodes use it: the admissible schemes, the cooperative ones, the rows of
``list_schemes`` and the 4-joint scheme a redundant set is followed under. Pure: the verdicts
(analysis/census.py's admissibility) are passed in."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import NamedTuple

from nao_coop_kinematics.actuation import ActuatedSet, regular_minimal
from nao_coop_kinematics.analysis.census import SchemeVerdict
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.schemes import Scheme, SchemeError, SchemeTable, all_schemes


class SchemeRow(NamedTuple):
    """One scheme as ListSchemes answers it (the fields of nao_coop_msgs/SchemeInfo)."""

    mask: str
    paper_number: int
    mirror_mask: str
    self_symmetric: bool
    admissible: bool
    reason: str
    cooperative: bool


class AdmissibleSchemes:
    """The verdicts of the 210 schemes and the sets drawn from them, computed once.

    Args:
        verdicts: every 4-joint scheme's verdict.
    """

    def __init__(self, verdicts: Mapping[Scheme, SchemeVerdict]):
        self.verdicts = dict(verdicts)
        self.admissible = {s for s, v in self.verdicts.items() if v.admissible}
        self.cooperative = sorted(s for s in self.admissible if s.cooperative)

    def listed(self, table: SchemeTable, distinct: bool) -> list[Scheme]:
        """The schemes ``list_schemes`` answers about: Table 2's 110 (``distinct``) or all 210."""
        return table.distinct() if distinct else all_schemes()

    def rows(self, table: SchemeTable, schemes: Iterable[Scheme], admissible_only: bool) -> list[SchemeRow]:
        """The ListSchemes answer over ``schemes`` (Table 2's distinct ones or all 210), in their order.

        Args:
            table: Table 2 (its numbers).
            schemes: the schemes asked about.
            admissible_only: leave the inadmissible ones out.
        """
        rows = []
        for scheme in schemes:
            verdict = self.verdicts[scheme]
            if admissible_only and not verdict.admissible:
                continue
            rows.append(
                SchemeRow(
                    scheme.mask,
                    table.number(scheme),
                    scheme.mirror().mask,
                    scheme.self_symmetric,
                    verdict.admissible,
                    verdict.reason or "",
                    scheme.cooperative,
                )
            )
        return rows

    def stand_in(self, joint_set: ActuatedSet, sigma: Callable[[Scheme], float]) -> tuple[Scheme, LogLine | None]:
        """A redundant set's 4-joint scheme: the contained admissible one with the largest ``sigma``.

        Returns:
            The scheme, and a warning when the set is inadmissible (the scheme manager never
            announces one): it is followed under its most regular 4-joint scheme all the same,
            whose solves are flagged singular.
        """
        try:
            return regular_minimal(joint_set, self.admissible, sigma), None
        except SchemeError:
            warning = LogLine(
                f"{joint_set} is inadmissible: the passive joints are not valid",
                "actuation_scheme/inadmissible",
                Severity.WARN,
            )
            return regular_minimal(joint_set, joint_set.minimal_schemes(), sigma), warning
