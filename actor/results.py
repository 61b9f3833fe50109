"""Outcomes of planning as plain data classes."""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Optional


class Status(str, enum.Enum):
    """How a search ended. Each limit is its own outcome."""

    SOLVED = "solved"
    NO_PLAN = "no_plan"  # the whole search space was explored
    TIME_LIMIT = "time_limit"
    NODE_LIMIT = "node_limit"
    DEPTH_LIMIT = "depth_limit"  # no plan within the depth bound; deeper ones may exist

    @property
    def limit_reached(self) -> bool:
        return self in (Status.TIME_LIMIT, Status.NODE_LIMIT, Status.DEPTH_LIMIT)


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

    @classmethod
    def from_json(cls, d: dict) -> "TreeNode":
        if "action" in d:
            return cls(kind="action", action=d["action"])
        if "concurrent" in d:
            return cls(kind="concurrent",
                       branches=[[cls.from_json(k) for k in b] for b in d["concurrent"]])
        if d.get("reached"):
            return cls(kind="reached", task=d["task"])
        return cls(kind="method", task=d["task"], method=d["method"],
                   bindings=dict(d.get("bindings", {})),
                   children=[cls.from_json(k) for k in d.get("children", [])])

    def to_json(self) -> dict:
        if self.kind == "action":
            return {"action": self.action}
        if self.kind == "concurrent":
            return {"concurrent": [[k.to_json() for k in b] for b in self.branches]}
        if self.kind == "reached":
            return {"task": self.task, "method": None, "reached": True, "children": []}
        return {"task": self.task, "method": self.method, "bindings": self.bindings,
                "children": [k.to_json() for k in self.children]}

    def walk(self):
        """This node and all below it, depth first, in order."""
        yield self
        for k in self.children:
            yield from k.walk()
        for b in self.branches:
            for k in b:
                yield from k.walk()


@dataclass
class Stats:
    nodes: int
    backtracks: int
    seconds: float
    depth: int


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

    def to_json(self) -> dict:
        return {
            "status": self.status.value,
            "tasks": self.tasks,
            "plan": self.plan,
            "tree": self.tree.to_json() if self.tree else None,
            "trees": [t.to_json() for t in self.trees],
            "stats": vars(self.stats),
            "valid": self.valid,
            "validation_errors": self.validation_errors,
        }


@dataclass
class Instance:
    """A method instance applicable to a task: one member of Instances(M, τ, s)."""

    method: str
    bindings: dict[str, str]
