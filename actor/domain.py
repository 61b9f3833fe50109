"""Loading a domain and asking the logic engine about it."""
from __future__ import annotations

import json
import math
import numbers
from pathlib import Path
from typing import Optional, Union

from .bridge import Atom, PrologBridge
from .errors import Diagnostic, DomainError, RaeError
from .results import EngineTrees, FlatTrees, Instance, PlanResult, Stats, Status, TreeNode

PathLike = Union[str, Path]


class Domain:
    """A checked domain (and optional problem) loaded into the logic engine.

    Every question about it is answered by the logic programs; this class
    only carries text across the bridge. Make one with `load_domain`.
    """

    def __init__(self, module: str, files: list[str], diagnostics: list[Diagnostic],
                 bridge: PrologBridge):
        self.module = module
        self.files = files
        self.warnings = [d for d in diagnostics if d.severity == "warning"]
        self._bridge = bridge

    def _atom(self) -> Atom:
        return Atom(self.module)

    def symbols(self) -> dict[str, str]:
        """Original names of an imported HDDL domain, by Prolog atom."""
        return dict(self._bridge.call("rae_symbols", self._atom())["symbols"])

    def describe(self) -> dict:
        """Counts of what the domain declares, and its tasks."""
        return self._bridge.call("rae_describe", self._atom())

    def instances(self, task: str) -> list[Instance]:
        """Instances(M, τ, s0): the applicable method instances for `task` in
        the initial state, in method order."""
        out = self._bridge.call("rae_instances", self._atom(), task)
        return [Instance(method=i["method"], bindings=i["bindings"]) for i in out["instances"]]

    def plan(self, task: Optional[str] = None, *, strategy: str = "dfs",
             time_limit: Optional[float] = None, node_limit: Optional[int] = None,
             depth_limit: Optional[int] = None, validate: bool = True,
             prune: bool = True, classical: str = "asp",
             views: Union[bool, str] = True, reach: bool = True) -> PlanResult:
        """SeRPE on `task` from the initial state (or, with no task, on the
        problem's tasks in order). Strategy "dfs" (depth first in method
        order) or "id" (iterative deepening on the refinement depth).
        `prune=False` turns off the look-ahead pruning (logic/prune.pl),
        to measure what it saves; `reach=False` turns off the checks of
        what the tasks left can still bring in and the candidates' order
        they guide (logic/reach.pl), to compare; the plans are the same, as with
        `views=False` (scans over a type answered afresh in every state,
        not by their views: logic/view.pl) and `views="always"` (every
        scan by its view, from its first answer on). `classical`: who
        plans a goal no method applies to, "asp" (clingo, the default: the
        action models as flat rules, else the goal's control graph),
        "graph" (clingo on the control graph only, to compare) or "prolog"
        (iterative deepening up to 8 actions)."""
        opts = plan_options(strategy, time_limit, node_limit, depth_limit, prune=prune,
                            classical=classical, views=views, reach=reach)
        out = self._bridge.call("rae_plan", self._atom(), task or "", opts)
        result = plan_result(out, self._bridge)
        if validate and result.solved:
            result.validation_errors = self.validate_result(result, task)
            result.valid = not result.validation_errors
        return result

    def validate(self, plan: list[str], trees: list[TreeNode],
                 task: Optional[str] = None) -> list[str]:
        """The validator's findings on `plan` with its refinement `trees` for
        `task` (or the problem's tasks) from the initial state; [] if valid."""
        return self._validate_flat(plan, [t.to_flat() for t in trees], task)

    def validate_result(self, result: PlanResult, task: Optional[str] = None) -> list[str]:
        """validate() on a planning result's plan and trees (trees still
        waiting in the engine are validated there, without crossing)."""
        f = result._flat
        if result._trees is None and isinstance(f, EngineTrees) and f.unread:
            return self._bridge.call("rae_validate_ticket", self._atom(), task or "",
                                     json.dumps(result.plan), f.ticket)["errors"]
        return self._validate_flat(result.plan, result.flat_trees(), task)

    def validate_ipc(self, text: str,
                     task: Optional[str] = None) -> tuple[list[str], list[TreeNode], list[str]]:
        """A plan in the competition's format (another planner's, or ours)
        checked against this domain and problem as the competition's
        verifier checks it: the actions replay, every abstract step is
        refined by the method it names (some applicable instance of it, its
        parameters found from the task, the subtasks and the state) into
        the subtasks it lists in execution order, and the goal holds.
        `task`: the tasks the plan is for (default: the problem's). Returns
        the plan, its trees and the validator's findings ([] if valid);
        raises ipc.PlanFormatError for a malformed plan text."""
        from .ipc import ipc_trees

        symbols = self.symbols()
        plan, trees = ipc_trees(text, symbols, "__top" in symbols.values())
        return plan, trees, self.validate(plan, trees, task)

    def _validate_flat(self, plan: list[str], flat: list[list[dict]], task: Optional[str]) -> list[str]:
        out = self._bridge.call("rae_validate", self._atom(), task or "",
                                json.dumps(plan), json.dumps(flat))
        return out["errors"]


