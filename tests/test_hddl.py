"""HDDL import, planning the competition's problems, the competition's
plan format, and malformed or unsupported HDDL."""
import json
import random
import re
from pathlib import Path

import pytest

from actor import DomainError, Status, load_domain
from actor.hddl import translate_files
from actor.ipc import ipc_plan, read_ipc
from actor.results import TreeNode
from conftest import ROOT

BENCH = ROOT.parent / "shared" / "benchmarks" / "ipc2020-total-order"
if not BENCH.exists():
    BENCH = ROOT / ".." / "shared" / "benchmarks" / "ipc2020-total-order"

SMALL = [("Transport", "pfile01.hddl"), ("Transport", "pfile05.hddl"), ("Depots", "p01.hddl"),
         ("Rover-GTOHP", "p01.hddl"), ("Barman-BDI", "pfile01.hddl"), ("Childsnack", "p01.hddl"),
         ("Satellite-GTOHP", "p01.hddl"), ("Towers", "pfile_03.hddl"),
         ("Blocksworld-GTOHP", "p01.hddl")]

needs_bench = pytest.mark.skipif(not BENCH.exists(), reason="shared benchmarks not present")


@needs_bench
@pytest.mark.parametrize("dom,prob", SMALL, ids=[f"{d}-{p}" for d, p in SMALL])
def test_competition_problem_plans_validly(dom, prob):
    d = load_domain(BENCH / dom / "domain.hddl", BENCH / dom / prob)
    r = d.plan(time_limit=60)
    assert r.solved and r.valid, (r.status, r.validation_errors)
    text = ipc_plan(r, d.symbols())
    check_ipc_structure(text, r)


def check_ipc_structure(text, result):
    parts = read_ipc(text)
    prims, roots, abstract = parts["primitive"], parts["root"], parts["abstract"]
    assert list(prims) == list(range(len(result.plan)))       # execution order, ids 0..n-1
    assert len(roots) == len(result.trees)
    ids = list(prims) + list(abstract)
    assert len(ids) == len(set(ids))
    used = [k for _, _, kids in abstract.values() for k in kids] + roots
    assert sorted(used) == sorted(ids)                          # every step used exactly once
    # every abstract step's subtasks, expanded, give the plan in order
    def leaves(i):
        return [i] if i in prims else [x for k in abstract[i][2] for x in leaves(k)]
    assert [x for r in roots for x in leaves(r)] == list(prims)


@needs_bench
def test_ipc_names_are_the_hddl_originals():
    d = load_domain(BENCH / "Blocksworld-GTOHP" / "domain.hddl", BENCH / "Blocksworld-GTOHP" / "p01.hddl")
    text = ipc_plan(d.plan(), d.symbols())
    assert " pick-up " in text or " put-down " in text       # hyphens restored
    assert "pick_up" not in text


@needs_bench
def test_import_writes_a_domain_file_that_plans(rae, tmp_path):
    out = tmp_path / "transport01.pl"
    code, _, err = rae("import", BENCH / "Transport" / "domain.hddl",
                       BENCH / "Transport" / "pfile01.hddl", "-o", out)
    assert code == 0, err
    assert "parameters(lifted)." in out.read_text()
    code, text, err = rae("plan", out, "--format", "ipc")
    assert code == 0, err
    assert text.startswith("==>") and text.rstrip().endswith("<==") and "root " in text


@needs_bench
def test_validator_rejects_a_tampered_competition_plan():
    d = load_domain(BENCH / "Depots" / "domain.hddl", BENCH / "Depots" / "p01.hddl")
    r = d.plan()
    plan = list(reversed(r.plan))
    assert d.validate(plan, r.trees)
    assert d.validate(r.plan[:-1], r.trees)


GOOD_DOMAIN = """(define (domain tiny)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types place - object)
  (:predicates (at ?p - place) (link ?a - place ?b - place))
  (:task go :parameters (?to - place))
  (:method m_here :parameters (?to - place) :task (go ?to)
     :precondition (at ?to) :ordered-subtasks ())
  (:method m_step :parameters (?from - place ?to - place) :task (go ?to)
     :precondition (and (at ?from) (not (at ?to)))
     :ordered-subtasks (and (t1 (move ?from ?to))))
  (:action move :parameters (?a - place ?b - place)
     :precondition (and (at ?a) (link ?a ?b))
     :effect (and (not (at ?a)) (at ?b))))
"""
GOOD_PROBLEM = """(define (problem p) (:domain tiny)
  (:objects a b - place)
  (:htn :parameters () :ordered-subtasks (and (t1 (go b))))
  (:init (at a) (link a b))
  (:goal (at b)))
"""


def write(tmp_path, domain=GOOD_DOMAIN, problem=GOOD_PROBLEM):
    d, p = tmp_path / "domain.hddl", tmp_path / "problem.hddl"
    d.write_text(domain)
    p.write_text(problem)
    return d, p


def test_tiny_hddl_plans(tmp_path):
    d, p = write(tmp_path)
    r = load_domain(d, p).plan()
    assert r.plan == ["move(a,b)"] and r.valid


def test_the_tiny_example_in_domains_plans_in_ipc_format(rae):
    code, out, err = rae("plan", ROOT / "domains/hddl/tiny_domain.hddl",
                         ROOT / "domains/hddl/tiny_problem.hddl", "--format", "ipc")
    assert code == 0, err
    assert out.splitlines() == ["==>", "0 move a b", "root 1", "1 go b -> m_step 0", "<=="]


@needs_bench
def test_goal_protection_spares_the_towers_the_goal_needs():
    """Blocksworld-GTOHP p08: in method order, the first plan breaks towers
    the goal needs and depth-first search backtracks for hundreds of
    thousands of nodes; trying first the candidates that keep goal atoms
    true finds a plan without backtracking."""
    d = load_domain(BENCH / "Blocksworld-GTOHP" / "domain.hddl", BENCH / "Blocksworld-GTOHP" / "p08.hddl")
    r = d.plan(time_limit=60)
    assert r.solved and r.valid and r.stats.backtracks == 0


def test_universal_and_conditional_effects_and_action_costs(tmp_path):
    dom = GOOD_DOMAIN.replace("(:predicates (at ?p - place) (link ?a - place ?b - place))",
                              "(:predicates (at ?p - place) (link ?a - place ?b - place) (lit ?p - place))\n"
                              "  (:functions (total-cost) - number)")
    dom = dom.replace("(and (not (at ?a)) (at ?b))",
                      "(and (not (at ?a)) (at ?b) (forall (?q - place) (when (link ?b ?q) (lit ?q)))"
                      " (increase (total-cost) 2))")
    prob = GOOD_PROBLEM.replace("(:objects a b - place)", "(:objects a b c - place)")
    prob = prob.replace("(link a b))", "(link a b) (link b c) (= (total-cost) 0))")
    prob = prob.replace("(:goal (at b))", "(:goal (and (at b) (lit c) (not (lit a))))")
    d, p = write(tmp_path, dom, prob)
    text = translate_files(d, p)
    assert "forall([isa(V_q_" in text and "if([link(" in text
    assert "lit(V_q_" in text and ",\n       2)." in text
    r = load_domain(d, p).plan()
    assert r.plan == ["move(a,b)"] and r.valid


def test_initial_task_network_with_variables(tmp_path):
    prob = GOOD_PROBLEM.replace("(:htn :parameters () :ordered-subtasks (and (t1 (go b))))",
                                "(:htn :parameters (?x - place) :ordered-subtasks (and (t1 (go ?x))))")
    prob = prob.replace("(:goal (at b))", "(:goal (and (at b)))")
    d, p = write(tmp_path, problem=prob)
    dom = load_domain(d, p)
    r = dom.plan()
    assert r.solved and r.valid
    text = ipc_plan(r, dom.symbols())
    assert "__top" not in text
    assert text.splitlines()[-3:] == ["root 1", "1 go b -> m_step 0", "<=="]


def test_goal_must_hold_at_the_end(tmp_path):
    d, p = write(tmp_path, problem=GOOD_PROBLEM.replace("(:goal (at b))", "(:goal (at a))"))
    r = load_domain(d, p).plan()
    assert r.status.value == "no_plan"


