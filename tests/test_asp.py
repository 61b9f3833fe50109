"""The clingo engine, against the Prolog engine: same solvability, valid
plans, optimal costs never worse; interleaving; Instances; errors and limits."""
import json
import random

import pytest

from actor import Status, load_domain
from actor.asp import instances_asp, instances_flat, instances_graph, plan_asp
from actor.errors import EngineError
from conftest import DOMAINS
from examples import EXAMPLES
from test_hddl import BENCH, needs_bench


@pytest.mark.parametrize("name,domain,problem,task,status,plan,methods", EXAMPLES,
                         ids=[e[0] for e in EXAMPLES])
def test_engines_agree_on_every_example(name, domain, problem, task, status, plan, methods):
    dom = load_domain(DOMAINS / domain, DOMAINS / problem if problem else None)
    serpe = dom.plan(task)
    asp = plan_asp(dom, task, optimal=True, max_horizon=40)
    assert asp.stats.engine == "asp" and asp.stats.asp["ground_nodes"] > 0
    if serpe.solved:
        assert asp.solved, name
        assert asp.valid, asp.validation_errors
        assert asp.stats.asp["optimal"]
        # every action of these domains costs 1: the cost is the length
        assert asp.stats.asp["cost"] == len(asp.plan) <= len(serpe.plan)
        leaves = [n.action for t in asp.trees for n in t.walk() if n.kind == "action"]
        assert sorted(leaves) == sorted(asp.plan)
    else:
        # no sequential plan, and none of the single task interleaved
        assert not asp.solved
        assert asp.status is Status.DEPTH_LIMIT


def test_interleaving_finds_the_notes_plan_that_serpe_cannot():
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    assert dom.plan().status is Status.NO_PLAN              # one task after the other
    r = plan_asp(dom, optimal=True)
    assert r.solved and r.valid, r.validation_errors
    assert len(r.plan) == 7 and r.stats.asp["optimal"]
    # the tasks' actions are interleaved: neither robot does all its work
    # before the other starts (the robot changes at least twice)
    robots = [a.split("(")[1].split(",")[0] for a in r.plan]
    assert sum(1 for a, b in zip(robots, robots[1:]) if a != b) >= 2
    # both trees are there, one per task, each with its own robot's actions
    assert [t.task for t in r.trees] == ["put_in_pile(r1,c1,p2)", "put_in_pile(r2,c3,p1)"]
    for t, robot in zip(r.trees, ("r1", "r2")):
        assert all(f"({robot}," in n.action for n in t.walk() if n.kind == "action")
    first = plan_asp(dom)                   # a first plan: no sequential one to find
    assert first.solved and first.valid and first.stats.asp["sequential"] is False
    # the sequential search, refuted by propagation alone at every horizon,
    # still pays for grounding them: it stops well short of the largest
    # (it grounded all 200 while the interleaved search found the plan at 9)
    searches = first.stats.asp["searches"]
    assert searches["interleaved"] == first.stats.asp["horizon"]
    assert searches["sequential"] <= 3 * searches["interleaved"] + 4, searches


def test_a_first_plan_for_several_tasks_is_sought_one_task_after_the_other_too(tmp_path):
    """Beside the interleaved search, one with the tasks in sequence: it
    finds such a plan (as SeRPE's are) without refuting every short
    interleaving first. Its plan is each tree's actions, tree after tree."""
    from actor.generate import containers_problem
    f = tmp_path / "c4.pl"
    f.write_text(containers_problem(4, 7))
    dom = load_domain(f)
    r = plan_asp(dom, time_limit=60)
    assert r.solved and r.valid, r.validation_errors
    assert r.stats.asp["sequential"] is True
    assert r.plan == [n.action for t in r.trees for n in t.walk() if n.kind == "action"]
    f2 = tmp_path / "c2.pl"
    f2.write_text(containers_problem(2, 7))
    two = load_domain(f2)
    o = plan_asp(two, optimal=True)                     # the least cost: interleaved only
    assert o.solved and o.stats.asp["optimal"] and o.stats.asp["sequential"] is False
    i = plan_asp(two, sequential=False)                 # asked for the interleaved search alone
    assert i.solved and i.valid and i.stats.asp["sequential"] is False


def test_concurrent_branches_are_interleaved():
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    assert dom.plan("both").status is Status.NO_PLAN       # SeRPE: branches in sequence
    r = plan_asp(dom, "both")
    assert r.solved and r.valid, r.validation_errors
    conc = r.tree.children[0]
    assert conc.kind == "concurrent" and len(conc.branches) == 2


