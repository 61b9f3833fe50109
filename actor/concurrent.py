"""Refine-Concurrent-Lookahead (notes, section 3.4).

    Refine-Concurrent-Lookahead(M, A, τ):
        π ← ⟨⟩; s ← abstraction of observed state ξ
        thread 1: loop  π ← SeRPE-Lookahead(M, A, s, τ)
        thread 2: loop  if s ⊨ τ then return success
                        else if π = failure then return failure
                        else if π ≠ ⟨⟩ and Simulate(Σ, s, τ, π) ≠ failure then
                            a ← pop-first-action(π); perform a
                            s ← abstraction of observed state ξ

pyswip is safe from one thread only and the actor must not wait for the
planner, so "thread 1" is a separate process with its own SWI-Prolog: it
keeps taking the newest observed state the actor sent, plans from it, and
sends the plan back. The actor never blocks on it: it polls for a newer
plan between steps, adopts it if Simulate accepts it from the current ξ,
and meanwhile executes the plan it has.
"""
from __future__ import annotations

import multiprocessing as mp
import os
import time
from typing import Callable, Optional

from .domain import Domain
from .lookahead import LookaheadActor
from .rae import record_kind, RunResult, TaskRecord, TaskStatus


def _planner(conn, files: list[str], horizon: Optional[int], time_limit: float) -> None:
    """The planner process: newest state in, plan out, until told to stop."""
    from .child import end_with_parent
    from .domain import load_domain

    end_with_parent()
    from .rae import ActingSession

    dom = load_domain(*files)
    session = ActingSession(dom)
    conn.send(("ready", os.getpid()))
    while True:
        msg = conn.recv()
        while conn.poll():                 # only the newest state matters
            msg = conn.recv()
        if msg[0] == "stop":
            break
        _, version, task, pairs = msg
        session.observe([tuple(p) for p in pairs])
        t0 = time.perf_counter()
        r = session.plan(task, time_limit=time_limit, horizon=horizon)
        conn.send(("plan", version, r.status.value, r.plan, time.perf_counter() - t0))


class ConcurrentLookaheadActor(LookaheadActor):
    """Refine-Concurrent-Lookahead over a platform, with the planner in its
    own process (started per run, stopped at its end)."""

    def __init__(self, domain: Domain, *, seed: int = 0, horizon: Optional[int] = None,
                 on_trace: Optional[Callable[[dict], None]] = None,
                 plan_time_limit: float = 10.0, max_actions: int = 10_000):
        super().__init__(domain, "lazy", seed=seed, horizon=horizon, on_trace=on_trace,
                         plan_time_limit=plan_time_limit, max_actions=max_actions)
        self.mode = "concurrent"
        self.planner_pid: Optional[int] = None

    def _run(self) -> RunResult:
        ctx = mp.get_context("spawn")
        mine, theirs = ctx.Pipe()
        files = self.domain.files if len(self.domain.files) > 1 else self.domain.files[:1]
        proc = ctx.Process(target=_planner, args=(theirs, files, self.horizon,
                                                  self.plan_time_limit), daemon=True)
        proc.start()
        try:
            _, self.planner_pid = mine.recv()
            self._emit("planner_started", pid=self.planner_pid)
            for i in sorted(self.session.inputs(), key=lambda i: i["time"]):
                while self.now < i["time"]:
                    self._tick()
                self._act_concurrently(i["term"], record_kind(i["kind"]), mine)
            mine.send(("stop",))
        finally:
            proc.join(timeout=5)
            if proc.is_alive():
                proc.terminate()
        self.session.free()
        return RunResult(tasks=self.records, ticks=self.now, commands=self.commands,
                         trace=self.trace, seed=self.seed, planning_seconds=self.planning_seconds)

    def _send_state(self, conn, version: int, task: str) -> None:
        pairs = [[k, v] for k, v in self.session.state().items()]
        conn.send(("state", version, task, pairs))
        self._emit("plan_requested", task=task, version=version)

    def _act_concurrently(self, task: str, kind: str, conn) -> None:
        rec = TaskRecord(task=task, kind=kind, arrived=self.now)
        self.records.append(rec)
        self._emit("task_arrived", task=task)
        version, plan, complete, have_plan = 0, [], False, False
        self._send_state(conn, version, task)

        def end(status: TaskStatus, message: str = "") -> None:
            rec.status, rec.ended, rec.message = status, self.now, message
            self._emit("task_succeeded" if status is TaskStatus.SUCCEEDED else "task_failed",
                       task=task, message=message)

        performed = 0
        recoveries = 0
        while True:
            if have_plan and not plan and complete:
                return end(TaskStatus.SUCCEEDED)     # the whole plan was performed
            # thread 1's newest plan, if any, without waiting for it
            newest = None
            while conn.poll():
                newest = conn.recv()
            if newest is not None:
                _, v, status, new_plan, secs = newest
                self.planning_seconds += secs
                self.plans += 1
                self._emit("plan_received", task=task, version=v, status=status, plan=new_plan)
                if v == version:                     # planned from the state we are in
                    if status == "no_plan" and recoveries < self.max_recoveries:
                        recoveries += 1               # a recovery method, planned here
                        fixed = self._recover(rec, task)
                        if fixed is not None:
                            performed += fixed
                            version += 1
                            self._send_state(conn, version, task)
                            continue
                    if status not in ("solved", "horizon"):
                        return end(TaskStatus.FAILED, f"no plan from the observed state ({status})")
                    plan, complete, have_plan = list(new_plan), status == "solved", True
                    if not plan and complete:
                        return end(TaskStatus.SUCCEEDED)   # nothing left to do: s ⊨ τ
            if not have_plan or not plan:
                conn.poll(0.01)                      # nothing to do yet: time passes,
                self._tick()                         # a tick per 10 ms of waiting
                continue
            ok, k, action = self.session.simulate(plan)
            if not ok:
                rec.retries += 1
                self._emit("replan", task=task, reason="simulate", step=k, action=action)
                have_plan = False
                version += 1
                self._send_state(conn, version, task)
                continue
            if performed >= self.max_actions:
                return end(TaskStatus.FAILED, f"stopped after {self.max_actions} actions")
            action = plan.pop(0)
            performed += 1
            success = self._perform(rec, action)
            if not success:
                rec.retries += 1
                self._emit("replan", task=task, reason="command failed", action=action)
                have_plan = False
            version += 1                             # the state moved on: older plans are stale
            if plan or not complete or not success:
                self._send_state(conn, version, task)  # keep the planner on the newest state
