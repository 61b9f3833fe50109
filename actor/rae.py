"""Rae, the Refinement Acting Engine (Ghallab, Nau & Traverso, section 3.2).

    Rae(M):
        Agenda ← ∅
        loop
            until the input stream of external tasks and events is empty do
                read τ in the input stream
                Candidates ← Instances(M, τ, ξ)
                if Candidates = ∅ then output("failed to address" τ)
                else arbitrarily choose m ∈ Candidates
                     Agenda ← Agenda ∪ {⟨(τ, m, nil, ∅)⟩}
            for each stack ∈ Agenda do
                Progress(stack)
                if stack = ∅ then Agenda ← Agenda \\ {stack}

    Progress(stack):
        (τ, m, i, tried) ← top(stack)
        if i ≠ nil and m[i] is a command then
            case status(m[i]): running: return; failure: Retry(stack); return; done: continue
        if i is the last step of m then pop(stack)
        else i ← nextstep(m, i)
             case type(m[i]): assignment: update ξ; return
                              command: trigger m[i]; return
                              task or goal: continue
             τ' ← m[i]; Candidates ← Instances(M, τ', ξ)
             if Candidates = ∅ then Retry(stack)
             else arbitrarily choose m' ∈ Candidates; push((τ', m', nil, ∅), stack)

    Retry(stack):
        (τ, m, i, tried) ← pop(stack); tried ← tried ∪ {m}
        Candidates ← Instances(M, τ, ξ) \\ tried       (in the *current* ξ)
        if Candidates ≠ ∅ then choose m'; push((τ, m', nil, tried), stack)
        else if stack ≠ ∅ then Retry(stack)
        else output("failed to accomplish" τ); Agenda ← Agenda \\ stack

This module holds what happens: the Agenda, the refinement stacks, the
clock, the input stream, command status. What things mean (Instances, the
next step of a body, tests, the state ξ) is asked of the logic engine, one
call per step (logic/rae.pl).

Extensions of the notes, all here: goals `achieve(G)` monitored at every step
of their stack (G true → stop early with success; G false after the body →
Retry); events start their own stack; `concurrent([B1, ..., Bn])` runs one
child stack per branch and fails the step if a branch fails; stack
priorities; suspend and resume; resources (`acquire(R)` / `release(R)` in a
body) so that two stacks do not drive the same robot at once, a stack of
higher priority preempting one of lower priority.
"""
from __future__ import annotations

import enum
import gc
from dataclasses import dataclass, field
from typing import Callable, Optional, Protocol

from .bridge import Atom, PrologBridge
from .domain import Domain
from .errors import EngineError, RaeError
from .platform import CommandStatus, Platform, SimulatedPlatform