def test_the_validator_rejects_a_tampered_interleaved_plan():
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    r = plan_asp(dom)
    # r1's part first, then r2's: each robot blocks the other's way
    sequential = [a for a in r.plan if "(r1," in a] + [a for a in r.plan if "(r2," in a]
    assert dom.validate(sequential, r.trees)
    assert dom.validate(list(reversed(r.plan)), r.trees)
    assert dom.validate(r.plan[:-1], r.trees)


@pytest.mark.parametrize("name,domain,problem,task", [
    (e[0], e[1], e[2], e[3]) for e in EXAMPLES] + [
    ("containers-all", "containers.pl", None, "put_in_pile(c2,p3)"),
    ("interleave", "containers_interleave.pl", None, "navigate(r1,d3)"),
    ("fetch-search", "fetch.pl", "fetch_unknown.pl", "search(r1,c2)"),
    ("charge", "fetch_charge.pl", "fetch_charge_go.pl", "search(r1,c1)")])
def test_instances_are_the_same_in_both_engines(name, domain, problem, task):
    dom = load_domain(DOMAINS / domain, DOMAINS / problem if problem else None)
    task = task or ""                      # the problem's first task
    prolog = [(i.method, i.bindings) for i in dom.instances(task)]
    asp = [(i.method, i.bindings) for i in instances_asp(dom, task)]
    assert asp == prolog
    # both clingo encodings: the flat rules and the control graph
    assert [(i.method, i.bindings) for i in instances_flat(dom, task)] == prolog
    assert [(i.method, i.bindings) for i in instances_graph(dom, task)] == prolog


def as_sets(instances):
    """Method order, and the set of instances of each method."""
    order = [i.method.split("(")[0] for i in instances]
    order = [m for k, m in enumerate(order) if k == 0 or order[k - 1] != m]
    return order, sorted((i.method, sorted(i.bindings.items())) for i in instances)


@pytest.mark.parametrize("n", [20, 60])
def test_flat_instances_on_large_object_sets(tmp_path, n):
    """Generated dispatch problems (type generators first in the
    preconditions) and a containers problem the control graph refuses:
    the flat rules give the Prolog engine's set of instances."""
    from actor.generate import containers_problem, dispatch_problem
    f = tmp_path / "d.pl"
    f.write_text(dispatch_problem(n, 3, tmp_path))
    dom = load_domain(f)
    tasks = [line[5:-2] for line in f.read_text().splitlines() if line.startswith("task(")]
    found = 0
    for task in tasks:
        prolog = dom.instances(task)
        assert as_sets(instances_asp(dom, task)) == as_sets(prolog)
        found += len(prolog)
    assert found > 0
    f = tmp_path / "c.pl"
    f.write_text(containers_problem(50, 7))
    dom = load_domain(f)
    with pytest.raises(EngineError) as e:
        instances_graph(dom, "put_in_pile(c1, p1)")
    assert e.value.kind == "too_large"
    assert as_sets(instances_asp(dom, "put_in_pile(c1, p1)")) == as_sets(dom.instances("put_in_pile(c1, p1)"))


def test_instances_outside_the_flat_fragment_come_from_the_control_graph(tmp_path):
    f = tmp_path / "d.pl"
    f.write_text("type(thing, [a, b, c]).\nstate_var(level(thing), [low, high]).\n"
                 "init(level(a), low). init(level(b), high). init(level(c), high).\n"
                 "method(m_pick(X), pick, [isa(X, thing), (level(X) = high -> true ; false)], []).\n"
                 "task(pick).\n")
    dom = load_domain(f)
    with pytest.raises(EngineError) as e:
        instances_flat(dom, "pick")
    assert e.value.kind == "unsupported" and "if-then-else" in str(e.value)
    assert [(i.method, i.bindings) for i in instances_asp(dom, "pick")] == \
        [(i.method, i.bindings) for i in dom.instances("pick")] == \
        [("m_pick(b)", {"X": "b"}), ("m_pick(c)", {"X": "c"})]


