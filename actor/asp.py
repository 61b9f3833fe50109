"""The ASP engine: refinement planning with clingo, to a horizon.

The domain and problem are read once, by the logic engine's reader; the
logic engine then computes the ground control graph of the tasks
(logic/ground.pl: every test, body step, method precondition and action
model evaluated with the same code SeRPE uses, on partial states) and hands
it to clingo as integer facts. The encoding (logic/refine.lp) is
domain-independent: refinement stacks, one per thread (a task of the
problem, or a branch of `concurrent`), interleaved one step at a time. The
horizon (steps of the stacks, not only actions) grows by multi-shot solving
(program parts base / step(t) / check(t) with the external query(t)), so
each step is grounded once; it grows one step at a time up to 4, then by
half of itself (0, 1, 2, 3, 4, 6, 9, 13, 19, ...), since a plan may finish
before the horizon and proving that none fits just below the needed
length is the expensive part. With `optimal`, the least total action cost
among the plans of at most H steps, H the first horizon with a plan (or the
one given) and a few beyond; where the control graph has no cycle, also at
step_bound(), past which no plan goes, so that the least cost is over all
plans (within the stack limit).

For a first plan with several tasks, a second search with the tasks one
after the other (refine.lp's seq(t)) runs beside the interleaved one,
sharing the solver's effort (see solve_facts).

What comes back has the Prolog engine's shape (PlanResult: status, plan,
refinement trees, stats), with the ASP figures in `stats.asp`.
"""
from __future__ import annotations

import contextlib
import json
import re
import resource
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

from .errors import EngineError
from .results import PlanResult, Stats, Status, TreeNode

ENCODING = Path(__file__).resolve().parent.parent / "logic" / "refine.lp"


@dataclass
class Grounded:
    """The control graph as facts, and the tables to read an answer."""

    facts: str
    tasks: list[str]
    actions: dict[int, str]
    task_names: dict[int, str]
    methods: dict[int, tuple[str, str, dict[str, str]]]
    nodes: int
    conditions: int
    facts_count: int
    seconds: float


def _methods(out: dict) -> dict[int, tuple[str, str, dict[str, str]]]:
    """The method table of a grounding answer: id -> (head, task, bindings)."""
    return {i: (h, t, {n: v for n, v in bs}) for i, h, t, bs in out["methods"]}


def ground(domain, task: Optional[str] = None, time_limit: Optional[float] = None) -> Grounded:
    """The control graph of `task` (or the problem's tasks) from the initial
    state; EngineError of kind "time_limit" past `time_limit` seconds."""
    t0 = time.perf_counter()
    out = domain._bridge.call("rae_ground", domain._atom(), task or "",
                              -1.0 if time_limit is None else float(time_limit))
    return Grounded(
        facts=out["facts"], tasks=out["tasks"],
        actions={i: a for i, a in out["actions"]},
        task_names={i: t for i, t in out["task_names"]},
        methods=_methods(out),
        nodes=out["nodes"], conditions=out["conditions"], facts_count=out["facts_count"],
        seconds=time.perf_counter() - t0)


_ROOT = re.compile(r"(?:^|\s)root\(")


def _roots(facts: str) -> int:
    """The root threads: one for each task, or one for all of them when
    they are a total order (an HDDL problem's, ground.pl)."""
    return len(_ROOT.findall(facts))


def _memory_error(e: BaseException) -> bool:
    text = str(e).lower()
    return isinstance(e, MemoryError) or any(
        w in text for w in ("bad_alloc", "memory", "resource temporarily unavailable"))


def plan_asp(domain, task: Optional[str] = None, *, optimal: bool = False,
             horizon: Optional[int] = None, max_horizon: int = 200,
             time_limit: Optional[float] = 60.0, memory_limit_mb: Optional[int] = None,
             max_level: int = 40, validate: bool = True,
             progress: Optional[Callable[[int], None]] = None,
             grounded: Optional[Grounded] = None, slack: int = 6,
             sequential: bool = True, windows: bool = True) -> PlanResult:
    """Plan with clingo. `horizon`: solve at exactly this many steps (a plan
    may finish earlier); otherwise grow it from 0 up to `max_horizon`. With
    `optimal` and no `horizon`, the least cost is sought up to `slack` steps
    beyond the first horizon with a plan (a cheaper plan may need more
    steps of the refinement stacks). With `memory_limit_mb`, clingo runs in
    a child process under that address-space limit: running out of memory
    ends that process, and the answer is memory_limit. `sequential`
    (several tasks, a first plan): also search with the tasks one after
    the other, beside the interleaved search (False: that one alone).
    `windows` (False: for comparison): ground each node only at the steps
    it can be visited in (step_windows)."""
    t_start = time.perf_counter()
    if memory_limit_mb:
        prestart_solver()             # its start overlaps the control graph's
    try:
        g = grounded or ground(domain, task, time_limit)
    except EngineError as e:
        if e.kind != "time_limit":
            raise
        seconds = time.perf_counter() - t_start
        return PlanResult(status=Status.TIME_LIMIT, tasks=[task] if task else [], plan=[], trees=[],
                          stats=Stats(nodes=0, backtracks=0, seconds=seconds, depth=0, engine="asp",
                                      asp={"engine": "asp", "error": str(e), "horizon": None,
                                           "graph_seconds": round(seconds, 6)}))
    info = {"engine": "asp", "ground_nodes": g.nodes, "conditions": g.conditions,
            "facts": g.facts_count, "graph_seconds": round(g.seconds, 6)}
    threads = _roots(g.facts)
    opts = dict(optimal=optimal, horizon=horizon, max_horizon=max_horizon,
                time_limit=None if time_limit is None else max(0.0, time_limit - g.seconds),
                max_level=max_level, slack=slack,
                tasks=threads, sequential_first=sequential, windows=windows)
    if memory_limit_mb:
        out = _solve_in_child(g.facts, opts, memory_limit_mb)
    else:
        out = solve_facts(g.facts, opts, progress)
    status = Status(out["status"])
    for k in ("horizon", "grounding_seconds", "solving_seconds", "ground_size", "undecided_horizons",
              "sequential", "searches", "step_bound"):
        info[k] = out.get(k)
    if out.get("error"):
        info["error"] = out["error"]
    plan: list[str] = []
    trees: list[TreeNode] = []
    info["optimal"] = False
    if status is Status.SOLVED:
        plan, trees = _decode(out["symbols"], g, threads)
        info["cost"] = out["cost"][0] if out["cost"] else len(plan)
        # the search ran to its end: the last model's cost is the least
        # (a plan of cost 0 cannot be bettered: costs are not negative)
        info["optimal"] = bool(optimal and (out.get("proven") or out.get("exhausted")
                                            or info["cost"] == 0))
        # over which plans: all of them when the horizon reached the step
        # bound (or the cost is 0), else those of at most `covered` steps
        info["optimal_over"] = None
        if optimal and (out.get("all_plans") or info["cost"] == 0):
            info["optimal"], info["optimal_over"] = True, "all plans"
        elif info["optimal"]:
            k = out.get("covered") or out.get("horizon")
            info["optimal_over"] = f"plans of at most {k} steps"
    seconds = time.perf_counter() - t_start
    stats = Stats(nodes=g.nodes, backtracks=0, seconds=seconds,
                  depth=max((tr.depth() for tr in trees), default=0), engine="asp", asp=info)
    result = PlanResult(status=status, tasks=g.tasks, plan=plan, trees=trees, stats=stats)
    if validate and result.solved:
        result.validation_errors = domain.validate(plan, trees, task)
        result.valid = not result.validation_errors
    return result