@pytest.mark.parametrize("mutate,where,fragment", [
    (lambda d, p: (d.replace("(:action move", "(:action move (", 1), p), "domain", "never closed"),
    (lambda d, p: (d + ")", p), "domain", "unexpected ')'"),
    (lambda d, p: (d.replace("(link ?a ?b)", "(lnk ?a ?b)"), p), "domain", "unknown predicate lnk"),
    (lambda d, p: (d, p.replace("(go b)", "(go c)")), "problem", "unknown object or constant c"),
    (lambda d, p: (d, p.replace("(go b)", "(fly b)")), "problem", "unknown task or action fly"),
    (lambda d, p: (d.replace(":ordered-subtasks (and (t1 (move ?from ?to)))",
                             ":subtasks (and (t1 (move ?from ?to)) (t2 (move ?from ?to)) (t3 (go ?to))"
                             " (t4 (go ?to)) (t5 (go ?to)))"), p),
     "domain", "unsupported feature: partial order in the subtasks of m_step (more than 24"),
    (lambda d, p: (d.replace("(:types place - object)", "(:types place - (either))"), p),
     "domain", "expected a type in the types"),
    (lambda d, p: (d.replace("(:types place - object)", "(:types place - object)\n (:functions (cost))"), p),
     "domain", "unsupported feature: numeric fluents"),
    (lambda d, p: (d, p.replace("(define (problem p)", "(define (domain p)")), "problem",
     "expected (problem NAME)"),
    # objects of the wrong type, a variable among the objects, a parameter without '?'
    (lambda d, p: (d.replace("(:types place - object)", "(:types place thing - object)"),
                   p.replace("(:objects a b - place)", "(:objects a b - place k - thing)")
                    .replace("(link a b)", "(link a k)")), "problem", "k is not of type place (argument 2 of link)"),
    (lambda d, p: (d.replace("(:types place - object)", "(:types place thing - object)"),
                   p.replace("(:objects a b - place)", "(:objects a b - place k - thing)")
                    .replace("(go b)", "(go k)")), "problem", "k is not of type place (argument 1 of go in"),
    (lambda d, p: (d, p.replace("(:objects a b - place)", "(:objects a ?b - place)")), "problem",
     "a variable, ?b, in the objects"),
    (lambda d, p: (d.replace("(:task go :parameters (?to - place))", "(:task go :parameters (to - place))"), p),
     "domain", "expected a variable (?name) in the parameters, found to"),
    (lambda d, p: (d.replace("(:task go :parameters (?to - place))", "(:task go :parameters (?to - plaice))"), p),
     "domain", "unknown type plaice"),
    # a keyword a definition does not have, or one given twice: never ignored
    (lambda d, p: (d.replace(":effect (and (not (at ?a)) (at ?b))", ":effects (and (not (at ?a)) (at ?b))"), p),
     "domain", "unexpected :effects in action move: expected :parameters, :precondition or :effect"),
    (lambda d, p: (d.replace(":precondition (and (at ?a) (link ?a ?b))",
                             ":requirements (and (at ?a) (link ?a ?b))"), p),
     "domain", "unexpected :requirements in action move"),
    (lambda d, p: (d.replace(":precondition (at ?to) :ordered-subtasks ()",
                             ":precondition (at ?to) :precondition (link ?to ?to) :ordered-subtasks ()"), p),
     "domain", ":precondition twice in method m_here"),
    (lambda d, p: (d.replace(":precondition (at ?to) :ordered-subtasks ()",
                             ":precondition (at ?to) :ordered-subtasks () :subtasks ()"), p),
     "domain", "method m_here has both :ordered-subtasks and :subtasks"),
    (lambda d, p: (d.replace(":precondition (at ?to) :ordered-subtasks ()",
                             ":precondition (at ?to) :ordered-subtasks () :causal-links ()"), p),
     "domain", "unsupported feature: causal links (:causal-links) in method m_here"),
    (lambda d, p: (d, p.replace("(define (problem p)", "(define (problem p (= ?a))")), "problem",
     "expected (problem NAME), one name"),
    (lambda d, p: (d, p.replace("(:init (at a)", "(:init (not) (at a)")), "problem",
     "(not ...) takes one initial fact"),
    (lambda d, p: (d, p.replace(":ordered-subtasks (and (t1 (go b)))", ":objects (and (t1 (go b)))")),
     "problem", "unexpected :objects in the initial task network (:htn)"),
    (lambda d, p: (d, p.replace("(:init (at a) (link a b))", "(:requirements (at a) (link a b))")),
     "problem", "expected a requirement such as :typing in :requirements"),
    (lambda d, p: (d.replace("(and (t1 (move ?from ?to)))", "(and (- (move ?from ?to)))"), p),
     "domain", "bad subtask id '-' in m_step: an id is a name"),
    (lambda d, p: (d, p.replace("(and (t1 (go b)))", "(and (t1 (go b)) (t1 (go a)))")),
     "problem", "subtask id t1 twice in"),
    (lambda d, p: (d.replace("(:types place - object)", "(:types :typing place - object)"), p),
     "domain", "a keyword, :typing, in the types: expected a name"),
    (lambda d, p: (d, p.replace(":ordered-subtasks (and (t1 (go b)))", ":ordering (and (t1 (go b)))")),
     "problem", "an :ordering but no :subtasks in the initial task network"),
])
def test_malformed_hddl(rae, tmp_path, mutate, where, fragment):
    dt, pt = mutate(GOOD_DOMAIN, GOOD_PROBLEM)
    d, p = write(tmp_path, dt, pt)
    code, _, err = rae("plan", d, p)
    assert code == 20, err
    assert "Traceback" not in err
    line = err.strip().splitlines()[0]
    target = d if where == "domain" else p
    assert line.startswith(f"{target}:") and ": error: " in line and fragment in line, err


def test_a_problem_for_another_domain_is_a_warning(tmp_path):
    d, p = write(tmp_path, problem=GOOD_PROBLEM.replace("(:domain tiny)", "(:domain tiny2)"))
    dom = load_domain(d, p)
    assert [str(w) for w in dom.warnings] == [
        f"{p}:1:30: warning: the problem is for domain tiny2, but domain.hddl defines domain tiny"]
    d, p = write(tmp_path, problem=GOOD_PROBLEM.replace("(:domain tiny)", "(:domain TINY)"))
    assert load_domain(d, p).warnings == []          # HDDL names are not case-sensitive
    d, p = write(tmp_path, problem=GOOD_PROBLEM.replace("(:domain tiny)", "(:domain)"))
    with pytest.raises(DomainError, match="expected \\(:domain NAME\\)"):
        load_domain(d, p)


def test_an_unknown_requirement_is_a_warning(rae, tmp_path):
    d, p = write(tmp_path, GOOD_DOMAIN.replace(":typing :hierarchy", ":typing :hierachy"))
    code, out, err = rae("plan", d, p)
    assert code == 0, err
    assert f"{d}:2:26: warning: unknown requirement :hierachy" in err


def test_a_variable_of_a_type_no_argument_place_shares_is_a_warning(rae, tmp_path):
    dom = GOOD_DOMAIN.replace("(:types place - object)", "(:types place thing - object)").replace(
        ":effect (and (not (at ?a)) (at ?b))", ":effect (and (not (at ?a)) (at ?b) (holds ?b))").replace(
        "(link ?a - place ?b - place))", "(link ?a - place ?b - place) (holds ?t - thing))")
    d, p = write(tmp_path, dom)
    code, _, err = rae("plan", d, p)
    assert code == 0, err
    assert "warning: ?b is a place, but argument 1 of holds is a thing: no object is both" in err, err
    assert err.count("argument 1 of holds") == 1


def test_position_of_an_hddl_error(tmp_path):
    bad = GOOD_DOMAIN.replace("(link ?a ?b)", "(lnk ?a ?b)")
    d, p = write(tmp_path, bad)
    with pytest.raises(DomainError) as e:
        translate_files(d, p)
    diag = e.value.diagnostics[0]
    lines = bad.splitlines()
    row = next(i for i, l in enumerate(lines, 1) if "(lnk ?a ?b)" in l)
    assert (diag.line, diag.col) == (row, lines[row - 1].index("lnk") + 1)


@pytest.mark.parametrize("where,old,new,at", [
    # an initial fact naming an unknown predicate or object: that fact
    ("problem", "(:init (at a) (link a b))", "(:init (at a)\n (lnk a b))", (5, 2)),
    ("problem", "(:init (at a) (link a b))", "(:init (at a)\n (link a c))", (5, 2)),
    # an unknown type: where it is first named
    ("problem", "(:objects a b - place)", "(:objects a\n b - plaice)", (3, 6)),
    ("domain", "(:predicates (at ?p - place)", "(:predicates\n (at ?p - plaice)", (5, 11)),
    # a ')' missing at the end of a method: the next section opens inside it
    ("domain", ":precondition (at ?to) :ordered-subtasks ())", ":precondition (at ?to) :ordered-subtasks ()",
     (8, 3)),
])
def test_errors_point_at_the_line_that_is_wrong(tmp_path, where, old, new, at):
    d_text, p_text = GOOD_DOMAIN, GOOD_PROBLEM
    if where == "domain":
        assert old in d_text
        d_text = d_text.replace(old, new)
    else:
        assert old in p_text
        p_text = p_text.replace(old, new)
    d, p = write(tmp_path, d_text, p_text)
    with pytest.raises(DomainError) as e:
        translate_files(d, p)
    diag = e.value.diagnostics[0]
    assert Path(diag.file).name == f"{where}.hddl", diag
    assert (diag.line, diag.col) == at, diag


def test_the_first_actions_precondition_is_hoisted_into_the_method():
    text = translate_files(ROOT / "domains/hddl/tiny_domain.hddl", ROOT / "domains/hddl/tiny_problem.hddl")
    m_step = text[text.index("method(m_step"):].split(").\n")[0]
    pre = m_step.split("[")[1]
    # m_step's own test, then move's: link(?from, ?to) in the method's variables
    assert "at(V_from)" in pre and "link(V_from, V_to)" in pre


def test_method_constraints_restrict_the_bindings(tmp_path):
    # a three-place line a - b - c; m_step may not start from b, so
    # go(c) from b must fail, and from a (via the link a-c) is fine
    dom_text = GOOD_DOMAIN.replace(
        ":precondition (and (at ?from) (not (at ?to)))",
        ":precondition (and (at ?from) (not (at ?to)))\n     :constraints (and (not (= ?from b)))")
    prob = GOOD_PROBLEM.replace("(:objects a b - place)", "(:objects a b c - place)")
    prob = prob.replace("(go b)", "(go c)").replace("(:goal (at b))", "(:goal (at c))")
    d, p = write(tmp_path, dom_text, prob.replace("(at a) (link a b)", "(at b) (link b c)"))
    assert load_domain(d, p).plan().status is Status.NO_PLAN
    d, p = write(tmp_path, dom_text, prob.replace("(at a) (link a b)", "(at a) (link a c)"))
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,c)"]
    # empty constraints are no constraints; others are reported by name
    d, p = write(tmp_path, GOOD_DOMAIN.replace(":ordered-subtasks ())", ":constraints () :ordered-subtasks ())"))
    assert load_domain(d, p).plan().solved
    bad = GOOD_DOMAIN.replace(":ordered-subtasks ())", ":constraints (at ?to) :ordered-subtasks ())")
    d, p = write(tmp_path, bad)
    with pytest.raises(DomainError, match="unsupported feature: constraint at"):
        load_domain(d, p)


def test_constraints_of_the_initial_task_network(tmp_path):
    prob = GOOD_PROBLEM.replace("(:objects a b - place)", "(:objects a b c - place)")
    prob = prob.replace("(:htn :parameters () :ordered-subtasks (and (t1 (go b))))",
                        "(:htn :parameters (?x - place) :ordered-subtasks (and (t1 (go ?x)))"
                        " :constraints (and (not (= ?x a)) (not (= ?x b))))")
    prob = prob.replace("(:goal (at b))", "").replace("(link a b)", "(link a b) (link a c)")
    d, p = write(tmp_path, problem=prob)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,c)"]