@pytest.mark.parametrize("seed", range(1, 7))
def test_random_small_problems_agree(tmp_path, seed):
    from actor.generate import blocks_problem, containers_problem
    rng = random.Random(seed)
    kind = ("blocks", "containers")[seed % 2]
    n = rng.randint(3, 4) if kind == "blocks" else rng.randint(2, 3)
    f = tmp_path / f"{kind}{n}.pl"
    f.write_text(blocks_problem(n, seed) if kind == "blocks" else containers_problem(n, seed))
    dom = load_domain(DOMAINS / "blocks.pl", f) if kind == "blocks" else load_domain(f)
    serpe = dom.plan()
    asp = plan_asp(dom, optimal=True, max_horizon=60, time_limit=20)
    assert serpe.solved == asp.solved
    if asp.solved:
        assert asp.valid, asp.validation_errors
        assert len(asp.plan) <= len(serpe.plan)
    first = plan_asp(dom, max_horizon=60, time_limit=20)    # with several tasks, two searches
    assert first.solved == serpe.solved
    if first.solved:
        assert first.valid, first.validation_errors


def test_horizon_and_time_limits_are_reported():
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    r = plan_asp(dom, horizon=5)
    assert r.status is Status.DEPTH_LIMIT and r.stats.asp["horizon"] == 5
    r = plan_asp(dom, time_limit=0.0)
    assert r.status is Status.TIME_LIMIT


def test_the_time_limit_holds_while_the_control_graph_is_built(tmp_path, rae):
    """A control graph that takes seconds to build (nine containers tasks):
    the time limit stops it and says so."""
    import time

    from actor.generate import containers_problem
    f = tmp_path / "c9.pl"
    f.write_text(containers_problem(9, 7))
    t0 = time.perf_counter()
    r = plan_asp(load_domain(f), time_limit=0.3)
    assert r.status is Status.TIME_LIMIT and time.perf_counter() - t0 < 5
    assert "control graph" in r.stats.asp["error"]
    code, out, err = rae("plan", f, "--backend", "asp", "--time-limit", "0.3")
    assert code == 11 and "while the control graph was built" in out, (out, err)


def test_memory_limit_stops_clingo_with_a_status():
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    r = plan_asp(dom, memory_limit_mb=10)          # clingo in a child process
    assert r.status is Status.MEMORY_LIMIT
    r = plan_asp(dom, memory_limit_mb=2048)
    assert r.solved and r.valid


def test_a_solver_started_ahead_serves_the_next_solve_and_a_dead_one_is_replaced():
    from actor import asp
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    asp.prestart_solver()
    waiting = asp._warm[0]
    r = plan_asp(dom, memory_limit_mb=2048)
    assert r.solved and r.valid
    assert asp._warm is None and not waiting.is_alive()     # it took the job, and ended
    asp.prestart_solver()
    asp._warm[0].kill()                                      # one that died while waiting
    asp._warm[0].join()
    r = plan_asp(dom, memory_limit_mb=2048)
    assert r.solved and r.valid
    r = plan_asp(dom, memory_limit_mb=10)                    # the limit still holds
    assert r.status is Status.MEMORY_LIMIT


def test_unbounded_values_are_found_by_fixpoint_or_named():
    # battery levels: integers without a range, reached from the initial
    # value by the effects, to a fixpoint
    dom = load_domain(DOMAINS / "spring_door.pl", DOMAINS / "spring_door_go.pl")
    r = plan_asp(dom)
    assert r.solved and r.valid
    assert r.plan == dom.plan().plan or len(r.plan) <= len(dom.plan().plan)


def test_a_counter_without_bound_is_a_clear_error(tmp_path):
    f = tmp_path / "count.pl"
    f.write_text("state_var(n, integer).\n"
                 "action(inc, [], [n := n + 1]).\n"
                 "method(m_up, up, [], [inc, up]).\n"
                 "init(n, 0).\ntask(up).\n")
    dom = load_domain(f)
    with pytest.raises(EngineError) as e:
        plan_asp(dom)
    assert "n takes more than 200" in str(e.value) and "between(L, H)" in str(e.value)


def test_hddl_domains_are_planned_with_ground_instances_and_ordered_tasks(tmp_path):
    """A lifted (HDDL) domain: method parameters that later steps bind are
    enumerated over their types, each binding its own question; the tasks
    of the initial network stay in their order (one thread), and the plan
    passes the competition-format check."""
    from actor.ipc import ipc_plan
    from test_verify import TWO_PROBLEM
    from test_hddl import write
    dom = load_domain(DOMAINS / "hddl" / "tiny_domain.hddl", DOMAINS / "hddl" / "tiny_problem.hddl")
    r = plan_asp(dom)
    assert r.solved and r.valid and r.plan == dom.plan().plan
    two = load_domain(*write(tmp_path, problem=TWO_PROBLEM))
    r = plan_asp(two)
    assert r.solved and r.valid, r.validation_errors
    assert r.plan == ["move(a,b)", "move(b,a)"]
    assert [t.task for t in r.trees] == ["go(b)", "go(a)"]
    assert r.stats.asp["sequential"] is False and r.stats.asp["searches"] is None
    assert two.validate_ipc(ipc_plan(r, two.symbols()))[2] == []
    with pytest.raises(EngineError) as e:       # Instances stay the Prolog engine's
        instances_asp(dom, "go(b)")
    assert "Prolog engine" in str(e.value)


