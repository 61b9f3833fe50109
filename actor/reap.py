"""REAP: Rae choosing its candidates with SeRPE (notes, section 3.4).

At every choice of a candidate, at every level (a task arriving, a subtask,
a Retry), the actor asks SeRPE, simulating from the current ξ with the
action models, whether each candidate can finish, in method order, and
takes the first that can. "Finish" means the candidate's task and then
what every enclosing element of the refinement stack still has to do (a
search that strands the robot where it cannot bring back what it found is
not chosen); `whole_stack=False` plans the task alone, as the notes do ("first that succeeds"; with `rank="cost"`, the
one whose plan costs least). When SeRPE proves that no candidate can
finish, the choice fails as if there were no candidates (Rae's Retry goes
up the stack, where another choice may still work). When planning cannot
tell (a search hit a limit) it falls back to method order, as Rae would.
Planning time is counted in `planning_seconds`.
"""
from __future__ import annotations

import time
from typing import Optional

from .rae import Rae, Stack
from .results import Status


class PlanningChooser:
    """The Chooser of REAP."""

    def __init__(self, *, time_limit: float = 2.0, node_limit: Optional[int] = 100_000,
                 rank: str = "first", whole_stack: bool = True):
        if rank not in ("first", "cost"):
            raise ValueError("rank is first or cost")
        self.time_limit, self.node_limit, self.rank = time_limit, node_limit, rank
        self.whole_stack = whole_stack
        self.planning_seconds = 0.0
        self.calls = 0
        self.fallbacks = 0

    def choose(self, rae: Rae, stack: Stack, task: str, candidates: list[str]) -> Optional[str]:
        t0 = time.perf_counter()
        try:
            best: Optional[tuple[int, str]] = None
            proven = True              # every candidate was shown unable to finish
            for m in candidates:
                self.calls += 1
                r = rae.session.plan_with(task, m, time_limit=self.time_limit,
                                          node_limit=self.node_limit,
                                          stack=[e.id for e in reversed(stack.elements)]
                                          if self.whole_stack else None)
                if r.status is not Status.NO_PLAN:
                    proven = False
                if r.solved:
                    if self.rank == "first":
                        return self._chosen(rae, stack, task, m, len(r.plan))
                    if best is None or len(r.plan) < best[0]:
                        best = (len(r.plan), m)
            if best is not None:
                return self._chosen(rae, stack, task, best[1], best[0])
            if proven:
                # SeRPE's search space is finite here and has no plan for any
                # candidate: like the notes' REAP, do not start one (Retry)
                rae._emit("planner_rejected", stack, task=task, candidates=candidates)
                return None
            self.fallbacks += 1
            rae._emit("planner_fallback", stack, task=task, method=candidates[0])
            return candidates[0]
        finally:
            self.planning_seconds += time.perf_counter() - t0

    def _chosen(self, rae: Rae, stack: Stack, task: str, method: str, length: int) -> str:
        rae._emit("planner_chose", stack, task=task, method=method, plan_length=length)
        return method