def test_infix_ordering_constraints(tmp_path):
    # Entertainment writes (t1 < t2) where the HDDL paper writes (< t1 t2)
    two = "(:htn :parameters () :subtasks (and (t1 (go b)) (t2 (go a))) :ordering (and (t1 < t2)))"
    prob = GOOD_PROBLEM.replace("(:htn :parameters () :ordered-subtasks (and (t1 (go b))))", two)
    prob = prob.replace("(link a b)", "(link a b) (link b a)").replace("(:goal (at b))", "")
    d, p = write(tmp_path, problem=prob)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,b)", "move(b,a)"]
    d, p = write(tmp_path, problem=prob.replace("(t1 < t2)", "(t1 > t2)"))
    assert load_domain(d, p).plan().plan == ["move(a,b)"]   # go(a) first: already there
    d, p = write(tmp_path, problem=prob.replace("(t1 < t2)", "(t1 t2)"))
    with pytest.raises(DomainError, match="expected"):
        load_domain(d, p)


MONROE_LIKE = """(define (domain someDomain)
  (:requirements :typing :hierarchy :negative-preconditions :equality)
  (:types
    powerco - callable
    callable - object
    police_unit - adult
    adult - person
    person - object
    point - object)
  (:constants fema - callable)
  (:predicates (atloc ?a - object ?b - point) (called ?c - callable) (l1))
  (:task tlt :parameters ())
  (:task get_to :parameters (?o - object ?p - point))
  (:method m_tlt :parameters (?p1 - police_unit ?p2 - police_unit ?loc - point) :task (tlt)
     :subtasks (and (task0 (call fema)) (task1 (get_to ?p1 ?loc)) (task2 (get_to ?p2 ?loc)))
     :ordering (and (< task0 task1) (< task1 task2))
     :constraints (and (not (= ?p1 ?p2))))
  (:method m_there :parameters (?o - object ?p - point) :task (get_to ?o ?p)
     :precondition (atloc ?o ?p) :subtasks ())
  (:method m_go :parameters (?o - object ?p - point ?q - point) :task (get_to ?o ?p)
     :precondition (and (atloc ?o ?q) (not (= ?p ?q))) :subtasks (and (walk ?o ?q ?p)))
  (:action call :parameters (?c - callable) :precondition (not (called ?c)) :effect (and (called ?c) (l1)))
  (:action walk :parameters (?o - object ?a - point ?b - point) :precondition (and (atloc ?o ?a) (l1))
     :effect (and (not (atloc ?o ?a)) (atloc ?o ?b)))
)
"""
MONROE_PROBLEM = """(define (problem p) (:domain someDomain)
  (:objects pu1 pu2 - police_unit x y - point)
  (:htn :parameters () :subtasks (and (task0 (tlt))))
  (:init (atloc pu1 x) (atloc pu2 x)))
"""


def test_builtin_names_as_hddl_names_and_method_constraints(tmp_path):
    # Monroe names an action `call` and a type `callable` (Prolog builtins)
    # and keeps two police units apart with :constraints
    d, p = write(tmp_path, MONROE_LIKE, MONROE_PROBLEM)
    dom = load_domain(d, p)
    r = dom.plan()
    assert r.solved and r.valid
    assert len(r.plan) == 1          # renamed inside (a Prolog builtin), restored in the output
    text = ipc_plan(r, dom.symbols())
    assert "0 call fema" in text and "-> m_tlt 0 2 3" in text
    assert "get_to pu1 x" in text and "get_to pu2 x" in text


NAMESAKE_DOMAIN = """(define (domain namesake)
  (:requirements :typing)
  (:types thing)
  (:predicates (done) (top) (at ?x - thing) (used ?x - thing) (act ?x - thing))
  (:task top :parameters ())
  (:method m_top :parameters (?x - thing) :task (top) :precondition (at ?x)
     :ordered-subtasks (and (t1 (act ?x))))
  (:action act :parameters (?x - thing) :precondition (at ?x)
     :effect (and (used ?x) (done) (top) (act ?x))))
"""
NAMESAKE_PROBLEM = """(define (problem p) (:domain namesake)
  (:objects other done - thing)
  (:htn :ordered-subtasks (and (t1 (top))))
  (:init (at done))
  (:goal (and (used done) (done) (top) (act done))))
"""


def test_predicates_named_like_an_object_a_task_or_an_action(tmp_path):
    # HDDL keeps predicates, tasks, actions and objects apart: the object
    # `done` is not the fact `(done)` (its argument was read as that fact's
    # value: no plan), and the predicates `top` and `act` are not the task
    # and the action (refused: declared twice)
    d, p = write(tmp_path, NAMESAKE_DOMAIN, NAMESAKE_PROBLEM)
    dom = load_domain(d, p)
    r = dom.plan()
    assert r.solved and r.valid
    text = ipc_plan(r, dom.symbols())
    assert "0 act done" in text and "-> m_top 0" in text
    plan, _, errors = dom.validate_ipc(text)      # read back: `done` is the object
    assert plan == ["act(done)"] and errors == []


EITHER_DOMAIN = """(define (domain tiny)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types place cave - object)
  (:predicates (at ?p - (either place cave)) (link ?a - (either place cave) ?b - (either place cave)))
  (:task go :parameters (?to - (either place cave)))
  (:method m_here :parameters (?to - (either place cave)) :task (go ?to)
     :precondition (at ?to) :ordered-subtasks ())
  (:method m_step :parameters (?from ?to - (either place cave)) :task (go ?to)
     :precondition (and (at ?from) (not (at ?to)))
     :ordered-subtasks (and (t1 (move ?from ?to))))
  (:action move :parameters (?a ?b - (either place cave))
     :precondition (and (at ?a) (link ?a ?b))
     :effect (and (not (at ?a)) (at ?b))))
"""
EITHER_PROBLEM = """(define (problem p) (:domain tiny)
  (:objects a - place b - cave)
  (:htn :parameters () :ordered-subtasks (and (t1 (go b))))
  (:init (at a) (link a b))
  (:goal (at b)))
"""


def test_either_types(tmp_path):
    d, p = write(tmp_path, EITHER_DOMAIN, EITHER_PROBLEM)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,b)"]
    d, p = write(tmp_path, EITHER_DOMAIN.replace("(either place cave))", "(either place hole))", 1),
                 EITHER_PROBLEM)
    with pytest.raises(DomainError, match="unknown type hole"):
        load_domain(d, p)


def test_tests_run_as_soon_as_their_variables_are_bound():
    from actor.hddl import order_tests
    pos = ["notexist(V_s)", "at_kitchen_bread(V_b)", "no_gluten_content(V_c)", "at_kitchen_content(V_c)"]
    neg = ["\\+ no_gluten_bread(V_b)", "V_s \\= V_x"]
    assert order_tests(pos, ["isa(V_b, bread)", "isa(V_x, thing)"], neg) == [
        "notexist(V_s)", "at_kitchen_bread(V_b)", "isa(V_b, bread)", "\\+ no_gluten_bread(V_b)",
        "no_gluten_content(V_c)", "at_kitchen_content(V_c)", "isa(V_x, thing)", "V_s \\= V_x"]



def test_an_empty_initial_task_network(tmp_path):
    empty = GOOD_PROBLEM.replace("(:htn :parameters () :ordered-subtasks (and (t1 (go b))))",
                                 "(:htn :parameters () :subtasks ())")
    d, p = write(tmp_path, problem=empty.replace("(:goal (at b))", "(:goal (at a))"))
    dom = load_domain(d, p)
    r = dom.plan()
    assert r.solved and r.valid and r.plan == []
    assert ipc_plan(r, dom.symbols()).splitlines() == ["==>", "root", "<=="]
    d, p = write(tmp_path, problem=empty)              # the goal (at b) does not hold
    assert load_domain(d, p).plan().status is Status.NO_PLAN


def test_an_object_declared_twice_keeps_its_most_specific_type(tmp_path):
    # the competition's Elevator problems list every object once with its
    # type and once more as OBJECT; the second must not hide the first
    twice = GOOD_PROBLEM.replace("(:objects a b - place)",
                                 "(:objects a - place b - place a - object b - OBJECT)")
    d, p = write(tmp_path, problem=twice)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,b)"]
    # and with two unrelated types the object has both
    both = (GOOD_DOMAIN.replace("(:types place - object)", "(:types place cave - object)")
            .replace("(at ?p - place)", "(at ?p - cave)"))
    d, p = write(tmp_path, both, GOOD_PROBLEM.replace("(:objects a b - place)",
                                                     "(:objects a b - place a b - cave)"))
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,b)"]


PROTECT_DOMAIN = """(define (domain protect)
  (:requirements :hierarchy)
  (:predicates (p) (q) (r) (busy))
  (:task t :parameters ())
  (:task sub :parameters ())
  (:method m_two :parameters () :task (t) :ordered-subtasks (and (sub) (fix2)))
  (:method m_one :parameters () :task (t) :ordered-subtasks (and (break1) (fix1)))
  (:method m_sub :parameters () :task (sub) :ordered-subtasks (and (break2)))
  (:action break2 :parameters () :effect (and (not (p)) (not (q)) (busy)))
  (:action fix2 :parameters () :precondition (busy) :effect (and (p) (q) (not (busy))))
  (:action break1 :parameters () :effect (and (not (r)) (busy)))
  (:action fix1 :parameters () :precondition (busy) :effect (and (r) (not (busy)))))
"""
PROTECT_PROBLEM = """(define (problem p) (:domain protect)
  (:htn :parameters () :ordered-subtasks (and (t1 (t))))
  (:init (p) (q) (r))
  (:goal (and (p) (q) (r))))
"""


def test_goal_protection_tries_first_what_breaks_fewest_goal_atoms(tmp_path):
    """Both methods of t undo goal atoms and restore them; the one whose
    first command makes fewer true goal atoms false is tried first (m_two's
    first command, under a subtask, breaks two, m_one's one). Without a
    goal, method order."""
    d, p = write(tmp_path, PROTECT_DOMAIN, PROTECT_PROBLEM)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["break1", "fix1"]
    d, p = write(tmp_path, PROTECT_DOMAIN, PROTECT_PROBLEM.replace("(:goal (and (p) (q) (r)))", ""))
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["break2", "fix2"]