@needs_bench
@pytest.mark.parametrize("dom,prob", [("Towers", "pfile_01.hddl"), ("Rover-GTOHP", "p01.hddl"),
                                      ("Depots", "p01.hddl"), ("Blocksworld-GTOHP", "p01.hddl")])
def test_competition_problems_with_clingo(dom, prob):
    from actor.ipc import ipc_plan
    d = load_domain(BENCH / dom / "domain.hddl", BENCH / dom / prob)
    r = plan_asp(d, time_limit=60)
    assert r.solved and r.valid, r.validation_errors
    plan, _, errors = d.validate_ipc(ipc_plan(r, d.symbols()))
    assert errors == [] and plan == r.plan
    # the least cost is never above SeRPE's plan (Rover p01: 16 against 18)
    best = plan_asp(d, optimal=True, time_limit=60)
    assert best.valid and best.stats.asp["cost"] <= len(d.plan().plan)


WINDOW_CASES = [(e[1], e[2], e[3]) for e in EXAMPLES if e[4] == "solved"] + [
    ("containers_interleave.pl", None, None), ("containers.pl", None, "put_in_pile(c2,p3)")]


@pytest.mark.parametrize("domain,problem,task", WINDOW_CASES,
                         ids=[f"{d}-{t}" for d, _, t in WINDOW_CASES])
def test_step_windows_lose_no_plan(domain, problem, task):
    """step_windows bounds when each node can be visited; with and without
    it, at each horizon up to the first with a plan, there is a plan or
    none alike, and the least cost is the same."""
    dom = load_domain(DOMAINS / domain, DOMAINS / problem if problem else None)
    first = plan_asp(dom, task, windows=False, time_limit=60).stats.asp["horizon"]
    for h in range(max(0, first - 3), first + 2):
        a = plan_asp(dom, task, optimal=True, horizon=h, time_limit=60)
        b = plan_asp(dom, task, optimal=True, horizon=h, time_limit=60, windows=False)
        assert a.status == b.status, h
        if a.solved:
            assert a.valid and b.valid
            assert a.stats.asp["cost"] == b.stats.asp["cost"], h
            assert a.stats.asp["ground_size"]["atoms"] <= b.stats.asp["ground_size"]["atoms"] + 200


# a body that ends on a test (a return that is not the body's end, the
# other way a failure): its caller goes on a step after the test, which the
# latest visits must count
EARLY_END = """state_var(flag, boolean, t).
state_var(n, between(0, 3), 0).
action(a1, [], [n := 1]).
action(a9, [], [n := 3]).
method(m_top, top, [], [sub, a9]).
method(m_sub, sub, [], [a1, if(flag = t, [], [fail])]).
task(top).
"""


def test_step_windows_count_a_return_that_ends_a_body_early(tmp_path):
    f = tmp_path / "early.pl"
    f.write_text(EARLY_END)
    dom = load_domain(f)
    for w in (True, False):
        r = plan_asp(dom, windows=w)
        assert r.valid and r.plan == ["a1", "a9"]
        assert r.stats.asp["horizon"] == 3


