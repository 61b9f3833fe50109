"""Acting with planning, non-hierarchically (notes, section 3.4).

    Refine-Lookahead(M, A, τ):
        while (s ← abstraction of observed state ξ) ⊭ τ do
            π ← SeRPE-Lookahead(M, A, s, τ)
            if π = failure then return failure
            a ← pop-first-action(π); perform a

    Refine-Lazy-Lookahead(M, A, τ):
        s ← abstraction of observed state ξ
        while s ⊭ τ do
            π ← SeRPE-Lookahead(M, A, s, τ)
            if π = failure then return failure
            while π ≠ ⟨⟩ and s ⊭ τ and Simulate(Σ, s, τ, π) ≠ failure do
                a ← pop-first-action(π); perform a
                s ← abstraction of observed state ξ

Refine-Lookahead goes on with its plan, instead of replanning, after an
action that changed nothing observable: SeRPE is deterministic, so it would
plan the same thing again from the same state, that action first, forever.

A task is accomplished (s ⊨ τ) when SeRPE, from the observed state, finds
that nothing is left to do (a goal `achieve(G)` that holds, an empty plan),
or when the last action of a complete plan has been performed. When no plan
exists from the observed state and the domain has a recovery method for the
task (a method for `recover(τ)` applicable now), its plan is performed and
τ is planned again (at most `max_recoveries` times). SeRPE-Lookahead is SeRPE with a
receding horizon: with `horizon=H` it returns the first H actions of a
plan. Simulate checks the remaining plan against the current ξ with the
action models (ActingSession.simulate). Planning and acting share the one
engine thread; the concurrent variant, with the planner in its own process,
is actor/concurrent.py.
"""
from __future__ import annotations

import time
from typing import Callable, Optional

from .domain import Domain
from .platform import CommandStatus, Platform, SimulatedPlatform
from .rae import record_kind, ActingSession, RunResult, TaskRecord, TaskStatus
from .results import Status


