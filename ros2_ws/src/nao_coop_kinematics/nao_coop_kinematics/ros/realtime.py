"""The node's scheduling requests. ``realtime_priority``: SCHED_FIFO for the node's threads,
and memory locked (mlockall), so that neither another process's work nor a page fault delays
a cycle; off by default; an OS that refuses (no CAP_SYS_NICE, an RLIMIT_RTPRIO or
RLIMIT_MEMLOCK of 0) is reported in one line and the node runs on at normal priority.
``niceness``: the opposite, for the nodes off the critical path: a higher nice value, which any
process may take without privileges, so that the scheduler serves the critical path's nodes
first when they wake at the same step. It only ever lowers a node's priority: a node started
niced above it (``nice -n 19``) keeps what it inherited, even as root."""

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


def niceness_to_set(inherited: int, asked: int) -> int | None:
    """The nice value a thread takes for a ``niceness`` parameter.

    Args:
        inherited: the thread's nice value now, as the node was started (-20 to 19).
        asked: the ``niceness`` parameter (0-19; 0 asks for nothing).

    Returns:
        ``asked`` when it is above ``inherited`` (a lower priority), else None: the inherited
        value stays, since a parameter must never raise a priority that whoever started the
        node lowered (root may, so the OS would not stop it).
    """
    if asked <= 0 or asked <= inherited:
        return None
    return asked


def request_niceness(niceness: int) -> str:
    """Raise the nice value of the process's threads to ``niceness`` (0-19), never lower it.

    Args:
        niceness: the nice value; 0 asks for nothing.

    Returns:
        One line saying what was set, kept or refused (empty for 0).
    """
    if niceness <= 0:
        return ""
    kept: list[int] = []  # the nice values of the threads left as they were started
    try:
        threads = _threads()
        for tid in threads:
            inherited = os.getpriority(os.PRIO_PROCESS, tid)
            target = niceness_to_set(inherited, niceness)
            if target is None:
                kept.append(inherited)
            else:
                os.setpriority(os.PRIO_PROCESS, tid, target)
    except OSError as error:
        return f"niceness {niceness}: the OS refused it ({error.strerror or error}); running on at normal priority"
    if not kept:
        return f"niceness {niceness} for its {len(threads)} threads"
    started = f"started at nice {', '.join(map(str, sorted(set(kept))))}, kept"
    if len(kept) == len(threads):
        return f"niceness {niceness} not taken: {started}"
    return f"niceness {niceness} for {len(threads) - len(kept)} of its {len(threads)} threads, the others {started}"
