"""The execution platform: a small interface, and a seeded simulator.

Rae talks to a platform only through `Platform`: trigger a command, ask its
status, collect what the platform observed, receive exogenous changes,
cancel. A real robot can stand behind the same interface.

`SimulatedPlatform` keeps the true world in the logic engine and plays the
domain's own rules (see logic/rae.pl): durations, failure probabilities,
`fails_if/2`, sensing with `sense/3`, `exogenous/3` changes, true values
drawn per run with `world_choice/2`, and the action
models as the default behaviour. Every random choice comes from one
`random.Random(seed)`: the same seed gives the same run.
"""
from __future__ import annotations

import enum
import random
from dataclasses import dataclass, field
from typing import Optional, Protocol

from .errors import RaeError


class CommandStatus(str, enum.Enum):
    RUNNING = "running"
    DONE = "done"
    FAILURE = "failure"


Observation = tuple[str, str]  # (state variable, value), as text


@dataclass
class CommandRun:
    """One triggered command on the platform."""

    handle: int
    command: str
    started: int
    ends: int
    outcome: str  # "ok" or why it fails
    status: CommandStatus = CommandStatus.RUNNING
    observations: list[Observation] = field(default_factory=list)


class Platform(Protocol):
    """What Rae needs from an execution platform."""

    def trigger(self, command: str, now: int) -> int:
        """Start `command`; return a handle."""

    def status(self, handle: int, now: int) -> CommandStatus:
        """running, done or failure."""

    def observations(self, handle: int) -> list[Observation]:
        """What the platform observed when the command ended, done or failed
        (ξ is updated with it)."""

    def exogenous(self, now: int) -> list[Observation]:
        """Changes of the world at time `now` that the actor observes."""

    def cancel(self, handle: int) -> None:
        """Stop a running command."""


class SimulatedPlatform:
    """The true world and the domain's behaviour rules, in the logic engine."""

    def __init__(self, session, seed: int = 0, draw_world: bool = True):
        self._s = session  # an ActingSession (actor.rae)
        self._rng = random.Random(seed)
        self._runs: dict[int, CommandRun] = {}
        self._next = 1
        self._exogenous_times: Optional[set] = None
        # the true values the world draws for this run (world_choice/2)
        if draw_world:
            for k in range(1, int(session.call("rae_sim_world_choices")["count"]) + 1):
                session.call("rae_sim_world_choose", k, self._rng.random())

    def trigger(self, command: str, now: int) -> int:
        u = self._rng.random()
        out = self._s.call("rae_sim_start", command, u)
        ticks = max(1, int(out["ticks"]))
        h = self._next
        self._next += 1
        self._runs[h] = CommandRun(h, command, now, now + ticks, out["outcome"])
        return h

    def status(self, handle: int, now: int) -> CommandStatus:
        run = self._runs.get(handle)
        if run is None:
            raise RaeError(f"unknown command handle {handle}")
        if run.status is CommandStatus.RUNNING and now >= run.ends:
            if run.outcome == "ok":
                out = self._s.call("rae_sim_finish", run.command)
                run.observations = [tuple(p) for p in out["observations"]]
                run.status = CommandStatus.DONE
            else:
                if run.outcome != "cancelled":      # failure_effect/2: what failing did
                    out = self._s.call("rae_sim_fail", run.command)
                    run.observations = [tuple(p) for p in out["observations"]]
                run.status = CommandStatus.FAILURE
        return run.status

    def failure_reason(self, handle: int) -> Optional[str]:
        run = self._runs[handle]
        return None if run.outcome == "ok" else run.outcome

    def observations(self, handle: int) -> list[Observation]:
        return self._runs[handle].observations

    def exogenous(self, now: int) -> list[Observation]:
        if self._exogenous_times is None:
            self._exogenous_times = set(self._s.call("rae_sim_exogenous_times")["times"])
        if now not in self._exogenous_times:
            return []
        out = self._s.call("rae_sim_exogenous", now)
        return [tuple(p) for p in out["observations"]]

    def cancel(self, handle: int) -> None:
        run = self._runs.get(handle)
        if run and run.status is CommandStatus.RUNNING:
            run.status = CommandStatus.FAILURE
            run.outcome = "cancelled"
