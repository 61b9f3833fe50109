"""SeRPE semantics: goals, concurrent, local assignment, backtracking,
strategies; and the validator rejecting tampered plans."""
import copy

import pytest

from actor import Status, TreeNode, load_domain
from conftest import DOMAINS

GOALS = """\
type(robot, [r1]).
type(location, [a, b, c, d]).
state_var(loc(robot), location).
state_var(seen(location), boolean, f).
state_var(light, [on, off], off).
action(go(R, L), [], [loc(R) := L, seen(L) := t]).
action(switch, [], [light := on]).
% the goal is reached after the second go: the body stops there
method(m_tour(R), achieve(seen(b)), [], [go(R, a), go(R, b), go(R, c), go(R, d)]).
% a goal method whose body ends without the goal: SeRPE backtracks to the next
method(m_wrong(R), achieve(seen(d)), [], [go(R, a)]).
method(m_right(R), achieve(seen(d)), [], [go(R, c), go(R, d)]).
method(m_both, both, [], [concurrent([[switch], [go(r1, c)]]), achieve(light = on)]).
% backtracking across a subtask: the first choice of where to go dead-ends later
method(m_pick(R, L), pick(R), [isa(L, location)], [go(R, L)]).
method(m_then(R), visit_then_check(R), [], [pick(R), check(R)]).
method(m_check(R), check(R), [loc(R) = c], []).
% local assignment, fresh in each iteration of the loop
method(m_sweep(R), sweep(R), [],
       [ while(some(L, seen(L) = f), [ Next := L, go(R, Next) ]) ]).
init(loc(r1), a).
"""


@pytest.fixture(scope="module")
def goals(tmp_path_factory):
    f = tmp_path_factory.mktemp("g") / "goals.pl"
    f.write_text(GOALS)
    return load_domain(f)


def test_goal_stops_early_when_it_holds(goals):
    r = goals.plan("achieve(seen(b))")
    assert r.plan == ["go(r1,a)", "go(r1,b)"]
    assert r.valid


def test_goal_unreached_at_the_end_fails_and_the_next_method_is_tried(goals):
    r = goals.plan("achieve(seen(d))")
    assert r.tree.method == "m_right(r1)"
    assert r.plan == ["go(r1,c)", "go(r1,d)"]
    assert r.stats.backtracks >= 1 and r.valid


def test_goal_that_holds_needs_no_method(goals):
    r = goals.plan("achieve(light = off)")
    assert r.solved and r.plan == [] and r.tree.kind == "reached"


def test_concurrent_is_planned_branch_after_branch(goals):
    r = goals.plan("both")
    assert r.plan == ["switch", "go(r1,c)"]
    conc = r.tree.children[0]
    assert conc.kind == "concurrent" and len(conc.branches) == 2
    assert r.tree.children[1].kind == "reached"
    assert r.valid


def test_backtracking_into_an_earlier_subtask(goals):
    r = goals.plan("visit_then_check(r1)")
    assert r.plan == ["go(r1,c)"]
    assert r.stats.backtracks == 2          # a and b were tried first
    assert r.valid


def test_a_limit_reports_the_backtracks_made_before_it(goals):
    # nodes in search order: visit_then_check, pick(r1) by L = a, go(r1,a)
    # (check fails: backtrack 1), pick(r1) by L = b, go(r1,b) (backtrack 2),
    # pick(r1) by L = c, ... A node limit stops the search as it counts one
    # node more; the candidates still being refined then are no backtracks
    # (the limit unwinds them, as a failure would).
    seen = {}
    for limit in (1, 2, 3, 4, 5, 6):
        r = goals.plan("visit_then_check(r1)", node_limit=limit)
        assert r.status == Status.NODE_LIMIT
        seen[limit] = (r.stats.nodes, r.stats.backtracks)
    assert seen == {1: (2, 0), 2: (3, 0), 3: (4, 1), 4: (5, 1), 5: (6, 2), 6: (7, 2)}


def test_local_assignment_is_fresh_in_every_iteration(goals):
    r = goals.plan("sweep(r1)")
    assert r.plan == ["go(r1,a)", "go(r1,b)", "go(r1,c)", "go(r1,d)"]


