"""Acting with planning: Refine-Lookahead and Refine-Lazy-Lookahead."""
import json

import pytest

from actor import load_domain
from actor.lookahead import LookaheadActor
from actor.rae import TaskStatus
from conftest import DOMAINS

RIVER = """
type(robot, [r1]).
type(place, [home, bridge, dock, far]).
state_var(at(robot), place).
state_var(bridge_open, boolean, f).
action(go(R, P), [], [at(R) := P]).
action(cross_bridge(R), [at(R) = bridge, bridge_open = t], [at(R) := far]).
action(take_ferry(R), [at(R) = dock], [at(R) := far]).
% written to work from any state, as lookahead needs (the notes' caveat)
method(m_bridge(R), cross(R), [], [if(at(R) \\= bridge, [go(R, bridge)]), cross_bridge(R)]).
method(m_ferry(R), cross(R), [], [if(at(R) \\= dock, [go(R, dock)]), take_ferry(R)]).
duration(go(_, _), 2).
exogenous(1, bridge_open, f).          % the bridge closes while the robot walks to it
init(at(r1), home).
init(bridge_open, t).
task(cross(r1)).
"""


def river(tmp_path):
    f = tmp_path / "river.pl"
    f.write_text(RIVER)
    return load_domain(f)


def test_lazy_replans_exactly_when_simulate_fails(tmp_path):
    r = LookaheadActor(river(tmp_path), "lazy").run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    kinds = [e["kind"] for e in r.trace]
    assert kinds.count("plan") == 2
    replans = [e for e in r.trace if e["kind"] == "replan"]
    assert len(replans) == 1 and replans[0]["reason"] == "simulate"
    assert replans[0]["action"] == "cross_bridge(r1)"
    # the replan comes right after the exogenous change was observed and the
    # walk to the bridge ended, before any other command
    i = kinds.index("replan")
    assert kinds[i - 1] == "command_finished" and "exogenous" in kinds[:i]
    assert [e["command"] for e in r.trace if e["kind"] == "command_triggered"] == \
        ["go(r1,bridge)", "go(r1,dock)", "take_ferry(r1)"]


def test_lookahead_plans_before_every_action(tmp_path):
    r = LookaheadActor(river(tmp_path), "lookahead").run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    kinds = [e["kind"] for e in r.trace]
    assert kinds.count("plan") == kinds.count("command_triggered") == 3
    assert "replan" not in kinds


def test_horizon_gives_partial_plans():
    dom = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_known.pl")
    r = LookaheadActor(dom, "lazy", horizon=1).run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    plans = [e for e in r.trace if e["kind"] == "plan"]
    assert [(p["status"], p["plan"]) for p in plans] == [
        ("horizon", ["move_to(r1,loc3)"]), ("solved", ["take(r1,c2,loc3)"])]


def test_no_plan_from_the_observed_state_fails_the_task():
    r = LookaheadActor(load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_sensor_broken.pl"),
                       "lazy").run()
    assert r.tasks[0].status is TaskStatus.FAILED and "no plan" in r.tasks[0].message


def test_act_cli_modes(rae, tmp_path):
    f = tmp_path / "river.pl"
    f.write_text(RIVER)
    for mode in ("lookahead", "lazy"):
        code, out, err = rae("act", f, "--mode", mode, "--json")
        assert code == 0, err
        assert json.loads(out)["tasks"][0]["status"] == "succeeded"


def test_concurrent_plans_in_another_process_and_acts_meanwhile():
    import os
    from actor.concurrent import ConcurrentLookaheadActor
    dom = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_known.pl")
    actor = ConcurrentLookaheadActor(dom)
    r = actor.run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    assert actor.planner_pid and actor.planner_pid != os.getpid()
    started = next(e for e in r.trace if e["kind"] == "planner_started")
    assert started["pid"] == actor.planner_pid
    # a command was triggered while a plan request was still outstanding:
    # the actor did not wait for the planner
    outstanding, acted_meanwhile = set(), False
    for e in r.trace:
        if e["kind"] == "plan_requested":
            outstanding.add(e["version"])
        elif e["kind"] == "plan_received":
            outstanding.discard(e["version"])
        elif e["kind"] == "command_triggered" and outstanding:
            acted_meanwhile = True
    assert acted_meanwhile
    assert [e["command"] for e in r.trace if e["kind"] == "command_triggered"] == \
        ["move_to(r1,loc3)", "take(r1,c2,loc3)"]