def _solve_child(conn) -> None:
    """A spawned process that solves one job sent through `conn`:
    (facts, opts, memory_limit_mb), its answer sent back. clingo is loaded
    before the job comes, so that a process started ahead of time
    (prestart_solver) has that behind it when the facts are ready."""
    import os

    import clingo  # noqa: F401  (loaded before the limit: the limit is for solving)

    from .child import end_with_parent
    end_with_parent()

    try:
        facts, opts, memory_limit_mb = conn.recv()
    except (EOFError, OSError):       # the parent went away, or needed none
        return
    # clingo's own last words when it cannot allocate go nowhere: the parent
    # reports memory_limit
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)

    with open("/proc/self/statm") as f:
        used = int(f.read().split()[0]) * resource.getpagesize()
    limit = used + memory_limit_mb * 1024 * 1024
    with contextlib.suppress(ValueError, OSError):
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        conn.send(solve_facts(facts, opts))
    except BaseException as e:  # MemoryError and the like: the parent reports it
        with contextlib.suppress(Exception):
            conn.send({"status": Status.MEMORY_LIMIT.value
                       if _memory_error(e) else "error",
                       "error": f"{type(e).__name__}: {e}"})


_warm_lock = threading.Lock()
_warm: Optional[tuple] = None       # (process, connection): a solver waiting for its job


def prestart_solver() -> None:
    """Start the process that will run clingo under the memory limit now, so
    that its start (a fresh Python loading clingo: about 0.4 s here) overlaps
    the work before the solve: reading the domain, the control graph. The
    next `memory_limit_mb` solve of this process takes it; it waits for no
    more than one job and ends with this process."""
    global _warm
    with _warm_lock:
        if _warm is None or not _warm[0].is_alive():
            _discard(_warm)
            _warm = _spawn_solver()


def _spawn_solver() -> tuple:
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    mine, theirs = ctx.Pipe()
    p = ctx.Process(target=_solve_child, args=(theirs,), daemon=True)
    p.start()
    theirs.close()
    return p, mine


def _discard(solver: Optional[tuple]) -> None:
    """A solver process that ended (or will get no job): reaped, its pipe closed."""
    if solver is not None:
        p, conn = solver
        if p.is_alive():
            p.terminate()
        p.join(timeout=5)
        conn.close()


def _take_solver() -> tuple:
    """The solver started ahead, if it still waits; else a new one."""
    global _warm
    with _warm_lock:
        w, _warm = _warm, None
    if w is None or not w[0].is_alive():
        _discard(w)
        w = _spawn_solver()
    return w


def _solve_in_child(facts: str, opts: dict, memory_limit_mb: int) -> dict:
    """solve_facts in a spawned process under an address-space limit."""
    p, mine = _take_solver()
    try:
        mine.send((facts, opts, memory_limit_mb))
    except (BrokenPipeError, OSError):      # it ended before its job: a new one
        _discard((p, mine))
        p, mine = _spawn_solver()
        mine.send((facts, opts, memory_limit_mb))
    wait = None if opts.get("time_limit") is None else opts["time_limit"] + 10.0
    try:
        if mine.poll(wait):
            try:
                out = mine.recv()
            except (EOFError, OSError):      # it died (a reset pipe, as well as an ended one)
                out = None
        else:
            out = {"status": Status.TIME_LIMIT.value}
    finally:
        _discard((p, mine))
    if out is None:          # the process died: clingo aborts when memory runs out
        out = {"status": Status.MEMORY_LIMIT.value,
               "error": f"clingo stopped (exit {p.exitcode}) under the {memory_limit_mb} MB limit"}
    if out.get("status") == "error":
        raise EngineError(f"clingo: {out.get('error')}")
    return out


def _plain(sym):
    """A clingo symbol as plain data (picklable): numbers as int, functions
    as (name, args)."""
    import clingo

    if sym.type == clingo.SymbolType.Number:
        return sym.number
    return (sym.name, tuple(_plain(a) for a in sym.arguments))