class ActingSession:
    """The logic side of one acting run: ξ, the simulated world and the code
    of every stack element, kept in the logic engine (logic/rae.pl)."""

    def __init__(self, domain: Domain, name: Optional[str] = None):
        self.domain = domain
        self._bridge: PrologBridge = domain._bridge
        self.name = name or self._bridge.call("rae_actor_new", Atom(domain.module))["actor"]

    def fork(self, element_ids: list[int], draws: list[float]) -> "ActingSession":
        """A session for a rollout: ξ and the code of the given stack
        elements copied; the simulated world is ξ with the values it does not
        know drawn (world_choice/2, ruled_out/3) from `draws`."""
        import json
        out = self.call("rae_actor_fork", json.dumps({"ids": element_ids, "draws": draws}))
        return ActingSession(self.domain, out["actor"])

    def call(self, predicate: str, *args) -> dict:
        return self._bridge.call(predicate, Atom(self.name), *args)

    def candidates(self, task: str, tried: list[str]) -> list[str]:
        import json
        return self.call("rae_actor_candidates", task,
                         json.dumps(tried))["candidates"]

    def push(self, eid: int, task: str, method: str) -> bool:
        return self.call("rae_actor_push", eid, task,
                         method)["ok"]

    def push_command(self, eid: int, task: str) -> bool:
        """Element eid runs task, a command given as a task."""
        return self.call("rae_actor_push_command", eid, task)["ok"]

    def push_branch(self, eid: int, parent: int, k: int) -> None:
        self.call("rae_actor_push_branch", eid, parent, k)

    def step(self, eid: int, goals: list[dict], observations=()) -> dict:
        """ξ takes the observations, then one Progress step of element eid."""
        import json
        return self.call("rae_actor_step", eid, json.dumps(goals),
                         json.dumps([list(o) for o in observations]))

    def holds(self, test: str) -> bool:
        return self.call("rae_actor_holds", test)["holds"]

    def observe(self, pairs: list[tuple[str, str]]) -> None:
        import json
        if pairs:
            self.call("rae_actor_observe", json.dumps([list(p) for p in pairs]))

    def hold(self, resource: str, owner: int) -> None:
        """Resource is held by stack `owner` (0: free), for `free(R)` tests."""
        self.call("rae_actor_hold", resource, owner)

    def drop(self, eid: int) -> None:
        self.call("rae_actor_drop", eid)

    def inputs(self) -> list[dict]:
        return self.call("rae_actor_inputs")["inputs"]

    def state(self, which: str = "xi") -> dict[str, str]:
        """ξ ("xi") or the simulated world ("world") as {state variable: value}."""
        return {sv: v for sv, v in self.call("rae_actor_state", Atom(which))["state"]}

    def plan(self, task: str, *, strategy: str = "dfs", time_limit: Optional[float] = None,
             node_limit: Optional[int] = None, depth_limit: Optional[int] = None,
             horizon: Optional[int] = None):
        """SeRPE for `task` from the current ξ (a snapshot: ξ is not changed);
        with `horizon`, SeRPE-Lookahead: the first `horizon` actions."""
        from .domain import plan_options, plan_result
        return plan_result(self.call("rae_actor_plan", task,
                                     plan_options(strategy, time_limit, node_limit, depth_limit,
                                                  horizon, outcomes=True)), self._bridge)

    def plan_with(self, task: str, method: str, *, time_limit: Optional[float] = None,
                  node_limit: Optional[int] = None, stack: Optional[list[int]] = None):
        """SeRPE from the current ξ for `task` refined first by `method`;
        with `stack` (ids of enclosing elements, innermost first), the plan
        goes on with what each of them still has to run."""
        from .domain import plan_options, plan_result
        return plan_result(self.call("rae_actor_plan_with", task, method,
                                     plan_options("dfs", time_limit, node_limit, None,
                                                  outcomes=True, stack=stack)), self._bridge)

    def simulate(self, plan: list[str]) -> tuple[bool, Optional[int], Optional[str]]:
        """Simulate(Σ, s, τ, π) with the action models from the current ξ:
        (True, None, None) when every action applies in turn, else
        (False, k, action) for the first (k from 1) that does not."""
        import json
        out = self.call("rae_actor_simulate", json.dumps(plan))
        return (True, None, None) if out["ok"] else (False, out["step"], out["action"])

    def mark(self) -> None:
        """Remember ξ as it is now, for unchanged()."""
        self.call("rae_actor_mark")

    def unchanged(self) -> bool:
        """ξ is the same state as at the last mark() (the logic engine decides)."""
        return self.call("rae_actor_unchanged")["unchanged"]

    def free(self) -> None:
        self.call("rae_actor_free")


class Chooser(Protocol):
    """How Rae picks among candidates ("arbitrarily choose m ∈ Candidates")."""

    def choose(self, rae: "Rae", stack: "Stack", task: str,
               candidates: list[str]) -> Optional[str]:
        """One of `candidates` (never empty), or None when the chooser knows
        that none of them can succeed: Rae then acts as if there were no
        candidates (Retry)."""


class FirstCandidate:
    """The default: the first candidate in method order."""

    def choose(self, rae, stack, task, candidates):
        return candidates[0]