def check_limits(**limits) -> None:
    """Search limits are positive numbers (None: no limit): a time limit in
    seconds, finite; node and depth limits whole numbers, a horizon and a
    memory limit (megabytes, 0: none) whole numbers from 0. A zero,
    negative, NaN or infinite one is refused by name, not searched with."""
    for name, v in limits.items():
        if v is None:
            continue
        flag = "--" + name.replace("_", "-")
        if isinstance(v, bool) or not isinstance(v, numbers.Real):
            raise RaeError(f"{flag} must be a number, not {v!r}")
        least = 0 if name in ("horizon", "memory_limit", "max_horizon") else 1
        if name == "time_limit":
            if not math.isfinite(v) or v <= 0:
                raise RaeError(f"{flag} must be a positive number of seconds, not {v}")
        elif not math.isfinite(v) or v != int(v) or v < least:
            raise RaeError(f"{flag} must be a whole number of at least {least}, not {v}")


def plan_options(strategy: str, time_limit, node_limit, depth_limit, horizon=None, *,
                 outcomes: bool = False, stack: Optional[list[int]] = None,
                 prune: bool = True, classical: str = "asp",
                 views: Union[bool, str] = True, reach: bool = True) -> str:
    """The options of a planning call, as the logic engine reads them.
    `outcomes`: the planner may assume the outcomes the domain declares
    (outcome/3), as an actor that replans does; `stack`: element ids whose
    rest the plan must also finish (REAP)."""
    if strategy not in ("dfs", "id"):
        raise RaeError(f"unknown strategy {strategy!r}: use dfs or id")
    check_limits(time_limit=time_limit, node_limit=node_limit, depth_limit=depth_limit,
                 horizon=horizon)
    time_limit = None if time_limit is None else float(time_limit)
    node_limit, depth_limit, horizon = (None if v is None else int(v)
                                        for v in (node_limit, depth_limit, horizon))
    if classical not in ("asp", "graph", "prolog"):
        raise RaeError(f"unknown classical planner {classical!r}: use asp, graph or prolog")
    if views not in (True, False, "always"):
        raise RaeError(f"unknown views setting {views!r}: use True, False or 'always'")
    opts = {"strategy": strategy, "time_limit": time_limit, "node_limit": node_limit,
            "depth_limit": depth_limit, "horizon": horizon, "outcomes": outcomes, "stack": stack,
            "prune": prune, "reach": reach, "classical": classical, "views": views}
    return options_text(opts)


def options_text(opts: dict) -> str:
    """Options as the logic engine reads them: a Prolog list of Key(Value)
    terms, the unset (None) left out; values are atoms, numbers, booleans
    and lists of whole numbers, all made here (reading this costs the
    engine about a quarter of the instructions parsing the same options as
    JSON took)."""
    def value(v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int):
            return str(v)
        if isinstance(v, float):
            return repr(v)
        if isinstance(v, list):
            return "[" + ",".join(str(int(x)) for x in v) + "]"
        if isinstance(v, str) and v.isidentifier() and v[0].islower():
            return v
        raise RaeError(f"bad option value {v!r}")
    return "[" + ",".join(f"{k}({value(v)})" for k, v in opts.items() if v is not None) + "]"


