"""UPOM-style choice by Monte-Carlo rollouts (beyond the book; in the
spirit of Patra, Mason, Ghallab, Nau & Traverso, "Deliberative acting,
planning and learning with hierarchical operational models", AIJ 2021).

At every choice of a candidate (a task arriving, a subtask, a Retry) the
actor estimates, for each candidate m, the chance that the whole
refinement stack succeeds if m is chosen now: it runs `rollouts` simulated
acting runs from a copy of ξ, in a simulated platform that plays the
domain's own probabilistic rules (failure_probability/2, fails_if/2,
sense/3, the action models) over a world drawn from what ξ does not know
(world_choice/2 minus ruled_out/3). Inside a rollout, later choices are
made at random among the candidates (Monte-Carlo). The candidate with the
highest estimated success wins; ties go to fewer commands, then to method
order. Where SeRPE needs deterministic models (or outcome/3 assumptions),
rollouts use the simulator's probabilities directly, so they can prefer a
method that usually works over one that can work.
"""
from __future__ import annotations

import random
import time
from typing import Optional

from .platform import SimulatedPlatform
from .rae import Element, Rae, Stack, TaskRecord


class RandomCandidate:
    """The rollout policy: a candidate drawn uniformly."""

    def __init__(self, rng: random.Random):
        self.rng = rng

    def choose(self, rae, stack, task, candidates):
        return candidates[self.rng.randrange(len(candidates))]


class RolloutChooser:
    """The Chooser of `--mode upom`."""

    def __init__(self, *, rollouts: int = 20, seed: int = 0, max_ticks: int = 2_000):
        if rollouts < 1:
            raise ValueError("rollouts must be at least 1")
        self.rollouts, self.max_ticks = rollouts, max_ticks
        self.rng = random.Random(seed * 7919 + 1)
        self.planning_seconds = 0.0
        self.simulated = 0
        self._choices: Optional[int] = None

    def choose(self, rae: Rae, stack: Stack, task: str, candidates: list[str]) -> Optional[str]:
        if len(candidates) == 1:
            return candidates[0]
        t0 = time.perf_counter()
        try:
            scores = []
            for k, m in enumerate(candidates):
                wins, cmds = 0, 0
                for _ in range(self.rollouts):
                    ok, n = self._rollout(rae, stack, task, m)
                    wins += ok
                    cmds += n
                scores.append((wins / self.rollouts, -cmds / self.rollouts, -k, m))
            best = max(scores)
            rae._emit("rollouts_chose", stack, task=task, method=best[3],
                      estimates={s[3]: round(s[0], 3) for s in scores})
            return best[3]
        finally:
            self.planning_seconds += time.perf_counter() - t0

    def _rollout(self, rae: Rae, stack: Stack, task: str, method: str) -> tuple[bool, int]:
        """One simulated run of the stack with `method` chosen for `task`."""
        if self._choices is None:
            self._choices = int(rae.session.call("rae_sim_world_choices")["all"])
        self.simulated += 1
        ids = [e.id for e in stack.elements]
        draws = [self.rng.random() for _ in range(self._choices)]
        sess = rae.session.fork(ids, draws)
        sim = Rae(rae.domain, SimulatedPlatform(sess, self.rng.randrange(1 << 30), draw_world=False),
                  chooser=RandomCandidate(self.rng), problem_inputs=False, session=sess)
        rec = TaskRecord(task=stack.root, kind="task", arrived=0)
        copy = Stack(id=stack.id, root=stack.root, priority=0, record=rec)
        copy.family = copy
        copy.elements = [Element(id=e.id, task=e.task, kind=e.kind, method=e.method,
                                 tried=list(e.tried), goal=e.goal, recovers=e.recovers,
                                 recovered=e.recovered) for e in stack.elements]
        sim._ids = rae._ids
        sim.records, sim.agenda = [rec], [copy]
        info = sess.call("rae_actor_classify", task)
        kind = "goal" if info["kind"] == "goal" else "task"
        sim._push(copy, Element(id=sim._new_id(), task=task, kind=kind, method=method,
                                goal=info.get("goal")))
        result = sim._loop(self.max_ticks)
        return result.tasks[0].status.value == "succeeded", result.commands