def test_exists_and_forall_in_preconditions(tmp_path):
    dom = GOOD_DOMAIN.replace(
        ":precondition (and (at ?from) (not (at ?to)))",
        ":precondition (and (at ?from) (not (at ?to)) (exists (?c - place) (link ?from ?c))"
        " (forall (?x - place) (not (link ?x ?x))))")
    d, p = write(tmp_path, dom)
    text = translate_files(d, p)
    # the literal binds the quantified variable, the type check follows
    assert re.search(r"some\(_, \[link\(V_from, (V_c\w*)\), isa\(\1, place\)\]\)", text), text
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["move(a,b)"]
    d, p = write(tmp_path, dom, GOOD_PROBLEM.replace("(link a b)", "(link a b) (link b b)"))
    assert load_domain(d, p).plan().status is Status.NO_PLAN   # the forall fails


NOOP_DOMAIN = """(define (domain marks)
  (:requirements :hierarchy :universal-preconditions)
  (:types thing)
  (:predicates (ready ?x - thing) (done ?x - thing))
  (:task finish :parameters ())
  (:method m_mark :parameters (?x - thing) :task (finish)
     :precondition (ready ?x) :ordered-subtasks (and (mark ?x) (finish)))
  (:method m_end :parameters () :task (finish)
     :precondition (forall (?x - thing) (done ?x)) :ordered-subtasks (and))
  (:action mark :parameters (?x - thing) :effect (done ?x)))
"""


def test_a_method_that_changes_nothing_and_recurses_costs_no_node(tmp_path):
    """m_mark applies to a thing marked already: marking it again changes
    nothing and leads back to finish in the same state, which the revisit
    check prunes; such candidates are dropped before they become nodes
    (20 things: 41 nodes, not the 230 of trying each one)."""
    things = [f"t{i}" for i in range(20)]
    problem = (f"(define (problem p) (:domain marks) (:objects {' '.join(things)} - thing)"
               " (:htn :parameters () :ordered-subtasks (and (t1 (finish))))"
               f" (:init {' '.join(f'(ready {t})' for t in things)}))")
    d, p = write(tmp_path, NOOP_DOMAIN, problem)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid
    assert sorted(r.plan) == sorted(f"mark({t})" for t in things)
    assert r.stats.nodes <= 2 * len(things) + 1 and r.stats.backtracks == 0


SETTLE_DOMAIN = """(define (domain settle)
  (:requirements :hierarchy)
  (:predicates (p) (q) (held))
  (:task t :parameters ())
  (:task finish :parameters ())
  (:method m_keep :parameters () :task (t) :ordered-subtasks (and (take_q) (finish)))
  (:method m_restore :parameters () :task (t) :ordered-subtasks (and (take_p) (finish)))
  (:method m_finish :parameters () :task (finish) :ordered-subtasks (and (put_back)))
  (:action take_q :parameters () :effect (and (not (q)) (held)))
  (:action take_p :parameters () :effect (and (not (p)) (held)))
  (:action put_back :parameters () :precondition (and (held) (not (p))) :effect (and (p) (not (held)))))
"""
SETTLE_PROBLEM = """(define (problem p) (:domain settle)
  (:htn :parameters () :ordered-subtasks (and (t1 (t))))
  (:init (p) (q))
  (:goal (and (p) (q))))
"""


def test_goal_protection_breaks_ties_by_what_the_method_restores(tmp_path):
    """Both methods' first commands make one true goal atom false; refined
    greedily, m_restore puts p back and m_keep leaves q false, so m_restore
    is tried first and the search does not backtrack."""
    d, p = write(tmp_path, SETTLE_DOMAIN, SETTLE_PROBLEM)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["take_p", "put_back"]
    assert r.stats.backtracks == 0


def test_a_lifted_first_step_is_not_taken_for_a_no_op(tmp_path):
    """m_mark's thing is bound by nothing but the action: the step is
    lifted, and one binding (a thing marked already) would change nothing
    while another makes progress; the candidate must stay."""
    dom = NOOP_DOMAIN.replace(":precondition (ready ?x) :ordered-subtasks (and (mark ?x) (finish))",
                              ":ordered-subtasks (and (mark ?x) (finish))")
    problem = ("(define (problem p) (:domain marks) (:objects a b - thing)"
               " (:htn :parameters () :ordered-subtasks (and (t1 (finish))))"
               " (:init (done a)))")
    d, p = write(tmp_path, dom, problem)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and "mark(b)" in r.plan


TYPED_DOMAIN = """(define (domain wires)
  (:requirements :typing :hierarchy :equality)
  (:types device - object tv - device)
  (:predicates (linked ?a - device ?b - device) (free ?a - device) (tested ?a - device))
  (:task top :parameters ())
  (:task hook :parameters (?a - device ?b - device))
  (:task connect :parameters (?a - device ?b - device))
  (:task test :parameters (?a - device))
  (:method m_top :parameters (?a - device ?t - tv) :task (top)
     :ordered-subtasks (and (hook ?a ?t) (test ?a)))
  (:method m_hook :parameters (?a - device ?b - device) :task (hook ?a ?b)
     :ordered-subtasks (and (connect ?a ?b)))
  (:method m_connect :parameters (?a - device ?b - device) :task (connect ?a ?b)
     :ordered-subtasks (and (plug ?a ?b)))
  (:method m_test_tv :parameters (?a - tv) :task (test ?a)
     :ordered-subtasks (and (test_picture ?a)))
  (:method m_test :parameters (?a - device) :task (test ?a)
     :ordered-subtasks (and (test_signal ?a)))
  (:action plug :parameters (?a - device ?b - device)
     :precondition (and (free ?a) (free ?b) (not (= ?a ?b)))
     :effect (and (linked ?a ?b) (not (free ?a)) (not (free ?b))))
  (:action test_picture :parameters (?a - device) :effect (tested ?a))
  (:action test_signal :parameters (?a - device) :effect (tested ?a)))
"""
TYPED_PROBLEM = """(define (problem p) (:domain wires)
  (:objects box cable - device screen - tv)
  (:htn :parameters () :ordered-subtasks (and (t1 (top))))
  (:init (free box) (free cable) (free screen)))
"""


def test_method_parameters_keep_their_types_when_a_later_step_binds_them(tmp_path):
    """m_top's ?t is a tv, bound by nothing but the action two levels
    below, whose own parameters are devices: the first pair the action
    offers (box, cable) does not make ?t a tv. m_test_tv asks for a tv
    where the task passes any device (box). A plan that binds either
    parameter to another device is invalid."""
    d, p = write(tmp_path, TYPED_DOMAIN, TYPED_PROBLEM)
    dom = load_domain(d, p)
    r = dom.plan()
    assert r.solved and r.valid
    assert r.plan == ["plug(box,screen)", "test_signal(box)"], r.plan
    # the validator rejects a tree whose method has a parameter of the wrong type
    trees = [TreeNode.from_flat(json.loads(json.dumps(t.to_flat()).replace("screen", "cable")))
             for t in r.trees]
    assert dom.validate(["plug(box,cable)", "test_signal(box)"], trees)
    trees = [TreeNode.from_flat(json.loads(json.dumps(t.to_flat())
                                           .replace("test_signal", "test_picture")
                                           .replace("m_test(", "m_test_tv(")))
             for t in r.trees]
    assert dom.validate(["plug(box,screen)", "test_picture(box)"], trees)


CHAIN_DOMAIN = """(define (domain chains)
  (:requirements :typing :hierarchy :equality :negative-preconditions)
  (:types device - object)
  (:predicates (fits ?a - device ?b - device) (linked ?a - device ?b - device) (adapter))
  (:task connect :parameters (?a - device ?c - device))
  (:method m_linked :parameters (?a - device ?c - device) :task (connect ?a ?c)
     :precondition (linked ?a ?c) :ordered-subtasks ())
  (:method m_direct :parameters (?a - device ?c - device) :task (connect ?a ?c)
     :ordered-subtasks (and (plug ?a ?c)))
  (:method m_chain :parameters (?a - device ?b - device ?c - device) :task (connect ?a ?c)
     :precondition (and (not (= ?a ?b)) (not (= ?b ?c)))
     :ordered-subtasks (and (connect ?a ?b) (plug ?b ?c)))
  (:action plug :parameters (?a - device ?b - device)
     :precondition (and (fits ?a ?b) (not (linked ?a ?b))) :effect (linked ?a ?b))
  (:action adapt :parameters (?a - device ?b - device)
     :precondition (adapter) :effect (and (fits ?a ?b) (not (adapter)))))
"""


def chain_problem(spare: int) -> str:
    """src -> mid -> dst, and `spare` devices that fit nothing, declared
    before mid (enumerated, they would be tried as the middle first)."""
    objs = " ".join(["src"] + [f"d{i}" for i in range(spare)] + ["mid", "dst"])
    return (f"(define (problem p) (:domain chains) (:objects {objs} - device)"
            " (:htn :parameters () :ordered-subtasks (and (t1 (connect src dst))))"
            " (:init (fits src mid) (fits mid dst)))")


def test_a_free_parameter_only_inequalities_mention_is_bound_by_the_later_step(tmp_path):
    """m_chain's ?b is bound by nothing before its first subtask, a
    left-recursive call: enumerating it would try every device as the
    middle of every chain (every ordering of the spare devices, as in the
    competition's Entertainment domain); left unbound, with the
    inequalities waiting on it (dif/2), the call is answered once."""
    d, p = write(tmp_path, CHAIN_DOMAIN, chain_problem(7))
    # enumerated: 229, 10,439 and 794,609 nodes for 3, 5 and 7 spare devices
    r = load_domain(d, p).plan(time_limit=20, node_limit=1000)
    assert r.solved and r.valid, r.status
    assert r.plan == ["plug(src,mid)", "plug(mid,dst)"], r.plan
    assert "dif(V_a, V_b)" in translate_files(d, p)


def test_files_of_the_two_languages_are_not_mixed_up(rae, tmp_path):
    d, p = write(tmp_path)
    cases = [
        ((tmp_path / "missing.hddl", p), "missing.hddl", "no such file"),
        ((ROOT / "domains/fetch.pl", p), "problem.hddl", "an HDDL problem needs its HDDL domain"),
        ((d, ROOT / "domains/fetch_known.pl"), "fetch_known.pl", "needs an HDDL problem"),
    ]
    for args, where, fragment in cases:
        code, _, err = rae("plan", *args)
        assert code == 20, err
        line = err.strip().splitlines()[0]
        assert where in line and ": error: " in line and fragment in line, err