def test_iterative_deepening_finds_the_shallower_refinement(tmp_path):
    f = tmp_path / "deep.pl"
    f.write_text("""
type(robot, [r1]).
state_var(steps(robot), integer, 0).
action(step(R), [], [steps(R) := steps(R) + 1]).
method(m_long(R, N), walk(R, N), [N > 0], [step(R), walk(R, N - 1)]).
method(m_end(R, N), walk(R, N), [N =< 0], []).
method(m_way1(R), go(R), [], [walk(R, 6)]).
method(m_way2(R), go(R), [], [walk(R, 1)]).
""")
    dom = load_domain(f)
    dfs = dom.plan("go(r1)")
    ids = dom.plan("go(r1)", strategy="id")
    assert len(dfs.plan) == 6 and len(ids.plan) == 1
    assert dfs.valid and ids.valid
    assert dom.plan("go(r1)", depth_limit=3).plan == ["step(r1)"]


def test_command_without_model_cannot_be_planned_through(tmp_path):
    f = tmp_path / "nomodel.pl"
    f.write_text("""
type(robot, [r1]).
command(beep(robot)).
method(m_b(R), b(R), [], [beep(R)]).
""")
    r = load_domain(f).plan("b(r1)")
    assert r.status is Status.NO_PLAN


def test_python_api_returns_data_classes():
    dom = load_domain(DOMAINS / "containers.pl")
    r = dom.plan("put_in_pile(c1,p2)")
    assert isinstance(r.tree, TreeNode)
    assert r.stats.nodes > 0 and r.stats.seconds >= 0
    assert r.to_json()["tree"]["task"] == "put_in_pile(c1,p2)"


def test_trees_stay_in_the_engine_until_read_and_belong_to_their_answer():
    import gc
    import json

    dom = load_domain(DOMAINS / "containers.pl")
    first = dom.plan("put_in_pile(c1,p2)", validate=False)
    second = dom.plan("put_in_pile(c3,p1)", validate=False)
    bridge = dom._bridge
    # each answer reads its own trees, in any order, as often as it likes
    assert second.tree.task == "put_in_pile(c3,p1)"
    assert first.tree.task == "put_in_pile(c1,p2)"
    assert first.flat_trees() == [first.tree.to_flat()]
    assert dom.validate_result(first, "put_in_pile(c1,p2)") == []
    assert dom.validate_result(second, "put_in_pile(c3,p1)") == []
    # read once: the engine holds no copy any more
    for r in (first, second):
        assert bridge.call("rae_forget_trees", json.dumps([r._flat.ticket]))["forgotten"] == 0
    # trees still in the engine are validated there, and stay there
    third = dom.plan("put_in_pile(c3,p1)", validate=False)
    assert dom.validate_result(third, "put_in_pile(c3,p1)") == [] and third._flat.unread
    swapped = list(third.plan)
    swapped[0], swapped[1] = swapped[1], swapped[0]
    third.plan = swapped
    assert dom.validate_result(third, "put_in_pile(c3,p1)")          # errors
    assert third.tree.task == "put_in_pile(c3,p1)"
    # an answer dropped unread: its copy goes at the next call
    unread = dom.plan("put_in_pile(c1,p2)", validate=False)
    ticket = unread._flat.ticket
    kept = dom.plan("put_in_pile(c1,p2)", validate=False)
    del unread
    gc.collect()
    dom.plan("put_in_pile(c3,p1)", validate=False)
    assert bridge.call("rae_forget_trees", json.dumps([ticket]))["forgotten"] == 0
    assert bridge.call("rae_forget_trees", json.dumps([kept._flat.ticket]))["forgotten"] == 1
    with pytest.raises(Exception, match="already read or forgotten"):
        kept.trees


@pytest.fixture(scope="module")
def containers():
    dom = load_domain(DOMAINS / "containers.pl")
    return dom, dom.plan("put_in_pile(c3,p1)")


def tampered(result, fn):
    plan = list(result.plan)
    trees = [copy.deepcopy(t) for t in result.trees]
    fn(plan, trees)
    return plan, trees


