"""Input freshness counted in cycles (watchdog.py)."""

from __future__ import annotations


def test_watchdog_counts_cycles():
    from nao_coop_kinematics.runtime.watchdog import Watchdog

    dog = Watchdog(period=0.01, cycles=3)
    assert not dog.stale(5.0)  # nothing received yet: not stale, simply not started
    dog.feed(1.0)
    assert not dog.stale(1.029) and dog.stale(1.0301)
    assert dog.missed_cycles(1.055) == 5
    dog.feed(1.06)
    assert not dog.stale(1.07)
