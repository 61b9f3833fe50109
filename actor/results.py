"""Outcomes of planning as plain data classes."""
from __future__ import annotations

import contextlib
import enum
import gc
import weakref
from dataclasses import dataclass, field
from typing import Iterator, Optional


@contextlib.contextmanager
def gc_paused() -> Iterator[None]:
    """No cyclic garbage collection while a large answer becomes objects:
    decoding a plan and its tree allocates thousands of objects, none of them
    in a cycle, and the collections that allocation triggers walk the whole
    heap (2 of the 3 ms a 50-block plan's tree took to build)."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


class Status(str, enum.Enum):
    """How a search ended. Each limit is its own outcome."""

    SOLVED = "solved"
    NO_PLAN = "no_plan"  # the whole search space was explored
    TIME_LIMIT = "time_limit"
    NODE_LIMIT = "node_limit"
    DEPTH_LIMIT = "depth_limit"  # no plan within the depth bound; deeper ones may exist
    MEMORY_LIMIT = "memory_limit"  # the logic engine's stacks are full
    HORIZON = "horizon"  # SeRPE-Lookahead: the first H actions of a plan (no tree)

    @property
    def limit_reached(self) -> bool:
        return self in (Status.TIME_LIMIT, Status.NODE_LIMIT, Status.DEPTH_LIMIT,
                        Status.MEMORY_LIMIT)


@dataclass
class TreeNode:
    """A node of a refinement tree.

    kind "method": `task` refined by method instance `method` (with its
    parameter `bindings`) into `children`; kind "action": a command, in
    `action`; kind "reached": a goal `task` that already held; kind
    "concurrent": `branches`, one list of nodes per branch.
    """

    kind: str
    task: Optional[str] = None
    method: Optional[str] = None
    bindings: dict[str, str] = field(default_factory=dict)
    children: list["TreeNode"] = field(default_factory=list)
    action: Optional[str] = None
    branches: list[list["TreeNode"]] = field(default_factory=list)

    # Trees can be thousands of levels deep (a recursive task refined once
    # per object), so nothing here recurses: explicit stacks throughout.

    @classmethod
    def from_flat(cls, flat: list[dict]) -> "TreeNode":
        """Rebuild a tree from the bridge's preorder node list."""
        it = iter(flat)

        def make(d: dict) -> tuple["TreeNode", list]:
            k = d["k"]
            if k == "a":
                return cls(kind="action", action=d["action"]), []
            if k == "r":
                return cls(kind="reached", task=d["task"]), []
            if k == "c":
                node = cls(kind="concurrent", branches=[[] for _ in d["branches"]])
                slots = [b for b, n in zip(node.branches, d["branches"]) for _ in range(n)]
                return node, slots
            node = cls(kind="method", task=d["task"], method=d["method"],
                       bindings=dict(d.get("bindings", {})))
            return node, [node.children] * d["n"]

        root, slots = make(next(it))
        pending = [list(reversed(slots))]  # stack of lists of child slots to fill
        while pending:
            if not pending[-1]:
                pending.pop()
                continue
            slot = pending[-1].pop()
            node, kid_slots = make(next(it))
            slot.append(node)
            if kid_slots:
                pending.append(list(reversed(kid_slots)))
        return root

    def to_flat(self) -> list[dict]:
        """The bridge's preorder node list."""
        out: list[dict] = []
        stack: list[TreeNode] = [self]
        while stack:
            n = stack.pop()
            if n.kind == "action":
                out.append({"k": "a", "action": n.action})
            elif n.kind == "reached":
                out.append({"k": "r", "task": n.task})
            elif n.kind == "concurrent":
                out.append({"k": "c", "branches": [len(b) for b in n.branches]})
                stack.extend(reversed([k for b in n.branches for k in b]))
            else:
                out.append({"k": "m", "task": n.task, "method": n.method,
                            "bindings": n.bindings, "n": len(n.children)})
                stack.extend(reversed(n.children))
        return out

    def _own_json(self) -> dict:
        if self.kind == "action":
            return {"action": self.action}
        if self.kind == "concurrent":
            return {"concurrent": [[] for _ in self.branches]}
        if self.kind == "reached":
            return {"task": self.task, "method": None, "reached": True, "children": []}
        return {"task": self.task, "method": self.method, "bindings": self.bindings,
                "children": []}

    def to_json(self) -> dict:
        """The nested JSON form: task, method, bindings, children."""
        root = self._own_json()
        stack = [(self, root)]
        while stack:
            node, d = stack.pop()
            if node.kind == "method":
                targets = [(k, d["children"]) for k in node.children]
            elif node.kind == "concurrent":
                targets = [(k, d["concurrent"][i]) for i, b in enumerate(node.branches) for k in b]
            else:
                targets = []
            for k, where in targets:
                kd = k._own_json()
                where.append(kd)
                stack.append((k, kd))
        return root

    def to_nodes(self) -> list[dict]:
        """The flat JSON form, readable at any depth: the nodes in preorder,
        each with its `id` (its index in the list) and its children's ids
        (`children`; `concurrent`: one list of ids per branch)."""
        out: list[dict] = []
        stack: list[tuple[TreeNode, Optional[list]]] = [(self, None)]
        while stack:
            n, where = stack.pop()
            d = {"id": len(out), **n._own_json()}
            out.append(d)
            if where is not None:
                where.append(d["id"])
            if n.kind == "method":
                stack.extend((k, d["children"]) for k in reversed(n.children))
            elif n.kind == "concurrent":
                stack.extend((k, d["concurrent"][i]) for i, b in reversed(list(enumerate(n.branches)))
                             for k in reversed(b))
        return out

    def walk(self):
        """This node and all below it, depth first, in order."""
        stack = [self]
        while stack:
            n = stack.pop()
            yield n
            stack.extend(reversed(n.children))
            stack.extend(reversed([k for b in n.branches for k in b]))

    def depth(self) -> int:
        best, stack = 0, [(self, 1)]
        while stack:
            n, d = stack.pop()
            best = max(best, d)
            stack.extend((k, d + 1) for k in n.children)
            stack.extend((k, d + 1) for b in n.branches for k in b)
        return best


