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
from typing import Optional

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


# the method of the root task an initial task network with variables was
# imported as (hddl.ROOT_TASK): any of its methods (validate.pl, named_tree/8)
ANY_METHOD = "'$named'(any)"


class PlanFormatError(ValueError):
    """A plan text that is not in the competition's format, at `line`."""

    def __init__(self, line: int, message: str):
        self.line = line
        super().__init__(message)


def read_ipc(text: str) -> dict:
    """The parts of a plan in the competition's format: primitive steps
    {id: words} in order, root ids, abstract steps {id: (task words,
    method, subtask ids)} and the line of every id ("lines"; the root line
    under -1). Text before `==>` and after `<==` is ignored, as the
    competition's verifier does; `<==` may be missing at the end. Raises
    PlanFormatError naming the line of a malformed one."""
    lines = text.splitlines()
    try:
        first = next(k for k, ln in enumerate(lines) if ln.strip() == "==>")
    except StopIteration:
        raise PlanFormatError(1, "no line ==> starts the plan") from None
    prims: dict[int, list[str]] = {}
    roots: Optional[list[int]] = None
    abstract: dict[int, tuple[list[str], str, list[int]]] = {}
    where: dict[int, int] = {}

    def number(word: str, no: int, what: str) -> int:
        if not re.fullmatch(r"\d+", word):
            raise PlanFormatError(no, f"{what} must be a whole number from 0, not {word!r}")
        return int(word)

    def new_id(word: str, no: int) -> int:
        i = number(word, no, "a step's id")
        if i in where:
            raise PlanFormatError(no, f"id {i} is given twice (first on line {where[i]})")
        where[i] = no
        return i

    for no, raw in enumerate(lines[first + 1:], start=first + 2):
        line = raw.strip()
        if line == "<==":
            break
        if not line:
            continue
        words = line.split()
        if words[0] == "root":
            if roots is not None:
                raise PlanFormatError(no, f"a second root line (the first is line {where[-1]})")
            roots = [number(w, no, "a root id") for w in words[1:]]
            where[-1] = no
        elif "->" in words:
            if roots is None:
                raise PlanFormatError(no, "an abstract step before the root line")
            arrow = words.index("->")
            if arrow < 2:
                raise PlanFormatError(no, "an abstract step is written <id> <task> <args...> -> "
                                          "<method> <subtask ids...>")
            if arrow == len(words) - 1:
                raise PlanFormatError(no, "no method after ->")
            i = new_id(words[0], no)
            abstract[i] = (words[1:arrow], words[arrow + 1],
                           [number(w, no, "a subtask id") for w in words[arrow + 2:]])
        else:
            if roots is not None:
                raise PlanFormatError(no, "a primitive step after the root line, or an abstract "
                                          "step without ->")
            if len(words) < 2:
                raise PlanFormatError(no, "a primitive step is written <id> <action> <args...>")
            prims[new_id(words[0], no)] = words[1:]
    if roots is None:
        raise PlanFormatError(len(lines), "no root line")
    return {"primitive": prims, "root": roots, "abstract": abstract, "lines": where}


