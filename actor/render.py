"""Readable and Graphviz views of refinement trees and plans."""
from __future__ import annotations

from .results import PlanResult, TreeNode


def tree_lines(node: TreeNode, prefix: str = "", last: bool = True, root: bool = True) -> list[str]:
    """An indented drawing of a refinement tree: task, then its method, then
    the children of the method."""
    lines: list[str] = []
    branch = "" if root else ("└─ " if last else "├─ ")
    child_prefix = prefix if root else prefix + ("   " if last else "│  ")
    if node.kind == "action":
        return [f"{prefix}{branch}{node.action}"]
    if node.kind == "reached":
        return [f"{prefix}{branch}{node.task}  (already holds)"]
    if node.kind == "concurrent":
        lines.append(f"{prefix}{branch}concurrent")
        for i, b in enumerate(node.branches):
            is_last = i == len(node.branches) - 1
            lines.append(f"{child_prefix}{'└─ ' if is_last else '├─ '}branch {i + 1}")
            bp = child_prefix + ("   " if is_last else "│  ")
            for j, k in enumerate(b):
                lines += tree_lines(k, bp, j == len(b) - 1, root=False)
        return lines
    lines.append(f"{prefix}{branch}{node.task}  ⇐ {node.method}")
    for i, k in enumerate(node.children):
        lines += tree_lines(k, child_prefix, i == len(node.children) - 1, root=False)
    return lines


def result_text(result: PlanResult) -> str:
    s = result.stats
    out = [f"status: {result.status.value}  ({s.nodes} nodes, {s.backtracks} backtracks, "
           f"depth {s.depth}, {s.seconds * 1000:.1f} ms)"]
    if result.solved:
        out.append(f"plan ({len(result.plan)} actions):")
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

    def visit(node: TreeNode) -> str:
        if node.kind == "action":
            return new(node.action, "plaintext")
        if node.kind == "reached":
            return new(f"{node.task} (holds)", "box")
        if node.kind == "concurrent":
            c = new("concurrent", "diamond")
            for b in node.branches:
                for k in b:
                    lines.append(f"  {c} -> {visit(k)};")
            return c
        t = new(node.task, "box")
        m = new(node.method, "ellipse")
        lines.append(f"  {t} -> {m};")
        for k in node.children:
            lines.append(f"  {m} -> {visit(k)};")
        return t

    for tree in trees:
        visit(tree)
    lines.append("}")
    return "\n".join(lines) + "\n"