NESTED_DEPTH = 500     # deeper trees are given in the flat form only (PlanResult.to_json)


@dataclass
class Stats:
    nodes: int
    backtracks: int
    seconds: float
    depth: int
    engine: str = "prolog"          # prolog (SeRPE) or asp (clingo)
    asp: Optional[dict] = None      # the ASP engine's figures: horizon, ground size, times, cost


@dataclass
class PlanResult:
    """The result of SeRPE on one task or a sequence of tasks."""

    status: Status
    tasks: list[str]
    plan: list[str]
    trees: list[TreeNode]
    stats: Stats
    valid: Optional[bool] = None
    validation_errors: list[str] = field(default_factory=list)

    @property
    def solved(self) -> bool:
        return self.status is Status.SOLVED

    @property
    def tree(self) -> Optional[TreeNode]:
        """The refinement tree of the first (usually only) task."""
        return self.trees[0] if self.trees else None

    def flat_trees(self) -> list[list[dict]]:
        """The trees in the bridge's flat form: as the engine gave them when
        they have not been made into TreeNodes (validation sends them back
        as they came)."""
        if self._trees is None and self._flat is not None:
            return _flat_of(self)
        return [t.to_flat() for t in self.trees]

    def to_json(self) -> dict:
        """`tree` and `trees` nest as the refinement does; past NESTED_DEPTH
        levels (where most JSON readers give up: Python's at about 1000)
        they are null, and `nodes`, the flat form of each tree, is the one
        to read."""
        nested = all(t.depth() <= NESTED_DEPTH for t in self.trees)
        return {
            "status": self.status.value,
            "tasks": self.tasks,
            "plan": self.plan,
            "tree": self.tree.to_json() if self.tree and nested else None,
            "trees": [t.to_json() for t in self.trees] if nested else None,
            "nodes": [t.to_nodes() for t in self.trees],
            "stats": vars(self.stats),
            "valid": self.valid,
            "validation_errors": self.validation_errors,
        }


class FlatTrees(list):
    """Refinement trees in the bridge's flat form (one preorder node list
    per tree), given as PlanResult's `trees`: they become TreeNodes when
    first read, so that a caller who wants only the plan (or validates the
    trees, which the engine reads in this form) never pays for the objects
    (a 65,535-step Towers plan has 196,623 nodes)."""


class EngineTrees:
    """Refinement trees still in the logic engine (an answer's ticket,
    logic/api.pl trees_out/2), given as PlanResult's `trees`: their text
    crosses the bridge when they are first read, and the engine's copy is
    dropped then, or when this object is collected unread."""

    def __init__(self, bridge, ticket: int) -> None:
        self._bridge, self.ticket = bridge, ticket
        self._flat: Optional[list] = None
        self._unread = weakref.finalize(self, bridge.forget_trees, ticket)
        self._unread.atexit = False

    @property
    def unread(self) -> bool:
        return self._flat is None

    def flat(self) -> list:
        if self._flat is None:
            self._flat = self._bridge.call("rae_trees", self.ticket)["trees"]
            self._unread.detach()
        return self._flat


def _flat_of(self: PlanResult) -> Optional[list]:
    f = self._flat
    return f.flat() if isinstance(f, EngineTrees) else f


def _get_trees(self: PlanResult) -> list[TreeNode]:
    if self._trees is None:
        flat = _flat_of(self)
        with gc_paused():
            self._trees = [TreeNode.from_flat(t) for t in flat or []]
    return self._trees


def _set_trees(self: PlanResult, value) -> None:
    if isinstance(value, EngineTrees):
        self._trees, self._flat = None, value
    elif isinstance(value, FlatTrees):
        self._trees, self._flat = None, list(value)
    else:
        self._trees, self._flat = list(value), None


PlanResult.trees = property(_get_trees, _set_trees)   # type: ignore[assignment]
PlanResult._trees = None                              # type: ignore[attr-defined]
PlanResult._flat = None                               # type: ignore[attr-defined]


@dataclass
class Instance:
    """A method instance applicable to a task: one member of Instances(M, τ, s)."""

    method: str
    bindings: dict[str, str]