def solve_facts(facts: str, opts: dict, progress: Optional[Callable[[int], None]] = None) -> dict:
    """The multi-shot solving loop over the facts of a control graph; plain
    data out: status, the shown atoms of the best model, cost, horizon,
    ground size and times. `opts`: optimal, horizon, max_horizon, slack,
    time_limit, max_level, tasks (how many root
    tasks: more than one, and no optimum asked, adds the sequential
    search), sequential_first (False: the interleaved search alone),
    windows (False: no step_windows facts, every node at every step),
    encoding ("flat": the facts are a whole flat program)."""
    import clingo

    optimal, horizon = opts.get("optimal", False), opts.get("horizon")
    max_horizon, slack = opts.get("max_horizon", 200), opts.get("slack", 6)
    max_level = opts.get("max_level", 40)
    time_limit = opts.get("time_limit")
    t_start = time.perf_counter()
    deadline = None if time_limit is None else t_start + time_limit
    args = ["--warn=none", f"-c maxlevel={max_level}"]
    flat = opts.get("encoding") == "flat"      # flat rules (logic/flat.pl) come whole
    least, bound = 0, None                     # no plan has fewer steps, or more
    if not flat:
        graph = _read_graph(facts)
        # when each node can be visited; the most steps a plan can take (an
        # optimum proved there is over all plans, and a horizon there with
        # none says that there is none), unless the stack or horizon limits
        # cut plans off
        windows_text, least = step_windows(graph, opts.get("windows", True))
        facts = f"{facts} {windows_text}"
        sb = step_bound(graph)
        if sb is not None and sb[1] <= max_level and sb[0] <= max_horizon:
            bound = sb[0]
    windows = time.perf_counter() - t_start
    main = _Search(clingo.Control(args), facts, flat, optimal)
    searches = [main]
    # A first plan for several tasks: a second search, over a second
    # control with the tasks one after the other (refine.lp's seq(t)), runs
    # beside the interleaved one, each horizon by horizon; the one that has
    # spent less (_Search.effort: conflicts, solve calls, atoms grounded)
    # goes next. Sequential plans are a far smaller search, so where one
    # exists it is found long before the interleaved search has refuted the
    # short horizons; where none does (the notes' two robots), propagation
    # refutes its horizons and it spends only their grounding.
    if not optimal and horizon is None and opts.get("tasks", 1) > 1 and not flat \
            and opts.get("sequential_first", True):
        searches.insert(0, _Search(clingo.Control(args), facts, flat, False, sequential=True))
    grounding, solving = windows, 0.0
    best: dict = {}

    def on_model(m):
        best["symbols"] = [_plain(x) for x in m.symbols(shown=True)]
        best["cost"] = list(m.cost)
        best["proven"] = m.optimality_proven

    def timed_out() -> bool:
        return deadline is not None and time.perf_counter() > deadline

    def remaining() -> Optional[float]:
        return None if deadline is None else max(0.0, deadline - time.perf_counter())

    status: Optional[Status] = None
    error = None
    found: Optional[_Search] = None
    sr = main
    try:
        g0 = time.perf_counter()
        for sr in searches:
            sr.grow(0, horizon if horizon is not None else min(least, max_horizon))
        grounding += time.perf_counter() - g0
        while True:
            sr = min((x for x in searches if x.alive), key=lambda x: x.effort)
            t = sr.t
            if progress and sr is main:
                progress(t)
            sr.ctl.assign_external(clingo.Function("query", [clingo.Number(t)]), True)
            s0 = time.perf_counter()
            # a horizon below the last one tried may take long to prove
            # plan-free: give it as much search as was done so far, counted
            # in conflicts (so that the answer does not depend on how busy
            # the machine is), then move on to a larger horizon (where a
            # plan is easier found)
            budget = None
            if horizon is None and t < max_horizon:
                budget = max(MIN_CONFLICTS, sr.conflicts)
            finished, res = _solve(sr.ctl, on_model, remaining(), budget)
            sr.spent(_conflicts(sr.ctl))
            solving += time.perf_counter() - s0
            if budget is not None and res.unknown and not res.satisfiable and not timed_out():
                sr.undecided.append(t)         # undecided: try further out
            if res.satisfiable and optimal and not (finished and res.exhausted) \
                    and budget is not None and not timed_out():
                # a plan at this horizon: now the whole remaining time
                # for proving the least cost
                s0 = time.perf_counter()
                finished, res2 = _solve(sr.ctl, on_model, remaining())
                solving += time.perf_counter() - s0
                if res2.satisfiable:
                    res = res2
            if res.satisfiable:
                status, found = Status.SOLVED, sr
                best["exhausted"] = res.exhausted and finished
                best["horizon"] = t
                if optimal and horizon is None and (slack > 0 or bound):
                    _widen(sr, t, slack, best, on_model, deadline, bound)
                break
            if not finished:
                status = Status.TIME_LIMIT
                break
            if sr is main and bound is not None and t >= bound and not res.unknown:
                status = Status.NO_PLAN        # refuted where every plan would fit
                break
            if horizon is not None or t >= max_horizon:
                sr.alive = False               # no plan within the horizon
                if sr is main:
                    status = Status.DEPTH_LIMIT
                    break
                continue
            if timed_out():
                status = Status.TIME_LIMIT
                break
            sr.ctl.release_external(clingo.Function("query", [clingo.Number(t)]))
            g0 = time.perf_counter()
            nxt = min(max_horizon, t + 1 if t < 4 else t + max(1, t // 2))
            if bound is not None and t < bound < nxt:
                nxt = bound                    # the horizon where no plan is cut off
            sr.grow(t + 1, nxt)
            grounding += time.perf_counter() - g0
    except RuntimeError as e:
        if not _memory_error(e):
            raise EngineError(f"clingo: {e}") from None
        status, error = Status.MEMORY_LIMIT, str(e)
    except MemoryError as e:
        status, error = Status.MEMORY_LIMIT, str(e) or "out of memory"

    # the figures of the search that found the plan (else the interleaved one)
    sr = found or main
    ground_size = None
    if status is not Status.MEMORY_LIMIT:
        with contextlib.suppress(Exception):
            ground_size = {k: int(_statistic(sr.ctl, ("problem", "lp", k))) for k in ("atoms", "rules")}
        if ground_size is None:
            with contextlib.suppress(KeyError, TypeError, RuntimeError):
                lp = sr.ctl.statistics["problem"]["lp"]
                ground_size = {"atoms": int(lp["atoms"]), "rules": int(lp["rules"])}
    if status is Status.SOLVED and "symbols" not in best:
        status = Status.TIME_LIMIT
    out = {"status": status.value, "horizon": best.get("horizon", sr.t),
           "grounding_seconds": round(grounding, 6), "solving_seconds": round(solving, 6),
           "ground_size": ground_size, "undecided_horizons": sr.undecided, "error": error,
           "sequential": sr.sequential, "step_bound": bound,
           # with two searches, how far each went
           "searches": {("sequential" if x.sequential else "interleaved"): x.t for x in searches}
           if len(searches) > 1 else None}
    if status is Status.SOLVED:
        out.update(symbols=best["symbols"], cost=best["cost"], proven=best.get("proven"),
                   exhausted=best.get("exhausted"), covered=best.get("covered"),
                   all_plans=bool(best.get("all_plans")))
    return out


MIN_CONFLICTS = 2000       # the least a horizon below a plan gets


# Grounding counts in a search's effort: a search whose horizons are
# refuted by propagation alone (the sequential one, where there is no such
# plan) would otherwise ground horizon after horizon for nothing (the
# two-robot example: to horizon 200, 274,000 atoms, while the interleaved
# search found its plan at 9). Measured here on these programs: about 7 us
# to ground an atom, 0.2-0.3 ms a conflict, so 25 atoms weigh somewhat
# less than a conflict's time.
ATOMS_PER_CONFLICT = 25


class _Search:
    """One multi-shot search of solve_facts: a control over the facts and
    the encoding (with refine.lp's seq(t) when `sequential`), the horizon
    it is at, and what it has spent."""

    def __init__(self, ctl, facts: str, flat: bool, optimal: bool, sequential: bool = False):
        self.ctl, self.sequential = ctl, sequential
        ctl.configuration.solve.opt_mode = "opt" if optimal else "ignore"
        ctl.add("base", [], facts)
        if not flat:
            ctl.load(str(ENCODING))
        self.t = 0
        self.conflicts = 0             # the solver's conflicts so far
        # conflicts, one for each solve call, and one for each
        # ATOMS_PER_CONFLICT atoms grounded
        self.effort = 0.0
        self.atoms = 0
        self.undecided: list[int] = [] # horizons left undecided (the budget ran out)
        self.alive = True

    def grow(self, first: int, last: int) -> None:
        """Ground base (first = 0), the steps first..last and the check at last."""
        import clingo

        parts = [("base", [])] if first == 0 else []
        for k in range(max(first, 1), last + 1):
            parts.append(("step", [clingo.Number(k)]))
            if self.sequential:
                parts.append(("seq", [clingo.Number(k)]))
        self.ctl.ground(parts + [("check", [clingo.Number(last)])])
        self.t = last
        atoms = len(self.ctl.symbolic_atoms)
        self.effort += (atoms - self.atoms) / ATOMS_PER_CONFLICT
        self.atoms = atoms

    def spent(self, conflicts: int) -> None:
        """After a solve call: its conflicts."""
        self.conflicts += conflicts
        self.effort += conflicts + 1

_FACT = re.compile(r"\b(out|lit|o_act|o_set|o_nop|o_call|o_ret|o_goal|o_fail|o_fork|o_branch|"
                   r"inst|entry|root|goal_task|cl_action|aleaf|cleaf|gleaf|pgoal)\(([-0-9,\s]*)\)")


@dataclass
class _Graph:
    """The control graph's facts that step_bound and step_windows read."""

    outs: dict = field(default_factory=dict)      # node -> [(o_* name, args)]
    conds: dict = field(default_factory=dict)     # (node, outcome) -> condition
    haslit: set = field(default_factory=set)      # conditions with a literal
    insts: dict = field(default_factory=dict)     # task -> [instance]
    entry: dict = field(default_factory=dict)     # instance -> entry node
    branches: dict = field(default_factory=dict)  # (node, outcome) -> [branch entry]
    roots: list = field(default_factory=list)
    goals: set = field(default_factory=set)       # goal tasks
    classical: list = field(default_factory=list) # the classical fallback's actions
    asked: list = field(default_factory=list)     # ("a", A, C), ("t", T, C), ("g", 0, C)

    def entries(self, t: int) -> list[int]:
        return [self.entry[m] for m in self.insts.get(t, []) if m in self.entry]

    def edges(self, n: int, ret: Callable[[int], Optional[int]]):
        """(steps, next node) from a visit of node n: a command, assignment
        or fork one step on (a fork's branches too), a call's instances'
        entries in the same step, and its return point ret(task) steps on
        (None: it is never reached)."""
        for name, a in self.outs.get(n, []):
            if name in ("o_act", "o_set", "o_nop"):
                yield 1, a[-1]
            elif name == "o_fork":
                yield 1, a[2]
                for b in self.branches.get((a[0], a[1]), []):
                    yield 1, b
            elif name == "o_call":
                for e in self.entries(a[2]):
                    yield 0, e
                w = ret(a[2])
                if w is not None:
                    yield w, a[3]


def _read_graph(facts: str) -> _Graph:
    g = _Graph()
    for name, args in _FACT.findall(facts):
        a = [int(x) for x in args.split(",")] if args.strip() else []
        if name == "out":
            g.conds[(a[0], a[1])] = a[2]
        elif name in ("aleaf", "gleaf", "cleaf"):
            g.asked.append(("a" if name == "aleaf" else "t", a[0], a[1]))
        elif name == "pgoal":
            g.asked.append(("g", 0, a[0]))
        elif name == "lit":
            g.haslit.add(a[0])
        elif name == "root":
            g.roots.append(a[1])
        elif name == "inst":
            g.insts.setdefault(a[0], []).append(a[1])
        elif name == "entry":
            g.entry[a[0]] = a[1]
        elif name == "o_branch":
            g.branches.setdefault((a[0], a[1]), []).append(a[3])
        elif name == "goal_task":
            g.goals.add(a[0])
        elif name == "cl_action":
            g.classical.append(a[0])
        else:
            g.outs.setdefault(a[0], []).append((name, a))
    return g


def step_bound(facts: "str | _Graph") -> Optional[tuple[int, int]]:
    """(steps, levels): the most steps of the refinement stacks any
    complete plan of the control graph can take, and the deepest stack it
    can need; None if that is unbounded: a call that can reach itself (a
    recursive task, a loop), or a goal that may fall back on classical
    planning (any number of actions). Each outcome is one step, except a
    call that pushes an instance: the instance's body goes on in the same
    step. Frames that only return are left in the step that reaches them,
    so a plan may take fewer. Solving at this horizon covers every plan, so
    an optimum proved there is the least cost of all plans, not only of the
    short ones."""
    g = _read_graph(facts) if isinstance(facts, str) else facts
    if g.goals or not g.roots:                   # a goal: any number of actions
        return None
    outs, insts, entry, branches, roots = g.outs, g.insts, g.entry, g.branches, g.roots
    memo: dict[int, tuple[int, int]] = {}

    def node(n: int) -> tuple[int, int]:
        """(steps, levels) from node n at the top of its frame to its return:
        depth first, iteratively (graphs can be deeper than Python's stack);
        a successor still on the path is a cycle."""
        if n in memo:
            return memo[n]
        path = {n}
        stack = [(n, iter(successors(n)))]
        while stack:
            m, todo = stack[-1]
            k = next((k for k in todo if k not in memo), None)
            if k is None:
                memo[m] = combine(m)
                path.discard(m)
                stack.pop()
            elif k in path:
                raise _Unbounded
            else:
                path.add(k)
                stack.append((k, iter(successors(k))))
        return memo[n]

    def successors(m: int) -> list[int]:
        return list(dict.fromkeys(k for _, k in g.edges(m, lambda t: 0)))

    def combine(m: int) -> tuple[int, int]:
        steps, levels = 0, 1
        for name, a in outs.get(m, []):
            if name in ("o_act", "o_set", "o_nop"):
                s2, l2 = memo[a[-1]]
                steps, levels = max(steps, 1 + s2), max(levels, l2)
            elif name == "o_call":
                body = [memo[entry[i]] for i in insts.get(a[2], []) if i in entry]
                s2, l2 = memo[a[3]]
                # the push and the body's first step are one step; a goal
                # that already holds takes one
                steps = max(steps, max([1, *(b[0] for b in body)]) + s2)
                levels = max(levels, l2, 1 + max((b[1] for b in body), default=0))
            elif name == "o_fork":
                bs = [memo[e] for e in branches.get((a[0], a[1]), [])]
                s2, l2 = memo[a[2]]
                steps = max(steps, 1 + sum(b[0] for b in bs) + s2)
                levels = max(levels, l2, *(b[1] for b in bs))
            else:                                # o_ret, o_goal, o_fail: one step
                steps = max(steps, 1)
        return steps, levels

    try:
        found = [node(r) for r in roots]
    except _Unbounded:
        return None
    return sum(f[0] for f in found), max((f[1] for f in found), default=0)


INF = float("inf")


def step_windows(facts: "str | _Graph", bounded: bool = True) -> tuple[str, int]:
    """Facts bounding when each node, task and action can be met, so that
    clingo grounds no step of the refinement stacks that cannot happen
    (refine.lp: win/3, twin/3, cwin/3; #sup for no bound).

    - The earliest step a node can be visited in (win(N, E, _)): a shortest
      path from the roots, where a command, assignment or fork takes one
      step, a call goes on to its instances' entries in the same step, and
      its return point comes at least rmin(T) steps later: the fewest steps
      any instance of T takes to return (0 for a goal, which may hold, or a
      body that returns at once). These are the least solutions of
      equations of sums and minima, found smallest first (Knuth's
      generalisation of Dijkstra's algorithm), so they are exact lower
      bounds, with no iteration left unfinished.
    - The latest (win(N, _, U)): only with one root thread and no
      `concurrent` (each step is then a step of that thread) and no goal
      that may fall back on classical planning, in a control graph without
      cycles: the longest such path, with rmax(T) the most steps an
      instance takes (a return one step, a frame that only returns none:
      it is left in the step that reaches it).
    - twin(T, E, U): the window of the nodes that call task T;
      cwin(C, E, U): of the questions that ask condition C (the nodes
      whose outcomes it selects, the actions they run, the tasks they
      call, the problem's goal at any step; the classical fallback's
      actions at any step).
    A node the roots cannot reach gets no window: it is never visited.
    Also returned: the fewest steps any plan takes, the sum over the root
    threads of their rmin (one thread steps at a time), where the horizon
    starts. `bounded` False: every node, task and action gets the window
    of all steps, and the horizon starts at 0 (to compare with)."""
    import heapq

    g = _read_graph(facts) if isinstance(facts, str) else facts
    outs, conds, insts, roots, goals = g.outs, g.conds, g.insts, g.roots, g.goals
    branches, entries = g.branches, g.entries
    if not roots:
        return "", 0
    if not bounded:
        return " ".join([f"win({n},0,#sup)." for n in outs]
                        + [f"twin({t},0,#sup)." for t in set(insts) | goals]
                        + [f"cwin({c},0,#sup)." for c in set(conds.values()) | {c for *_, c in g.asked}]
                        ), 0

    def pureret(n: int) -> bool:                 # refine.lp's pureret/1
        o = outs.get(n, [])
        return len(o) == 1 and o[0][0] == "o_ret" and conds.get((n, o[0][1][1])) not in g.haslit

    # rmin: rules (head, constant, inputs), solved least first; a node is
    # its id, a task T is -1 - T
    rules: list[tuple[int, int, tuple]] = []
    for n, os_ in outs.items():
        for name, a in os_:
            if name in ("o_ret", "o_goal"):
                rules.append((n, 0, ()))
            elif name in ("o_act", "o_set", "o_nop"):
                rules.append((n, 1, (a[-1],)))
            elif name == "o_fork":
                rules.append((n, 1, (a[2],)))
            elif name == "o_call":
                rules.append((n, 0, (-1 - a[2], a[3])))
    for t in set(insts) | goals:
        if t in goals:
            rules.append((-1 - t, 0, ()))
        for e in entries(t):
            rules.append((-1 - t, 0, (e,)))
    rmin: dict[int, int] = {}
    waiting: dict[int, list[int]] = {}
    pending = []
    heap: list = []
    for i, (head, c, ins) in enumerate(rules):
        pending.append(len(ins))
        for x in ins:
            waiting.setdefault(x, []).append(i)
        if not ins:
            heapq.heappush(heap, (c, head))
    while heap:
        v, key = heapq.heappop(heap)
        if key in rmin:
            continue
        rmin[key] = v
        for i in waiting.get(key, []):
            pending[i] -= 1
            if pending[i] == 0:
                head, c, ins = rules[i]
                if head not in rmin:
                    heapq.heappush(heap, (c + sum(rmin[x] for x in ins), head))

    # the earliest visits: Dijkstra from the roots
    early: dict[int, int] = {}
    heap = [(0, r) for r in roots]
    while heap:
        d, n = heapq.heappop(heap)
        if n in early:
            continue
        early[n] = d
        for w, m in g.edges(n, lambda t: rmin.get(-1 - t)):
            if m not in early:
                heapq.heappush(heap, (d + w, m))

    late = _latest(g, pureret, early) if len(roots) == 1 and not branches and not goals else None

    def win(n: int) -> tuple[int, object]:
        return early[n], (late[n] if late is not None else INF)

    out = []
    twin: dict[int, list] = {}
    awin: dict[int, list] = {}
    for n in early:
        e, u = win(n)
        out.append(f"win({n},{e},{_sup(u)}).")
        for name, a in outs.get(n, []):
            if name == "o_call":
                w = twin.setdefault(a[2], [e, u])
            elif name == "o_act":
                w = awin.setdefault(a[2], [e, u])
            else:
                continue
            w[0], w[1] = min(w[0], e), max(w[1], u)
    for a in g.classical:
        awin[a] = [0, INF]
    out += [f"twin({t},{e},{_sup(u)})." for t, (e, u) in twin.items()]
    # a condition's window: the union of those of the questions that ask it
    cwin: dict[int, list] = {}

    def widen(c: int, w) -> None:
        x = cwin.setdefault(c, [w[0], w[1]])
        x[0], x[1] = min(x[0], w[0]), max(x[1], w[1])

    for (n, _), c in conds.items():
        if n in early:
            widen(c, win(n))
    for kind, k, c in g.asked:
        w = (0, INF) if kind == "g" else (awin if kind == "a" else twin).get(k)
        if w is not None:
            widen(c, w)
    out += [f"cwin({c},{e},{_sup(u)})." for c, (e, u) in cwin.items()]
    least = sum(rmin.get(r, 0) for r in roots)
    return " ".join(out), least


def _sup(u) -> str:
    return "#sup" if u == INF else str(u)


def _latest(g: "_Graph", pureret, early) -> Optional[dict[int, int]]:
    """The latest visit of each node reached, one thread's steps (see
    step_windows); None when a cycle makes it unbounded."""
    import graphlib

    # rmax of the nodes, deepest first (a node after the nodes it leads to)
    try:
        order = list(graphlib.TopologicalSorter(
            {n: [m for _, m in g.edges(n, lambda t: 0)] for n in early}).static_order())
    except graphlib.CycleError:
        return None
    rmax: dict[int, int] = {}
    tmax: dict[int, int] = {}

    def task_max(t: int) -> int:
        if t not in tmax:
            tmax[t] = max((rmax.get(e, 0) for e in g.entries(t)), default=0)
        return tmax[t]

    for n in order:                              # successors come first
        best = 0
        for name, a in g.outs.get(n, []):
            if name in ("o_ret", "o_goal"):
                best = max(best, 0 if pureret(n) else 1)
            elif name in ("o_act", "o_set", "o_nop"):
                best = max(best, 1 + rmax.get(a[-1], 0))
            elif name == "o_call":
                best = max(best, task_max(a[2]) + rmax.get(a[3], 0))
        rmax[n] = best
    late: dict[int, int] = {r: 0 for r in g.roots}
    for n in reversed(order):                    # predecessors first
        d = late.get(n, 0)
        late[n] = d
        for w, m in g.edges(n, task_max):
            if late.get(m, -1) < d + w:
                late[m] = d + w
    return late


class _Unbounded(Exception):
    """A cycle in the control graph."""


def _solve(ctl, on_model, seconds: Optional[float], conflicts: Optional[int] = None):
    """One solve call, interrupted after `seconds` (None: no limit), stopped
    after `conflicts` conflicts (None: no limit; the result is then
    unknown): (finished, result)."""
    ctl.configuration.solve.solve_limit = "umax" if conflicts is None else str(conflicts)
    with ctl.solve(on_model=on_model, async_=True) as h:
        finished = h.wait(seconds) if seconds is not None else h.wait()
        if not finished:
            h.cancel()
        return finished, h.get()


def _conflicts(ctl) -> int:
    """The conflicts of the last solve call. `ctl.statistics` builds the
    whole tree of about 600 values as dicts (1.3 ms a call, a tenth of a
    small plan's solving); this walks clingo's C interface to the one value,
    and falls back on the dict where that interface is not as expected."""
    with contextlib.suppress(Exception):
        return int(_statistic(ctl, ("solving", "solvers", "conflicts")))
    with contextlib.suppress(KeyError, TypeError, RuntimeError):
        return int(ctl.statistics["solving"]["solvers"]["conflicts"])
    return 0


def _statistic(ctl, path: tuple[str, ...]) -> float:
    """One value of the last solve call's statistics, by its path of keys."""
    from clingo._internal import _c_call, _ffi, _lib

    stats = _c_call("clingo_statistics_t*", _lib.clingo_control_statistics, ctl._rep)
    key = _c_call(_ffi.new("uint64_t*"), _lib.clingo_statistics_root, stats)
    for name in path:
        key = _c_call(_ffi.new("uint64_t*"), _lib.clingo_statistics_map_at, stats, key, name.encode())
    return _c_call("double", _lib.clingo_statistics_value_get, stats, key)


def _widen(sr: "_Search", t: int, slack: int, best: dict, on_model, deadline,
           bound: Optional[int] = None) -> None:
    """Optimal mode: look for cheaper plans at horizons t+1 .. t+slack, and
    at `bound` (step_bound/1: no plan needs more steps) when there is one.
    best["covered"] is the largest horizon whose every plan was weighed
    (its solve ran to the end); best["all_plans"] whether that covers all
    plans."""
    import clingo

    found = dict(best)
    found["covered"] = t if best.get("exhausted") else None
    horizons = list(range(t + 1, t + slack + 1))
    if bound is not None:
        horizons = [k for k in horizons if k < bound] + ([bound] if bound > t else [])
    prev = t
    for k in horizons:
        if deadline is not None and time.perf_counter() > deadline:
            break
        sr.ctl.release_external(clingo.Function("query", [clingo.Number(prev)]))
        sr.grow(prev + 1, k)
        sr.ctl.assign_external(clingo.Function("query", [clingo.Number(k)]), True)
        prev = k
        best.clear()
        remaining = None if deadline is None else max(0.0, deadline - time.perf_counter())
        done, res = _solve(sr.ctl, on_model, remaining)
        if res.satisfiable and "cost" in best and best["cost"] < found["cost"]:
            found = dict(best, exhausted=res.exhausted and done, horizon=k,
                         covered=found.get("covered"))
        if not done:
            break
        found["covered"] = k                     # every plan of at most k steps weighed
    found["all_plans"] = bound is not None and found.get("covered") is not None \
        and found["covered"] >= bound
    best.clear()
    best.update(found)


def _decode(symbols, g: Grounded, nthreads: int) -> tuple[list[str], list[TreeNode]]:
    """The plan and the refinement trees from the shown atoms of a model
    (as plain (name, args) data): act/3, call/5, scall/6, reached/5,
    clcall/3, ret/2, pop/3, fork/4 (skipto/5 orders a step's skips),
    replayed per thread in time order."""
    # A step is a chain (refine.lp): level by level from the bottom up, the
    # calls that did not push (a goal that held, a body that returned at
    # once: scall, reached) in the order of their return points (skipto),
    # then the call that pushed the next level; then the outcome that ends
    # the step, the return of the top frame, and the frames left as it
    # unwinds (pop/3), from the top down.
    succ: dict = {}                              # (thread, level, step) -> {node: return point}
    for name, args in symbols:
        if name == "skipto":
            th, level, n, n2, t = args
            succ.setdefault((th, level, t), {})[n] = n2
    order: dict = {}                             # (thread, level, step) -> {node: position}
    for key, nxt in succ.items():
        k = next(iter(set(nxt) - set(nxt.values())), None)   # the one no other leads to
        seq: list = []
        while k in nxt and k not in seq:
            seq.append(k)
            k = nxt[k]
        order[key] = {n: i for i, n in enumerate(seq)}
    rank = {"call": 0, "scall": 0, "reached": 0, "act": 1, "clcall": 1, "fork": 1, "ret": 2, "pop": 3}
    events = []
    for name, args in symbols:
        if name == "skipto":
            continue
        t = args[-1]
        if name == "call":                      # the push from level L - 1: after its skips
            key = (args[3] - 1, float("inf"))
        elif name in ("scall", "reached"):
            level, n = args[-3], args[-2]
            key = (level, order.get((args[0], level, t), {}).get(n, 0))
        elif name == "pop":
            key = (-args[1], 0)
        else:
            key = (0, 0)
        events.append((t, rank[name], key, name, args))
    events.sort(key=lambda e: e[:3])
    roots: list[list[TreeNode]] = [[] for _ in range(nthreads)]
    stacks: dict = {("r", (k + 1,)): [roots[k]] for k in range(nthreads)}
    forks: dict = {}
    plan: list[str] = []

    def frames(th) -> list[list[TreeNode]]:
        st = stacks.get(th)
        if not st:                               # a branch starting: its list in the fork node
            parent, n, i, b = th[1]
            node = forks[(parent, n, i)]
            while len(node.branches) < b:
                node.branches.append([])
            st = stacks[th] = [node.branches[b - 1]]
        return st

    for *_, name, args in events:
        th = args[0]
        st = frames(th)
        if name == "act":
            a = g.actions[args[1]]
            plan.append(a)
            st[-1].append(TreeNode(kind="action", action=a))
        elif name in ("call", "scall"):        # scall: a body that returned at once
            head, task, bindings = g.methods[args[2]]
            node = TreeNode(kind="method", task=task, method=head, bindings=dict(bindings))
            st[-1].append(node)
            if name == "call":
                st.append(node.children)
        elif name == "clcall":                   # the classical fallback for a goal
            node = TreeNode(kind="method", task=g.task_names[args[1]], method="classical")
            st[-1].append(node)
            st.append(node.children)
        elif name == "reached":
            st[-1].append(TreeNode(kind="reached", task=g.task_names[args[1]]))
        elif name in ("ret", "pop"):
            st.pop()
        elif name == "fork":
            node = TreeNode(kind="concurrent", branches=[])
            st[-1].append(node)
            forks[(th, args[1], args[2])] = node
    # a root thread's code is its task, or all the tasks in their order
    trees = [node for r in roots for node in r]
    return plan, trees


def plan_classical(domain, goal: str, *, encoding: str = "flat", time_limit: Optional[float] = 60.0,
                   max_horizon: int = 16) -> dict:
    """The classical fallback on its own: a shortest plan after which test
    `goal` holds, from the initial state, by clingo, as SeRPE asks for it
    (least cost at the first horizon with a plan, up to `max_horizon`).
    `encoding`: "flat" (the action models as flat rules, logic/flat.pl)
    or "graph" (the control graph of achieve(goal), logic/ground.pl, in
    logic/refine.lp's classical frame). Plain data: status, plan, horizon,
    ground size, the seconds of making the program, grounding and
    solving, and in all."""
    t0 = time.perf_counter()
    opts = {"time_limit": time_limit, "max_horizon": max_horizon, "optimal": True, "slack": 0}
    if encoding == "flat":
        prog = domain._bridge.call("rae_flat_classical", domain._atom(), goal)
        made = time.perf_counter() - t0
        out = solve_facts(prog["program"], dict(opts, encoding="flat"))
        steps = sorted((args[1], args[0]) for name, args in out.get("symbols", []) if name == "occ")
        plan = [prog["actions"][i - 1] for _, i in steps]
    elif encoding == "graph":
        g = ground(domain, f"achieve({goal})")
        made = g.seconds
        out = solve_facts(g.facts, opts)
        plan = _decode(out["symbols"], g, len(g.tasks))[0] if out["status"] == "solved" else []
    else:
        raise EngineError(f"unknown encoding {encoding!r}: use flat or graph", "error")
    return {"status": out["status"], "plan": plan, "horizon": out.get("horizon"),
            "ground_size": out.get("ground_size"), "program_seconds": round(made, 6),
            "grounding_seconds": out.get("grounding_seconds"),
            "solving_seconds": out.get("solving_seconds"),
            "seconds": round(time.perf_counter() - t0, 6)}


def instances_asp(domain, task: str) -> list:
    """Instances(M, τ, s0) by clingo, in method order. The preconditions are
    compiled into flat rules (instances_flat) when they are in that
    encoding's fragment; otherwise the control graph answers (the method
    instances whose condition leaf holds in the initial state)."""
    try:
        return instances_flat(domain, task)
    except EngineError as e:
        if e.kind != "unsupported":
            raise
    return instances_graph(domain, task)


def instances_graph(domain, task: str) -> list:
    """Instances(M, τ, s0) from the control graph (logic/ground.pl), in
    method order and, within a method, in the Prolog engine's order."""
    import clingo
    from .results import Instance

    out = domain._bridge.call("rae_ground_instances", domain._atom(), task)
    methods = _methods(out)
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], out["facts"])
    ctl.load(str(ENCODING))
    ctl.ground([("base", [])])
    found: list[tuple[int, int]] = []
    with ctl.solve(yield_=True) as h:
        for m in h:
            found = [(s.arguments[2].number, s.arguments[1].number)
                     for s in m.symbols(atoms=True) if s.name == "instance"]
            break
    # method order: the position of each instance in the leaf that holds
    return [Instance(method=methods[i][0], bindings=dict(methods[i][2])) for _, i in sorted(found)]


