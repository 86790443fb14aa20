"""The node's scheduling requests. ``realtime_priority``: SCHED_FIFO for the node's threads,
and memory locked (mlockall), so that neither another process's work nor a page fault delays
a cycle; off by default; an OS that refuses (no CAP_SYS_NICE, an RLIMIT_RTPRIO or
RLIMIT_MEMLOCK of 0) is reported in one line and the node runs on at normal priority.
``niceness``: the opposite, for the nodes off the critical path: a higher nice value, which any
process may take without privileges, so that the scheduler serves the critical path's nodes
first when they wake at the same step."""

from __future__ import annotations

import ctypes
import os

MCL_CURRENT, MCL_FUTURE = 1, 2  # <sys/mman.h> on Linux


def _threads() -> list[int]:
    """The process's thread ids: Linux schedules each thread on its own, the DDS threads that
    deliver the messages too (threads started later inherit from the one that starts them)."""
    return [int(tid) for tid in os.listdir("/proc/self/task")]


def request_realtime(priority: int) -> str:
    """Ask for SCHED_FIFO at ``priority`` (1-99) for the process's threads and lock its memory.

    Args:
        priority: the SCHED_FIFO priority; 0 asks for nothing.

    Returns:
        One line saying what was granted and what the OS refused (empty for 0).
    """
    if priority <= 0:
        return ""
    parts = []
    try:
        threads = _threads()
        for tid in threads:
            os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
        parts.append(f"SCHED_FIFO priority {priority} for its {len(threads)} threads")
    except (OSError, AttributeError) as error:
        parts.append(f"the OS refused SCHED_FIFO priority {priority} ({getattr(error, 'strerror', None) or error})")
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.mlockall(MCL_CURRENT | MCL_FUTURE) == 0:
        parts.append("memory locked")
    else:
        parts.append(f"the OS refused to lock memory ({os.strerror(ctypes.get_errno())})")
    refused = any("refused" in p for p in parts)
    return f"realtime_priority {priority}: " + "; ".join(parts) + ("; running on at normal priority" if refused else "")


def request_niceness(niceness: int) -> str:
    """Raise the nice value of the process's threads to ``niceness`` (0-19).

    Args:
        niceness: the nice value; 0 asks for nothing.

    Returns:
        One line saying what was set or why not (empty for 0).
    """
    if niceness <= 0:
        return ""
    try:
        threads = _threads()
        for tid in threads:
            os.setpriority(os.PRIO_PROCESS, tid, niceness)
    except OSError as error:
        return f"niceness {niceness}: the OS refused it ({error.strerror or error}); running on at normal priority"
    return f"niceness {niceness} for its {len(threads)} threads"
