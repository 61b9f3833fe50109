"""Rae on the simulated platform: the scenarios of the notes, and faults."""
import json

import pytest

from actor import load_domain
from actor.rae import Rae, TaskStatus
from conftest import DOMAINS


def kinds(trace, *wanted):
    return [(e["kind"], e.get("task") or e.get("command")) for e in trace if e["kind"] in wanted]


def run(domain, problem=None, seed=0, **kw):
    dom = load_domain(DOMAINS / domain, DOMAINS / problem if problem else None)
    return Rae(dom, seed=seed, **kw).run()


def test_fetch_with_sensor_failure_follows_the_slides():
    r = run("fetch.pl", "fetch_sensor_fails.pl")
    steps = kinds(r.trace, "method_chosen", "command_triggered", "command_failed", "retry",
                  "failed_to_accomplish")
    assert steps == [
        ("method_chosen", "fetch(r1,c2)"), ("method_chosen", "search(r1,c2)"),
        ("command_triggered", "move_to(r1,loc0)"), ("command_triggered", "perceive(r1,loc0)"),
        ("command_failed", "perceive(r1,loc0)"),
        ("retry", "search(r1,c2)"), ("retry", "fetch(r1,c2)"),
        ("failed_to_accomplish", "fetch(r1,c2)")]
    retries = [e for e in r.trace if e["kind"] == "retry"]
    assert retries[0]["failed"] == "m_search(r1,c2)" and retries[0]["candidates"] == []
    assert retries[1]["failed"] == "m_fetch(r1,c2)" and retries[1]["candidates"] == []
    assert r.tasks[0].status is TaskStatus.FAILED
    assert r.tasks[0].message == "failed to accomplish fetch(r1,c2)"


def test_a_second_search_method_succeeds_on_retry():
    r = run("fetch_two_searches.pl", "fetch_sensor_fails.pl")
    retry = next(e for e in r.trace if e["kind"] == "retry")
    assert retry["task"] == "search(r1,c2)" and retry["candidates"] == ["m_search_camera(r1,c2)"]
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    assert r.tasks[0].retries == 1


def test_retry_recomputes_instances_in_the_current_state(tmp_path):
    """The candidates of a Retry come from the state after the failure, not
    from the state when the task started."""
    f = tmp_path / "d.pl"
    f.write_text("""
type(robot, [r1]).
state_var(mode(robot), [a, b, c], a).
action(try(R), [], []).
action(switch(R, M), [], [mode(R) := M]).
fails_if(try(_), true).
method(m_first(R), job(R), [mode(R) = a], [switch(R, c), try(R)]).
method(m_when_b(R), job(R), [mode(R) = b], [switch(R, a)]).
method(m_when_c(R), job(R), [mode(R) = c], [switch(R, a)]).
task(job(r1)).
""")
    r = Rae(load_domain(f)).run()
    retry = next(e for e in r.trace if e["kind"] == "retry")
    assert retry["candidates"] == ["m_when_c(r1)"]   # not m_when_b: mode is c now
    assert r.tasks[0].status is TaskStatus.SUCCEEDED


def test_emergency_gets_its_own_stack_and_preempts_the_fetch():
    r = run("fetch_goals.pl", "fetch_emergency.pl")
    fetch, emergency = r.tasks
    arrived = next(e for e in r.trace if e["kind"] == "event_arrived")
    fetch_stack = next(e["stack"] for e in r.trace if e["kind"] == "task_arrived")
    assert arrived["stack"] != fetch_stack
    assert arrived["priority"] == 10
    assert any(e["kind"] == "suspended" and e["stack"] == fetch_stack for e in r.trace)
    # the two stacks never drive the robot at once: while the emergency holds
    # r1, the fetch stack triggers no command
    start = next(i for i, e in enumerate(r.trace) if e["kind"] == "preempted")
    end = next(i for i, e in enumerate(r.trace) if e["kind"] == "released" and
               e["stack"] == arrived["stack"])
    assert all(e["stack"] != fetch_stack for e in r.trace[start:end]
               if e["kind"] == "command_triggered")
    # and nothing of the fetch was running when the emergency took the robot
    running = set()
    for e in r.trace[:start]:
        if e["kind"] == "command_triggered":
            running.add(e["command"])
        elif e["kind"] in ("command_finished", "command_failed"):
            running.discard(e["command"])
    assert not running
    assert emergency.status is TaskStatus.SUCCEEDED
    assert fetch.status is TaskStatus.SUCCEEDED    # resumed; recovered by Retry


