"""Plans in the planning competition's output format (IPC 2020, HTN track).

    ==>
    0 drive truck_0 city_loc_2 city_loc_1
    ...
    root 8 9
    8 deliver package_0 city_loc_0 -> m_deliver_ordering_0 10 1 11 12
    ...
    <==

Primitive steps first, in execution order, then `root` with the ids of the
initial task network's tasks, then one line per abstract task: the task,
`->`, its method and the ids of its subtasks in execution order. Names are
the HDDL originals (from the imported domain's hddl_symbol/2 facts).
"""
from __future__ import annotations

import re

from .results import PlanResult, TreeNode

_TERM = re.compile(r"^([a-z][A-Za-z0-9_]*)(?:\((.*)\))?$")


def split_term(text: str) -> tuple[str, list[str]]:
    """`name(a,b)` -> ("name", ["a", "b"]) for the flat ground terms of plans."""
    m = _TERM.match(text)
    if not m:
        raise ValueError(f"not a flat ground term: {text}")
    args = m.group(2)
    return m.group(1), ([a.strip().strip("'") for a in args.split(",")] if args else [])


def ipc_plan(result: PlanResult, symbols: dict[str, str]) -> str:
    def orig(a: str) -> str:
        return symbols.get(a, a)

    def show(text: str) -> str:
        name, args = split_term(text)
        return " ".join([orig(name)] + [orig(x) for x in args])

    lines = ["==>"]
    next_id = 0
    action_ids: list[int] = []
    for a in result.plan:
        lines.append(f"{next_id} {show(a)}")
        action_ids.append(next_id)
        next_id += 1
    # an initial task network with variables was refined through one root
    # method (hddl.ROOT_TASK): its subtasks are the network's tasks
    trees = result.trees
    if len(trees) == 1 and trees[0].kind == "method" and \
            orig(split_term(trees[0].task)[0]) == "__top":
        trees = trees[0].children
    # number abstract nodes in preorder; actions by their place in the plan
    ids: dict[int, int] = {}
    order: list[TreeNode] = []
    act_iter = iter(action_ids)
    for tree in trees:
        for n in tree.walk():
            if n.kind == "action":
                ids[id(n)] = next(act_iter)
            elif n.kind in ("method", "reached"):
                ids[id(n)] = next_id
                next_id += 1
                order.append(n)
    lines.append(" ".join(["root"] + [str(ids[id(t)]) for t in trees]))
    for n in order:
        if n.kind == "reached":
            continue
        method = split_term(n.method)[0]
        kids = " ".join(str(ids[id(k)]) for k in n.children)
        lines.append(f"{ids[id(n)]} {show(n.task)} -> {orig(method)}" + (f" {kids}" if kids else ""))
    lines.append("<==")
    return "\n".join(lines) + "\n"


def read_ipc(text: str) -> dict:
    """The parts of a plan in the competition's format: primitive steps
    {id: words} in order, root ids, and abstract steps
    {id: (task words, method, subtask ids)}. Raises ValueError when a line
    is malformed."""
    if "==>" not in text or "<==" not in text:
        raise ValueError("a plan is written between ==> and <==")
    body = text.split("==>", 1)[1].split("<==", 1)[0]
    prims: dict[int, list[str]] = {}
    roots: list[int] = []
    abstract: dict[int, tuple[list[str], str, list[int]]] = {}
    for raw in body.strip().splitlines():
        line = raw.strip()
        if not line:
            continue
        if line.startswith("root"):
            roots = [int(x) for x in line.split()[1:]]
        elif "->" in line:
            left, right = line.split("->", 1)
            lw, rw = left.split(), right.split()
            abstract[int(lw[0])] = (lw[1:], rw[0], [int(x) for x in rw[1:]])
        else:
            w = line.split()
            prims[int(w[0])] = w[1:]
    return {"primitive": prims, "root": roots, "abstract": abstract}