ORDERS_DOMAIN = """(define (domain swap)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types cell - object)
  (:predicates (full ?c - cell) (red ?c - cell))
  (:task paint :parameters (?c - cell))
  (:method m_repaint :parameters (?c - cell) :task (paint ?c)
     :subtasks (and (t1 (fill ?c)) (t2 (clear ?c))))
  (:action fill :parameters (?c - cell) :precondition (not (full ?c)) :effect (and (full ?c) (red ?c)))
  (:action clear :parameters (?c - cell) :precondition (full ?c) :effect (not (full ?c))))
"""
ORDERS_PROBLEM = """(define (problem p) (:domain swap) (:objects a - cell)
  (:htn :parameters () :subtasks (and (t1 (paint a))))
  (:init (full a))
  (:goal (red a)))
"""


def test_unordered_subtasks_are_planned_in_each_of_their_orders(rae, tmp_path):
    """m_repaint's two subtasks have no :ordering: the order written (fill,
    then clear) cannot run, since the cell is full; the other can. The
    competition's Minecraft domains, in the total-order track, write a
    method so."""
    d, p = write(tmp_path, ORDERS_DOMAIN, ORDERS_PROBLEM)
    r = load_domain(d, p).plan()
    assert r.solved and r.valid and r.plan == ["clear(a)", "fill(a)"], r.plan
    code, out, err = rae("plan", d, p, "--format", "ipc")
    assert code == 0, err
    assert "warning: partial order in the subtasks of m_repaint: planned as each of its 2" in err
    # the competition's format names the method as the domain does
    assert "paint a -> m_repaint 0 1" in out, out
    # an ordering leaves one order: no warning
    d2, p2 = write(tmp_path, ORDERS_DOMAIN.replace("(t2 (clear ?c))))", "(t2 (clear ?c)))\n"
                                                   "     :ordering (and (t2 < t1)))"), ORDERS_PROBLEM)
    code, out, err = rae("plan", d2, p2, "--format", "ipc")
    assert code == 0 and "warning" not in err, err


def test_an_unbound_parameter_of_an_instance_shows_as_an_underscore(rae, tmp_path):
    d, p = write(tmp_path, CHAIN_DOMAIN, chain_problem(1))
    code, out, err = rae("instances", d, p, "--task", "connect(src,dst)")
    assert code == 0, err
    assert "m_chain(src,_,dst)" in out and "V_b=_" in out, out


ITEMS_HEADER = """(define (domain DOMAIN)
  (:requirements :typing :hierarchy :negative-preconditions :universal-preconditions)
  (:types item - object)
  (:predicates (ticket ?i - item) (placed ?i - item) (done ?i - item))
  (:task work :parameters ())
  (:method finish :parameters () :task (work)
     :precondition (forall (?i - item) (done ?i)) :ordered-subtasks ())
"""


TICKETS_DOMAIN = ITEMS_HEADER.replace("DOMAIN", "tickets") + """  (:method skip :parameters (?i - item) :task (work)
     :precondition (and (ticket ?i) (not (done ?i)))
     :ordered-subtasks (and (spend ?i) (mark ?i) (work)))
  (:method place_it :parameters (?i - item) :task (work)
     :precondition (and (not (done ?i)))
     :ordered-subtasks (and (place_abstract ?i) (mark ?i) (work)))
  (:task place_abstract :parameters (?i - item))
  (:method by_ticket :parameters (?i - item) :task (place_abstract ?i)
     :precondition (ticket ?i) :ordered-subtasks (and (spend ?i) (put ?i)))
  (:action spend :parameters (?i - item) :precondition (ticket ?i) :effect (not (ticket ?i)))
  (:action mark :parameters (?i - item) :effect (done ?i))
  (:action put :parameters (?i - item) :effect (placed ?i)))
"""


def tickets_problem(n: int) -> str:
    items = " ".join(f"i{k}" for k in range(n))
    return (f"(define (problem p) (:domain tickets) (:objects {items} - item)"
            " (:htn :parameters () :ordered-subtasks (and (t1 (work))))"
            " (:init " + " ".join(f"(ticket i{k})" for k in range(n)) + ")"
            " (:goal (and " + " ".join(f"(placed i{k})" for k in range(n)) + ")))")


def test_a_goal_atom_that_can_no_longer_be_made_true_fails_the_branch_at_once(tmp_path):
    """`skip` spends an item's ticket and marks it done unplaced; only
    `by_ticket` places, and it needs the ticket, which nothing gives back.
    Depth-first search skips every item, finds the goal false at the end and
    backtracks through all 2^n ways; the goal atom placed(i) with no
    reachable achiever left fails the branch as soon as it is entered."""
    d, p = write(tmp_path, TICKETS_DOMAIN, tickets_problem(14))
    # without the check: 191,243 nodes for 6 items, over 500,000 for 10;
    # with it 94, 216 and 386 nodes for 6, 10 and 14
    r = load_domain(d, p).plan(time_limit=20, node_limit=2000)
    assert r.solved and r.valid, r.status
    assert r.plan.count("put(i0)") == 1 and len(r.plan) == 3 * 14, r.plan


PENDING_DOMAIN = ITEMS_HEADER.replace("DOMAIN", "pending") + """  (:method place_it :parameters (?i - item) :task (work)
     :precondition (and (ticket ?i) (not (done ?i)))
     :ordered-subtasks (and (place_abstract ?i) (put ?i) (mark ?i) (work)))
  (:task place_abstract :parameters (?i - item))
  (:method by_ticket :parameters (?i - item) :task (place_abstract ?i)
     :ordered-subtasks (and (spend ?i) (later ?i)))
  (:task later :parameters (?i - item))
  (:method at_once :parameters (?i - item) :task (later ?i) :ordered-subtasks ())
  (:method again :parameters (?i - item) :task (later ?i)
     :precondition (and (done ?i) (not (done ?i))) :ordered-subtasks (and (later ?i)))
  (:action spend :parameters (?i - item) :precondition (ticket ?i) :effect (not (ticket ?i)))
  (:action mark :parameters (?i - item) :effect (done ?i))
  (:action put :parameters (?i - item) :effect (placed ?i)))
"""


def test_a_step_still_waiting_keeps_its_goal_atom_reachable(tmp_path):
    """`later` (recursive) is the last step of by_ticket, after the ticket
    is spent, but by_ticket's task is not the last step of place_it: the
    put(i) that place_it runs next is still to come, though place_it (it
    needs the ticket) can bring in no new one. The check must not apply
    below a step that something waits for."""
    d, p = write(tmp_path, PENDING_DOMAIN, tickets_problem(3).replace("(:domain tickets)",
                                                                      "(:domain pending)"))
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["spend(i0)", "put(i0)", "mark(i0)", "spend(i1)", "put(i1)", "mark(i1)",
                      "spend(i2)", "put(i2)", "mark(i2)"], r.plan


OBSERVED_DOMAIN = """(define (domain observed)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types spot - object)
  (:predicates (seen) (done) (visited ?s - spot))
  (:task explain :parameters ())
  (:task wander :parameters (?a - spot ?b - spot ?c - spot))
  (:task work :parameters ())
  (:method by_wandering :parameters (?a - spot ?b - spot ?c - spot) :task (explain)
     :ordered-subtasks (and (wander ?a ?b ?c)))
  (:method by_working :parameters () :task (explain) :ordered-subtasks (and (work)))
  (:method walk :parameters (?a - spot ?b - spot ?c - spot) :task (wander ?a ?b ?c)
     :ordered-subtasks (and (visit ?a) (visit ?b) (visit ?c)))
  (:method finish :parameters () :task (work) :ordered-subtasks (and (observe) (conclude)))
  (:action visit :parameters (?s - spot) :effect (visited ?s))
  (:action observe :parameters () :effect (seen))
  (:action conclude :parameters () :precondition (seen) :effect (done)))
"""


# by_wandering rests after wandering: `wander` is no longer the last step
RESTING_DOMAIN = OBSERVED_DOMAIN.replace(
    ":ordered-subtasks (and (wander ?a ?b ?c)))",
    ":ordered-subtasks (and (wander ?a ?b ?c) (rest)))").replace(
    "(:task work :parameters ())",
    "(:task work :parameters ()) (:task rest :parameters ())"
    " (:method lie_down :parameters (?x - spot) :task (rest) :ordered-subtasks (and (visit ?x)))")


def observed_problem(spots: int, tasks: str = "(t1 (explain))") -> str:
    names = " ".join(f"s{k}" for k in range(spots))
    return (f"(define (problem p) (:domain observed) (:objects {names} - spot)"
            f" (:htn :parameters () :ordered-subtasks (and {tasks}))"
            " (:init) (:goal (and (done))))")


@pytest.mark.parametrize("domain", [OBSERVED_DOMAIN, RESTING_DOMAIN],
                         ids=["wander-last", "rest-follows"])
def test_a_task_whose_subtasks_cannot_achieve_a_false_goal_atom_is_not_searched(tmp_path, domain):
    """Monroe's shape (IPC 2020, partially observable): the top task's
    methods each lead to one task, and only one of those can ever run the
    command that makes the goal true. Depth-first search tried every
    binding of by_wandering's free spots (6^3 here) before finding the goal
    false each time; seen by task names alone, `wander` can bring in no
    achiever of (done), and it is the last thing left to refine. When
    `rest` follows it, neither can, nor anything after the top task, so
    the branch is dead as `wander` begins, before its spots are bound."""
    d, p = write(tmp_path, domain, observed_problem(6))
    # without the check: 264 nodes (the 216 bindings tried); the same with
    # RESTING_DOMAIN when only last steps are asked
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["observe", "conclude"]
    assert r.stats.nodes <= 10, r.stats


def test_a_task_that_cannot_achieve_the_goal_is_fine_when_a_later_task_can(tmp_path):
    """The same `wander` followed by a top-level `work`: what comes after
    can still make (done) true, so wandering is not pruned."""
    d, p = write(tmp_path, OBSERVED_DOMAIN, observed_problem(2, "(t1 (wander s0 s1 s0)) (t2 (work))"))
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["visit(s0)", "visit(s1)", "visit(s0)", "observe", "conclude"]


