"""The kinematics commands of ``nao-coop`` (summary, schemes, analyze, singularities, draw)
and the helpers every command shares (:mod:`.support`)."""

from nao_coop_kinematics.cli.support import UsageError

__all__ = ["UsageError"]