def test_find_where_stops_early(tmp_path):
    p = tmp_path / "p.pl"
    p.write_text("init(loc(r1), loc0). init(load(r1), nil). init(pos(c2), unknown).\n"
                 "init(pos(c1), loc2). init(pos(c3), loc2). world(pos(c2), loc1).\n")
    dom = load_domain(DOMAINS / "fetch_goals.pl", p)
    rae = Rae(dom, problem_inputs=False)
    rae.push("achieve(pos(c2)\\=unknown)")
    r = rae.run()
    perceived = [e["command"] for e in r.trace if e["kind"] == "command_triggered"
                 and e["command"].startswith("perceive")]
    assert perceived == ["perceive(r1,loc0)", "perceive(r1,loc1)"]   # not loc2, loc3
    assert any(e["kind"] == "goal_reached" for e in r.trace)
    assert r.tasks[0].status is TaskStatus.SUCCEEDED


def test_find_where_fails_and_retries_when_the_body_ends_without_the_goal(tmp_path):
    d = tmp_path / "d.pl"
    d.write_text(f"include('{DOMAINS / 'fetch_goals.pl'}').\n"
                 "action(ask_operator(C), [], []).\n"
                 "sense(ask_operator(C), pos(C), true).\n"
                 "method(m_ask(C), achieve(pos(C) \\= unknown), [], [ask_operator(C)]).\n")
    p = tmp_path / "p.pl"
    p.write_text("init(loc(r1), loc0). init(load(r1), nil). init(pos(c2), unknown).\n"
                 "init(pos(c1), loc2). init(pos(c3), loc2). world(pos(c2), r1).\n")
    rae = Rae(load_domain(d, p), problem_inputs=False)
    rae.push("achieve(pos(c2)\\=unknown)")
    r = rae.run()
    assert ("goal_not_reached", "achieve(pos(c2)\\=unknown)") in kinds(r.trace, "goal_not_reached")
    retry = next(e for e in r.trace if e["kind"] == "retry")
    assert retry["failed"] == "m_find_where(r1,c2)" and retry["candidates"] == ["m_ask(c2)"]
    assert r.tasks[0].status is TaskStatus.SUCCEEDED


CONC = """
type(robot, [r1, r2]).
type(location, [a, b, c]).
state_var(loc(robot), location).
state_var(has(robot), boolean, f).
action(go(R, L), [], [loc(R) := L]).
action(grab(R), [loc(R) = c], [has(R) := t]).
duration(go(_, _), 2).
method(m_both, both, [], [concurrent([[go(r1, b)], [go(r2, c), grab(r2)]]), done_both]).
method(m_done, done_both, [], []).
method(m_bad, bad, [], [concurrent([[go(r1, b), go(r1, c)], [grab(r2)]])]).
method(m_bad_fallback, bad, [], [go(r2, c), grab(r2)]).
init(loc(r1), a). init(loc(r2), a).
"""


def test_concurrent_branches_run_side_by_side(tmp_path):
    f = tmp_path / "c.pl"
    f.write_text(CONC + "task(both).\n")
    r = Rae(load_domain(f)).run()
    triggered = [(e["t"], e["command"]) for e in r.trace if e["kind"] == "command_triggered"]
    assert (triggered[0][0], triggered[1][0]) == (triggered[0][0], triggered[0][0])
    assert {c for _, c in triggered[:2]} == {"go(r1,b)", "go(r2,c)"}
    assert r.tasks[0].status is TaskStatus.SUCCEEDED


def test_a_failing_branch_stops_its_sibling_and_retries(tmp_path):
    f = tmp_path / "c.pl"
    f.write_text(CONC + "task(bad).\n")
    r = Rae(load_domain(f)).run()
    ks = [e["kind"] for e in r.trace]
    assert "branch_failed" in ks and "stack_stopped" in ks
    retry = next(e for e in r.trace if e["kind"] == "retry")
    assert retry["failed"] == "m_bad" and retry["candidates"] == ["m_bad_fallback"]
    # the stopped sibling's second move was never triggered
    assert "go(r1,c)" not in [e.get("command") for e in r.trace]
    assert r.tasks[0].status is TaskStatus.SUCCEEDED