class LookaheadActor:
    """Refine-Lookahead (`mode="lookahead"`) or Refine-Lazy-Lookahead
    (`mode="lazy"`) over a platform, for the problem's tasks in order."""

    def __init__(self, domain: Domain, mode: str = "lazy", *, seed: int = 0,
                 horizon: Optional[int] = None, platform: Optional[Platform] = None,
                 on_trace: Optional[Callable[[dict], None]] = None,
                 plan_time_limit: float = 10.0, max_actions: int = 10_000,
                 max_recoveries: int = 3):
        if mode not in ("lookahead", "lazy"):
            raise ValueError("mode is lookahead or lazy")
        self.domain, self.mode, self.seed, self.horizon = domain, mode, seed, horizon
        self.session = ActingSession(domain)
        self.platform = platform if platform is not None else SimulatedPlatform(self.session, seed)
        self.on_trace = on_trace
        self.plan_time_limit, self.max_actions = plan_time_limit, max_actions
        self.max_recoveries = max_recoveries
        self.now = 0
        self.trace: list[dict] = []
        self.records: list[TaskRecord] = []
        self.commands = 0
        self.plans = 0
        self.planning_seconds = 0.0

    def _emit(self, kind: str, **data) -> None:
        ev = {"t": self.now, "stack": None, "kind": kind, **data}
        self.trace.append(ev)
        if self.on_trace:
            self.on_trace(ev)

    def run(self) -> RunResult:
        """Act on the problem's tasks (and events) one after another."""
        return self.session._bridge.run_in_engine(self._run)

    def _run(self) -> RunResult:
        for i in sorted(self.session.inputs(), key=lambda i: i["time"]):
            while self.now < i["time"]:
                self._tick()
            self._act(i["term"], record_kind(i["kind"]))
        self.session.free()
        return RunResult(tasks=self.records, ticks=self.now, commands=self.commands,
                         trace=self.trace, seed=self.seed, planning_seconds=self.planning_seconds)

    def _tick(self) -> None:
        obs = self.platform.exogenous(self.now)
        if obs:
            self.session.observe(obs)
            self._emit("exogenous", observations=[list(o) for o in obs])
        self.now += 1

    def _plan(self, task: str):
        t0 = time.perf_counter()
        r = self.session.plan(task, time_limit=self.plan_time_limit, horizon=self.horizon)
        self.planning_seconds += time.perf_counter() - t0
        self.plans += 1
        self._emit("plan", task=task, status=r.status.value, plan=r.plan)
        return r

    def _perform(self, rec: TaskRecord, action: str) -> bool:
        h = self.platform.trigger(action, self.now)
        self.commands += 1
        rec.commands += 1
        self._emit("command_triggered", command=action)
        while True:
            self._tick()
            st = self.platform.status(h, self.now)
            if st is not CommandStatus.RUNNING:
                break
        if st is CommandStatus.FAILURE:
            obs = self.platform.observations(h)
            if obs:
                self.session.observe(obs)
            self._emit("command_failed", command=action, observations=[list(o) for o in obs],
                       reason=getattr(self.platform, "failure_reason", lambda h: None)(h))
            return False
        obs = self.platform.observations(h)
        self.session.observe(obs)
        self._emit("command_finished", command=action, observations=[list(o) for o in obs])
        return True

    def _recover(self, rec: TaskRecord, task: str) -> Optional[int]:
        """Plan recover(τ) from the observed state and perform that plan;
        the number of actions performed, or None when no recovery applies."""
        rtask = f"recover({task})"
        if not self.session.candidates(rtask, []):
            return None
        r = self._plan(rtask)
        if not r.solved:
            return None
        self._emit("recovery", task=task, plan=r.plan)
        n = 0
        for action in r.plan:
            n += 1
            if not self._perform(rec, action):
                rec.retries += 1
                break
        return n

    def _act(self, task: str, kind: str) -> None:
        rec = TaskRecord(task=task, kind=kind, arrived=self.now)
        self.records.append(rec)
        self._emit("task_arrived", task=task)
        performed = 0

        def end(status: TaskStatus, message: str = "") -> None:
            rec.status, rec.ended, rec.message = status, self.now, message
            self._emit("task_succeeded" if status is TaskStatus.SUCCEEDED else "task_failed",
                       task=task, message=message)

        recoveries = 0
        while True:
            r = self._plan(task)
            if r.status is Status.NO_PLAN and recoveries < self.max_recoveries:
                # the notes' caveat: no method applies in the state acting has
                # reached. A recovery method (for the task recover(τ)) may
                # mend it; its whole plan is performed, then τ is planned again
                recoveries += 1
                fixed = self._recover(rec, task)
                if fixed is None:
                    return end(TaskStatus.FAILED, "no plan from the observed state (no_plan)"
                                                  " and no recovery method applies")
                performed += fixed
                continue
            if r.status not in (Status.SOLVED, Status.HORIZON):
                return end(TaskStatus.FAILED, f"no plan from the observed state ({r.status.value})")
            if r.status is Status.SOLVED and not r.plan:
                return end(TaskStatus.SUCCEEDED)       # nothing is left to do: s ⊨ τ
            plan = list(r.plan)
            complete = r.status is Status.SOLVED
            while plan:
                if performed >= self.max_actions:
                    return end(TaskStatus.FAILED, f"stopped after {self.max_actions} actions")
                if self.mode == "lazy":
                    ok, k, action = self.session.simulate(plan)
                    if not ok:
                        rec.retries += 1
                        self._emit("replan", task=task, reason="simulate", step=k, action=action)
                        break
                action = plan.pop(0)
                performed += 1
                if self.mode == "lookahead":
                    self.session.mark()
                if not self._perform(rec, action):
                    rec.retries += 1
                    self._emit("replan", task=task, reason="command failed", action=action)
                    break
                if self.mode == "lookahead":
                    if complete and not plan:
                        return end(TaskStatus.SUCCEEDED)  # the last action of a whole plan
                    if plan and self.session.unchanged():
                        # nothing observable changed: SeRPE would give the same
                        # plan again, first action included (a move to where
                        # the robot is), and never get further; go on instead
                        self._emit("plan_kept", task=task, reason="state unchanged")
                        continue
                    break                               # replan after every action
            else:
                if complete and self.mode == "lazy":
                    return end(TaskStatus.SUCCEEDED)    # the whole plan was performed