def test_step_windows_on_an_ordered_network(tmp_path):
    """Ten ordered tasks of an HDDL problem, each of three steps with many
    instances to choose from: a task's nodes are grounded only at the
    steps the tasks before it leave possible (with the latest steps too:
    one thread, no cycle), so the program stays a fraction of the size."""
    from test_hddl import write
    dom_text = """(define (domain deliver)
  (:requirements :typing :hierarchy)
  (:types item place - object)
  (:predicates (at ?i - item ?p - place) (link ?a - place ?b - place) (done ?i - item))
  (:task deliver :parameters (?i - item))
  (:method m :parameters (?i - item ?a - place ?b - place ?c - place) :task (deliver ?i)
    :precondition (and (at ?i ?a) (link ?a ?b) (link ?b ?c))
    :ordered-subtasks (and (carry ?i ?a ?b) (carry ?i ?b ?c) (finish ?i ?c)))
  (:action carry :parameters (?i - item ?a - place ?b - place)
    :precondition (and (at ?i ?a) (link ?a ?b)) :effect (and (not (at ?i ?a)) (at ?i ?b)))
  (:action finish :parameters (?i - item ?c - place)
    :precondition (at ?i ?c) :effect (done ?i)))"""
    items = [f"i{k}" for k in range(10)]
    places = [f"p{k}" for k in range(5)]
    links = " ".join(f"(link {a} {b})" for a in places for b in places if a != b)
    prob = f"""(define (problem p) (:domain deliver)
  (:objects {" ".join(items)} - item {" ".join(places)} - place)
  (:htn :parameters () :ordered-subtasks (and {" ".join(f"(t{k} (deliver {i}))" for k, i in enumerate(items))}))
  (:init {" ".join(f"(at {i} p0)" for i in items)} {links})
  (:goal (and {" ".join(f"(done {i})" for i in items)})))"""
    dom = load_domain(*write(tmp_path, domain=dom_text, problem=prob))
    a = plan_asp(dom, time_limit=60)
    b = plan_asp(dom, time_limit=60, windows=False)
    assert a.valid and b.valid and len(a.plan) == len(b.plan) == 30
    assert [t.task for t in a.trees] == [f"deliver({i})" for i in items]
    assert a.stats.asp["ground_size"]["atoms"] * 4 < b.stats.asp["ground_size"]["atoms"]


def test_no_plan_where_the_control_graph_bounds_the_steps(tmp_path):
    """Without cycles, the control graph bounds the steps of every plan
    (step_bound): a horizon there without a plan is no plan at all, as
    SeRPE says; with a cycle, the answer stays the horizon limit."""
    from test_hddl import GOOD_PROBLEM, write
    dom = load_domain(*write(tmp_path, problem=GOOD_PROBLEM.replace("(:goal (at b))", "(:goal (at a))")))
    r = plan_asp(dom)
    assert dom.plan().status is Status.NO_PLAN
    assert r.status is Status.NO_PLAN and r.stats.asp["horizon"] <= r.stats.asp["step_bound"]
    r = plan_asp(dom, horizon=r.stats.asp["step_bound"])
    assert r.status is Status.NO_PLAN
    r = plan_asp(dom, horizon=0)                # below the bound: the horizon is the limit
    assert r.status is Status.DEPTH_LIMIT
    loop = load_domain(DOMAINS / "containers.pl")  # navigate/2 calls itself
    r = plan_asp(loop, "put_in_pile(c1,p2)", horizon=2)
    assert r.status is Status.DEPTH_LIMIT and r.stats.asp["step_bound"] is None


def test_the_depth_limit_bounds_the_asp_engine_as_it_bounds_serpe(rae):
    """--depth-limit caps the refinement depth of the plans clingo weighs
    (the stack levels, one more than the depth), as it caps SeRPE's."""
    for backend in ("prolog", "asp"):
        code, out, _ = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                           "--backend", backend, "--depth-limit", "2")
        assert code == 13 and out.startswith("status: depth_limit"), (backend, out)
        code, out, _ = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                           "--backend", backend, "--depth-limit", "3", "--json")
        res = json.loads(out)
        assert code == 0 and res["stats"]["depth"] == 3 and res["valid"], backend


def test_the_largest_horizon_is_a_limit_of_the_command_line(rae):
    """--max-horizon: the interleaving example needs 9 steps."""
    code, out, _ = rae("plan", DOMAINS / "containers_interleave.pl", "--backend", "asp",
                       "--max-horizon", "6", "--json")
    res = json.loads(out)
    assert code == 13 and res["status"] == "depth_limit" and res["stats"]["asp"]["horizon"] == 6
    code, out, _ = rae("plan", DOMAINS / "containers_interleave.pl", "--backend", "asp",
                       "--max-horizon", "9")
    assert code == 0 and out.startswith("status: solved")
    code, _, err = rae("plan", DOMAINS / "containers_interleave.pl", "--backend", "asp",
                       "--max-horizon", "-1")
    assert code == 2 and "--max-horizon must be a whole number" in err