def test_concurrent_replans_when_the_world_changes(tmp_path):
    """The concurrent actor's clock runs while it waits for the planner (a
    tick per 10 ms), so the river's times are stretched a hundredfold
    here: the bridge still closes while the robot walks to it when the
    first plan takes up to a second, not 10 ms (which a busy machine
    exceeded; at ten times, 100 ms, it failed once in a full run)."""
    from actor.concurrent import ConcurrentLookaheadActor
    f = tmp_path / "river.pl"
    f.write_text(RIVER.replace("duration(go(_, _), 2).", "duration(go(_, _), 200).")
                 .replace("exogenous(1, bridge_open, f).", "exogenous(100, bridge_open, f)."))
    r = ConcurrentLookaheadActor(load_domain(f)).run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    assert any(e["kind"] == "replan" and e["reason"] == "simulate" for e in r.trace), r.trace
    assert [e["command"] for e in r.trace if e["kind"] == "command_triggered"][-1] == "take_ferry(r1)"


def test_a_seeded_experiment_gives_the_same_table_twice(tmp_path):
    from actor.experiment import run_experiment, table, write_outputs
    args = (DOMAINS / "spring_door.pl", [DOMAINS / "spring_door_go.pl"], ["rae", "reap", "lazy"], 5, 1)
    rows1, s1 = run_experiment(*args)
    rows2, s2 = run_experiment(*args)
    strip = lambda s: [{k: v for k, v in x.items() if not k.startswith("planning")} for x in s]
    assert strip(s1) == strip(s2) and table(s1).splitlines()[0] == table(s2).splitlines()[0]
    paths = write_outputs(tmp_path / "out", rows1, s1)
    assert {p.name for p in paths} == {"results.csv", "summary.csv", "experiment.png", "experiment.svg"}
    assert (tmp_path / "out" / "experiment.svg").read_text().lstrip().startswith("<?xml")


def test_planning_modes_spend_fewer_retries_on_the_spring_door():
    from actor.experiment import run_experiment
    _, s = run_experiment(DOMAINS / "spring_door.pl", [DOMAINS / "spring_door_go.pl"],
                          ["rae", "lazy"], 20, 1)
    rae, lazy = s
    assert lazy["retries"] < rae["retries"] and lazy["success"] >= rae["success"]


# ------------------------------------------------ fetch under uncertainty

def fetch_charge():
    return load_domain(DOMAINS / "fetch_charge.pl", DOMAINS / "fetch_charge_go.pl")


def test_world_choice_draws_the_true_world_per_seed():
    from actor.platform import SimulatedPlatform
    from actor.rae import ActingSession
    dom = fetch_charge()
    seen = set()
    for seed in range(12):
        s = ActingSession(dom)
        s._bridge.run_in_engine(lambda: SimulatedPlatform(s, seed))
        world, xi = s.state("world"), s.state("xi")
        assert xi["pos(c1)"] == "unknown"           # the actor does not know it
        seen.add(world["pos(c1)"])
        s.free()
    assert seen == {"loc1", "loc2", "loc3", "loc4"}


def test_the_planner_assumes_declared_outcomes_and_simulate_accepts_them():
    from actor.rae import ActingSession
    dom = fetch_charge()
    # without outcomes (the validated planner of `rae plan`), searching cannot
    # be planned: the model of perceive does not say what will be seen
    assert dom.plan("fetch(r1,c1)").status.value == "no_plan"
    s = ActingSession(dom)
    r = s._bridge.run_in_engine(lambda: s.plan("fetch(r1,c1)"))
    assert r.plan == ["move_to(r1,loc1)", "perceive(r1,loc1)", "take(r1,c1,loc1)",
                      "move_to(r1,base)", "put(r1,c1,base)"]
    ok = s._bridge.run_in_engine(lambda: s.simulate(r.plan))
    assert ok == (True, None, None)
    # at loc1, before perceiving, the rest still works (c1 may be here) ...
    s._bridge.run_in_engine(lambda: s.observe([("loc(r1)", "loc1"), ("charge(r1)", "4")]))
    assert s._bridge.run_in_engine(lambda: s.simulate(r.plan[1:]))[0] is True
    # ... once the actor has seen c1 elsewhere, it fails at take
    s._bridge.run_in_engine(lambda: s.observe([("view(r1,loc1)", "t"), ("pos(c1)", "loc3")]))
    assert s._bridge.run_in_engine(lambda: s.simulate(r.plan[1:])) == \
        (False, 2, "take(r1,c1,loc1)")
    s.free()