# Monroe's observations (IPC 2020, partially observable), in small: an
# automaton l1 -> l2 -> l3 advanced by two ground commands, each run only by
# a method of a task whose argument must be the constant radio. `fix` reaches
# those tasks by name, but passes a utility (`last`: the last observation
# `typed`: a utility can be neither; `chain`: any callable, so `report`
# with radio, the last observation, but not the first, which only `ccall`
# runs, and only `alert` calls that).
RECOGNIZED_DOMAIN = """(define (domain recognized)
  (:requirements :typing :hierarchy :negative-preconditions :equality)
  (:types agency utility - callable callable spot - object)
  (:constants radio - agency)
  (:predicates (l1) (l2) (l3) (visited ?s - spot))
  (:task tlt :parameters ())
  (:task fix :parameters (?a - spot ?b - spot ?c - spot))
  (:task alert :parameters ())
  (:task ccall :parameters (?x - callable))
  (:task report :parameters (?x - callable))
  (:method m_tlt_fix :parameters (?a - spot ?b - spot ?c - spot) :task (tlt)
     :ordered-subtasks (and (fix ?a ?b ?c)))
  (:method m_tlt_alert :parameters () :task (tlt) :ordered-subtasks (and (alert)))
  (:method m_fix :parameters (?a - spot ?b - spot ?c - spot ?u - UTYPE) :task (fix ?a ?b ?c)
     :ordered-subtasks (and (visit ?a) (visit ?b) (visit ?c) FIXCALLS))
  (:method m_alert :parameters () :task (alert) :ordered-subtasks (and (ccall radio) (report radio)))
  (:method regular :parameters (?x - callable) :task (ccall ?x) :ordered-subtasks (and (call ?x)))
  (:method prefix_1 :parameters (?x - callable) :task (ccall ?x) :precondition (= ?x radio)
     :ordered-subtasks (and (p_1call)))
  (:method plain_report :parameters (?x - callable) :task (report ?x) :ordered-subtasks (and (call ?x)))
  (:method prefix_2 :parameters (?x - callable) :task (report ?x) :precondition (= ?x radio)
     :ordered-subtasks (and (p_2call)))
  (:action visit :parameters (?s - spot) :effect (visited ?s))
  (:action call :parameters (?x - callable))
  (:action p_1call :parameters () :precondition (l1) :effect (and (l2) (not (l1))))
  (:action p_2call :parameters () :precondition (l2) :effect (and (l3) (not (l2)))))
"""


def recognized_problem(spots: int) -> str:
    names = " ".join(f"s{k}" for k in range(spots))
    return (f"(define (problem p) (:domain recognized) (:objects {names} - spot power water - utility)"
            " (:htn :parameters () :ordered-subtasks (and (t1 (tlt)))) (:init (l1)) (:goal (and (l3))))")


@pytest.mark.parametrize("utype, calls", [("utility", "(ccall ?u) (report ?u)"),
                                          ("callable", "(report ?u)")], ids=["typed", "chain"])
def test_a_task_whose_arguments_cannot_bring_in_the_next_observation_is_not_searched(tmp_path, utype,
                                                                                      calls):
    """Every task reaches the observations by name; by their arguments only
    `alert` does. Without looking at the arguments: 8,124 nodes (`typed`),
    and 5,124 (`chain`, where `fix` can run the last observation but not
    the first, which must come before it); every binding of fix's spots
    was tried before the goal was found false. Pruned by arguments but
    tried in method order: 11 nodes (`regular`, first, calls instead of
    observing); with the candidates guided to the next observation, no
    backtracking at all."""
    dom = RECOGNIZED_DOMAIN.replace("UTYPE", utype).replace("FIXCALLS", calls)
    d, p = write(tmp_path, dom, recognized_problem(10))
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["p_1call", "p_2call"]
    assert r.stats.nodes <= 8 and r.stats.backtracks == 0, r.stats


def test_a_command_after_the_task_can_be_the_achiever_it_waits_for(tmp_path):
    """`alert` calls `ccall radio` and then runs the last observation
    itself: below `ccall`, what follows can bring in l3, though it is a
    command and has no patterns. (It was counted as missing it, and the
    problem had no plan.)"""
    dom = (RECOGNIZED_DOMAIN.replace("UTYPE", "utility").replace("FIXCALLS", "(report ?u)")
           .replace("(and (ccall radio) (report radio))", "(and (ccall radio) (p_2call))"))
    d, p = write(tmp_path, dom, recognized_problem(4))
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["p_1call", "p_2call"]


def observed_random(seed: int) -> tuple[str, str]:
    """A random domain of Monroe's shape: observations l1 -> ... -> lk+1
    made by ground commands that only methods with a constant in their
    precondition run, below two compiled tasks; random tasks whose methods
    call later tasks, the compiled tasks, an observation itself and plain
    commands, with their own parameters, constants or free parameters
    (seeded)."""
    rnd = random.Random(seed)
    objs = {t: [f"{t}{i}" for i in range(rnd.randint(2, 4))] for t in ("ta", "tb", "tc")}
    k, names = rnd.randint(2, 4), [f"t{i}" for i in range(rnd.randint(3, 6))]
    targ = {t: [rnd.choice(list(objs)) for _ in range(rnd.randint(0, 2))] for t in names}
    out = ["(define (domain rnd) (:requirements :typing :hierarchy :negative-preconditions :equality)",
           "(:types ta tb tc - object)",
           "(:predicates " + " ".join(f"(l{i})" for i in range(1, k + 2)) + " (m ?x - object))",
           "(:task top :parameters ())", "(:task cpa :parameters (?x - ta))", "(:task cpb :parameters (?x - tb))"]
    out += [f"(:task {t} :parameters ({' '.join(f'?a{i} - {ty}' for i, ty in enumerate(targ[t]))}))"
            for t in names]
    for t in names:
        ps = " ".join(f"?a{i} - {ty}" for i, ty in enumerate(targ[t]))
        out.append(f"(:method top_{t} :parameters ({ps}) :task (top) :ordered-subtasks "
                   f"(and ({t} {' '.join(f'?a{i}' for i in range(len(targ[t])))})))")
    for n, t in enumerate(names):
        for m in range(rnd.randint(1, 2)):
            pvars = {f"?a{i}": ty for i, ty in enumerate(targ[t])}

            def arg(ty):
                same = [v for v, vt in pvars.items() if vt == ty]
                r = rnd.random()
                if same and r < 0.4:
                    return rnd.choice(same)
                if r < 0.7:
                    return rnd.choice(objs[ty])
                v = f"?f{len(pvars)}"
                pvars[v] = ty
                return v
            body = []
            for _ in range(rnd.randint(1, 3)):
                c = rnd.random()
                if c < 0.35 and n + 1 < len(names):
                    u = rnd.choice(names[n + 1:])
                    body.append(f"({u} {' '.join(arg(ty) for ty in targ[u])})")
                elif c < 0.75:
                    ct, ty = rnd.choice([("cpa", "ta"), ("cpb", "tb")])
                    body.append(f"({ct} {arg(ty)})")
                elif c < 0.85:                       # an observation run directly
                    body.append(f"(p_{rnd.randint(1, k)})")
                else:
                    body.append(f"(mark {rnd.choice([o for v in objs.values() for o in v])})")
            ps = " ".join(f"{v} - {ty}" for v, ty in pvars.items())
            out.append(f"(:method m_{t}_{m} :parameters ({ps}) :task ({t} "
                       f"{' '.join(f'?a{i}' for i in range(len(targ[t])))}) :ordered-subtasks (and {' '.join(body)}))")
    out += ["(:method reg_a :parameters (?x - ta) :task (cpa ?x) :ordered-subtasks (and (pa ?x)))",
            "(:method reg_b :parameters (?x - tb) :task (cpb ?x) :ordered-subtasks (and (pb ?x)))"]
    for i in range(1, k + 1):
        ct, ty = rnd.choice([("cpa", "ta"), ("cpb", "tb")])
        out.append(f"(:method prefix_{i} :parameters (?x - {ty}) :task ({ct} ?x) "
                   f":precondition (= ?x {rnd.choice(objs[ty])}) :ordered-subtasks (and (p_{i})))")
    out += ["(:action pa :parameters (?x - ta) :effect (m ?x))", "(:action pb :parameters (?x - tb) :effect (m ?x))",
            "(:action mark :parameters (?x - object) :effect (m ?x))"]
    out += [f"(:action p_{i} :parameters () :precondition (l{i}) :effect (and (l{i + 1}) (not (l{i}))))"
            for i in range(1, k + 1)]
    declared = " ".join(f"{' '.join(v)} - {t}" for t, v in objs.items())
    problem = (f"(define (problem p) (:domain rnd) (:objects {declared}) (:htn :parameters () "
               f":ordered-subtasks (and (top))) (:init (l1)) (:goal (and (l{k + 1}))))")
    return "\n".join(out) + ")", problem


def plans_alike_with_and_without_reach(tmp_path, generate, seeds: int) -> None:
    """Each seeded domain of `generate` planned with the reachability
    checks and with all of them off (`reach=False`): the same answer every
    time (a plan, valid, or no plan), both answers among the seeds, and
    fewer nodes in all (they prune and order, so each search may differ)."""
    seen, nodes_on, nodes_off = set(), 0, 0
    for seed in range(seeds):
        d, p = write(tmp_path, *generate(seed))
        dom = load_domain(d, p)
        on, off = dom.plan(time_limit=20), dom.plan(time_limit=20, reach=False)
        assert on.status is off.status and on.status.value in ("solved", "no_plan"), (seed, on.status, off.status)
        assert not on.solved or on.valid, seed
        seen.add(on.status.value)
        nodes_on, nodes_off = nodes_on + on.stats.nodes, nodes_off + off.stats.nodes
    assert seen == {"solved", "no_plan"}
    assert nodes_on < nodes_off, (nodes_on, nodes_off)


