"""JSON text for documents of any depth.

The standard encoder recurses once per nesting level and gives up past
Python's recursion limit; a refinement tree of a thousand-block problem is
deeper than that. This encoder keeps its own stack.
"""
from __future__ import annotations

import json

_scalar = json.JSONEncoder(ensure_ascii=False).encode


def dumps(obj) -> str:
    """`obj` (dicts, lists, strings, numbers, booleans, None) as compact JSON."""
    out: list[str] = []
    stack: list = [obj]
    while stack:
        item = stack.pop()
        if isinstance(item, _Text):
            out.append(item.text)
        elif isinstance(item, dict):
            parts: list = [_Text("}")]
            entries = list(item.items())
            for i, (k, v) in reversed(list(enumerate(entries))):
                parts.append(v)
                parts.append(_Text(("" if i == 0 else ", ") + _scalar(str(k)) + ": "))
            parts.append(_Text("{"))
            stack.extend(parts)
        elif isinstance(item, (list, tuple)):
            parts = [_Text("]")]
            for i, v in reversed(list(enumerate(item))):
                parts.append(v)
                if i:
                    parts.append(_Text(", "))
            parts.append(_Text("["))
            stack.extend(parts)
        else:
            out.append(_scalar(item))
    return "".join(out)


class _Text:
    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text