def plan_result(out: dict, bridge: PrologBridge) -> PlanResult:
    """A PlanResult from the logic engine's answer to a planning call: its
    trees stay in the engine until first read (a ticket), then become
    TreeNodes when first read as such."""
    t = out["trees"]
    trees = EngineTrees(bridge, t["ticket"]) if isinstance(t, dict) else FlatTrees(t)
    return PlanResult(status=Status(out["status"]), tasks=out["tasks"], plan=out["plan"],
                      trees=trees, stats=Stats(**out["stats"]))


def load_domain(domain: PathLike, problem: Optional[PathLike] = None) -> Domain:
    """Read, check and load a domain file and optionally a problem file.
    An HDDL domain (a `.hddl` file, or any file that reads as
    `(define (domain ...)`, such as the competitions' `.pddl` ones; with its
    HDDL problem) is translated first.

    Raises DomainError with every diagnostic when a file has errors."""
    from .hddl import hddl_kind

    if str(domain).lower().endswith(".hddl") or hddl_kind(domain) == "domain":
        return _load_hddl(domain, problem)
    if problem is not None and (str(problem).lower().endswith(".hddl")
                                or hddl_kind(problem) == "problem"):
        raise DomainError([Diagnostic("error", str(problem), 0, 0,
                                      f"an HDDL problem needs its HDDL domain; {domain} is a "
                                      "domain in rae's own language")])
    files = [str(Path(domain))] + ([str(Path(problem))] if problem else [])
    _check_text(files)
    bridge = PrologBridge.get()
    out = bridge.call("rae_load", json.dumps(files))
    diags = [Diagnostic(d["severity"], d["file"], d["line"], d["col"], d["message"])
             for d in out["diagnostics"]]
    if out["domain"] is None:
        raise DomainError(diags)
    return Domain(out["domain"], files, diags, bridge)


def _from_translation(d: Diagnostic, path: Path, domain: PathLike, problem: PathLike) -> Diagnostic:
    if d.file != str(path):
        return d
    return Diagnostic(d.severity, str(domain), 0, 0,
                      f"{d.message} (with {Path(problem).name}: line {d.line} of their translation, "
                      "which `rae import` writes out)")


def _check_text(files: list[str]) -> None:
    """Files that are not UTF-8 text are refused before the reader sees them."""
    from .hddl import HddlError, read_text

    for f in files:
        if Path(f).is_file():
            try:
                read_text(f)
            except HddlError as e:
                d = e.diag
                raise DomainError([Diagnostic("error", d.file, d.line, d.col,
                                              "not UTF-8 text (is this a domain file?)")]) from None
        elif Path(f).is_dir():
            raise DomainError([Diagnostic("error", f, 0, 0, "cannot read file: it is a directory")])


def _load_hddl(domain: PathLike, problem: Optional[PathLike]) -> Domain:
    import tempfile

    from .hddl import translate_files

    if not Path(domain).exists():
        raise DomainError([Diagnostic("error", str(domain), 0, 0, "cannot read file: no such file")])
    if problem is None:
        raise DomainError([Diagnostic("error", str(domain), 0, 0,
                                      "an HDDL domain needs its HDDL problem file")])
    if not str(problem).lower().endswith(".hddl") and Path(problem).is_file():
        head = Path(problem).read_text(errors="replace")[:4000].lstrip("\ufeff \t\r\n")
        if not head.startswith(("(", ";")):
            raise DomainError([Diagnostic("error", str(problem), 0, 0,
                                          f"an HDDL domain needs an HDDL problem; this looks like "
                                          "a problem in rae's own language")])
    warnings: list[Diagnostic] = []
    text = translate_files(domain, problem, warnings)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / (Path(problem).stem + ".pl")
        path.write_text(text)
        try:
            dom = load_domain(path)
        except DomainError as e:
            # what the translator let through but the loader refuses: named
            # against the HDDL files, not the translation that is now gone
            raise DomainError([_from_translation(d, path, domain, problem) for d in e.diagnostics]) \
                from None
    dom.files = [str(domain), str(problem)]
    dom.warnings = warnings + dom.warnings
    return dom