def test_cli_backends(rae):
    code, out, err = rae("plan", DOMAINS / "containers_interleave.pl", "--backend", "asp",
                         "--optimal", "--json")
    assert code == 0, err
    res = json.loads(out)
    assert res["status"] == "solved" and len(res["plan"]) == 7 and res["valid"]
    assert res["stats"]["engine"] == "asp"
    assert {"horizon", "ground_size", "grounding_seconds", "solving_seconds", "cost", "optimal"} \
        <= set(res["stats"]["asp"])
    code, out, err = rae("plan", DOMAINS / "containers_interleave.pl", "--backend", "portfolio")
    assert code == 0, err
    assert "portfolio: asp answered first" in out
    code, out, err = rae("instances", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                         "--backend", "asp")
    assert code == 0 and "m2_put_in_pile(r1,c1,p1,d1,p2,d2)" in out
    code, out, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                         "--backend", "nope")
    assert code == 2 and "unknown backend" in err
    code, out, err = rae("plan", DOMAINS / "containers_interleave.pl", "--backend", "asp",
                         "--horizon", "4")
    assert code == 13 and "depth_limit" in out


def test_the_portfolio_with_optimal_waits_for_a_proof():
    # SeRPE answers first but proves nothing: with --optimal the plan that
    # wins is the one clingo proved least costly; without, the first
    from actor.portfolio import plan_portfolio
    dom = load_domain(DOMAINS / "dispatch.pl")
    r = plan_portfolio(dom, optimal=True, time_limit=60)
    assert r.solved and r.valid and r.stats.engine == "asp"
    assert r.stats.asp["optimal"] and r.stats.asp["optimal_over"] == "all plans"
    assert r.stats.asp["portfolio"]["why"] == "answered with a plan proven optimal"
    r = plan_portfolio(dom, time_limit=60)
    assert r.solved and r.valid and r.stats.asp["portfolio"]["why"] == "answered first"


def test_classical_fallback_in_both_engines():
    """achieve(G) with no method for G: both engines plan for G with the
    action models, and the tree says so."""
    dom = load_domain(DOMAINS / "containers.pl")
    task = "achieve(top(p3)=c1)"
    for r in (dom.plan(task), plan_asp(dom, task, optimal=True)):
        assert r.solved and r.valid, r.validation_errors
        assert r.plan == ["load(r1,c1,nil,p1,d1)", "move(r1,d1,d2)", "unload(r1,c1,nil,p3,d2)"]
        assert r.tree.method == "classical" and r.tree.task == "achieve(top(p3)=c1)"
    # a classical plan that does not reach the goal is rejected
    bad = dom.validate(["load(r1,c1,nil,p1,d1)"],
                       [type(r.tree)(kind="method", task=task, method="classical",
                                     children=[r.tree.children[0]])], task)
    assert any("does not hold after its classical plan" in e for e in bad)


def test_classical_refinement_is_refused_where_a_method_applies():
    from actor.results import TreeNode
    dom = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_unknown.pl")
    task = "achieve(pos(c2)\\=unknown)"        # m_find_where applies
    tree = TreeNode(kind="method", task=task, method="classical", children=[])
    errs = dom.validate([], [tree], task)
    assert any("although a method applies" in e for e in errs)


def test_dead_end_heavy_choices_are_easy_for_asp_and_hard_for_dfs():
    dom = load_domain(DOMAINS / "dead_ends.pl")
    assert dom.plan(node_limit=20000).status is Status.NODE_LIMIT
    r = plan_asp(dom)
    assert r.solved and r.valid
    assert r.plan == [f"set_on(b{i})" for i in range(1, 17)]


def test_serpe_plans_its_classical_fallback_with_clingo():
    """SeRPE hands a goal that no method refines to clingo (through the
    bridge, from inside its search): a 9-action plan, beyond the 8 actions
    of the Prolog fallback; the Prolog fallback remains with classical="prolog"."""
    dom = load_domain(DOMAINS / "containers.pl")
    task = "achieve([top(p1)=c2, top(p2)=c1])"
    by_clingo = dom.plan(task, time_limit=60)
    assert by_clingo.solved and by_clingo.valid, by_clingo.validation_errors
    assert len(by_clingo.plan) == 9
    assert by_clingo.tree.method == "classical"
    assert dom.plan(task, classical="prolog", time_limit=60).status is Status.NO_PLAN
    # the same shortest plans where both find one
    for goal in ("achieve(top(p3)=c1)", "achieve([top(p1)=c3, top(p3)=c2])"):
        a, p = dom.plan(goal), dom.plan(goal, classical="prolog")
        assert a.valid and p.valid and len(a.plan) == len(p.plan)