def test_random_observed_domains_plan_alike_with_and_without_the_reachability_checks(tmp_path):
    """160 seeded random domains of Monroe's shape, each planned with the
    checks of what the tasks left can still bring in (by names, arguments
    and precondition chains) and the order they guide, and with all of it
    off (`reach=False`): the same answer every time (a plan, valid, or no
    plan), and fewer nodes in all (they prune and order, so each search
    may differ). A command that follows a task and is itself an
    observation once counted as missing it: seeds 131 and 146 then had no
    plan."""
    plans_alike_with_and_without_reach(tmp_path, observed_random, 160)


def test_a_free_parameter_that_can_be_the_observed_constant_keeps_its_task(tmp_path):
    """The same with fix's ?u any callable and no `alert`: the free
    parameter can be radio, so fix can bring in both observations, and it
    is the only way."""
    dom = (RECOGNIZED_DOMAIN.replace("UTYPE", "callable").replace("FIXCALLS", "(ccall ?u) (report ?u)")
           .replace("(:method m_tlt_alert :parameters () :task (tlt) :ordered-subtasks (and (alert)))", ""))
    d, p = write(tmp_path, dom, recognized_problem(4))
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["visit(s0)", "visit(s0)", "visit(s0)", "p_1call", "p_2call"]


HOPS_DOMAIN = """(define (domain hops)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types place item - object)
  (:predicates (at ?i - item ?p - place) (linked ?p - place ?q - place))
  (:task deliver :parameters (?i - item ?d - place))
  (:method arrived :parameters (?i - item ?d - place) :task (deliver ?i ?d)
     :precondition (at ?i ?d) :ordered-subtasks ())
  (:method hop :parameters (?i - item ?d - place ?p - place) :task (deliver ?i ?d)
     :precondition (not (at ?i ?d)) PRE
     :ordered-subtasks (and (jump ?i ?p) (deliver ?i ?d)))
  (:action jump :parameters (?i - item ?p - place)
     :precondition (and (not (at ?i ?p)) (exists (?q - place) (and (at ?i ?q) (linked ?q ?p))))
     :effect (and (at ?i ?p) (forall (?q - place) (when (at ?i ?q) (not (at ?i ?q)))))))
"""


def hops_problem(n: int) -> str:
    """n places declared before the target, every place linked to every other."""
    places = [f"z{k}" for k in range(n)] + ["dest"]
    links = " ".join(f"(linked {a} {b})" for a in places for b in places if a != b)
    return (f"(define (problem p) (:domain hops) (:objects {' '.join(places)} - place box - item)"
            " (:htn :parameters () :ordered-subtasks (and (t1 (deliver box dest))))"
            f" (:init (at box z0) {links}))")


@pytest.mark.parametrize("where", ["command", "method"])
def test_a_free_binding_near_the_task_at_hand_is_tried_first(tmp_path, where):
    """The place to jump to is free: bound by the command's precondition
    or by the method's. Tried in declaration order, the box visits every
    place before the target (a plan of 9 jumps); the places linked more
    closely to the arguments of the task at hand (the target itself) go
    first (focus.pl)."""
    pre = "" if where == "command" else "(exists (?q - place) (and (at ?i ?q) (linked ?q ?p)))"
    dom = HOPS_DOMAIN.replace("(not (at ?i ?d)) PRE", f"(and (not (at ?i ?d)) {pre})")
    d, p = write(tmp_path, dom, hops_problem(9))
    r = load_domain(d, p).plan(time_limit=20)
    assert r.solved and r.valid, r.status
    assert r.plan == ["jump(box,dest)"], r.plan


SITES_DOMAIN = """(define (domain sites)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types spot thing - object)
  (:predicates (free ?s - spot) (built ?t - thing ?s - spot) (needs ?t - thing ?u - thing)
               (leaf ?t - thing))
  (:task make :parameters (?t - thing ?s - spot))
  (:task prepare :parameters (?t - thing))
  (:method m_make :parameters (?t - thing ?s - spot) :task (make ?t ?s)
     :precondition (free ?s) :ordered-subtasks (and (prepare ?t) (build ?t ?s)))
  (:method m_leaf :parameters (?t - thing) :task (prepare ?t)
     :precondition (leaf ?t) :ordered-subtasks ())
  (:method m_part :parameters (?t - thing ?u - thing ?x - spot) :task (prepare ?t)
     :precondition (needs ?t ?u) :ordered-subtasks (and (make ?u ?x)))
  (:action build :parameters (?t - thing ?s - spot) :precondition (free ?s)
     :effect (and (built ?t ?s) (not (free ?s)))))
"""


def sites_problem(n: int) -> str:
    """t0 needs t1, which needs t2, ... each built on a free spot of its own;
    t0's spot, a_spot, comes first in the order spots are tried."""
    things = " ".join(f"t{k}" for k in range(n + 1))
    spots = " ".join(["a_spot"] + [f"s{k}" for k in range(1, n + 1)])
    init = " ".join([f"(free {s})" for s in spots.split()]
                    + [f"(needs t{k} t{k + 1})" for k in range(n)] + [f"(leaf t{n})"])
    return (f"(define (problem p) (:domain sites) (:objects {things} - thing {spots} - spot)"
            " (:htn :parameters () :ordered-subtasks (and (t1 (make t0 a_spot))))"
            f" (:init {init}))")


def test_a_step_that_would_spoil_what_a_later_command_needs_is_not_tried(tmp_path):
    """t0 is built on a_spot after its parts; `free` is monotone (only
    build deletes it), so the part that would take a_spot spoils the
    command waiting for it at the top. Tried, that fails only when t0 is
    built, after every way of placing the other parts; noticed when the
    method instance is chosen, it costs nothing."""
    d, p = write(tmp_path, SITES_DOMAIN, sites_problem(6))
    # without it: 122,135 nodes; with it: 21 nodes, no backtracking
    r = load_domain(d, p).plan(time_limit=20, node_limit=1000)
    assert r.solved and r.valid, r.status
    assert r.plan[-1] == "build(t0,a_spot)" and "build(t1,s1)" in r.plan, r.plan


SWITCHES = """(define (domain switches)
  (:requirements :typing :hierarchy :conditional-effects :negative-preconditions)
  (:types switch)
  (:predicates (lit ?s - switch) (adj ?a ?b - switch))
  (:task play :parameters ())
  (:task turn :parameters ())
  (:method do_play :parameters () :task (play) :ordered-subtasks (and (turn) (play)))
  (:method end_game :parameters () :task (play) :ordered-subtasks (and))
  (:method do_turn :parameters (?s - switch) :task (turn) :ordered-subtasks (and (press ?s)))
  (:action press :parameters (?s - switch)
     :effect (forall (?t - switch) (and (when (and (adj ?s ?t) (lit ?t)) (not (lit ?t)))
                                        (when (and (adj ?s ?t) (not (lit ?t))) (lit ?t))))))
"""


def switches_problem(n, lit):
    objs = " ".join(f"s{i}" for i in range(n))
    adj = " ".join(f"(adj s{i} s{j})" for i in range(n) for j in range(n) if abs(i - j) <= 1)
    goal = " ".join(f"(lit s{i})" for i in range(n))
    init = " ".join(f"(lit s{i})" for i in lit)
    return (f"(define (problem p) (:domain switches) (:objects {objs} - switch)"
            f" (:htn :ordered-subtasks (and (play))) (:init {adj} {init}) (:goal (and {goal})))")


def test_a_chain_of_tail_calls_is_one_chain_from_the_start(tmp_path):
    """Lights out on a line of 8 switches (pressing one toggles it and its
    neighbours), play being a turn and then play again: 256 states, and from
    one lit switch the goal cannot be reached. Each play in a state its chain
    has had is pruned, so the search proves that in a few thousand nodes;
    when the chain's id was only given once states began to be recorded,
    every play below that point began a chain of its own (728,401 nodes and
    the time limit at 60 s)."""
    d, p = write(tmp_path, SWITCHES, switches_problem(8, [0]))
    r = load_domain(d, p).plan(node_limit=20000)
    assert r.status is Status.NO_PLAN, r.stats
    d, p = write(tmp_path, SWITCHES, switches_problem(8, [0, 1]))
    r = load_domain(d, p).plan(node_limit=20000)
    assert r.solved and r.valid


def test_a_primitive_task_in_the_initial_task_network_runs_as_it_is(tmp_path):
    # HDDL allows actions in the problem's task network: the action is its
    # own tree, and the competition's format lists its step id in `root`
    prim = GOOD_PROBLEM.replace("(:ordered-subtasks (and (t1 (go b))))", "").replace(
        "(and (t1 (go b)))", "(and (t0 (move a b)) (t1 (go a)))").replace(
        "(:init (at a) (link a b))", "(:init (at a) (link a b) (link b a))").replace(
        "(:goal (at b))", "(:goal (at a))")
    d, p = write(tmp_path, problem=prim)
    dom = load_domain(d, p)
    r = dom.plan()
    assert r.solved and r.valid, r.validation_errors
    assert r.plan == ["move(a,b)", "move(b,a)"]
    assert ipc_plan(r, dom.symbols()).splitlines() == [
        "==>", "0 move a b", "1 move b a", "root 0 2", "2 go a -> m_step 1", "<=="]
    # the validator holds the root action to the task it stands for
    wrong = TreeNode.from_flat([{"k": "a", "action": "move(b,a)"}])
    assert dom.validate(["move(b,a)", "move(b,a)"], [wrong, r.trees[1]])


def test_what_only_the_loader_refuses_is_named_against_the_hddl_files(rae, tmp_path):
    clash = GOOD_DOMAIN.replace("(:task go :parameters (?to - place))",
                                "(:task go :parameters (?to - place)) (:task move :parameters "
                                "(?a - place ?b - place)) (:method m_mv :parameters "
                                "(?a - place ?b - place) :task (move ?a ?b) :ordered-subtasks ())")
    d, p = write(tmp_path, domain=clash)
    code, out, err = rae("plan", d, p)
    assert code != 0 and "Traceback" not in err
    first = err.strip().splitlines()[0]
    assert first.startswith(f"{d}:") and "both a command and a task" in first
    assert "problem.hddl" in first and "tmp" not in first.split(":")[0][len(str(tmp_path)):]