def test_reap_plans_the_rest_of_the_stack_and_rejects_doomed_candidates():
    """From loc2 with 3 units left, no search can still bring c1 home: REAP
    refuses them all and Retry reaches fetch, which recharges first."""
    from actor.rae import Rae
    from actor.reap import PlanningChooser
    r = Rae(fetch_charge(), seed=19, chooser=PlanningChooser()).run()
    kinds = [e["kind"] for e in r.trace]
    assert "planner_rejected" in kinds
    chosen = [e["method"] for e in r.trace if e["kind"] == "planner_chose"
              and e["task"] == "fetch(r1,c1)"]
    assert chosen == ["m_fetch_now(r1,c1)", "m_fetch_charged(r1,c1)"]
    first_recharge = [e["t"] for e in r.trace if e["kind"] == "command_triggered"
                      and e["command"] == "recharge(r1)"]
    assert first_recharge and all(e["command"] != "move_to(r1,loc3)" for e in r.trace
                                  if e["kind"] == "command_triggered" and e["t"] < first_recharge[0])


def test_planning_modes_beat_rae_on_fetch_under_uncertainty():
    from actor.experiment import run_experiment
    _, s = run_experiment(DOMAINS / "fetch_charge.pl", [DOMAINS / "fetch_charge_go.pl"],
                          ["rae", "reap", "lazy"], 30, 1)
    rae, reap, lazy = s
    assert rae["success"] < 0.8
    for planned in (reap, lazy):
        assert planned["success"] > rae["success"] + 0.2
        assert planned["retries"] < rae["retries"]


# ------------------------------------------------------- recovery methods

def road_trip():
    return load_domain(DOMAINS / "road_trip.pl", DOMAINS / "road_trip_nail.pl")


def _commands(r):
    return [e["command"] for e in r.trace if e["kind"] == "command_triggered"]


def test_rae_uses_a_recovery_method_then_refines_the_task_again():
    from actor.rae import Rae
    r = Rae(road_trip()).run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    kinds = [e["kind"] for e in r.trace]
    i = kinds.index("recovery")
    assert kinds[i - 1] == "no_candidates" and "recovered" in kinds[i:]
    cmds = _commands(r)
    assert cmds[1] == "change_tire(car1)" and cmds[-1] == "drive(car1,c,d)"


def test_lookahead_modes_plan_and_perform_the_recovery():
    from actor.concurrent import ConcurrentLookaheadActor
    for actor in (LookaheadActor(road_trip(), "lookahead"), LookaheadActor(road_trip(), "lazy"),
                  ConcurrentLookaheadActor(road_trip())):
        r = actor.run()
        assert r.tasks[0].status is TaskStatus.SUCCEEDED, actor
        assert "change_tire(car1)" in _commands(r)
        assert any(e["kind"] == "recovery" for e in r.trace)


def test_without_a_recovery_method_the_failure_is_reported(tmp_path):
    text = (DOMAINS / "road_trip.pl").read_text()
    start = text.index("method(m_fix_flat")
    f = tmp_path / "no_fix.pl"
    f.write_text(text[:start] + text[text.index("duration(drive"):])
    dom = load_domain(f, DOMAINS / "road_trip_nail.pl")
    from actor.rae import Rae
    r = Rae(dom).run()
    assert r.tasks[0].status is TaskStatus.FAILED
    assert "failed to accomplish travel(car1,d)" in r.tasks[0].message
    r = LookaheadActor(dom, "lookahead").run()
    assert r.tasks[0].status is TaskStatus.FAILED
    assert "no recovery method applies" in r.tasks[0].message


def test_a_task_sequence_can_be_planned(rae):
    code, out, err = rae("plan", DOMAINS / "road_trip.pl", DOMAINS / "road_trip_nail.pl",
                         "--task", "travel(car1,b), travel(car1,d)", "--json")
    assert code == 0, err
    res = json.loads(out)
    assert res["status"] == "solved" and len(res["trees"]) == 2
    assert res["plan"] == ["drive(car1,a,b)", "drive(car1,b,c)", "drive(car1,c,d)"]


# ------------------------------------------------------------------ UPOM