def _classical_tree(goal, plan):
    from actor.results import TreeNode
    return TreeNode(kind="method", task=f"achieve({goal})", method="classical",
                    children=[TreeNode(kind="action", action=a) for a in plan])


PAINT = """type(item, [a, b]).
state_var(mark(item), [x, y, z], x).
state_var(done, boolean, f).
action(paint(I, J), [], [mark(I) := y, mark(J) := z]).
action(finish, [mark(a) = y], [done := t]).
"""
# a command with two action models: γ takes the first whose precondition holds
FLIP = """action(flip, [done = f], [done := t]).
action(flip, [done = t], [done := f]).
"""


def test_classical_fallback_by_flat_rules_agrees_with_the_control_graph(tmp_path):
    """The classical fallback's two encodings (logic/flat.pl's flat rules,
    SeRPE's default, and the control graph) give plans of the same length,
    or no plan, on seeded random goals; the flat rules' plans reach the goal
    (the validator replays them), and SeRPE's plans through either are as
    long."""
    import random

    from actor.asp import plan_classical

    rng = random.Random(11)
    cont = load_domain(DOMAINS / "containers.pl")
    lits = ([f"top(p{i})={c}" for i in (1, 2, 3) for c in ("c1", "c2", "c3", "nil")]
            + [f"pos(c{i})={c}" for i in (1, 2, 3) for c in ("c1", "c2", "c3", "nil")]
            + [f"loc(r1)=d{i}" for i in (1, 2, 3)])
    cases = [(cont, "[" + ", ".join(rng.sample(lits, rng.choice((1, 2)))) + "]") for _ in range(7)]
    blocks = load_domain(DOMAINS / "blocks.pl", DOMAINS / "blocks_sussman.pl")
    cases += [(blocks, "[pos(a)=b, pos(b)=c]"), (blocks, "[pos(c)=b]"), (blocks, "holding=a")]
    # two assignments to one state variable (paint(a, a)): the last wins
    paint = tmp_path / "paint.pl"
    paint.write_text(PAINT)
    painting = load_domain(paint)
    cases += [(painting, "mark(a)=z"), (painting, "[mark(a)=y, mark(b)=z]"), (painting, "done=t")]
    # effects that use what the precondition binds (pass(R, D) goes to the
    # room between_rooms/3 gives; move_to spends the distance dist/3 gives),
    # and integer state variables
    spring = load_domain(DOMAINS / "spring_door.pl", DOMAINS / "spring_door_go.pl")
    charge = load_domain(DOMAINS / "fetch_charge.pl", DOMAINS / "fetch_charge_go.pl")
    cases += [(spring, "[at(r1)=lab, at(r2)=lab]"), (spring, "battery(r1)=3"),
              (charge, "charge(r1)=2"), (charge, "view(r1,loc4)=t")]
    solved = 0
    for dom, goal in cases:
        # a horizon of the flat rules counts actions; one of the control
        # graph's counts the steps of the stack (the call, the actions, the
        # return): at the same horizon it reaches fewer actions
        f = plan_classical(dom, goal, encoding="flat", max_horizon=10)
        g = plan_classical(dom, goal, encoding="graph",
                           max_horizon=16 if f["status"] == "solved" else 10)
        assert f["status"] == g["status"], (goal, f, g)
        assert len(f["plan"]) == len(g["plan"]), (goal, f["plan"], g["plan"])
        if f["status"] == "solved":
            solved += 1
            assert dom.validate(f["plan"], [_classical_tree(goal, f["plan"])],
                                f"achieve({goal})") == [], goal
            a = dom.plan(f"achieve({goal})", time_limit=60)
            b = dom.plan(f"achieve({goal})", classical="graph", time_limit=60)
            assert a.valid and b.valid and len(a.plan) == len(b.plan) == len(f["plan"]), goal
    assert solved >= 13
    # a precondition outside the flat rules' fragment (member/2, opendoor's
    # turn): SeRPE plans the goal through the control graph
    door = load_domain(DOMAINS / "opendoor.pl")
    with pytest.raises(EngineError, match="does not cover"):
        plan_classical(door, "monitoring(r1)=d2", encoding="flat")
    r = door.plan("achieve(monitoring(r1)=d2)", time_limit=60)
    assert r.valid and r.plan == ["monitor_status(r1,d2)"]
    assert plan_classical(painting, "mark(a)=z")["plan"] == ["paint(a,a)"]
    # two models of one command: not the flat rules' (the control graph's)
    flip = tmp_path / "flip.pl"
    flip.write_text(PAINT + FLIP)
    flipping = load_domain(flip)
    with pytest.raises(EngineError, match="does not cover"):
        plan_classical(flipping, "done=t", encoding="flat")
    r = flipping.plan("achieve(done=t)")
    assert r.valid and r.plan == ["flip"]


