"""The kinematics commands of ``nao-coop`` (summary, schemes, analyze, singularities, draw)
and the helpers every command shares (:mod:`.support`)."""

from .support import UsageError

__all__ = ["UsageError"]