@pytest.mark.parametrize("how,fragment", [
    ("swap", "not applicable"),
    ("drop", "not applicable"),
    ("argument", "not applicable"),
    ("extra", "not applicable"),
    ("tree-method", "not an applicable method instance"),
    ("tree-order", "the body runs"),
    ("tree-leaves", "not the plan"),
])
def test_validator_rejects_tampered_plans(containers, how, fragment):
    dom, good = containers
    assert good.solved and dom.validate(good.plan, good.trees, "put_in_pile(c3,p1)") == []

    def change(plan, trees):
        root = trees[0]
        if how == "swap":
            plan[1], plan[2] = plan[2], plan[1]
        elif how == "drop":
            del plan[1]
        elif how == "argument":
            plan[-1] = plan[-1].replace("p1", "p3")
        elif how == "extra":
            plan.append("move(r1,d1,d1)")
        elif how == "tree-method":
            root.method = "m2_put_in_pile(r1,c3,p2,d2,p3,d2)"
        elif how == "tree-order":
            root.children[2], root.children[3] = root.children[3], root.children[2]
        elif how == "tree-leaves":
            plan[:] = plan[:-1]
            plan.append("move(r1,d1,d2)")
    plan, trees = tampered(good, change)
    errors = dom.validate(plan, trees, "put_in_pile(c3,p1)")
    assert errors and any(fragment in e for e in errors), errors


@pytest.mark.parametrize("seed", range(1, 6))
def test_generated_blocks_problems_plan_validly(tmp_path, seed):
    from actor.generate import blocks_problem
    p = tmp_path / f"b{seed}.pl"
    p.write_text(blocks_problem(25, seed))
    r = load_domain(DOMAINS / "blocks.pl", p).plan()
    assert r.solved and r.valid, r.validation_errors


def test_if_then_else_in_tests_commits_to_the_first_way(tmp_path):
    f = tmp_path / "ite.pl"
    f.write_text("""
type(thing, [a, b, c]).
state_var(size(thing), integer, 0).
action(pick(X), [], []).
big(X) :- member(X, [b, c]).
method(m(X), choose, [( isa(X, thing), big(X) -> true ; X = a )], [pick(X)]).
method(m2(X), other, [( isa(X, thing), size(X) > 5 -> true ; X = c )], [pick(X)]).
""")
    dom = load_domain(f)
    assert [i.method for i in dom.instances("choose")] == ["m(b)"]      # not c: committed
    assert [i.method for i in dom.instances("other")] == ["m2(c)"]      # the else branch


def test_each_instance_comes_once_however_often_its_precondition_holds(tmp_path):
    # a disjunction, an existential, a rule and repeated facts can each prove
    # a precondition twice with the same bindings; Instances is a set
    f = tmp_path / "once.pl"
    f.write_text("""
type(place, [a, b, c]).
state_var(at(place), boolean, f).
state_var(lit(place), boolean, f).
action(go(X), [], [at(X) := t]).
link(a, b). link(a, b). link(b, c).
near(X, Y) :- link(X, Y) ; link(Y, X).
method(m_or(X), visit, [(at(X) ; lit(X))], [go(X)]).
method(m_some(X), light, [some(Y, (lit(X), lit(Y)))], [go(X)]).
method(m_rule(X), hop(Y), [near(X, Y)], [go(X)]).
method(m_facts(Y), next(X), [link(X, Y)], [go(Y)]).
init(at(a), t). init(lit(a), t). init(lit(b), t).
""")
    dom = load_domain(f)
    assert [i.method for i in dom.instances("visit")] == ["m_or(a)", "m_or(b)"]
    assert [i.method for i in dom.instances("light")] == ["m_some(a)", "m_some(b)"]
    assert [i.method for i in dom.instances("hop(b)")] == ["m_rule(a)", "m_rule(c)"]
    assert [i.method for i in dom.instances("next(a)")] == ["m_facts(b)"]


def test_a_state_variable_read_twice_in_a_test_gives_the_same_answers(tmp_path):
    # compile:shared_reads/2 reads such a state variable once, at the
    # clause's entry, when its term is ground then; not when it is bound
    # later (X by isa/2, again on backtracking), nor when it has no value
    f = tmp_path / "twice.pl"
    f.write_text("""
type(place, [a, b, c, d]).
state_var(color(place), [red, green]).
state_var(mark(place), [m1, m2]).
action(go(X), [], []).
init(color(a), red). init(color(b), green). init(color(c), red). init(color(d), green).
init(mark(a), m1). init(mark(b), m2).
derived(red_not_green(X), [isa(X, place), color(X) = red, \\+ color(X) = green]).
derived(not_m2(X), [\\+ mark(X) = m2, (mark(X) = m1 ; true)]).
derived(m1_twice(X), [mark(X) = m1, \\+ mark(X) = m2]).
method(m_red(X), red, [red_not_green(X)], [go(X)]).
method(m_not2(X), not2, [isa(X, place), not_m2(X)], [go(X)]).
method(m_one(X), one(X), [m1_twice(X)], [go(X)]).
""")
    dom = load_domain(f)
    assert [i.method for i in dom.instances("red")] == ["m_red(a)", "m_red(c)"]
    # c and d have no mark: the negation holds, the disjunction's second way
    assert [i.method for i in dom.instances("not2")] == ["m_not2(a)", "m_not2(c)", "m_not2(d)"]
    assert [i.method for i in dom.instances("one(a)")] == ["m_one(a)"]
    assert dom.instances("one(b)") == [] and dom.instances("one(c)") == []