def test_classical_fallback_gives_up_within_its_horizon():
    # c1 on c2 and c2 the top of p1 cannot both hold
    dom = load_domain(DOMAINS / "containers.pl")
    r = dom.plan("achieve([top(p1)=c2, top(p3)=c3, pos(c1)=c2])", time_limit=60)
    assert r.status is Status.NO_PLAN
    assert r.stats.seconds < 20


DEEP = """% the cheap plan is deep: one action under 13 levels of tasks, each of
% which marks its way back with a state assignment (a step, but no cost)
state_var(done, boolean, f).
state_var(mark, boolean, f).
action(a1, [], [done := t]).
action(a2, [], []).
action(a3, [], []).
action(b, [], [done := t]).
method(m_shallow, top, [], [a1, a2, a3]).
method(m_deep, top, [], [d1]).
""" + "".join(f"method(m_d{i}, d{i}, [], [d{i + 1}, mark := t]).\n" for i in range(1, 13)) + """
method(m_d13, d13, [], [b]).
task(top).
"""


def test_optimal_covers_every_plan_where_the_graph_bounds_the_steps(tmp_path):
    from actor.asp import ground, step_bound
    f = tmp_path / "deep.pl"
    f.write_text(DEEP)
    dom = load_domain(f)
    steps, levels = step_bound(ground(dom).facts)
    assert levels == 15 and steps >= 28     # the root frame and 14 methods deep
    # the first horizon with a plan holds only the shallow one (3 actions);
    # the cheap one needs a step per assignment on the way back up
    r = plan_asp(dom, optimal=True, slack=0)
    assert r.solved and r.valid and r.plan == ["b"]
    assert r.stats.asp["optimal"] and r.stats.asp["optimal_over"] == "all plans"
    assert r.stats.asp["step_bound"] == steps
    first = plan_asp(dom)                          # not optimal: the first plan found
    assert first.plan == ["a1", "a2", "a3"]


def test_optimal_in_a_recursive_domain_says_how_far_it_looked():
    from actor.asp import ground, step_bound
    dom = load_domain(DOMAINS / "containers_interleave.pl")
    assert step_bound(ground(dom).facts) is None   # navigate/2 calls itself
    r = plan_asp(dom, optimal=True)
    assert r.stats.asp["step_bound"] is None
    assert r.stats.asp["optimal_over"] == f"plans of at most {r.stats.asp['horizon'] + 6} steps"


@pytest.mark.parametrize("name", ["dispatch.pl", "dead_ends.pl"])
def test_the_step_bound_is_never_below_a_plan(name):
    from actor.asp import ground, step_bound
    dom = load_domain(DOMAINS / name)
    steps, _ = step_bound(ground(dom).facts)
    r = plan_asp(dom, optimal=True)
    assert r.solved and r.stats.asp["horizon"] <= steps
    assert r.stats.asp["optimal_over"] == "all plans"


DONE_ALREADY = """% tasks already done on the way to one command: each costs no step
state_var(lit, boolean, t).
state_var(moved, boolean, f).
action(go, [], [moved := t]).
method(m_top, top, [], [first, achieve(lit = t), second, go, third]).
method(m_first, first, [], []).
method(m_second_done, second, [lit = t], []).
method(m_second, second, [lit = f], [go]).
method(m_third, third, [], [inner]).
method(m_inner, inner, [moved = t], []).
task(top).
"""


def test_calls_that_return_at_once_take_no_step_and_keep_their_order(tmp_path):
    f = tmp_path / "done.pl"
    f.write_text(DONE_ALREADY)
    r = plan_asp(load_domain(f))
    assert r.solved and r.valid, r.validation_errors
    assert r.plan == ["go"]
    # two steps: first, the goal, second and go; then third, whose inner
    # task is done once go has run (a step a call would be five)
    assert r.stats.asp["horizon"] == 2
    kids = r.trees[0].children
    assert [k.kind for k in kids] == ["method", "reached", "method", "action", "method"]
    assert [k.method for k in kids if k.kind == "method"] == ["m_first", "m_second_done", "m_third"]
    assert [k.method for k in kids[4].children] == ["m_inner"]
