"""`rae verify`: plans in the competition's format checked against an HDDL
domain and problem, ours or another planner's, as the competition's
verifier checks them; malformed plan texts reported by line."""
import json

import pytest

from actor import load_domain
from actor.ipc import PlanFormatError, ipc_plan
from test_hddl import BENCH, GOOD_DOMAIN, GOOD_PROBLEM, SMALL, needs_bench, write

# go to b, then back to a: two roots, two actions
TWO_PROBLEM = GOOD_PROBLEM.replace(
    "(:htn :parameters () :ordered-subtasks (and (t1 (go b))))",
    "(:htn :parameters () :ordered-subtasks (and (t1 (go b)) (t2 (go a))))"
).replace("(link a b)", "(link a b) (link b a)").replace("(:goal (at b))", "(:goal (at a))")
TWO_PLAN = """some output of a planner, ignored
==>
0 move a b
1 move b a
root 2 3
2 go b -> m_step 0
3 go a -> m_step 1
<==
"""


@pytest.fixture
def two(tmp_path):
    return load_domain(*write(tmp_path, problem=TWO_PROBLEM))


def test_a_plan_written_by_hand_is_valid(two):
    plan, trees, errors = two.validate_ipc(TWO_PLAN)
    assert errors == []
    assert plan == ["move(a,b)", "move(b,a)"]
    assert [t.task for t in trees] == ["go(b)", "go(a)"]
    assert trees[0].children[0].action == "move(a,b)"


@pytest.mark.parametrize("old,new,fragment", [
    ("2 go b -> m_step 0", "2 go b -> m_here 0", "no method m_here for go(b) applies"),
    ("0 move a b", "0 move b a", "step 1: move(b,a) is not applicable"),
    ("2 go b -> m_step 0", "2 go a -> m_step 0", "refines go(a) where go(b) is expected"),
    ("1 move b a\n", "1 move b a\n2 move a b\n", None),       # id 2 given twice: a format error
    ("1 move b a\nroot 2 3\n2 go b -> m_step 0\n3 go a -> m_step 1\n",
     "root 2\n2 go b -> m_step 0\n", "1 refinement trees (roots) for 2 tasks"),
], ids=["wrong method", "inapplicable action", "wrong task", "-", "a task missing"])
def test_wrong_plans_are_rejected(two, old, new, fragment):
    text = TWO_PLAN.replace(old, new)
    assert text != TWO_PLAN
    if fragment is None:
        with pytest.raises(PlanFormatError):
            two.validate_ipc(text)
        return
    _, _, errors = two.validate_ipc(text)
    assert any(fragment in e for e in errors), errors


@pytest.mark.parametrize("old,new,line,fragment", [
    ("==>\n", "", 1, "no line ==> starts the plan"),
    ("0 move a b", "x move a b", 3, "a step's id must be a whole number from 0, not 'x'"),
    ("1 move b a", "0 move b a", 4, "id 0 is given twice (first on line 3)"),
    ("root 2 3\n", "", 5, "an abstract step before the root line"),
    ("3 go a -> m_step 1", "3 go a -> m_step 1\n4 move a b", 8, "a primitive step after the root line"),
    ("0 move a b", "0 fly a b", 3, "action 'fly' is not a name of the domain or problem"),
    ("0 move a b", "0 move a z", 3, "argument 'z' is not a name"),
    ("m_step 0", "m_jump 0", 6, "method 'm_jump' is not a method of the domain"),
    ("m_step 0", "m_step 9", 6, "step 2 has the subtask 9, which no line gives"),
    ("m_step 1", "m_step 0", 7, "step 0 is a subtask of both 2 and 3"),
    ("root 2 3", "root 2 3 2", 5, "root 2 is given twice"),
    ("root 2 3", "root 2 7", 5, "root 7 is not a step of the plan"),
    ("root 2 3", "root 2", 7, "step 3 is neither a root nor a subtask of any step"),
    ("root 2 3", "root 3 2", 5, "the roots are not in execution order"),
    ("-> m_step 0", "-> m_step 0 2", 6, "step 2 has itself as a subtask"),
    ("-> m_step 0", "->", 6, "no method after ->"),
    ("3 go a -> m_step 1", "3 go a -> m_step 1\n4 go a -> m_step 5\n5 go b -> m_step 4", 8,
     "step 4 is part of a cycle of subtasks that no root reaches"),
], ids=lambda v: v if isinstance(v, int) else None)
def test_malformed_plan_texts_are_reported_by_line(two, old, new, line, fragment):
    text = TWO_PLAN.replace(old, new, 1)
    assert text != TWO_PLAN
    with pytest.raises(PlanFormatError) as e:
        two.validate_ipc(text)
    assert fragment in str(e.value) and e.value.line == line