def instances_flat(domain, task: str) -> list:
    """Instances(M, τ, s0) from flat rules (logic/flat.pl): one rule per
    method over the state's entries, the objects' types and the rigid
    relations' tuples, so clingo's grounder joins each precondition's
    literals in the order it finds best. The same set of instances as the
    Prolog engine; in method order, within a method in the standard order of
    their bindings."""
    import clingo

    from .results import Instance

    out = domain._bridge.call("rae_flat_instances", domain._atom(), task)
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], out["program"])
    ctl.ground([("base", [])])
    found: list = []
    with ctl.solve(yield_=True) as h:
        for m in h:
            for s in m.symbols(atoms=True):
                if s.name == "inst" and len(s.arguments) == 2:
                    found.append([s.arguments[0].number,
                                  [_flat_value(a) for a in s.arguments[1].arguments]])
            break
    res = domain._bridge.call("rae_flat_render", domain._atom(), task, json.dumps(found))
    return [Instance(method=i["method"], bindings=dict(i["bindings"])) for i in res["instances"]]


def _flat_value(sym):
    import clingo

    if sym.type == clingo.SymbolType.String:
        return sym.string
    if sym.type == clingo.SymbolType.Number:
        return sym.number
    raise EngineError(f"the flat encoding of Instances gave a value it cannot read: {sym}", "error")