def test_rollouts_estimate_the_chance_of_each_candidate():
    from actor.rae import Rae
    from actor.upom import RolloutChooser
    ch = RolloutChooser(rollouts=10, seed=1)
    r = Rae(fetch_charge(), seed=1, chooser=ch).run()
    assert r.tasks[0].status is TaskStatus.SUCCEEDED
    first = next(e for e in r.trace if e["kind"] == "rollouts_chose")
    est = first["estimates"]
    # with half a battery and c1 anywhere, setting off at once fails often;
    # charging first almost never does
    assert first["task"] == "fetch(r1,c1)" and first["method"] == "m_fetch_charged(r1,c1)"
    assert est["m_fetch_charged(r1,c1)"] > est["m_fetch_now(r1,c1)"]
    assert ch.simulated >= 20 and r.planning_seconds > 0


def test_rollouts_leave_the_actor_untouched():
    """A rollout acts in its own session: ξ, the world and the trace of the
    real run are not changed by simulating."""
    from actor.rae import Rae
    from actor.upom import RolloutChooser
    plain = Rae(fetch_charge(), seed=4).run()
    rolled = Rae(fetch_charge(), seed=4, chooser=RolloutChooser(rollouts=3, seed=4)).run()
    # the true world is the same: c1 is found where the seed put it
    where = lambda r: [e for e in r.trace if e["kind"] == "command_finished"
                       and ["pos(c1)", "r1"] in e["observations"]]
    assert where(plain) and where(rolled)
    assert [c for c in _commands(rolled) if c.startswith("take")] == \
        [c for c in _commands(plain) if c.startswith("take")]


def test_upom_mode_from_the_cli(rae):
    code, out, err = rae("act", DOMAINS / "fetch_charge.pl", DOMAINS / "fetch_charge_go.pl",
                         "--mode", "upom", "--rollouts", "5", "--seed", "2", "-q")
    assert code == 0, err
    assert "succeeded" in out
    code, out, err = rae("act", DOMAINS / "fetch_charge.pl", DOMAINS / "fetch_charge_go.pl",
                         "--mode", "upom", "--rollouts", "0", "-q")
    assert code == 2 and "rollouts" in err


def test_a_failed_command_changes_the_world_by_its_failure_effect():
    """Pushing through the spring door alone fails; the door springs shut and
    the battery is used, and the actor observes both."""
    from actor.rae import Rae
    dom = load_domain(DOMAINS / "spring_door.pl", DOMAINS / "spring_door_go.pl")
    failed = None
    for seed in range(10):         # a run where opening the door alone worked
        r = Rae(dom, seed=seed).run()
        failed = next((e for e in r.trace if e["kind"] == "command_failed"
                       and e["command"] == "pass(r1,d1)"), None)
        if failed:
            break
    assert failed["reason"] == "fails_if"
    assert ["door_open(d1)", "f"] in failed["observations"]
    assert ["battery(r1)", "3"] in failed["observations"]      # 5 - open - failed pass


# The notes' examples. The open-door methods are Rae's operational model:
# they are not written to be planned again from the middle (monitor_status
# and grasp cannot run twice), which is the notes' caveat on lookahead, so
# the modes that replan from the observed state are not run on them.
NOTES_EXAMPLES = [("fetch.pl", "fetch_known.pl", None, True),
                  ("fetch.pl", "fetch_unknown.pl", None, True),
                  ("containers.pl", None, "put_in_pile(c1,p2)", True),
                  ("containers.pl", None, "put_in_pile(c3,p1)", True),
                  ("opendoor.pl", None, "opendoor(r1,d1)", False),
                  ("opendoor.pl", None, "opendoor(r1,d2)", False),
                  ("opendoor.pl", None, "opendoor(r1,d3)", False)]


@pytest.mark.parametrize("mode", ["rae", "reap", "lookahead", "lazy", "concurrent", "upom"])
def test_every_mode_acts_out_the_notes_examples(mode, tmp_path):
    from actor.experiment import make_actor
    for domain, problem, task, replannable in NOTES_EXAMPLES:
        if not replannable and mode in ("lookahead", "lazy", "concurrent"):
            continue
        if task:
            problem_file = tmp_path / "task.pl"
            problem_file.write_text(f"task({task}).\n")
        else:
            problem_file = DOMAINS / problem
        dom = load_domain(DOMAINS / domain, problem_file)
        r = make_actor(dom, mode, 1, rollouts=3).run()
        assert r.tasks and all(t.status is TaskStatus.SUCCEEDED for t in r.tasks), \
            (mode, domain, problem, task, [t.message for t in r.tasks])
