"""Acting with planning: Refine-Lookahead and Refine-Lazy-Lookahead."""
import json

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
