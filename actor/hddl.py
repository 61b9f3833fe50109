"""HDDL (total order) to the rae-logic domain language.

Reads an HDDL domain and problem (the planning competition's hierarchical
format), checks them, and writes one domain file of ours:

- types, constants and objects become `type/2` and `subtype/2`;
- a predicate some action changes becomes a boolean state variable with
  default `f` (so the initial state lists only true atoms); a predicate no
  action changes becomes a rigid relation: indexed Prolog facts;
- an action becomes an action model: its precondition as a test (positive
  literals first, so that they bind the parameters, then type checks, then
  negative literals and (in)equalities, which are only tested once ground),
  its effects as assignments, deletes before adds (an add wins, as in
  HDDL);
- an abstract task is a task; a method becomes a method whose body is its
  subtasks in their (total) order, or one method per order its partial
  order allows (a warning says so); method parameters the task and the
  precondition do not bind stay unbound until a later step binds them
  (`parameters(lifted)`), as HDDL's semantics says;
- the problem's initial task network becomes `task/1` facts in order, its
  `:goal` a `goal/1` that must hold at the end.

Names are made into Prolog atoms (lower case, other characters as `_`, a
suffix where that collides with another name or a reserved word); the
original names are kept as `hddl_symbol/2` facts, so that a plan can be
printed in the competition's format. Universal and conditional effects
become `forall/2` and `if/2` effects; `(increase (total-cost) N)` becomes the
action's cost. Malformed input is reported as `file:line:col: error:
message`; unsupported features (numeric fluents other than total-cost, a
partial order with more than MAX_ORDERS orders) by name.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Union

from .errors import Diagnostic, DomainError

RESERVED = {
    # declarations and statements of the domain language
    "type", "subtype", "state_var", "action", "command", "method", "derived", "init", "world",
    "task", "event", "include", "goal", "parameters", "if", "while", "achieve", "concurrent",
    "acquire", "release", "fail", "true", "false", "not", "some", "forall", "isa", "free",
    "hddl_symbol", "t", "f", "nil", "unknown", "object", "any", "number", "integer", "boolean",
    # Prolog builtins a rigid relation must not redefine
    "atom", "atomic", "number", "var", "nonvar", "compound", "callable", "is_list", "ground",
    "length", "member", "memberchk", "append", "last", "nth0", "nth1", "reverse", "msort", "sort",
    "between", "succ", "plus", "is", "call", "once", "ignore", "findall", "forall", "aggregate_all",
    "assert", "asserta", "assertz", "retract", "write", "print", "format", "halt", "catch",
    "throw", "functor", "arg", "copy_term", "tab", "nl", "read", "repeat", "dif", "freeze",
    "string", "text", "float", "integer", "abs", "max", "min", "delete", "select", "subtract",
    "union", "intersection", "permutation", "flatten", "sum_list", "max_list", "min_list",
    "numlist", "exclude", "include", "partition", "maplist", "foldl", "atom_length", "char_code",
    "atom_chars", "atom_codes", "number_codes", "sub_atom", "atom_concat", "term_to_atom",
    "setof", "bagof", "keysort", "pairs_keys_values", "tab", "get_char", "put_char", "apply",
    "table", "dynamic", "discontiguous", "initialization", "module", "use_module", "ensure_loaded",
    "consult", "op", "current_op", "clause", "abolish", "erase", "recorda", "recordz", "recorded",
    "flag", "succ_or_fail", "tab", "time", "statistics", "garbage_collect", "shell", "open",
    "close", "see", "seen", "tell", "told", "char_type", "code_type", "upcase_atom", "term_string",
}


class HddlError(Exception):
    def __init__(self, file: str, line: int, col: int, message: str):
        self.diag = Diagnostic("error", file, line, col, message)
        super().__init__(str(self.diag))


# ----------------------------------------------------------------- reading

@dataclass
class Sym:
    text: str
    line: int
    col: int

    @property
    def low(self) -> str:
        return self.text.lower()


@dataclass
class SList:
    items: list
    line: int
    col: int


Node = Union[Sym, SList]


SECTIONS = {":requirements", ":types", ":constants", ":predicates", ":functions", ":task",
            ":method", ":action", ":objects", ":htn", ":init", ":goal", ":domain", ":metric"}


def read_sexprs(text: str, file: str) -> list[Node]:
    """The S-expressions of an HDDL file, with positions. A '(' that is
    never closed is reported where the ')' is most likely missing: before
    the first section keyword that opens inside another section."""
    stack: list[SList] = []
    top: list[Node] = []
    misplaced: Optional[tuple[int, int]] = None
    last_section: Optional[tuple[int, int]] = None
    line, col, i, n = 1, 1, 0, len(text)
    while i < n:
        c = text[i]
        if c == "\n":
            line, col, i = line + 1, 1, i + 1
            continue
        if c in " \t\r\f":
            i, col = i + 1, col + 1
            continue
        if c == ";":
            while i < n and text[i] != "\n":
                i += 1
            continue
        if c == "(":
            if len(stack) == 1:
                last_section = (line, col)
            if misplaced is None and len(stack) >= 2:
                word = re.match(r"\(\s*(:[A-Za-z-]+)", text[i:i + 40])
                if word and word.group(1).lower() in SECTIONS:
                    misplaced = (line, col)
            stack.append(SList([], line, col))
            i, col = i + 1, col + 1
            continue
        if c == ")":
            if not stack:
                raise HddlError(file, line, col, "unexpected ')'")
            done = stack.pop()
            (stack[-1].items if stack else top).append(done)
            i, col = i + 1, col + 1
            continue
        j = i
        while j < n and text[j] not in " \t\r\n\f();":
            j += 1
        sym = Sym(text[i:j], line, col)
        (stack[-1].items if stack else top).append(sym)
        col += j - i
        i = j
    if stack:
        if misplaced is not None:
            raise HddlError(file, *misplaced,
                            "a ')' is missing before this section: it opens inside the one "
                            "before it, and a '(' is never closed")
        s = stack[-1]
        if len(stack) == 1 and last_section is not None:
            raise HddlError(file, s.line, s.col,
                            "this '(' is never closed: a ')' is missing at the end of the file, "
                            f"or in the last section (line {last_section[0]}, column "
                            f"{last_section[1]})")
        raise HddlError(file, s.line, s.col, "this '(' is never closed")
    return top


# ----------------------------------------------------------------- model

@dataclass
class Literal:
    positive: bool
    pred: str
    args: list[str]          # variables ("?x") or constants


@dataclass
class Action:
    name: str
    params: list[tuple[str, str]]
    pre: Optional[Node]
    eff: Optional[Node]
    node: Node


@dataclass
class Method:
    name: str
    params: list[tuple[str, str]]
    task: tuple[str, list[str]]
    pre: Optional[Node]
    subtasks: list[tuple[str, list[str]]]
    node: Node
    origin: Optional[str] = None      # the HDDL method this one is an order of


def add_typed(objects: dict[str, list[str]], pairs: list[tuple[str, str]]) -> None:
    """Record each object's declared types; an object may be declared more
    than once (`P0 - passenger` and `P0 - object`)."""
    for o, t in pairs:
        ts = objects.setdefault(o, [])
        if t not in ts:
            ts.append(t)


@dataclass
class Model:
    file: str
    name: str = ""
    types: dict[str, str] = field(default_factory=dict)           # type -> parent
    constants: dict[str, list[str]] = field(default_factory=dict)  # object -> its declared types
    predicates: dict[str, list[str]] = field(default_factory=dict)
    tasks: dict[str, list[str]] = field(default_factory=dict)
    actions: dict[str, Action] = field(default_factory=dict)
    methods: list[Method] = field(default_factory=list)
    either: dict[str, list[str]] = field(default_factory=dict)    # (either a b) -> [a, b]


@dataclass
class Problem:
    file: str
    domain_name: Optional[Sym] = None                              # its (:domain NAME)
    objects: dict[str, list[str]] = field(default_factory=dict)   # object -> its declared types
    init: list[tuple[str, list[str]]] = field(default_factory=list)
    htn_orders: list[list[tuple[str, list[str]]]] = field(default_factory=lambda: [[]])
    htn_params: list[tuple[str, str]] = field(default_factory=list)
    htn_constraints: Optional[Node] = None
    goal: Optional[Node] = None
    init_nodes: list[Node] = field(default_factory=list)         # where each initial fact is
    htn_node: Node = field(default_factory=lambda: SList([], 1, 1))

    @property
    def htn(self) -> list[tuple[str, list[str]]]:
        """The initial task network in the order written."""
        return self.htn_orders[0]


class Reader:
    def __init__(self, file: str):
        self.file = file
        self.spelling: dict[str, str] = {}   # lower case -> as first written
        self.either: dict[str, list[str]] = {}   # union types met, by their made-up name
        self.type_at: dict[str, Node] = {}       # where each type is first named
        self.warnings: list[Diagnostic] = []

    def where_type(self, t: str) -> Node:
        """Where type t is first named in this file (for error messages)."""
        return self.type_at.get(t, SList([], 1, 1))

    def err(self, node: Node, msg: str) -> HddlError:
        return HddlError(self.file, node.line, node.col, msg)

    def sym(self, node: Node, what: str) -> str:
        if not isinstance(node, Sym):
            raise self.err(node, f"expected {what}, found a list")
        self.spelling.setdefault(node.low, node.text)
        return node.low

    def lst(self, node: Node, what: str) -> SList:
        if not isinstance(node, SList):
            raise self.err(node, f"expected {what}, found {node.text!r}")
        return node

    def typed_list(self, items: list[Node], what: str) -> list[tuple[str, str]]:
        """`a b - t c` -> [(a, t), (b, t), (c, object)]."""
        out: list[tuple[str, str]] = []
        pending: list[str] = []
        i = 0
        while i < len(items):
            it = items[i]
            if isinstance(it, Sym) and it.text == "-":
                if i + 1 >= len(items):
                    raise self.err(it, f"'-' without a type in the {what}")
                t = items[i + 1]
                if isinstance(t, SList):
                    head = t.items[0].low if t.items and isinstance(t.items[0], Sym) else ""
                    if head != "either" or len(t.items) < 2:
                        raise self.err(t, f"expected a type in the {what}")
                    # (either a b): a type of its own, with a and b below it
                    members = [self.sym(x, "a type") for x in t.items[1:]]
                    tname = "either_" + "_".join(members)
                    self.either[tname] = members
                else:
                    tname = t.low
                self.type_at.setdefault(tname, t)
                for p in pending:
                    out.append((p, tname))
                pending = []
                i += 2
                continue
            name = self.sym(it, f"a name in the {what}")
            if name.startswith("?") and what in ("types", "constants", "objects"):
                raise self.err(it, f"a variable, {name}, in the {what}: names there have no '?'")
            if name.startswith(":"):
                raise self.err(it, f"a keyword, {it.text}, in the {what}: expected a name")
            if not name.startswith("?") and what in ("parameters", "predicate", "exists", "forall"):
                raise self.err(it, f"expected a variable (?name) in the {what}, found {name}")
            pending.append(name)
            i += 1
        out += [(p, "object") for p in pending]
        return out

    def atom(self, node: Node, what: str) -> tuple[str, list[str]]:
        lst = self.lst(node, what)
        if not lst.items:
            raise self.err(node, f"empty {what}")
        return (self.sym(lst.items[0], f"the name of a {what}"),
                [self.sym(a, f"an argument of a {what}") for a in lst.items[1:]])

    def keyed(self, items: list[Node], start: int, what: str,
              allowed: tuple[str, ...]) -> dict[str, Node]:
        """The `:key value` pairs of a definition (`what`: "action move"),
        each key one of `allowed`, none twice, at most one task network."""
        out: dict[str, Node] = {}
        i = start
        while i < len(items):
            k = items[i]
            if not (isinstance(k, Sym) and k.text.startswith(":")):
                raise self.err(k, f"expected a keyword such as {allowed[0]} in {what}")
            if k.low in (":causal-links", ":causallinks"):
                raise self.err(k, f"unsupported feature: causal links ({k.text}) in {what}")
            if k.low not in allowed:
                raise self.err(k, f"unexpected {k.text} in {what}: expected "
                                  + ", ".join(allowed[:-1]) + f" or {allowed[-1]}")
            if k.low in out:
                raise self.err(k, f"{k.text} twice in {what}")
            if i + 1 >= len(items):
                raise self.err(k, f"{k.text} has no value")
            out[k.low] = items[i + 1]
            i += 2
        networks = [k for k in out if k in NETWORK_KEYS]
        if len(networks) > 1:
            raise self.err(items[start], f"{what} has both {networks[0]} and {networks[1]}")
        return out

    def requirements(self, s: SList) -> None:
        """A :requirements section: keywords only; one this reader does not
        know is a warning (the features a file uses are checked where used)."""
        for r in s.items[1:]:
            if not (isinstance(r, Sym) and r.text.startswith(":") and len(r.text) > 1):
                raise self.err(r, "expected a requirement such as :typing in :requirements")
            if r.low not in KNOWN_REQUIREMENTS:
                self.warnings.append(Diagnostic("warning", self.file, r.line, r.col,
                                                f"unknown requirement {r.text}"))

    def define(self, nodes: list[Node], kind: str) -> SList:
        if len(nodes) != 1:
            where = nodes[1] if len(nodes) > 1 else None
            if where is None:
                raise HddlError(self.file, 1, 1, "empty file: expected (define ...)")
            raise self.err(where, "expected one (define ...) in the file")
        d = self.lst(nodes[0], "(define ...)")
        if not d.items or not isinstance(d.items[0], Sym) or d.items[0].low != "define":
            raise self.err(d, "expected (define ...)")
        if len(d.items) < 2:
            raise self.err(d, f"expected (define ({kind} NAME) ...)")
        head = self.lst(d.items[1], f"({kind} NAME)")
        if not head.items or self.sym(head.items[0], kind) != kind:
            raise self.err(head, f"expected ({kind} NAME): is this a {kind} file?")
        if len(head.items) != 2:
            raise self.err(head.items[2] if len(head.items) > 2 else head,
                           f"expected ({kind} NAME), one name")
        self.sym(head.items[1], f"the {kind}'s name")
        return d

    def domain(self, text: str) -> Model:
        d = self.define(read_sexprs(text, self.file), "domain")
        m = Model(self.file, d.items[1].items[1].text)
        for sec in d.items[2:]:
            s = self.lst(sec, "a section such as (:types ...)")
            if not s.items:
                raise self.err(s, "empty section")
            key = self.sym(s.items[0], "a section keyword")
            if key == ":requirements":
                self.requirements(s)
                continue
            if key == ":types":
                for name, parent in self.typed_list(s.items[1:], "types"):
                    m.types[name] = parent
                for parent in list(m.types.values()):
                    if parent != "object" and parent not in m.types:
                        m.types[parent] = "object"      # named only as a parent
            elif key == ":constants":
                add_typed(m.constants, self.typed_list(s.items[1:], "constants"))
            elif key == ":predicates":
                for p in s.items[1:]:
                    pl = self.lst(p, "a predicate (name ?arg - type ...)")
                    name = self.sym(pl.items[0], "a predicate name")
                    m.predicates[name] = [t for _, t in self.typed_list(pl.items[1:], "predicate")]
            elif key == ":functions":
                for f in s.items[1:]:
                    if isinstance(f, Sym) and f.text in ("-", "number"):
                        continue
                    fl = self.lst(f, "a function")
                    if not (len(fl.items) == 1 and isinstance(fl.items[0], Sym)
                            and fl.items[0].low == "total-cost"):
                        raise self.err(f, "unsupported feature: numeric fluents (:functions other "
                                          "than total-cost)")
            elif key == ":task":
                name = self.sym(s.items[1], "a task name")
                kv = self.keyed(s.items, 2, f"task {name}", (":parameters", ":precondition", ":effect"))
                for k in (":precondition", ":effect"):
                    if k in kv:       # hybrid planning's; HDDL's semantics ignore them
                        self.warnings.append(Diagnostic(
                            "warning", self.file, kv[k].line, kv[k].col,
                            f"{k} of the abstract task {name} ignored"))
                params = self.typed_list(self.lst(kv[":parameters"], "parameters").items,
                                         "parameters") if ":parameters" in kv else []
                m.tasks[name] = [t for _, t in params]
            elif key == ":method":
                m.methods.extend(self.method(s))
            elif key == ":action":
                a = self.action(s)
                m.actions[a.name] = a
            else:
                raise self.err(s.items[0], f"unsupported domain section {key}")
        return m

    def params(self, kv: dict, owner: Node) -> list[tuple[str, str]]:
        if ":parameters" not in kv:
            return []
        return self.typed_list(self.lst(kv[":parameters"], "parameters").items, "parameters")

    def action(self, s: SList) -> Action:
        name = self.sym(s.items[1], "an action name")
        kv = self.keyed(s.items, 2, f"action {name}", (":parameters", ":precondition", ":effect"))
        return Action(name, self.params(kv, s), kv.get(":precondition"), kv.get(":effect"), s)

    def subtask_list(self, node: Node, ordering: Optional[Node], owner: str,
                     ordered: bool) -> list[list]:
        """The orders of the subtasks, each a list [(name, args)]: one for
        `:ordered-subtasks`, else every order the `:ordering` allows (all
        of them without one), the order written first, at most MAX_ORDERS."""
        lst = self.lst(node, "subtasks")
        items = lst.items
        if items and isinstance(items[0], Sym) and items[0].low == "and":
            items = items[1:]
        elif items and isinstance(items[0], Sym):
            items = [lst]              # a single subtask, written bare
        subs: list[tuple[Optional[str], tuple[str, list[str]], Node]] = []
        for it in items:
            il = self.lst(it, "a subtask")
            if len(il.items) == 2 and isinstance(il.items[0], Sym) and isinstance(il.items[1], SList):
                label = il.items[0]
                if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_\-]*", label.text):
                    raise self.err(label, f"bad subtask id {label.text!r} in {owner}: an id is a "
                                          "name (a letter, then letters, digits, - or _)")
                if any(s[0] == label.low for s in subs):
                    raise self.err(label, f"subtask id {label.text} twice in {owner}")
                subs.append((label.low, self.atom(il.items[1], "subtask"), il))
            else:
                subs.append((None, self.atom(il, "subtask"), il))
        if ordered:
            return [[s[1] for s in subs]]
        if ordering is None:
            ordering = SList([], node.line, node.col)
        ol = self.lst(ordering, "an ordering")
        pairs = ol.items[1:] if ol.items and isinstance(ol.items[0], Sym) and \
            ol.items[0].low == "and" else ([ol] if ol.items else [])
        ids = [s[0] for s in subs]
        edges: list[tuple[str, str]] = []
        for p in pairs:
            pl = self.lst(p, "(< task1 task2)")
            # prefix (< t1 t2) as the HDDL paper writes it, or infix (t1 < t2)
            # as some competition domains do
            it = pl.items
            if len(it) == 3 and isinstance(it[0], Sym) and it[0].text in ("<", ">"):
                op, x1, x2 = it
            elif len(it) == 3 and isinstance(it[1], Sym) and it[1].text in ("<", ">"):
                x1, op, x2 = it
            else:
                raise self.err(pl, "expected (< task1 task2) in the ordering")
            a, b = self.sym(x1, "a subtask id"), self.sym(x2, "a subtask id")
            if op.text == ">":
                a, b = b, a
            for x, node in ((a, x1), (b, x2)):
                if x not in ids:
                    raise self.err(node, f"unknown subtask id {x} in the ordering of {owner}")
            edges.append((a, b))
        # the linear extensions, depth first, the subtask written first first
        keys = [s[0] if s[0] is not None else k for k, s in enumerate(subs)]
        preds = {k: {a for a, b in edges if b == k} for k in keys}
        orders: list[list] = []

        def extend(order: list, left: list) -> None:
            if not left:
                orders.append(order)
                return
            ready = [k for k in left if not (preds[k] - set(order))]
            if not ready:
                raise self.err(ordering, f"the ordering of {owner} has a cycle")
            for k in ready:
                if len(orders) > MAX_ORDERS:
                    return
                extend(order + [k], [x for x in left if x != k])

        extend([], keys)
        if len(orders) > MAX_ORDERS:
            raise self.err(ordering if ordering.items else node,
                           f"unsupported feature: partial order in the subtasks of {owner} "
                           f"(more than {MAX_ORDERS} orders)")
        by_key = dict(zip(keys, (s[1] for s in subs)))
        return [[by_key[k] for k in o] for o in orders]

    def task_network(self, kv: dict, owner: str, what: str) -> list:
        """The subtasks of a method or of the initial task network, in their
        total order: `:ordered-subtasks`/`:ordered-tasks`, or `:subtasks`/
        `:tasks` with an `:ordering`."""
        node, ordered = None, False
        for k in NETWORK_KEYS:
            if k in kv:
                node, ordered = kv[k], k.startswith(":ordered")
        if node is None:
            o = kv.get(":ordering")
            if isinstance(o, SList) and any(not (isinstance(x, Sym) and x.low == "and")
                                            for x in o.items):
                raise self.err(o, f"an :ordering but no :subtasks in {what}")
            return [[]]
        orders = self.subtask_list(node, None if ordered else kv.get(":ordering"), owner, ordered)
        if len(orders) > 1:
            self.warnings.append(Diagnostic(
                "warning", self.file, node.line, node.col,
                f"partial order in {what}: planned as each of its {len(orders)} total orders "
                "(the subtasks of one task are not interleaved with another's)"))
        return orders

    def method(self, s: SList) -> Method:
        name = self.sym(s.items[1], "a method name")
        kv = self.keyed(s.items, 2, f"method {name}",
                        (":parameters", ":task", ":precondition") + NETWORK_PARTS)
        if ":task" not in kv:
            raise self.err(s, f"method {name} has no :task")
        task = self.atom(kv[":task"], "task")
        orders = self.task_network(kv, name, f"the subtasks of {name}")
        pre = self.with_constraints(kv.get(":precondition"), kv.get(":constraints"), name)
        params = self.params(kv, s)
        # one method per order of the subtasks, the others named apart
        return [Method(name if k == 0 else f"{name}__order{k + 1}", params, task, pre, o, s,
                       None if k == 0 else name) for k, o in enumerate(orders)]

    def with_constraints(self, pre: Optional[Node], cons: Optional[Node], owner: str) -> Optional[Node]:
        """A task network's :constraints ((in)equalities of its variables)
        join its precondition: they read no state, so they hold when the
        method starts or never."""
        if cons is None:
            return pre
        cl = self.lst(cons, "constraints")
        if not cl.items:
            return pre
        parts = cl.items[1:] if isinstance(cl.items[0], Sym) and cl.items[0].low == "and" else [cl]
        for c in parts:
            self.check_constraint(c, owner)
        if pre is None or (isinstance(pre, SList) and not pre.items):
            return cl
        return SList([Sym("and", cl.line, cl.col), pre, cl], cl.line, cl.col)

    def check_constraint(self, c: Node, owner: str) -> None:
        cl = self.lst(c, "a constraint")
        if not cl.items:
            return
        head = self.sym(cl.items[0], "a constraint")
        if head == "not" and len(cl.items) == 2:
            inner = self.lst(cl.items[1], "a constraint")
            if inner.items and isinstance(inner.items[0], Sym) and inner.items[0].low == "=":
                return self.check_constraint(inner, owner)
        if head == "=" and len(cl.items) == 3 and all(isinstance(x, Sym) for x in cl.items[1:]):
            return
        raise self.err(cl, f"unsupported feature: constraint {head} in {owner} "
                           "(only (= a b) and (not (= a b)))")

    def problem(self, text: str) -> Problem:
        d = self.define(read_sexprs(text, self.file), "problem")
        p = Problem(self.file)
        for sec in d.items[2:]:
            s = self.lst(sec, "a section such as (:objects ...)")
            if not s.items:
                raise self.err(s, "empty section")
            key = self.sym(s.items[0], "a section keyword")
            if key == ":requirements":
                self.requirements(s)
                continue
            if key == ":domain":
                if len(s.items) != 2 or not isinstance(s.items[1], Sym):
                    raise self.err(s, "expected (:domain NAME)")
                p.domain_name = s.items[1]
                continue
            if key == ":objects":
                add_typed(p.objects, self.typed_list(s.items[1:], "objects"))
            elif key == ":init":
                for a in s.items[1:]:
                    al = self.lst(a, "an initial fact")
                    if al.items and isinstance(al.items[0], Sym) and al.items[0].low == "not":
                        if len(al.items) != 2:
                            raise self.err(al, "(not ...) takes one initial fact")
                        self.atom(al.items[1], "initial fact")
                        continue   # closed world: a negative initial fact says nothing
                    if al.items and isinstance(al.items[0], Sym) and al.items[0].low == "=":
                        if is_total_cost(al, 1):
                            continue      # (= (total-cost) 0)
                        raise self.err(al, "unsupported feature: numeric initial values")
                    p.init.append(self.atom(al, "initial fact"))
                    p.init_nodes.append(al)
            elif key == ":htn":
                p.htn_node = s
                kv = self.keyed(s.items, 1, "the initial task network (:htn)",
                                (":parameters",) + NETWORK_PARTS)
                if ":parameters" in kv:
                    p.htn_params = self.typed_list(self.lst(kv[":parameters"], "parameters").items,
                                                   "parameters")
                p.htn_orders = self.task_network(kv, "the initial task network",
                                                 "the initial task network")
                p.htn_constraints = self.with_constraints(None, kv.get(":constraints"),
                                                          "the initial task network")
            elif key == ":goal":
                p.goal = s.items[1] if len(s.items) > 1 else None
            elif key == ":constraints":
                raise self.err(s, "unsupported feature: :constraints")
            elif key == ":metric":
                continue                  # plans are not optimised here
            else:
                raise self.err(s.items[0], f"unsupported problem section {key}")
        return p


# ------------------------------------------------------------- translating

NETWORK_KEYS = (":ordered-subtasks", ":ordered-tasks", ":subtasks", ":tasks")
NETWORK_PARTS = NETWORK_KEYS + (":ordering", ":constraints")   # a method's or :htn's
KNOWN_REQUIREMENTS = frozenset(
    ":strips :typing :negative-preconditions :disjunctive-preconditions :equality "
    ":existential-preconditions :universal-preconditions :quantified-preconditions "
    ":conditional-effects :fluents :numeric-fluents :object-fluents :adl :durative-actions "
    ":duration-inequalities :continuous-effects :derived-predicates :timed-initial-literals "
    ":preferences :constraints :action-costs :hierarchy :method-preconditions "
    ":method-precondition :htn-method-preconditions :htn-method-prec :htn :hierarchie "
    ":partial-order :total-order :universal-effects :negation :typeof-predicate".split())
ROOT_TASK = "__top"   # the task that binds the variables of an initial task network
MAX_ORDERS = 24       # the orders of one task network that are planned (4 unordered subtasks)


def is_total_cost(lst: SList, at: int = 1) -> bool:
    """Whether lst.items[at] is the function term (total-cost)."""
    if len(lst.items) <= at or not isinstance(lst.items[at], SList):
        return False
    f = lst.items[at].items
    return len(f) == 1 and isinstance(f[0], Sym) and f[0].low == "total-cost"


class Names:
    """HDDL names to Prolog atoms and variables, kept reversible: `original`
    maps each atom back to the name as the HDDL files first spell it (HDDL is
    case-insensitive; the competition's output repeats the domain's names)."""

    def __init__(self, spelling: Optional[dict[str, str]] = None):
        self.atoms: dict[str, str] = {}
        self.used: set[str] = set(RESERVED)
        self.original: dict[str, str] = {}
        self.spelling = spelling or {}

    def atom(self, name: str, space: Optional[str] = None) -> str:
        """The atom of `name`; a name in another `space` (a predicate named
        like an object, a task or an action: Translator.pred_space) gets an
        atom of its own."""
        key = name if space is None else f"{space}\0{name}"
        if key in self.atoms:
            return self.atoms[key]
        base = re.sub(r"[^a-z0-9_]", "_", name.lower())
        if not base or not base[0].isalpha():
            base = "h" + base
        a, k = base, 1
        while a in self.used:
            k += 1
            a = f"{base}_{k}"
        self.used.add(a)
        self.atoms[key] = a
        if space is None:           # (a plan's names are read back by `original`)
            self.original[a] = self.spelling.get(name, name)
        return a

    @staticmethod
    def var(name: str) -> str:
        return "V_" + re.sub(r"[^A-Za-z0-9_]", "_", name.lstrip("?"))


class Translator:
    def __init__(self, model: Model, problem: Problem, dom_reader: Reader, prob_reader: Reader):
        self.m, self.p = model, problem
        self.rd, self.rp = dom_reader, prob_reader
        self.n = Names({**prob_reader.spelling, **dom_reader.spelling})
        changed: set[str] = set()
        for a in model.actions.values():
            for lit in self.effect_literals(a.eff, a):
                changed.add(lit.pred)
        self.fluents = changed
        declared: dict[str, list[str]] = {}
        for table in (model.constants, problem.objects):
            add_typed(declared, [(o, t) for o, ts in table.items() for t in ts])
        # object -> the most specific of its declared types (a declaration
        # with a supertype adds nothing); several if they are unrelated
        self.objects: dict[str, list[str]] = {
            o: [t for t in ts if not any(u != t and self.below(u, t) for u in ts)]
            for o, ts in declared.items()}
        # HDDL keeps predicates, tasks, actions and objects apart; here an
        # atom that names a 0-ary state variable is read as its value
        # wherever it stands, and a state variable is no task or command:
        # such a predicate gets an atom other than its namesake's
        self.pred_space = {p for p, ts in model.predicates.items()
                           if (not ts and p in self.objects) or p in model.tasks
                           or p in model.actions}
        for name in [*self.objects, *model.tasks, *model.actions]:
            self.n.atom(name)       # before their predicate namesakes: the plain atoms
        self.var_types: dict[str, str] = {}
        self.type_warned: set = set()
        self._left: Optional[set[str]] = None        # left_recursive()
        self._rigid: Optional[set[str]] = None       # rigid_atoms()

    def below(self, t: str, u: str) -> bool:
        """Type t is u or below it."""
        seen: set[str] = set()
        while t not in seen:
            if t == u:
                return True
            seen.add(t)
            t = self.m.types.get(t, "object")
        return u == "object"

    def fits(self, obj: str, t: str) -> bool:
        """Object or constant obj has type t, or one below it."""
        def under(u: str, w: str) -> bool:
            return self.below(u, w) or any(under(u, x) for x in self.m.either.get(w, []))
        return any(under(u, t) for u in self.objects.get(obj, ["object"]))

    def check_types(self, args: list[str], types: list[str], what: str, node: Node,
                    reader: Reader) -> None:
        """The objects among args (not variables) have the types declared
        for their places. The logic engine's loader checks the initial
        state's values too, but only for state variables and against the
        translated file; here every fact and task is checked, at its HDDL
        line."""
        for i, (x, t) in enumerate(zip(args, types), 1):
            if not x.startswith("?") and x in self.objects and not self.fits(x, t):
                raise reader.err(node, f"{x} is not of type {t} (argument {i} of {what})")

    # terms
    def arg(self, x: str, vars_: dict, node: Node, reader: Reader) -> str:
        if x.startswith("?"):
            if x not in vars_:
                raise reader.err(node, f"unknown variable {x}")
            return vars_[x]
        if x not in self.objects:
            raise reader.err(node, f"unknown object or constant {x}")
        return self.n.atom(x)

    def pred_term(self, pred: str, args: list[str], vars_, node, reader) -> str:
        if pred not in self.m.predicates:
            raise reader.err(node, f"unknown predicate {pred}")
        if len(args) != len(self.m.predicates[pred]):
            raise reader.err(node, f"{pred} takes {len(self.m.predicates[pred])} arguments, "
                                   f"given {len(args)}")
        name = self.pred_atom(pred)
        if not args:
            return name
        self.check_var_types(pred, args, vars_, node, reader)
        return f"{name}({', '.join(self.arg(a, vars_, node, reader) for a in args)})"

    def pred_atom(self, pred: str) -> str:
        return self.n.atom(pred, "predicate" if pred in self.pred_space else None)

    # formulas -> (positives, negatives): lists of test texts
    def formula(self, node: Optional[Node], vars_: dict, reader: Reader, owner: str,
                pos: list, neg: list) -> None:
        if node is None:
            return
        lst = reader.lst(node, "a formula")
        if not lst.items:
            return
        head = reader.sym(lst.items[0], "a formula")
        args = lst.items[1:]
        if head == "and":
            for a in args:
                self.formula(a, vars_, reader, owner, pos, neg)
        elif head == "not":
            if len(args) != 1:
                raise reader.err(lst, "not takes one formula")
            inner = reader.lst(args[0], "a formula")
            ih = reader.sym(inner.items[0], "a formula") if inner.items else ""
            if ih == "=":
                a, b = [self.arg(reader.sym(x, "a term"), vars_, x, reader) for x in inner.items[1:3]]
                neg.append(f"{a} \\= {b}")
            elif ih in self.m.predicates:
                neg.append(f"\\+ {self.pred_term(ih, [reader.sym(x, 'a term') for x in inner.items[1:]], vars_, inner, reader)}")
            else:
                p2, n2 = [], []
                self.formula(args[0], vars_, reader, owner, p2, n2)
                neg.append(f"\\+ [{', '.join(p2 + n2)}]")
        elif head == "=":
            if len(args) != 2:
                raise reader.err(lst, "= takes two terms")
            a, b = [self.arg(reader.sym(x, "a term"), vars_, x, reader) for x in args]
            neg.append(f"{a} == {b}" if False else f"{a} = {b}")
        elif head in ("or", "imply"):
            parts = []
            for k, a in enumerate(args):
                p2, n2 = [], []
                self.formula(a, vars_, reader, owner, p2, n2)
                t = f"[{', '.join(p2 + n2)}]"
                parts.append(f"\\+ {t}" if head == "imply" and k == 0 else t)
            neg.append("(" + " ; ".join(parts) + ")")
        elif head in ("forall", "exists"):
            if len(args) != 2:
                raise reader.err(lst, f"{head} takes a variable list and a formula")
            qvars = reader.typed_list(reader.lst(args[0], "variables").items, head)
            inner_vars = dict(vars_)
            binds = []
            for v, t in qvars:
                inner_vars[v] = Names.var(v) + f"_{len(inner_vars)}"
                self.var_types[inner_vars[v]] = t
                binds.append(f"isa({inner_vars[v]}, {self.type_atom(t, args[0], reader)})")
            p2, n2 = [], []
            self.formula(args[1], inner_vars, reader, owner, p2, n2)
            body = f"[{', '.join(p2 + n2)}]"
            cond = f"[{', '.join(binds)}]"
            if head == "forall":
                neg.append(f"forall({cond}, {body})")
            else:       # the literals bind the quantified variables, then the type checks
                neg.append(f"some(_, [{', '.join(order_tests(p2, binds, n2))}])")
        elif head == "when":
            raise reader.err(lst, f"unsupported feature: conditional effects (when) in {owner}")
        elif head in self.m.predicates:
            pos.append(self.pred_term(head, [reader.sym(x, "a term") for x in args], vars_, lst, reader))
        else:
            raise reader.err(lst.items[0], f"unknown predicate {head} in {owner}")

    def effect_literals(self, node: Optional[Node], a: Action) -> list[Literal]:
        out: list[Literal] = []
        rd = self.rd

        def walk(n: Node):
            lst = rd.lst(n, "an effect")
            if not lst.items:
                return
            head = rd.sym(lst.items[0], "an effect")
            if head == "and":
                for x in lst.items[1:]:
                    walk(x)
            elif head == "not":
                inner = rd.lst(lst.items[1], "an effect")
                name, args = rd.atom(inner, "effect")
                out.append(Literal(False, name, args))
            elif head == "when":
                walk(lst.items[2] if len(lst.items) > 2 else SList([], lst.line, lst.col))
            elif head == "forall":
                walk(lst.items[2] if len(lst.items) > 2 else SList([], lst.line, lst.col))
            elif head == "increase" and is_total_cost(lst):
                pass                  # action costs: see effects()
            elif head in ("increase", "decrease", "assign", "scale-up", "scale-down"):
                raise rd.err(lst, f"unsupported feature: numeric effects ({head}) in action {a.name}")
            else:
                name, args = rd.atom(lst, "effect")
                if name not in self.m.predicates:
                    raise rd.err(lst, f"unknown predicate {name} in the effects of {a.name}")
                out.append(Literal(True, name, args))
        if node is not None:
            walk(node)
        return out

    def effects(self, node: Optional[Node], vars_: dict, a: Action) -> tuple[list[str], Optional[str]]:
        """Our effects for an HDDL effect: deletes, then adds (an add wins),
        then universal (`forall/2`) and conditional (`if/2`) effects, whose
        conditions are tested in the state before the action. Also the cost
        of an `(increase (total-cost) N)`."""
        rd = self.rd
        dels: list[str] = []
        adds: list[str] = []
        nested: list[str] = []
        cost: list[str] = []

        def walk(n: Node, vs: dict):
            lst = rd.lst(n, "an effect")
            if not lst.items:
                return
            head = rd.sym(lst.items[0], "an effect")
            if head == "and":
                for x in lst.items[1:]:
                    walk(x, vs)
            elif head == "not":
                name, args = rd.atom(rd.lst(lst.items[1], "an effect"), "effect")
                dels.append(f"{self.pred_term(name, args, vs, lst, rd)} := f")
            elif head == "forall":
                if len(lst.items) != 3:
                    raise rd.err(lst, "forall takes a variable list and an effect")
                qvars = rd.typed_list(rd.lst(lst.items[1], "variables").items, "forall")
                inner = dict(vs)
                binds = []
                for v, t in qvars:
                    inner[v] = Names.var(v) + f"_{len(inner)}"
                    self.var_types[inner[v]] = t
                    binds.append(f"isa({inner[v]}, {self.type_atom(t, lst, rd)})")
                body, _ = self.effects(lst.items[2], inner, a)
                nested.append(f"forall([{', '.join(binds)}], [{', '.join(body)}])")
            elif head == "when":
                if len(lst.items) != 3:
                    raise rd.err(lst, "when takes a condition and an effect")
                pos, neg = [], []
                self.formula(lst.items[1], vs, rd, f"action {a.name}", pos, neg)
                body, _ = self.effects(lst.items[2], vs, a)
                nested.append(f"if([{', '.join(pos + neg)}], [{', '.join(body)}])")
            elif head == "increase" and is_total_cost(lst):
                amount = lst.items[2]
                if not (isinstance(amount, Sym) and re.fullmatch(r"\d+(\.\d+)?", amount.text)):
                    raise rd.err(amount, "unsupported feature: action costs that are not numbers")
                cost.append(amount.text)
            elif head in ("increase", "decrease", "assign", "scale-up", "scale-down"):
                raise rd.err(lst, f"unsupported feature: numeric effects ({head}) in action {a.name}")
            else:
                name, args = rd.atom(lst, "effect")
                adds.append(f"{self.pred_term(name, args, vs, lst, rd)} := t")
        if node is not None:
            walk(node, vars_)
        return dels + adds + nested, (cost[0] if cost else None)

    def type_atom(self, t: str, node: Node, reader: Reader) -> str:
        if t != "object" and t not in self.m.types:
            raise reader.err(node, f"unknown type {t}")
        return "object" if t == "object" else self.n.atom(t)

    def params(self, params, node, reader) -> tuple[dict, list[tuple[str, str]]]:
        vars_, typed = {}, []
        self.var_types = {}            # the definition's variables' types (pred_term)
        for v, t in params:
            if v in vars_:
                raise reader.err(node, f"parameter {v} is declared twice")
            vars_[v] = Names.var(v)
            self.var_types[vars_[v]] = t
            typed.append((vars_[v], self.type_atom(t, node, reader)))
        return vars_, typed

    def overlap(self, t: str, u: str) -> bool:
        """Some object could have both types: one is below the other, or an
        object or constant has both."""
        return (self.below(t, u) or self.below(u, t) or t in self.m.either or u in self.m.either
                or any(self.fits(o, t) and self.fits(o, u) for o in self.objects))

    def check_var_types(self, pred: str, args: list[str], vars_: dict, node: Node,
                        reader: Reader) -> None:
        """A variable whose type no object shares with the predicate's
        argument type there is most likely a slip: a warning, once per
        place (the literal can never hold of it, or never be made to)."""
        for k, (x, t) in enumerate(zip(args, self.m.predicates[pred]), 1):
            tv = self.var_types.get(vars_.get(x, ""))
            if tv is None or tv == t or self.overlap(tv, t):
                continue
            key = (reader.file, node.line, node.col, x, pred, k)
            if key in self.type_warned:
                continue
            self.type_warned.add(key)
            reader.warnings.append(Diagnostic(
                "warning", reader.file, node.line, node.col,
                f"{x} is a {tv}, but argument {k} of {pred} is a {t}: no object is both"))

    def call(self, name: str, args: list[str], vars_, node, reader, what: str) -> str:
        if name in self.m.tasks:
            types = list(self.m.tasks[name])
        elif name in self.m.actions:
            types = [t for _, t in self.m.actions[name].params]
        else:
            raise reader.err(node, f"unknown task or action {name} in {what}")
        arity = len(types)
        if len(args) != arity:
            raise reader.err(node, f"{name} takes {arity} arguments, given {len(args)} in {what}")
        self.check_types(args, types, f"{name} in {what}", node, reader)
        a = self.n.atom(name)
        return f"{a}({', '.join(self.arg(x, vars_, node, reader) for x in args)})" if args else a

    def hoisted(self, me, vars_: dict) -> tuple[list[str], list[str]]:
        """What a method's own precondition can test of its subtasks'
        actions, in the method's variables, so that a wrong binding of its
        free parameters is rejected before the search commits to it:
        - the whole precondition of its first subtask, when that is an
          action: it is tested in the same state (nothing runs in between);
        - the rigid literals (of predicates no action changes) of every
          other subtask that is an action: they hold when the action runs
          if and only if they hold when the method starts. Satellite's
          m0_do_mission leaves the instrument free for do_prepare to bind;
          take_image, last, needs (supports ?i ?m): tested at the start,
          an instrument that cannot take the image is never switched on,
          calibrated and turned before the search finds out.
        A literal is not moved before an earlier subtask that is a
        left-recursive task and shares one of the literal's variables:
        that call is open on purpose, and its answers (the places
        Transport's get_to(?v, ?l2) can reach) come from one table, where
        the literal, tested first, would make a ground call of it for every
        road that leads to the goal."""
        pos: list[str] = []
        neg: list[str] = []
        rigid = self.rigid_atoms()
        open_vars: set[str] = set()          # those of the left-recursive calls so far
        for k, (name, args) in enumerate(me.subtasks):
            if name in self.left_recursive():
                open_vars |= {vars_[x] for x in args if x in vars_}
            a = self.m.actions.get(name)
            if a is None or a.pre is None or len(args) != len(a.params):
                continue
            mapping = {p: self.arg(x, vars_, me.node, self.rd) for (p, _), x in zip(a.params, args)}
            p2, n2 = [], []
            self.formula(a.pre, mapping, self.rd, f"action {a.name}", p2, n2)
            if k == 0:
                pos, neg = p2, n2
            else:
                pos += [t for t in p2 if t.split("(", 1)[0] in rigid and t not in pos
                        and not set(_VAR.findall(t)) & open_vars]
        return pos, neg

    def rigid_atoms(self) -> set[str]:
        """The names (as atoms) of the predicates no action changes."""
        if self._rigid is None:
            self._rigid = {self.pred_atom(p) for p in self.m.predicates if p not in self.fluents}
        return self._rigid

    def left_recursive(self) -> set[str]:
        """The tasks that can be their own first step, through first steps."""
        if self._left is None:
            first: dict[str, set[str]] = {}
            for me in self.m.methods:
                if me.subtasks and me.subtasks[0][0] in self.m.tasks:
                    first.setdefault(me.task[0], set()).add(me.subtasks[0][0])
            left = set()
            for t in first:
                seen, todo = set(), list(first[t])
                while todo:
                    u = todo.pop()
                    if u not in seen:
                        seen.add(u)
                        todo.extend(first.get(u, ()))
                if t in seen:
                    left.add(t)
            self._left = left
        return self._left

    @staticmethod
    def delayed_inequalities(neg: list[str], pos_vars: set[str],
                             free: set[str]) -> tuple[list[str], set[str]]:
        """The negative tests with each inequality on a free parameter that no
        other test mentions written as dif/2, and those parameters."""
        ineq = {t: m for t in neg if (m := _INEQ.fullmatch(t))}
        others = set(_VAR.findall(" ".join(t for t in neg if t not in ineq)))
        only = {v for t in ineq for v in _VAR.findall(t)} & free
        only -= pos_vars | others
        out = [f"dif({ineq[t].group(1)}, {ineq[t].group(2)})"
               if t in ineq and set(_VAR.findall(t)) & only else t for t in neg]
        return out, only

    def translate(self) -> str:
        m, p, n = self.m, self.p, self.n
        out = [f"% Imported from {Path(m.file).name} and {Path(p.file).name} by `rae import`.",
               "% HDDL semantics: method parameters are bound by the task, the precondition",
               "% or a later step.", "parameters(lifted).", ""]
        # types
        for t in list(m.types) + [t for ts in self.objects.values() for t in ts if t not in m.types]:
            if t != "object" and t not in m.types:
                rd = self.rp if t in self.rp.type_at else self.rd
                raise rd.err(rd.where_type(t), f"unknown type {t}")
        for t, parent in m.types.items():
            if t == "object":
                continue
            objs = [n.atom(o) for o, ots in self.objects.items() if t in ots]
            out.append(f"type({n.atom(t)}, [{', '.join(objs)}]).")
            if parent != "object":
                if parent not in m.types:
                    raise self.rd.err(self.rd.where_type(parent), f"unknown type {parent}")
                out.append(f"subtype({n.atom(t)}, {n.atom(parent)}).")
        for u, members in m.either.items():            # (either a b): a and b below it
            for t in members:
                if t == "object":
                    continue                   # everything is an object already
                if t not in m.types:
                    raise self.rd.err(self.rd.where_type(u), f"unknown type {t} in (either ...)")
                out.append(f"subtype({n.atom(t)}, {n.atom(u)}).")
        plain = [n.atom(o) for o, ots in self.objects.items() if ots == ["object"]]
        if plain:
            out.append(f"type(hddl_object, [{', '.join(plain)}]).")
        out.append("")
        # predicates
        for pred, types in m.predicates.items():
            ts = [self.type_atom(t, self.rd.where_type(t), self.rd) for t in types]
            if pred in self.fluents:
                sv = f"{self.pred_atom(pred)}({', '.join(ts)})" if ts else self.pred_atom(pred)
                out.append(f"state_var({sv}, boolean, f).")
        for types in m.tasks.values():      # an abstract task's parameter types exist too
            for t in types:
                self.type_atom(t, self.rd.where_type(t), self.rd)
        out.append("")
        # actions
        for a in m.actions.values():
            vars_, typed = self.params(a.params, a.node, self.rd)
            pos, neg = [], []
            self.formula(a.pre, vars_, self.rd, f"action {a.name}", pos, neg)
            pre = order_tests(pos, [f"isa({v}, {t})" for v, t in typed if t != "object"], neg)
            eff, cost = self.effects(a.eff, vars_, a)
            head = f"{n.atom(a.name)}({', '.join(vars_.values())})" if vars_ else n.atom(a.name)
            cost_arg = f",\n       {cost}" if cost is not None else ""
            out.append(f"action({head},\n       [{', '.join(pre)}],\n       [{', '.join(eff)}]{cost_arg}).")
        out.append("")
        # methods
        for me in m.methods:
            vars_, typed = self.params(me.params, me.node, self.rd)
            tname, targs = me.task
            if tname not in m.tasks:
                if tname in m.actions:
                    raise self.rd.err(me.node, f"method {me.name} refines {tname}, an action")
                raise self.rd.err(me.node, f"method {me.name} refines the unknown task {tname}")
            task = self.call(tname, targs, vars_, me.node, self.rd, f"method {me.name}")
            pos, neg = [], []
            self.formula(me.pre, vars_, self.rd, f"method {me.name}", pos, neg)
            hp, hn = self.hoisted(me, vars_)
            pos += [x for x in hp if x not in pos]
            neg += [x for x in hn if x not in neg]
            # parameters in negative literals and (in)equalities must be bound
            # before those are tested: a type check binds (or checks) them;
            # the task's own arguments may be unbound too (lifted)
            pos_vars = set(_VAR.findall(" ".join(pos)))
            # a free parameter that only inequalities mention is not
            # enumerated: dif/2 waits until a later step binds it (the
            # middle device of Entertainment's chains, bound by the first
            # subtask, which is then a left-recursive call with one table)
            neg, free_dif = self.delayed_inequalities(neg, pos_vars, {vars_[v] for v, _ in me.params
                                                                     if v not in targs})
            neg_vars = set(_VAR.findall(" ".join(neg))) - free_dif
            # a parameter the task passes is checked where the method asks
            # for a narrower type than the task declares
            task_types = dict(zip(targs, m.tasks[tname]))
            narrower = {vars_[v] for v, t in me.params
                        if v in task_types and not self.below(task_types[v], t)}
            checks = [f"isa({v}, {t})" for v, t in typed
                      if (v in neg_vars or v in narrower or (v in pos_vars and t != "object"))]
            pre = order_tests(pos, checks, neg)
            body = [self.call(s, a, vars_, me.node, self.rd, f"method {me.name}") for s, a in me.subtasks]
            hparams = [f"{v}:{t}" for v, t in typed]
            atom = n.atom(me.name)
            if me.origin is not None:             # another order of an HDDL method
                n.original[atom] = n.original[n.atom(me.origin)]
            head = f"{atom}({', '.join(hparams)})" if hparams else atom
            out.append(f"method({head},\n       {task},\n       [{', '.join(pre)}],\n"
                       f"       [{', '.join(body)}]).")
        out.append("")
        # problem
        for (pred, args), node in zip(p.init, p.init_nodes):
            if pred not in m.predicates:
                raise self.rp.err(node, f"unknown predicate {pred} in :init")
            term = self.pred_term(pred, args, {}, node, self.rp)
            self.check_types(args, m.predicates[pred], pred, node, self.rp)
            out.append(f"init({term}, t)." if pred in self.fluents else f"{term}.")
        # a static predicate with no true fact still needs a definition
        for pred in m.predicates:
            if pred not in self.fluents and not any(q == pred for q, _ in p.init):
                arity = len(m.predicates[pred])
                args = ", ".join("_" for _ in range(arity))
                out.append(f"{self.pred_atom(pred)}({args}) :- fail." if arity else f"{self.pred_atom(pred)} :- fail.")
        out.append("")
        rooted = bool(p.htn_params) or not p.htn or len(p.htn_orders) > 1
        if rooted:
            # variables of the initial task network: one root method binds
            # them (an empty network: the root method has no subtasks, and
            # the plan is empty if the goal holds); one per order of a
            # partially ordered network
            vars_, typed = self.params(p.htn_params, p.htn_node, self.rp)
            root = n.atom(ROOT_TASK)
            pos, neg = [], []
            self.formula(p.htn_constraints, vars_, self.rp, "the initial task network", pos, neg)
            neg_vars = set(_VAR.findall(" ".join(neg)))
            checks = [f"isa({v}, {t})" for v, t in typed if v in neg_vars]
            for k, order in enumerate(p.htn_orders):
                body = [self.call(name, args, vars_, p.htn_node, self.rp, "the initial task network")
                        for name, args in order]
                head = n.atom(ROOT_TASK + "_method" + (f"_{k + 1}" if k else ""))
                if typed:
                    head += f"({', '.join(f'{v}:{t}' for v, t in typed)})"
                out.append(f"method({head}, {root}, [{', '.join(order_tests(pos, checks, neg))}], "
                           f"[{', '.join(body)}]).")
            out.append(f"task({root}).")
        if p.htn_constraints is not None and not p.htn_params:
            raise self.rp.err(p.htn_constraints, "unsupported feature: :constraints on an "
                              "initial task network without :parameters")
        for name, args in ([] if rooted else p.htn):
            out.append(f"task({self.call(name, args, {}, p.htn_node, self.rp, 'the initial task network')}).")
        if p.goal is not None:
            pos, neg = [], []
            self.formula(p.goal, {}, self.rp, "the goal", pos, neg)
            out.append(f"goal([{', '.join(pos + neg)}]).")
        out.append("")
        for a, orig in sorted(n.original.items()):
            out.append(f"hddl_symbol({a}, '{orig}').")
        return "\n".join(out) + "\n"


_DEFINE = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\b", re.IGNORECASE)


def hddl_kind(path: Union[str, Path]) -> Optional[str]:
    """"domain" or "problem" for a file that reads as an HDDL (or PDDL)
    definition, whatever its name ends with (the competitions ship HDDL as
    .hddl and as .pddl); None otherwise (a domain in rae's own language)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            head = f.read(8192)
    except OSError:
        return None
    text = "\n".join(line.split(";", 1)[0] for line in head.lstrip("\ufeff").splitlines())
    m = _DEFINE.search(text)
    return m.group(1).lower() if m and not text[:m.start()].strip() else None


def read_text(path: Union[str, Path]) -> str:
    """The text of a file, or an HddlError naming what is wrong with it."""
    try:
        data = Path(path).read_bytes()
    except IsADirectoryError:
        raise HddlError(str(path), 0, 0, "cannot read file: it is a directory")
    except OSError as e:
        raise HddlError(str(path), 0, 0, f"cannot read file: {e.strerror}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        before = data[:e.start]
        line = before.count(b"\n") + 1
        col = e.start - (before.rfind(b"\n") + 1) + 1
        raise HddlError(str(path), line, col, "not UTF-8 text (is this an HDDL file?)")


_VAR = re.compile(r"\bV_\w+")
_INEQ = re.compile(r"(\S+) \\= (\S+)")


def order_tests(pos: list[str], checks: list[str], neg: list[str]) -> list[str]:
    """A precondition's tests in the order they run. The positive literals
    bind parameters, in the order written, except that a literal whose
    variables are all bound already is a plain test and runs as soon as they
    are; each negative literal or (in)equality too (it needs them bound).
    A test run early rejects a binding before the next literals multiply it
    (Childsnack: `not no_gluten_bread(B)` and `at_kitchen_bread(B)` right
    after B is bound, not after every content portion too). A test binds
    nothing, so the solutions and their order stay the same. Type checks
    follow the literals; what is still not ground goes last, as before."""
    out: list[str] = []
    bound: set[str] = set()
    tests = [(t, set(_VAR.findall(t))) for t in pos + checks]
    waiting = [(t, set(_VAR.findall(t))) for t in neg]

    def release() -> None:
        for pool in (tests, waiting):
            for item in list(pool):
                if item[1] <= bound:
                    out.append(item[0])
                    pool.remove(item)

    release()
    while tests:
        t, vs = tests.pop(0)
        out.append(t)
        bound.update(vs)
        release()
    out += [t for t, _ in waiting]
    return out


def translate_files(domain: Union[str, Path], problem: Union[str, Path],
                    warnings: Optional[list] = None) -> str:
    """Our domain-language text for an HDDL domain and problem; what the
    reader warns of is added to `warnings`. Raises DomainError with a
    file:line:col diagnostic on bad input."""
    try:
        dr, pr = Reader(str(domain)), Reader(str(problem))
        dtext, ptext = read_text(domain), read_text(problem)
        model = dr.domain(dtext)
        prob = pr.problem(ptext)
        for name, members in {**dr.either, **pr.either}.items():
            model.either[name] = members
            model.types.setdefault(name, "object")
        text = Translator(model, prob, dr, pr).translate()
        named = prob.domain_name
        if named is not None and named.low != model.name.lower():
            pr.warnings.append(Diagnostic("warning", pr.file, named.line, named.col,
                                          f"the problem is for domain {named.text}, but "
                                          f"{Path(dr.file).name} defines domain {model.name}"))
        if warnings is not None:
            warnings.extend(dr.warnings + pr.warnings)
        return text
    except HddlError as e:
        raise DomainError([e.diag]) from None
    except (IndexError, KeyError) as e:  # a structure the reader did not expect
        raise DomainError([Diagnostic("error", str(domain), 0, 0, f"malformed HDDL: {e}")]) from None
