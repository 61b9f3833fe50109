"""REAP: Rae choosing its candidates with SeRPE (notes, section 3.4).

At every choice of a candidate, at every level (a task arriving, a subtask,
a Retry), the actor asks SeRPE, simulating from the current ξ with the
action models, whether each candidate can finish, in method order, and
takes the first that can ("first that succeeds"; with `rank="cost"`, the
one whose plan costs least). When planning cannot tell (every candidate
failed or hit a limit) it falls back to method order, as Rae would.
Planning time is counted in `planning_seconds`.
"""
from __future__ import annotations

import time
from typing import Optional

from .rae import Rae, Stack


class PlanningChooser:
    """The Chooser of REAP."""

    def __init__(self, *, time_limit: float = 2.0, node_limit: Optional[int] = 100_000,
                 rank: str = "first"):
        if rank not in ("first", "cost"):
            raise ValueError("rank is first or cost")
        self.time_limit, self.node_limit, self.rank = time_limit, node_limit, rank
        self.planning_seconds = 0.0
        self.calls = 0
        self.fallbacks = 0

    def choose(self, rae: Rae, stack: Stack, task: str, candidates: list[str]) -> str:
        if len(candidates) == 1:
            return candidates[0]
        t0 = time.perf_counter()
        try:
            best: Optional[tuple[int, str]] = None
            for m in candidates:
                self.calls += 1
                r = rae.session.plan_with(task, m, time_limit=self.time_limit,
                                          node_limit=self.node_limit)
                if r.solved:
                    if self.rank == "first":
                        return self._chosen(rae, stack, task, m, len(r.plan))
                    if best is None or len(r.plan) < best[0]:
                        best = (len(r.plan), m)
            if best is not None:
                return self._chosen(rae, stack, task, best[1], best[0])
            self.fallbacks += 1
            rae._emit("planner_fallback", stack, task=task, method=candidates[0])
            return candidates[0]
        finally:
            self.planning_seconds += time.perf_counter() - t0

    def _chosen(self, rae: Rae, stack: Stack, task: str, method: str, length: int) -> str:
        rae._emit("planner_chose", stack, task=task, method=method, plan_length=length)
        return method