def test_the_bridge_serves_callers_from_many_threads_and_one_that_stops_waiting():
    import threading
    import time

    dom = load_domain(DOMAINS / "containers.pl")
    bridge = dom._bridge
    tasks = ["put_in_pile(c1,p2)", "put_in_pile(c3,p1)", "put_in_pile(c2,p3)"]
    alone = {t: dom.plan(t, validate=False).plan for t in tasks}
    got: dict = {}

    def caller(i):
        for _ in range(5):
            t = tasks[i % 3]
            got.setdefault(i, []).append(dom.plan(t, validate=False).plan == alone[t])
            i += 1
    threads = [threading.Thread(target=caller, args=(i,)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert sum(len(v) for v in got.values()) == 20 and all(all(v) for v in got.values())
    # a caller that stops waiting: the job runs on, and the next caller
    # waits for it before its own job runs, and gets its own answer
    done = []
    with pytest.raises(TimeoutError):
        bridge._run(lambda: (time.sleep(0.3), done.append(1)), timeout=0.05)
    assert bridge._run(lambda: len(done)) == 1
    assert dom.plan(tasks[0], validate=False).plan == alone[tasks[0]]
    # an exception in the engine's thread reaches its caller
    with pytest.raises(ZeroDivisionError):
        bridge._run(lambda: 1 / 0)
    assert dom.plan(tasks[1], validate=False).plan == alone[tasks[1]]


def test_a_refinement_70000_levels_deep_crosses_the_bridge_and_prints(tmp_path):
    # a tree this deep is too deep for assertz/1 to compile (it brought the
    # whole process down in the engine's thread) and drew a square of
    # indentation in the CLI's tree
    f = tmp_path / "deep.pl"
    f.write_text("""
state_var(n, integer, 0).
action(inc, [], [n := n + 1]).
method(m_more, down, [n < 70000], [inc, down]).
method(m_done, down, [n >= 70000], []).
task(down).
""")
    from actor.render import result_text
    r = load_domain(f).plan(validate=False, time_limit=120)
    assert r.solved and len(r.plan) == 70000
    flat = r.flat_trees()
    assert len(flat) == 1 and len(flat[0]) == 140001
    text = result_text(r)
    assert len(text) < 40_000_000 and text.rstrip().endswith("down  ⇐ m_done")


def test_a_body_assignment_counts_as_making_a_goal_reachable(tmp_path):
    """Only the method body's `key := t` gives the key that unlock needs for
    the goal `open`. The check of what the tasks left can still make true,
    preconditions included (hreach.pl), sees actions only; in a domain whose
    bodies assign state it must stay off (it failed this problem at once,
    no plan, before it did)."""
    f = tmp_path / "keys.pl"
    f.write_text("state_var(key, boolean, f).\nstate_var(open, boolean, f).\n"
                 "action(unlock, [key = t], [open := t]).\n"
                 "method(m_get, get_key, [], [key := t]).\n"
                 "method(m_go, go, [], [get_key, unlock]).\n"
                 "task(go).\ngoal([open]).\n")
    r = load_domain(f).plan(validate=False)   # (the validator replays the actions alone)
    assert r.solved and r.plan == ["unlock"], r.status


def test_a_boolean_true_by_default_is_reachable_as_a_pattern(tmp_path):
    """`lit(L)` is true by default (no entry), so the pattern lit(_) that
    the achiever of `done` needs holds in the initial state though no entry
    says so (hreach.pl asks state:true_entries/3, which reads defaults)."""
    f = tmp_path / "lamps.pl"
    f.write_text("type(lamp, [l1, l2]).\n"
                 "state_var(lit(lamp), boolean, t).\nstate_var(done, boolean, f).\n"
                 "action(finish(L), [lit(L) = t], [done := t]).\n"
                 "method(m_work, work, [], [finish(_)]).\n"
                 "task(work).\ngoal([done]).\n")
    r = load_domain(f).plan()
    assert r.solved and r.valid, r.status