def ipc_trees(text: str, symbols: dict[str, str],
              rooted: bool) -> tuple[list[str], list[TreeNode]]:
    """A plan in the competition's format as our plan and refinement trees,
    for the validator: names mapped back to the domain's atoms (`symbols`:
    original name by atom), every abstract step a tree node whose method is
    named only (`'$named'([Atom, ...])`: the validator finds its
    parameters). `rooted`: the problem's initial task network was imported
    as one root task (hddl.ROOT_TASK), whose method may be any. Raises
    PlanFormatError for a malformed plan or one whose ids do not form
    trees whose leaves are the primitive steps in order."""
    parts = read_ipc(text)
    prims, roots, abstract, where = parts["primitive"], parts["root"], parts["abstract"], parts["lines"]
    if len(roots) == 1 and roots[0] in abstract and abstract[roots[0]][0] == ["__top"]:
        # some planners print the initial task network as one root task,
        # `__top`, decomposed by `__top_method`: its subtasks are the roots
        roots = abstract.pop(roots[0])[2]
    atoms: dict[str, list[str]] = {}
    for a, orig in sorted(symbols.items()):
        for key in {orig, orig.lower()}:
            atoms.setdefault(key, []).append(a)

    def known(name: str) -> list[str]:
        """The atoms a name of the plan stands for, as written or in lower case."""
        return atoms.get(name) or atoms.get(name.lower()) or []

    def atom(name: str, no: int, what: str) -> str:
        if known(name):
            return known(name)[0]
        if not symbols and re.fullmatch(r"[a-z][A-Za-z0-9_]*|-?\d+", name):
            return name                     # a domain of ours: its own names
        raise PlanFormatError(no, f"{what} {name!r} is not a name of the domain or problem")

    def term(words: list[str], no: int, what: str) -> str:
        name = atom(words[0], no, what)
        args = [atom(w, no, "argument") for w in words[1:]]
        return f"{name}({','.join(args)})" if args else name

    def method(name: str, no: int) -> str:
        names = known(name)
        if not names:
            if symbols or not re.fullmatch(r"[a-z][A-Za-z0-9_]*", name):
                raise PlanFormatError(no, f"method {name!r} is not a method of the domain")
            names = [name]
        return "'$named'([" + ",".join(names) + "])"

    parent: dict[int, int] = {}
    for i, (_, _, kids) in abstract.items():
        for k in kids:
            if k not in prims and k not in abstract:
                raise PlanFormatError(where[i], f"step {i} has the subtask {k}, which no line gives")
            if k == i:
                raise PlanFormatError(where[i], f"step {i} has itself as a subtask")
            if k in parent:
                raise PlanFormatError(where[i], f"step {k} is a subtask of both {parent[k]} and {i}")
            parent[k] = i
    for r in roots:
        if r not in prims and r not in abstract:
            raise PlanFormatError(where[-1], f"root {r} is not a step of the plan")
        if r in parent:
            raise PlanFormatError(where[-1], f"root {r} is also a subtask of step {parent[r]}")
        if roots.count(r) > 1:
            raise PlanFormatError(where[-1], f"root {r} is given twice")

    # build the trees without recursion (they can be thousands deep): each
    # step has at most one parent and no root has one, so from the roots
    # every step is met once; a step never met is an orphan, or in a cycle
    nodes: dict[int, TreeNode] = {}
    leaves: list[int] = []
    for r in roots:
        stack = [r]
        while stack:
            i = stack.pop()
            if i in prims:
                nodes[i] = TreeNode(kind="action", action=term(prims[i], where[i], "action"))
                leaves.append(i)
                continue
            words, m, kids = abstract[i]
            nodes[i] = TreeNode(kind="method", task=term(words, where[i], "task"),
                                method=method(m, where[i]))
            stack.extend(reversed(kids))
    lost = sorted((i for i in list(prims) + list(abstract) if i not in nodes), key=where.get)
    tops = [i for i in lost if i not in parent]
    if tops:       # the top of a subtree that no root reaches
        raise PlanFormatError(where[tops[0]], f"step {tops[0]} is neither a root nor a subtask "
                              "of any step")
    if lost:       # every one has a parent: they are subtasks of each other
        raise PlanFormatError(where[lost[0]], f"step {lost[0]} is part of a cycle of subtasks "
                              "that no root reaches")
    for i, (_, _, kids) in abstract.items():
        nodes[i].children = [nodes[k] for k in kids]
    order = list(prims)
    if leaves != order:
        # the step whose subtasks are listed out of order: the lowest one
        # above both the leaf met and the one the plan has there
        k = next(j for j, (a, b) in enumerate(zip(leaves, order)) if a != b)
        met, due = leaves[k], order[k]
        above = set()
        while met in parent:
            met = parent[met]
            above.add(met)
        while due in parent and due not in above:
            due = parent[due]
        if due in above:
            raise PlanFormatError(where[due], f"the subtasks of step {due} are not in execution "
                                  f"order: step {leaves[k]} is listed before step {order[k]}, "
                                  "which the plan runs first")
        raise PlanFormatError(where[-1], f"the roots are not in execution order: step {leaves[k]} "
                              f"is refined before step {order[k]}, which the plan runs first")
    plan = [nodes[i].action for i in order]
    trees = [nodes[r] for r in roots]
    if rooted:
        top = atoms["__top"][0]
        trees = [TreeNode(kind="method", task=top, method=ANY_METHOD, children=trees)]
    return plan, trees
