"""Traces of acting runs: JSON lines, a readable live view, and metrics."""
from __future__ import annotations

import json
import math
from typing import IO, Optional

from .rae import RunResult, TaskStatus

LABELS = {
    "task_arrived": "task arrived", "event_arrived": "event arrived",
    "method_chosen": "method chosen", "command_triggered": "command triggered",
    "command_finished": "command finished", "command_failed": "command FAILED",
    "retry": "Retry", "goal_reached": "goal reached", "goal_not_reached": "goal not reached",
    "task_succeeded": "task succeeded", "task_failed": "task FAILED",
    "failed_to_address": "failed to address", "failed_to_accomplish": "failed to accomplish",
    "no_candidates": "no candidates", "body_failed": "body fails",
    "command_task": "command as task",
}


def describe(ev: dict) -> str:
    """One readable line for a trace event."""
    k = ev["kind"]
    label = LABELS.get(k, k.replace("_", " "))
    if k == "method_chosen":
        detail = f"{ev['task']}  ⇐ {ev['method']}"
    elif k in ("command_triggered", "command_finished"):
        detail = ev["command"]
        if ev.get("observations"):
            detail += "   observed " + ", ".join(f"{a}={b}" for a, b in ev["observations"])
    elif k == "command_failed":
        detail = f"{ev['command']}  ({ev.get('reason') or 'failure'})"
    elif k == "retry":
        c = ", ".join(ev["candidates"]) or "none left"
        detail = f"{ev['task']}: {ev['failed']} failed; candidates: {c}"
    elif k == "assign":
        detail = f"{ev['var']} := {ev['value']}"
    elif k == "task_failed":
        detail = ev.get("message", ev.get("task", ""))
    elif k in ("acquired", "released", "waiting", "preempted", "preempting"):
        detail = ev["resource"] + (f" (from stack {ev['victim']})" if k in ("preempted", "preempting") else "")
    elif k in ("suspended", "resumed"):
        detail = ev.get("reason", "")
    else:
        detail = ev.get("task", "") or ev.get("message", "")
    stack = f"s{ev['stack']}" if ev.get("stack") is not None else "  "
    return f"t={ev['t']:>4} {stack:>4}  {label:<20} {detail}"


class TraceWriter:
    """Writes trace events as JSON lines and/or a live readable view."""

    def __init__(self, jsonl: Optional[IO] = None, live: Optional[IO] = None):
        self.jsonl, self.live = jsonl, live

    def __call__(self, ev: dict) -> None:
        if self.jsonl:
            self.jsonl.write(json.dumps(ev) + "\n")
        if self.live:
            self.live.write(describe(ev) + "\n")
            self.live.flush()


def mean_sd(xs: list[float]) -> tuple[float, float]:
    if not xs:
        return 0.0, 0.0
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def batch_summary(results: list[RunResult]) -> dict:
    """Success ratio, retries per task and commands per run, with spread."""
    ratios = [r.success_ratio for r in results]
    retries = [t.retries for r in results for t in r.tasks]
    commands = [r.commands for r in results]
    ticks = [r.ticks for r in results]
    return {"runs": len(results),
            "success_ratio": mean_sd(ratios),
            "retries_per_task": mean_sd(retries),
            "commands_per_run": mean_sd(commands),
            "ticks_per_run": mean_sd(ticks),
            "tasks": sum(len(r.tasks) for r in results),
            "succeeded": sum(t.status is TaskStatus.SUCCEEDED for r in results for t in r.tasks)}


def run_text(result: RunResult) -> str:
    lines = [f"run (seed {result.seed}): {result.ticks} ticks, {result.commands} commands, "
             f"success ratio {result.success_ratio:.2f}"]
    for t in result.tasks:
        lines.append(f"  {t.status.value:<13} {t.task}  (retries {t.retries}, commands {t.commands}, "
                     f"ticks {t.ticks})" + (f"  {t.message}" if t.message and
                                            t.status is not TaskStatus.SUCCEEDED else ""))
    return "\n".join(lines)


def batch_text(s: dict) -> str:
    def f(key):
        m, sd = s[key]
        return f"{m:.3f} ± {sd:.3f}"
    return (f"{s['runs']} runs, {s['tasks']} tasks, {s['succeeded']} succeeded\n"
            f"  success ratio      {f('success_ratio')}\n"
            f"  retries per task   {f('retries_per_task')}\n"
            f"  commands per run   {f('commands_per_run')}\n"
            f"  ticks per run      {f('ticks_per_run')}")