def test_opendoor_chooses_by_kind_and_retries_a_failing_unlatch():
    for door, method in [("d1", "m1_unlatch"), ("d2", "m2_unlatch"), ("d3", "m3_unlatch")]:
        dom = load_domain(DOMAINS / "opendoor.pl")
        rae = Rae(dom, problem_inputs=False)
        rae.push(f"opendoor(r1,{door})")
        r = rae.run()
        chosen = [e["method"] for e in r.trace if e["kind"] == "method_chosen"
                  and e["task"].startswith("unlatch")]
        assert chosen[0].startswith(method + "(")
        assert r.tasks[0].status is TaskStatus.SUCCEEDED
    r = run("opendoor.pl", "opendoor_stuck.pl")
    retry = next(e for e in r.trace if e["kind"] == "retry")
    assert retry["task"] == "unlatch(r1,d1)" and retry["candidates"] == ["m4_unlatch(r1,d1)"]
    assert r.tasks[0].status is TaskStatus.SUCCEEDED


def test_500_tasks_over_time_none_lost(tmp_path):
    from actor.generate import deliveries_problem
    p = tmp_path / "d500.pl"
    p.write_text(deliveries_problem(500, seed=3))
    r = Rae(load_domain(p), seed=3).run()
    assert len(r.tasks) == 500
    assert all(t.status in (TaskStatus.SUCCEEDED, TaskStatus.FAILED) for t in r.tasks)
    assert all(t.ended is not None for t in r.tasks)
    assert sum(t.status is TaskStatus.SUCCEEDED for t in r.tasks) > 450
    assert r.retries > 0       # 5% of grasps fail; Retry picks another robot


def test_same_seed_same_trace(tmp_path):
    from actor.generate import deliveries_problem
    p = tmp_path / "d.pl"
    p.write_text(deliveries_problem(60, seed=1))
    dom = load_domain(p)
    a = Rae(dom, seed=5).run().trace
    b = Rae(dom, seed=5).run().trace
    c = Rae(dom, seed=6).run().trace
    assert a == b and a != c


def test_a_fault_in_one_stack_fails_only_its_task(tmp_path):
    f = tmp_path / "f.pl"
    f.write_text("""
type(robot, [r1, r2]).
state_var(n(robot), integer, 0).
action(tick(R), [], [n(R) := n(R) + 1]).
broken(X) :- X is foo + 1.
method(m_ok(R), ok(R), [], [tick(R), tick(R), tick(R)]).
method(m_boom(R), boom(R), [], [tick(R), if(broken(R), [tick(R)])]).
task(boom(r1)).
task(ok(r2)).
""")
    r = Rae(load_domain(f)).run()
    boom, ok = r.tasks
    assert boom.status is TaskStatus.FAILED and "error" in boom.message
    assert ok.status is TaskStatus.SUCCEEDED and ok.commands == 3


def test_task_without_method_is_not_addressed(tmp_path):
    p = tmp_path / "p.pl"
    p.write_text("init(loc(r1), loc0). init(load(r1), nil). init(pos(c1), loc1).\n"
                 "init(pos(c2), loc1). init(pos(c3), loc1).\n")
    rae = Rae(load_domain(DOMAINS / "fetch.pl", p), problem_inputs=False)
    rae.push("search(r1,c1)")      # pos(c1) is known: m_search is not applicable
    r = rae.run()
    assert r.tasks[0].status is TaskStatus.NOT_ADDRESSED
    assert ("failed_to_address", "search(r1,c1)") in kinds(r.trace, "failed_to_address")


