"""The processes rae-logic starts (clingo under a memory limit, the
portfolio's two engines, the concurrent lookahead's planner) end with the
process that started them.

A daemonic multiprocessing child is ended by its parent's normal exit
only: a parent killed by a signal it does not handle (`timeout`'s SIGTERM,
SIGKILL) or leaving by `os._exit` (the command line's Ctrl-C) used to leave
clingo solving on as an orphan, a core busy until its own time limit.
"""
from __future__ import annotations

import os
import threading


def end_with_parent() -> None:
    """In a process started by multiprocessing: end this process as soon
    as its parent has ended. A thread waits on the parent's sentinel (a
    pipe that reads as closed once the parent is gone); clingo's solving
    and grounding run outside the interpreter lock, so it gets its turn."""
    import multiprocessing as mp
    from multiprocessing.connection import wait

    parent = mp.parent_process()
    if parent is None:
        return

    def watch() -> None:
        wait([parent.sentinel])
        os._exit(1)

    threading.Thread(target=watch, name="end-with-parent", daemon=True).start()


def end_children() -> None:
    """End the processes this one started through multiprocessing (before
    an `os._exit`, which runs no exit handlers)."""
    import multiprocessing as mp

    for p in mp.active_children():
        p.kill()