SHOOT_DOMAIN = """(define (domain shoot)
  (:requirements :typing :negative-preconditions)
  (:types instrument mode place - object)
  (:predicates (supports ?i - instrument ?m - mode) (on ?i - instrument) (done ?m - mode)
               (road ?a - place ?b - place) (at ?p - place))
  (:task take :parameters (?m - mode))
  (:task prepare :parameters (?i - instrument))
  (:task reach :parameters (?p - place))
  (:method m_take :parameters (?m - mode ?i - instrument) :task (take ?m)
     :ordered-subtasks (and (t1 (prepare ?i)) (t2 (shoot ?i ?m))))
  (:method m_prepare :parameters (?i - instrument) :task (prepare ?i)
     :ordered-subtasks (and (t1 (switch_on ?i))))
  (:method m_via :parameters (?a - place ?b - place) :task (reach ?b)
     :ordered-subtasks (and (t1 (reach ?a)) (t2 (go ?a ?b))))
  (:method m_here :parameters (?a - place) :task (reach ?a) :precondition (at ?a)
     :ordered-subtasks ())
  (:action switch_on :parameters (?i - instrument) :precondition (not (on ?i)) :effect (on ?i))
  (:action shoot :parameters (?i - instrument ?m - mode)
     :precondition (and (on ?i) (supports ?i ?m)) :effect (done ?m))
  (:action go :parameters (?a - place ?b - place)
     :precondition (and (at ?a) (road ?a ?b)) :effect (and (not (at ?a)) (at ?b))))
"""
SHOOT_PROBLEM = """(define (problem p) (:domain shoot)
  (:objects i1 i2 i3 i4 i5 i6 - instrument m - mode x y - place)
  (:htn :parameters () :ordered-subtasks (and (t1 (take m))))
  (:init (supports i6 m) (at x) (road x y)))
"""


def test_rigid_literals_of_later_actions_are_tested_with_the_method(tmp_path):
    """m_take leaves the instrument to prepare; shoot, its last step, needs
    (supports ?i ?m), which no action changes: tested when m_take starts, the
    instrument that supports the mode is the only one switched on (Satellite's
    m0_do_mission has this shape)."""
    d, p = write(tmp_path, SHOOT_DOMAIN, SHOOT_PROBLEM)
    text = translate_files(d, p)
    take = text[text.index("method(m_take"):].split(").\n")[0]
    assert "supports(V_i, V_m)" in take
    r = load_domain(d, p).plan()
    assert r.plan == ["switch_on(i6)", "shoot(i6,m)"] and r.valid
    assert r.stats.backtracks == 0
    # not before an open left-recursive call: reach(?a) enumerates where it
    # can get, from one table; (road ?a ?b) first would make a call per road
    via = text[text.index("method(m_via"):].split(").\n")[0]
    assert "road(" not in via


# A guide leads walkers along spots; at each leg any of them may follow,
# one after another, and `none` (no one more) is the first method tried.
# The goal: everyone at the last spot. s0 also leads into a dead end
# d1 -> d2, its `next` fact first.
def convoy_domain(lit: bool = False) -> str:
    """The convoy domain; with `lit`, the convoy at night (below)."""
    lead_step, lit_pred, lit_pre, golight = "go", "", "", ""
    if lit:
        lead_step, lit_pred, lit_pre = "golight", " (lit ?s - spot)", " (lit ?b)"
        golight = """
  (:action golight :parameters (?w - walker ?a - spot ?b - spot)
     :precondition (and (at ?w ?a) (next ?a ?b) (guide ?w))
     :effect (and (not (at ?w ?a)) (at ?w ?b) (lit ?b)))"""
    return f"""(define (domain convoy)
  (:requirements :typing :hierarchy :negative-preconditions)
  (:types walker spot - object)
  (:predicates (at ?w - walker ?s - spot) (next ?a - spot ?b - spot) (guide ?w - walker){lit_pred})
  (:task travel :parameters (?a - spot ?b - spot))
  (:task leg :parameters (?a - spot ?b - spot))
  (:task follow :parameters (?a - spot ?b - spot))
  (:method here :parameters (?a - spot ?b - spot) :task (travel ?a ?b)
     :precondition (= ?a ?b) :ordered-subtasks ())
  (:method onward :parameters (?a - spot ?b - spot ?m - spot) :task (travel ?a ?b)
     :precondition (next ?a ?m)
     :ordered-subtasks (and (leg ?a ?m) (travel ?m ?b)))
  (:method lead :parameters (?a - spot ?b - spot ?g - walker) :task (leg ?a ?b)
     :precondition (and (guide ?g) (at ?g ?a) (next ?a ?b))
     :ordered-subtasks (and ({lead_step} ?g ?a ?b) (follow ?a ?b)))
  (:method none :parameters (?a - spot ?b - spot) :task (follow ?a ?b) :ordered-subtasks ())
  (:method one :parameters (?a - spot ?b - spot ?w - walker) :task (follow ?a ?b)
     :precondition (and (at ?w ?a) (not (guide ?w)))
     :ordered-subtasks (and (go ?w ?a ?b) (follow ?a ?b))){golight}
  (:action go :parameters (?w - walker ?a - spot ?b - spot)
     :precondition (and (at ?w ?a) (next ?a ?b){lit_pre})
     :effect (and (not (at ?w ?a)) (at ?w ?b))))
"""


CONVOY_DOMAIN = convoy_domain()


def convoy_problem(walkers: int, spots: int, goal: bool = True, edges=None, start=None) -> str:
    ws = ["g"] + [f"w{i}" for i in range(1, walkers + 1)]
    ss = [f"s{i}" for i in range(spots)] + ["d1", "d2"]
    if edges is None:
        edges = [("s0", "d1"), ("d1", "d2")] + [(f"s{i}", f"s{i + 1}") for i in range(spots - 1)]
    start = start or {}
    last = f"s{spots - 1}"
    at = " ".join(f"(at {w} {start.get(w, 's0')})" for w in ws)
    nexts = " ".join(f"(next {a} {b})" for a, b in edges)
    g = f" (:goal (and {' '.join(f'(at {w} {last})' for w in ws)}))" if goal else ""
    return (f"(define (problem p) (:domain convoy) (:objects {' '.join(ws)} - walker {' '.join(ss)} - spot)"
            f" (:htn :parameters () :ordered-subtasks (and (t1 (travel s0 {last}))))"
            f" (:init (guide g) {at} {nexts}){g})")


def test_walkers_left_behind_fail_the_branch_at_the_next_leg(tmp_path):
    """A walker who does not follow on a leg can never reach the last spot:
    only later legs remain, and they move walkers from later spots. The goal
    says so at the very end; the check of what the tasks left can still make
    true, preconditions included (hreach.pl), says so as the next leg is
    entered. Without it (reach=False, and before hreach.pl) 6 walkers over
    8 spots took 265,054 nodes, 14 s; with it 155."""
    d, p = write(tmp_path, CONVOY_DOMAIN, convoy_problem(6, 8))
    r = load_domain(d, p).plan(time_limit=20, node_limit=5000)
    assert r.solved and r.valid, r.status
    assert len(r.plan) == 7 * 7 and r.stats.nodes < 1000, (len(r.plan), r.stats.nodes)


def test_a_step_that_no_refinement_can_finish_drops_its_instance(tmp_path):
    """No spot leads back from the dead end d1 -> d2, so travel(d1, s5) has
    no refinement whose rigid literals (`next`) hold, in any state: onward
    through d1 is no candidate. Without a goal every leg succeeds at once,
    and the walk into the dead end and out of it cost every way of following
    on its two legs."""
    d, p = write(tmp_path, CONVOY_DOMAIN, convoy_problem(5, 6, goal=False))
    dom = load_domain(d, p)
    on, off = dom.plan(time_limit=20), dom.plan(time_limit=20, reach=False)
    assert on.solved and on.valid and off.solved and off.valid
    assert not any("d1" in a for a in on.plan), on.plan
    assert on.stats.nodes < off.stats.nodes, (on.stats.nodes, off.stats.nodes)


# The convoy at night: the guide lights each spot it walks to (golight),
# and a walker may only go to a lit spot. Every walker's way to the last
# spot now needs the guide's own way there: achievers the walkers share.
LIT_CONVOY_DOMAIN = convoy_domain(lit=True)


def test_walkers_left_behind_are_found_when_their_achievers_share_a_long_way(tmp_path):
    """Each question of the check (hreach.pl) has a budget of tabled keys.
    Here proving that a walker who followed can still arrive takes more keys
    than the first budget (the guide's way to the last spot, lit spot by lit
    spot, and the walker's), so the question goes past it; the questions
    after it in the same round reuse those answers and find the walker left
    behind at once, and a walker answered reachable with their help is
    asked again in the next round. If such a walker counted as proven, the
    walker left behind was missed often enough that 10 walkers over 40
    spots took more than 20,000 nodes (1,327 with the rounds as they are)."""
    d, p = write(tmp_path, LIT_CONVOY_DOMAIN, convoy_problem(10, 40))
    r = load_domain(d, p).plan(time_limit=60, node_limit=5000)
    assert r.solved and r.valid, r.status
    assert len(r.plan) == 11 * 39 and r.stats.nodes < 2000, (len(r.plan), r.stats.nodes)


def convoy_random(seed: int):
    """Small random convoys: spots in a random DAG (edges forward only, some
    dead ends), some walkers starting elsewhere (the goal may then be out
    of reach), with or without the goal."""
    rng = random.Random(seed)
    spots = rng.randint(3, 5)
    names = [f"s{i}" for i in range(spots)] + ["d1", "d2"]
    edges = {(f"s{i}", f"s{i + 1}") for i in range(spots - 1)}
    for _ in range(rng.randint(0, 4)):
        a, b = sorted(rng.sample(range(len(names)), 2))
        edges.add((names[a], names[b]))
    edges = sorted(edges, key=lambda e: rng.random())
    walkers = rng.randint(1, 3)
    start = {f"w{i}": rng.choice(names) for i in range(1, walkers + 1) if rng.random() < 0.3}
    return CONVOY_DOMAIN, convoy_problem(walkers, spots, goal=rng.random() < 0.8, edges=edges, start=start)


def test_random_convoys_plan_alike_with_and_without_the_reachability_checks(tmp_path):
    """80 seeded random convoys, planned with the checks and with all of
    them off: the same answer every time (a valid plan or no plan), and
    fewer nodes in all."""
    plans_alike_with_and_without_reach(tmp_path, convoy_random, 80)
