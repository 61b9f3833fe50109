"""Readable and Graphviz views of refinement trees and plans."""
from __future__ import annotations

from .results import PlanResult, TreeNode


SHOWN_LEVELS = 30


def tree_lines(node: TreeNode) -> list[str]:
    """An indented drawing of a refinement tree: each task with the method
    that refines it, then the children of the method (no recursion: trees
    can be thousands of levels deep). Below SHOWN_LEVELS levels a line shows
    its depth and the last SHOWN_LEVELS levels of indentation, so that the
    drawing grows with the tree, not with its square (a 65,535-step Towers
    plan is 65,535 levels deep)."""
    lines: list[str] = []
    keep = 3 * SHOWN_LEVELS
    # (node, prefix for this line, prefix for its children, label override, depth)
    stack: list = [(node, "", "", None, 0)]
    while stack:
        n, prefix, child_prefix, label, depth = stack.pop()
        if depth > SHOWN_LEVELS:
            prefix = f"[{depth}] " + prefix[-keep:]
        kids: list = []
        if label is not None:
            lines.append(prefix + label)
            kids = n
        elif n.kind == "action":
            lines.append(prefix + n.action)
        elif n.kind == "reached":
            lines.append(prefix + f"{n.task}  (already holds)")
        elif n.kind == "concurrent":
            lines.append(prefix + "concurrent")
            kids = [(f"branch {i + 1}", b) for i, b in enumerate(n.branches)]
        else:
            lines.append(prefix + f"{n.task}  ⇐ {n.method}")
            kids = n.children
        entries = []
        for i, k in enumerate(kids):
            last = i == len(kids) - 1
            p = child_prefix + ("└─ " if last else "├─ ")
            cp = (child_prefix + ("   " if last else "│  "))[-keep:]
            if isinstance(k, tuple):
                entries.append((k[1], p, cp, k[0], depth + 1))
            else:
                entries.append((k, p, cp, None, depth + 1))
        stack.extend(reversed(entries))
    return lines


def result_text(result: PlanResult) -> str:
    s = result.stats
    if s.engine == "asp" and s.asp:
        a = s.asp
        size = a.get("ground_size") or {}
        if a.get("ground_nodes") is None:          # stopped while the graph was built
            return (f"status: {result.status.value}  (clingo: {a.get('error', 'no control graph')}, "
                    f"{s.seconds * 1000:.0f} ms in all)")
        line = (f"status: {result.status.value}  (clingo: horizon {a.get('horizon')}, "
                f"{a.get('ground_nodes')} graph nodes, {size.get('atoms', '?')} atoms, "
                f"{size.get('rules', '?')} rules, grounding {(a.get('grounding_seconds') or 0) * 1000:.0f} ms, "
                f"solving {(a.get('solving_seconds') or 0) * 1000:.0f} ms, {s.seconds * 1000:.0f} ms in all)")
        out = [line]
        if result.solved:
            over = a.get("optimal_over") or "plans within the horizon"
            out.append(f"cost: {a.get('cost')}" + (f" (optimal over {over})" if a.get("optimal") else "")
                       + ("; found with the tasks one after the other" if a.get("sequential") else ""))
    else:
        out = [f"status: {result.status.value}  ({s.nodes} nodes, {s.backtracks} backtracks, "
               f"depth {s.depth}, {s.seconds * 1000:.1f} ms)"]
    if s.asp and "portfolio" in s.asp:
        pf = s.asp["portfolio"]
        out.append(f"portfolio: {pf['winner']} {pf.get('why', 'answered first')} "
                   f"({pf['seconds']:.2f} s); the other: {pf['other']}")
    if result.solved:
        out.append(f"plan ({len(result.plan)} action{'' if len(result.plan) == 1 else 's'}):")
        out += [f"  {i:3d}. {a}" for i, a in enumerate(result.plan, 1)]
        if result.valid is not None:
            out.append("validator: plan and refinement tree valid" if result.valid
                       else "validator: INVALID: " + "; ".join(result.validation_errors))
        out.append("refinement tree:")
        for t in result.trees:
            out += ["  " + line for line in tree_lines(t)]
    return "\n".join(out)


def tree_dot(trees: list[TreeNode]) -> str:
    """The refinement trees in Graphviz dot: tasks as boxes, methods as
    ellipses, actions as plain text."""
    lines = ["digraph refinement {", "  node [fontname=Helvetica];"]
    counter = [0]

    def q(s: str) -> str:
        return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'

    def new(label: str, shape: str) -> str:
        counter[0] += 1
        n = f"n{counter[0]}"
        lines.append(f"  {n} [label={q(label)}, shape={shape}];")
        return n

    def visit(root: TreeNode) -> None:
        stack: list = [(root, None)]
        while stack:
            node, parent = stack.pop()
            if node.kind == "action":
                me = new(node.action, "plaintext")
                kids: list = []
            elif node.kind == "reached":
                me = new(f"{node.task} (holds)", "box")
                kids = []
            elif node.kind == "concurrent":
                me = new("concurrent", "diamond")
                kids = [k for b in node.branches for k in b]
            else:
                me = new(node.task, "box")
                m = new(node.method, "ellipse")
                lines.append(f"  {me} -> {m};")
                kids = node.children
                me_children = m
            if parent is not None:
                lines.append(f"  {parent} -> {me};")
            anchor = me_children if node.kind == "method" else me
            stack.extend((k, anchor) for k in reversed(kids))

    for tree in trees:
        visit(tree)
    lines.append("}")
    return "\n".join(lines) + "\n"