def test_malformed_task_is_an_error():
    from actor import RaeError
    rae = Rae(load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_known.pl"), problem_inputs=False)
    with pytest.raises(RaeError, match="bad task"):
        rae.push("fetch(r1,")


def test_suspend_and_resume(tmp_path):
    f = tmp_path / "s.pl"
    f.write_text("type(robot, [r1]).\nstate_var(n(robot), integer, 0).\n"
                 "action(tick(R), [], [n(R) := n(R) + 1]).\n"
                 "method(m(R), count(R), [], [tick(R), tick(R), tick(R)]).\ntask(count(r1)).\n")
    rae = Rae(load_domain(f))
    rae.step()
    sid = rae.agenda[0].id
    rae.suspend(sid)
    before = rae.commands
    for _ in range(5):
        rae.step()
    assert rae.commands == before
    rae.resume(sid)
    r = rae.run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED and r.commands == 3


def test_act_cli_json_and_trace(rae, tmp_path):
    t = tmp_path / "run.jsonl"
    code, out, err = rae("act", DOMAINS / "fetch.pl", DOMAINS / "fetch_unknown.pl", "--seed", "7",
                         "--trace", t, "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["success_ratio"] == 1.0 and d["tasks"][0]["status"] == "succeeded"
    lines = [json.loads(l) for l in t.read_text().splitlines()]
    assert lines[0]["kind"] == "task_arrived" and lines[-1]["kind"] == "task_succeeded"
    assert {"t", "stack", "kind"} <= set(lines[0])


def test_act_cli_batch(rae):
    code, out, err = rae("act", DOMAINS / "fetch.pl", DOMAINS / "fetch_sensor_fails.pl",
                         "--runs", "5", "--seed", "1")
    assert code == 0, err
    assert "5 runs" in out and "success ratio      0.000" in out


def test_planning_and_simulating_from_the_current_belief():
    """The primitives of acting with planning: SeRPE from ξ, and Simulate."""
    from actor.rae import ActingSession
    dom = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_known.pl")
    s = ActingSession(dom)
    r = s.plan("fetch(r1,c2)")
    assert r.solved and r.plan == dom.plan("fetch(r1,c2)").plan == ["move_to(r1,loc3)", "take(r1,c2,loc3)"]
    assert s.simulate(r.plan) == (True, None, None)
    s.observe([("loc(r1)", "loc3")])
    assert s.plan("fetch(r1,c2)").plan == ["take(r1,c2,loc3)"]       # from what is believed now
    s.observe([("pos(c2)", "loc1")])
    assert s.simulate(r.plan) == (False, 2, "take(r1,c2,loc3)")
    assert s.state()["pos(c2)"] == "loc1"                              # planning left ξ alone
    s.free()


RIVER = """
type(robot, [r1]).
type(place, [home, bridge, dock, far]).
state_var(at(robot), place).
state_var(bridge_open, boolean, f).
action(go(R, P), [], [at(R) := P]).
action(cross_bridge(R), [at(R) = bridge, bridge_open = t], [at(R) := far]).
action(take_ferry(R), [at(R) = dock], [at(R) := far]).
method(m_bridge(R), cross(R), [], [go(R, bridge), cross_bridge(R)]).
method(m_ferry(R), cross(R), [], [go(R, dock), take_ferry(R)]).
init(at(r1), home).
task(cross(r1)).
"""


def test_reap_chooses_the_candidate_that_planning_says_can_finish(tmp_path):
    from actor.reap import PlanningChooser
    f = tmp_path / "river.pl"
    f.write_text(RIVER)
    dom = load_domain(f)
    plain = Rae(dom).run()
    assert plain.tasks[0].status is TaskStatus.SUCCEEDED and plain.tasks[0].retries == 1
    chooser = PlanningChooser()
    reap = Rae(dom, chooser=chooser).run()
    t = reap.tasks[0]
    assert t.status is TaskStatus.SUCCEEDED and t.retries == 0
    assert t.commands < plain.tasks[0].commands
    chose = next(e for e in reap.trace if e["kind"] == "planner_chose")
    assert chose["method"] == "m_ferry(r1)"
    assert reap.planning_seconds > 0 and chooser.calls == 2


def test_act_with_nothing_to_act_on_says_so(rae, tmp_path):
    code, out, err = rae("act", DOMAINS / "containers.pl")
    assert code == 20 and "nothing to act on" in err and out == "", (code, out, err)
    code, _, err = rae("act", DOMAINS / "fetch.pl", DOMAINS / "fetch_unknown.pl", "--max-ticks", "0")
    assert code == 2 and "--max-ticks must be at least 1" in err
    code, _, err = rae("act", DOMAINS / "fetch.pl", DOMAINS / "fetch_unknown.pl",
                       "--trace", tmp_path / "no" / "t.jsonl")
    assert code == 2 and "cannot write the trace file" in err


def test_act_cli_reap_mode(rae, tmp_path):
    f = tmp_path / "river.pl"
    f.write_text(RIVER)
    code, out, err = rae("act", f, "--mode", "reap", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["retries"] == 0 and d["planning_seconds"] > 0
    code, _, err = rae("act", f, "--mode", "magic")
    assert code == 2 and "unknown mode" in err


def test_a_command_given_as_a_task_is_run_by_its_element(tmp_path):
    # as an HDDL initial task network may hold one; SeRPE plans it as it is
    f = tmp_path / "cmd.pl"
    f.write_text("""
type(robot, [r1]).
state_var(n(robot), integer, 0).
action(tick(R), [], [n(R) := n(R) + 1]).
action(jam(R), [], []).
failure_probability(jam(_), 1).
task(tick(r1)).
task(jam(r1)).
""")
    dom = load_domain(f)
    assert dom.plan().plan == ["tick(r1)", "jam(r1)"]
    r = Rae(dom).run()
    tick, jam = r.tasks
    assert tick.status is TaskStatus.SUCCEEDED and tick.commands == 1
    assert jam.status is TaskStatus.FAILED and "failed to accomplish jam(r1)" in jam.message
    assert ("command_task", "tick(r1)") in kinds(r.trace, "command_task")