def test_a_root_task_named_top_stands_for_the_initial_task_network(two):
    text = TWO_PLAN.replace("root 2 3", "root 4\n4 __top -> __top_method 2 3")
    assert two.validate_ipc(text)[2] == []
    with pytest.raises(PlanFormatError, match="step 3 is neither a root nor a subtask"):
        two.validate_ipc(text.replace("__top_method 2 3", "__top_method 2"))


HOP_DOMAIN = GOOD_DOMAIN.replace(
    "(:task go :parameters (?to - place))",
    "(:task go :parameters (?to - place)) (:task tour :parameters ())\n"
    "  (:method m_hop :parameters (?x - place ?y - place) :task (tour)\n"
    "     :precondition (link ?x ?y) :ordered-subtasks (and (t1 (go ?y))))")
HOP_PROBLEM = GOOD_PROBLEM.replace("(t1 (go b))", "(t1 (tour))").replace(
    "(:objects a b - place)", "(:objects a b c - place)").replace(
    "(link a b)", "(link a b) (link a c)").replace("(:goal (at b))", "")


def test_parameters_that_only_the_precondition_binds_are_found(tmp_path):
    """m_hop's ?x and ?y are not in the plan: the verifier tries the
    applicable instances, (a,b) first, whose go(b) is not the plan's go(c)."""
    d = load_domain(*write(tmp_path, HOP_DOMAIN, HOP_PROBLEM))
    text = "==>\n0 move a c\nroot 1\n1 tour -> m_hop 2\n2 go c -> m_step 0\n<==\n"
    assert d.validate_ipc(text)[2] == []
    _, _, errors = d.validate_ipc(text.replace("0 move a c", "0 move a b").replace("go c", "go b")
                                  .replace("(link a c)", ""))
    assert errors == []
    _, _, errors = d.validate_ipc(text.replace("0 move a c", "0 move c a").replace("go c", "go a"))
    assert errors, "go(a) is no tour: a has no link into it"


def test_an_initial_task_network_with_variables(tmp_path):
    prob = GOOD_PROBLEM.replace("(:htn :parameters () :ordered-subtasks (and (t1 (go b))))",
                                "(:htn :parameters (?x - place) :ordered-subtasks (and (t1 (go ?x))))")
    d = load_domain(*write(tmp_path, problem=prob))
    text = ipc_plan(d.plan(), d.symbols())
    assert text.splitlines()[2] == "root 1"             # the network's task, not the root task
    assert d.validate_ipc(text)[2] == []
    # the goal (at b) must hold at the end: going nowhere is not enough
    _, _, errors = d.validate_ipc("==>\nroot 0\n0 go a -> m_here\n<==\n")
    assert any("goal" in e for e in errors), errors


@needs_bench
@pytest.mark.parametrize("dom,prob", SMALL, ids=[f"{d}-{p}" for d, p in SMALL])
def test_our_competition_plans_pass_verify(dom, prob):
    d = load_domain(BENCH / dom / "domain.hddl", BENCH / dom / prob)
    r = d.plan(time_limit=60)
    plan, _, errors = d.validate_ipc(ipc_plan(r, d.symbols()))
    assert errors == [] and plan == r.plan


@needs_bench
def test_verify_from_the_command_line(rae, tmp_path):
    dom, prob = BENCH / "Transport" / "domain.hddl", BENCH / "Transport" / "pfile01.hddl"
    code, text, err = rae("plan", dom, prob, "--format", "ipc")
    assert code == 0, err
    good = tmp_path / "plan.txt"
    good.write_text(text)
    code, out, err = rae("verify", dom, prob, good)
    assert (code, out.strip()) == (0, f"{good}: plan valid (8 actions, 10 refined tasks)"), err
    bad = tmp_path / "bad.txt"
    bad.write_text(text.replace("m_drive_to_ordering_0 0", "m_i_am_there_ordering_0 0"))
    code, out, err = rae("verify", dom, prob, bad, "--json")
    assert code == 1 and json.loads(out)["valid"] is False
    assert "no method m_i_am_there_ordering_0 for get_to(truck_0,city_loc_1)" in out
    bad.write_text(text.replace("root 8 13", "root 8"))
    code, out, err = rae("verify", dom, prob, bad)
    assert code == 20 and f"{bad}:16: error: step 13 is neither a root nor a subtask" in err