class TaskStatus(str, enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"              # failed to accomplish
    NOT_ADDRESSED = "not_addressed"  # failed to address: no candidate at arrival


def record_kind(kind: str) -> str:
    """Inputs are tasks, goals or events; records say task or event."""
    return "event" if kind == "event" else "task"


@dataclass
class TaskRecord:
    """The outcome of one external task or event of the input stream."""

    task: str
    kind: str
    arrived: int
    status: TaskStatus = TaskStatus.RUNNING
    retries: int = 0
    commands: int = 0
    ended: Optional[int] = None
    message: str = ""

    @property
    def ticks(self) -> Optional[int]:
        return None if self.ended is None else self.ended - self.arrived


@dataclass(eq=False)
class Element:
    """A refinement-stack element (τ, m, i, tried); i is the code kept in the
    logic engine under `id`."""

    id: int
    task: str
    kind: str                     # task, goal, event, branch
    method: Optional[str]
    tried: list[str] = field(default_factory=list)
    goal: Optional[str] = None    # the condition of a goal element
    command: Optional[int] = None  # handle of m[i] while it is a running command
    command_text: Optional[str] = None
    blocked_on: Optional[str] = None
    resources: list[str] = field(default_factory=list)
    recovers: Optional[tuple[str, Optional[str]]] = None  # (τ, goal) a recover(τ) element mends
    recovered: bool = False        # τ is refined again after a recovery: no second one


@dataclass(eq=False)
class Stack:
    """A refinement stack of the Agenda."""

    id: int
    root: str
    priority: int
    record: Optional[TaskRecord]
    elements: list[Element] = field(default_factory=list)
    state: str = "active"          # active, waiting (for branches), suspended, succeeded, failed
    suspended_for: set = field(default_factory=set)
    parent: Optional[tuple["Stack", Element]] = None
    children: list["Stack"] = field(default_factory=list)
    family: Optional["Stack"] = None   # the root stack of a family of branch stacks

    @property
    def top(self) -> Element:
        return self.elements[-1]

    @property
    def finished(self) -> bool:
        return self.state in ("succeeded", "failed")


@dataclass
class RunResult:
    """What one run of Rae did."""

    tasks: list[TaskRecord]
    ticks: int
    commands: int
    trace: list[dict]
    seed: int = 0
    planning_seconds: float = 0.0

    @property
    def success_ratio(self) -> float:
        return sum(t.status is TaskStatus.SUCCEEDED for t in self.tasks) / max(len(self.tasks), 1)

    @property
    def retries(self) -> int:
        return sum(t.retries for t in self.tasks)

    def to_json(self) -> dict:
        return {"seed": self.seed, "ticks": self.ticks, "commands": self.commands,
                "planning_seconds": self.planning_seconds,
                "success_ratio": self.success_ratio, "retries": self.retries,
                "tasks": [{"task": t.task, "kind": t.kind, "status": t.status.value,
                           "retries": t.retries, "commands": t.commands, "arrived": t.arrived,
                           "ended": t.ended, "ticks": t.ticks, "message": t.message}
                          for t in self.tasks]}


class Rae:
    """The acting engine over a domain and a platform.

        rae = Rae(domain, seed=7)          # the simulated platform, seeded
        result = rae.run()                 # the problem's tasks and events
        rae.push("fetch(r1,c2)", time=3)   # or feed the input stream yourself
        rae.step()                         # one loop iteration
    """

    def __init__(self, domain: Domain, platform: Optional[Platform] = None, *, seed: int = 0,
                 chooser: Optional[Chooser] = None,
                 on_trace: Optional[Callable[[dict], None]] = None,
                 problem_inputs: bool = True, session: Optional[ActingSession] = None):
        self.domain = domain
        self.session = session or ActingSession(domain)
        self.platform = platform if platform is not None else SimulatedPlatform(self.session, seed)
        self.seed = seed
        self.chooser = chooser or FirstCandidate()
        self.on_trace = on_trace
        self.now = 0
        self.agenda: list[Stack] = []
        self.records: list[TaskRecord] = []
        self.trace: list[dict] = []
        self.commands = 0
        self.resources: dict[str, tuple[Stack, Element]] = {}
        self._preempted: dict[str, list[tuple[Stack, Element]]] = {}
        self._ids = 0
        self.steps = 0
        self._inputs: list[dict] = []
        if problem_inputs:
            for i in self.session.inputs():
                self._inputs.append(dict(i))

    # ----------------------------------------------------------- input stream

    def push(self, task: str, time: Optional[int] = None, *, priority: int = 0) -> None:
        """Add a task (or `event(E)`) to the input stream, arriving at `time`
        (default: now). A malformed task is an error here, not later."""
        try:
            self.session.candidates(task, [])
            info = self.session.call("rae_actor_classify", task)
        except EngineError as e:
            raise RaeError(f"bad task {task!r}: {e}") from None
        info.update(time=self.now if time is None else time, priority=priority)
        self._inputs.append(info)

    def _new_id(self) -> int:
        self._ids += 1
        return self._ids

    def _emit(self, kind: str, stack: Optional[Stack], **data) -> None:
        ev = {"t": self.now, "stack": stack.id if stack else None, "kind": kind, **data}
        self.trace.append(ev)
        if self.on_trace:
            self.on_trace(ev)

    def _read_inputs(self) -> None:
        due = [i for i in self._inputs if i["time"] <= self.now]
        self._inputs = [i for i in self._inputs if i["time"] > self.now]
        for i in due:
            task, kind = i["term"], i["kind"]
            rec = TaskRecord(task=task, kind=record_kind(kind), arrived=self.now)
            self.records.append(rec)
            stack = Stack(id=self._new_id(), root=task, priority=int(i.get("priority", 0)), record=rec)
            stack.family = stack
            self._emit("event_arrived" if kind == "event" else "task_arrived", stack, task=task,
                       priority=stack.priority)
            cands = self.session.candidates(task, [])
            if not cands and kind == "task" and self.session.call("rae_actor_classify", task).get("command"):
                # a command given as a task (as an HDDL task network may
                # hold one): no method refines it; its element runs it
                el = Element(id=self._new_id(), task=task, kind=kind, method=None)
                self.session.push_command(el.id, task)
                stack.elements.append(el)
                self._emit("command_task", stack, task=task)
                self.agenda.append(stack)
                continue
            if not cands:
                rec.status, rec.ended = TaskStatus.NOT_ADDRESSED, self.now
                rec.message = f"failed to address {task}"
                self._emit("failed_to_address", stack, task=task)
                continue
            m = self.chooser.choose(self, stack, task, cands)
            if m is None:          # the chooser found that none can succeed
                rec.status, rec.ended = TaskStatus.NOT_ADDRESSED, self.now
                rec.message = f"failed to address {task}: no candidate can succeed"
                self._emit("failed_to_address", stack, task=task)
                continue
            el = Element(id=self._new_id(), task=task, kind=kind, method=m, goal=i.get("goal"))
            self._push(stack, el)
            self.agenda.append(stack)

    def _push(self, stack: Stack, el: Element) -> None:
        if not self.session.push(el.id, el.task, el.method):
            raise RaeError(f"{el.method} is no longer applicable to {el.task}")
        stack.elements.append(el)
        self._emit("method_chosen", stack, task=el.task, method=el.method, depth=len(stack.elements))

    # ------------------------------------------------------------- the loop

    def step(self) -> bool:
        """One iteration of Rae's loop; returns whether anything happened."""
        return self.session._bridge.run_in_engine(self._step)

    def _step(self) -> bool:
        obs = self.platform.exogenous(self.now)
        if obs:
            self.session.observe(obs)
            self._emit("exogenous", None, observations=[list(o) for o in obs])
        self._read_inputs()
        busy = False
        for stack in sorted(self.agenda, key=lambda s: (-s.priority, s.id)):
            if stack.finished:
                continue
            if stack.elements and stack.elements[-1].blocked_on is not None and \
                    self._still_blocked(stack, stack.elements[-1].blocked_on):
                continue
            try:
                busy |= self._progress(stack)
            except Exception as e:  # a fault in one stack fails that task only
                self._fault(stack, e)
                busy = True
        self.agenda = [s for s in self.agenda if not s.finished]
        self.now += 1
        return busy

    def run(self, max_ticks: int = 100_000) -> RunResult:
        """Run until the Agenda and the input stream are empty (quiescence).
        Stacks that can no longer progress (deadlocked or left suspended)
        fail with a message; `max_ticks` bounds the run."""
        return self.session._bridge.run_in_engine(lambda: self._run(max_ticks))

    def _run(self, max_ticks: int) -> RunResult:
        # the loop allocates many small objects that live until the end (the
        # trace): the cyclic collector would scan them again and again
        gc_was_enabled = gc.isenabled()
        gc.disable()
        try:
            return self._loop(max_ticks)
        finally:
            if gc_was_enabled:
                gc.enable()

    def _loop(self, max_ticks: int) -> RunResult:
        idle = 0
        while self.agenda or self._inputs:
            if self.now >= max_ticks:
                for s in list(self.agenda):
                    self._end_family(s, "failed", f"stopped at the tick limit {max_ticks}")
                break
            busy = self._step()
            idle = 0 if busy or self._inputs else idle + 1
            if idle > 3:
                for s in list(self.agenda):
                    why = ("suspended" if s.state == "suspended" else "blocked") + \
                          " with nothing left to wait for"
                    self._end_family(s, "failed", why)
                self.agenda = []
        self.session.free()
        return RunResult(tasks=self.records, ticks=self.now, commands=self.commands,
                         trace=self.trace, seed=self.seed,
                         planning_seconds=getattr(self.chooser, "planning_seconds", 0.0))

    # ------------------------------------------------------------ Progress

    def _goals(self, stack: Stack) -> list[dict]:
        return [{"id": e.id, "goal": e.goal} for e in stack.elements if e.kind == "goal"]

    def _progress(self, stack: Stack) -> bool:
        if stack.state not in ("active", "suspended") or not stack.elements:
            return False
        top = stack.top
        if stack.state == "suspended" and top.command is None:
            return False           # a suspended stack only sees its running command end
        if top.blocked_on is not None:
            if not self._acquire(stack, top, top.blocked_on):
                return False
            top.blocked_on = None
        if top.command is not None:
            status = self.platform.status(top.command, self.now)
            if status is CommandStatus.RUNNING:
                return True
            h, text = top.command, top.command_text
            top.command = top.command_text = None
            if status is CommandStatus.FAILURE:
                why = getattr(self.platform, "failure_reason", lambda h: None)(h)
                obs = self.platform.observations(h)
                if obs:
                    self.session.observe(obs)
                self._emit("command_failed", stack, command=text, reason=why,
                           observations=[list(o) for o in obs])
                self._retry(stack)
                return True
            obs = self.platform.observations(h)
            self._emit("command_finished", stack, command=text,
                       observations=[list(o) for o in obs])
            if stack.state == "suspended":
                self.session.observe(obs)
                return True
        else:
            obs = []
        self.steps += 1
        res = self.session.step(top.id, self._goals(stack), obs)
        kind = res["kind"]
        if kind == "goal_reached":
            self._goal_reached(stack, res["element"])
        elif kind == "done":
            if top.kind == "goal":
                self._emit("goal_not_reached", stack, task=top.task)
                self._retry(stack)
            else:
                self._pop(stack)
        elif kind == "assign":
            self._emit("assign", stack, var=res["var"], value=res["value"])
        elif kind == "command":
            self._trigger(stack, top, res["command"])
        elif kind in ("task", "goal"):
            self._subtask(stack, res["task"], res.get("goal"))
        elif kind == "fail":
            self._emit("body_failed", stack, task=top.task, method=top.method)
            self._retry(stack)
        elif kind == "concurrent":
            self._concurrent(stack, top, res["branches"])
        elif kind == "acquire":
            if not self._acquire(stack, top, res["resource"]):
                top.blocked_on = res["resource"]
        elif kind == "release":
            self._release(res["resource"], stack)
        return True

    def _trigger(self, stack: Stack, el: Element, command: str) -> None:
        try:
            h = self.platform.trigger(command, self.now)
        except Exception as e:  # the platform refused: the command fails
            self._emit("command_failed", stack, command=command, reason=f"platform error: {e}")
            self._retry(stack)
            return
        el.command, el.command_text = h, command
        self.commands += 1
        if stack.family.record:
            stack.family.record.commands += 1
        self._emit("command_triggered", stack, command=command)

    def _subtask(self, stack: Stack, task: str, goal: Optional[str],
                 recovered: bool = False) -> None:
        if goal is not None and self.session.holds(goal):
            self._emit("goal_reached", stack, task=task, already=True)
            return
        cands = self.session.candidates(task, [])
        m = self.chooser.choose(self, stack, task, cands) if cands else None
        if m is None:
            self._emit("no_candidates", stack, task=task,
                       why="none can succeed" if cands else "no applicable method")
            if not recovered and self._recover(stack, task, goal):
                return
            self._retry(stack)
            return
        self._push(stack, Element(id=self._new_id(), task=task, kind="goal" if goal else "task",
                                  method=m, goal=goal, recovered=recovered))

    def _recover(self, stack: Stack, task: str, goal: Optional[str]) -> bool:
        """No method can refine `task` in the state acting has reached: if
        the domain has a recovery method for it, a method for the task
        `recover(τ)` applicable now ("fix the flat tire"), run it; τ is
        refined afresh when it ends."""
        rtask = f"recover({task})"
        cands = self.session.candidates(rtask, [])
        m = self.chooser.choose(self, stack, rtask, cands) if cands else None
        if m is None:
            return False
        self._emit("recovery", stack, task=task, method=m)
        self._push(stack, Element(id=self._new_id(), task=rtask, kind="task", method=m,
                                  recovers=(task, goal)))
        return True

    def _goal_reached(self, stack: Stack, eid: int) -> None:
        while stack.elements:
            el = stack.elements.pop()
            self._cleanup(el, stack)
            if el.id == eid:
                self._emit("goal_reached", stack, task=el.task)
                break
        if not stack.elements:
            self._stack_done(stack)

    def _pop(self, stack: Stack) -> None:
        el = stack.elements.pop()
        self._cleanup(el, stack)
        self._emit("element_done", stack, task=el.task, method=el.method)
        if el.recovers is not None:            # mended: refine τ again, from scratch
            task, goal = el.recovers
            self._emit("recovered", stack, task=task)
            self._subtask(stack, task, goal, recovered=True)
            if stack.elements or stack.finished:
                return
        if not stack.elements:
            self._stack_done(stack)

    def _cleanup(self, el: Element, stack: Stack) -> None:
        if el.command is not None:
            self.platform.cancel(el.command)
            el.command = None
        for r in list(el.resources):
            self._release(r, stack)
        self.session.drop(el.id)

    # --------------------------------------------------------------- Retry

    def _retry(self, stack: Stack) -> None:
        while stack.elements:
            el = stack.elements.pop()
            self._cleanup(el, stack)
            if el.kind == "branch":
                self._branch_failed(stack, f"branch failed: {el.task}")
                return
            tried = el.tried + ([el.method] if el.method is not None else [])  # None: a command task
            rec = stack.family.record
            if rec:
                rec.retries += 1
            cands = self.session.candidates(el.task, tried)
            self._emit("retry", stack, task=el.task, failed=el.method, tried=tried,
                       candidates=cands)
            m = self.chooser.choose(self, stack, el.task, cands) if cands else None
            if m is not None:
                self._push(stack, Element(id=self._new_id(), task=el.task, kind=el.kind,
                                          method=m, tried=tried, goal=el.goal,
                                          recovered=el.recovered))
                return
            if el.kind in ("task", "goal") and not el.recovered and el.recovers is None \
                    and self._recover(stack, el.task, el.goal):
                return
        self._emit("failed_to_accomplish", stack, task=stack.root)
        self._stack_failed(stack, f"failed to accomplish {stack.root}")

    # --------------------------------------------------- ends of stacks

    def _stack_done(self, stack: Stack) -> None:
        stack.state = "succeeded"
        if stack.parent is not None:
            parent, _ = stack.parent
            if all(c.state == "succeeded" for c in parent.children):
                parent.children = []
                parent.state = "active" if not parent.suspended_for else "suspended"
                self._emit("branches_done", parent)
            return
        rec = stack.record
        rec.status, rec.ended = TaskStatus.SUCCEEDED, self.now
        self._emit("task_succeeded", stack, task=stack.root)

    def _stack_failed(self, stack: Stack, message: str) -> None:
        stack.state = "failed"
        if stack.parent is not None:
            self._branch_failed(stack, message)
            return
        rec = stack.record
        rec.status, rec.ended, rec.message = TaskStatus.FAILED, self.now, message
        self._emit("task_failed", stack, task=stack.root, message=message)

    def _branch_failed(self, branch: Stack, message: str) -> None:
        branch.state = "failed"
        parent, _ = branch.parent
        for sib in parent.children:
            if sib is not branch and not sib.finished:
                self._stop(sib)
        parent.children = []
        parent.state = "active"
        self._emit("branch_failed", parent, message=message)
        self._retry(parent)

    def _stop(self, stack: Stack) -> None:
        while stack.elements:
            self._cleanup(stack.elements.pop(), stack)
        for c in stack.children:
            self._stop(c)
        stack.state = "failed"
        self._emit("stack_stopped", stack)

    def _end_family(self, stack: Stack, state: str, message: str) -> None:
        root = stack.family
        for s in self.agenda:
            if s.family is root and s is not root:
                self._stop(s)
        self._stop(root) if root.elements else None
        root.state = state
        if root.record and root.record.status is TaskStatus.RUNNING:
            root.record.status, root.record.ended = TaskStatus.FAILED, self.now
            root.record.message = message
            self._emit("task_failed", root, task=root.root, message=message)

    def _fault(self, stack: Stack, exc: Exception) -> None:
        message = f"error while progressing {stack.root}: {exc}"
        self._end_family(stack, "failed", message)

    # ----------------------------------------------------------- concurrency

    def _concurrent(self, stack: Stack, el: Element, n: int) -> None:
        stack.state = "waiting"
        for k in range(1, n + 1):
            child = Stack(id=self._new_id(), root=f"branch {k} of {el.task}", priority=stack.priority,
                          record=None, parent=(stack, el), family=stack.family)
            b = Element(id=self._new_id(), task=child.root, kind="branch", method=None)
            self.session.push_branch(b.id, el.id, k)
            child.elements.append(b)
            stack.children.append(child)
            self.agenda.append(child)
        self._emit("concurrent", stack, branches=[c.id for c in stack.children])

    # ----------------------------------------------- progress control: resources

    def _acquire(self, stack: Stack, el: Element, res: str) -> bool:
        holder = self.resources.get(res)
        if holder is None or holder[0].family is stack.family:
            if holder is None:
                self.session.hold(res, stack.family.id)
            self.resources[res] = (stack, el)
            if res not in el.resources:
                el.resources.append(res)
            self._emit("acquired", stack, resource=res)
            return True
        other, other_el = holder
        if stack.priority > other.family.priority:
            # The victim stops before its next step; a command it is running
            # ends first, so that two stacks never drive the resource at once.
            if "preempted:" + res not in other.suspended_for:
                self._suspend(other.family, f"preempted:{res}")
                self._emit("preempting", stack, resource=res, victim=other.family.id)
            if self._family_running(other.family):
                return False
            self._preempted.setdefault(res, []).append((other, other_el))
            other_el.resources.remove(res)
            self.resources[res] = (stack, el)
            self.session.hold(res, stack.family.id)
            el.resources.append(res)
            self._emit("preempted", stack, resource=res, victim=other.id)
            return True
        if el.blocked_on is None:
            self._emit("waiting", stack, resource=res, holder=other.id)
        return False

    def _still_blocked(self, stack: Stack, res: str) -> bool:
        """A stack waiting for `res` that has no reason to try again yet."""
        holder = self.resources.get(res)
        return (holder is not None and holder[0].family is not stack.family
                and stack.priority <= holder[0].family.priority)

    def _family_running(self, root: Stack) -> bool:
        return any(e.command is not None for s in self.agenda if s.family is root
                   for e in s.elements)

    def _release(self, res: str, stack: Stack) -> None:
        holder = self.resources.pop(res, None)
        if holder is not None:
            self.session.hold(res, 0)
            _, el = holder
            if res in el.resources:
                el.resources.remove(res)
            self._emit("released", stack, resource=res)
        waiting = self._preempted.get(res)
        while waiting:
            other, other_el = waiting.pop()
            if other.finished or other_el not in other.elements:
                continue
            self.resources[res] = (other, other_el)
            other_el.resources.append(res)
            self.session.hold(res, other.family.id)
            self._resume(other.family, f"preempted:{res}")
            break

    def _suspend(self, stack: Stack, why: str) -> None:
        stack.suspended_for.add(why)
        if stack.state in ("active", "waiting"):
            stack.state = "suspended"
        for c in stack.children:
            self._suspend(c, why)
        self._emit("suspended", stack, reason=why)

    def _resume(self, stack: Stack, why: str) -> None:
        stack.suspended_for.discard(why)
        for c in stack.children:
            self._resume(c, why)
        if not stack.suspended_for and stack.state == "suspended":
            stack.state = "waiting" if stack.children else "active"
            self._emit("resumed", stack, reason=why)

    def suspend(self, stack_id: int) -> None:
        """Suspend a stack (and its branches) until resume()."""
        self._suspend(self._stack(stack_id), "user")

    def resume(self, stack_id: int) -> None:
        self._resume(self._stack(stack_id), "user")

    def set_priority(self, stack_id: int, priority: int) -> None:
        self._stack(stack_id).priority = priority

    def _stack(self, sid: int) -> Stack:
        for s in self.agenda:
            if s.id == sid:
                return s
        raise RaeError(f"no stack {sid} in the Agenda")
