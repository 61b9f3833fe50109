"""Every registered example plans to its expected outcome, and every plan
the suite produces passes the validator."""
import pytest

from actor import Status, load_domain
from conftest import DOMAINS
from examples import EXAMPLES


def methods_in(tree):
    return [n.method for n in tree.walk() if n.kind == "method"]


@pytest.mark.parametrize("name,domain,problem,task,status,plan,methods", EXAMPLES,
                         ids=[e[0] for e in EXAMPLES])
@pytest.mark.parametrize("strategy", ["dfs", "id"])
def test_example(name, domain, problem, task, status, plan, methods, strategy):
    dom = load_domain(DOMAINS / domain, DOMAINS / problem if problem else None)
    result = dom.plan(task, strategy=strategy)
    assert result.status is Status(status)
    if result.solved:
        assert result.valid, result.validation_errors
        if plan is not None:
            assert result.plan == plan
        if methods is not None:
            assert methods_in(result.tree) == methods
        leaves = [n.action for t in result.trees for n in t.walk() if n.kind == "action"]
        assert leaves == result.plan


def test_containers_tree_has_the_shape_of_the_notes():
    dom = load_domain(DOMAINS / "containers.pl")
    tree = dom.plan("put_in_pile(c1,p2)").tree
    assert tree.task == "put_in_pile(c1,p2)"
    assert tree.method == "m2_put_in_pile(r1,c1,p1,d1,p2,d2)"
    assert tree.bindings == {"R": "r1", "C": "c1", "P": "p1", "D": "d1", "P1": "p2", "D1": "d2"}
    shape = [(k.kind, k.task or k.action) for k in tree.children]
    assert shape == [("method", "uncover(c1)"), ("action", "load(r1,c1,nil,p1,d1)"),
                     ("method", "navigate(r1,d2)"), ("action", "unload(r1,c1,c2,p2,d2)")]


def test_fetch_known_versus_unknown_with_broken_sensor():
    """The notes: with the sensor known to be broken, SeRPE infers that
    search cannot succeed; with pos(c2) known it plans without searching."""
    known = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_known.pl").plan()
    assert known.solved and "perceive" not in " ".join(known.plan)
    broken = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_sensor_broken.pl").plan()
    assert broken.status is Status.NO_PLAN
    assert broken.stats.backtracks > 0


def test_instances_in_method_order():
    dom = load_domain(DOMAINS / "fetch_goals.pl", DOMAINS / "fetch_unknown.pl")
    got = [i.method for i in dom.instances("fetch(r1,c2)")]
    assert got == ["m_fetch(r1,c2)", "m_fetch_goal(r1,c2)"]
    assert [i.method for i in dom.instances("search(r1,c2)")] == ["m_search(r1,c2)"]
    # a parameter not fixed by the goal is enumerated over its type
    goal = dom.instances("achieve(pos(c2)\\=unknown)")
    assert [(i.method, i.bindings) for i in goal] == [("m_find_where(r1,c2)", {"R": "r1", "C": "c2"})]
    # an event method whose robot is bound by the precondition
    ev = dom.instances("event(emergency(loc1,i2))")
    assert [i.method for i in ev] == ["m_emergency(r1,loc1,i2)"]
    # the precondition excludes methods: search is not applicable when pos is known
    known = load_domain(DOMAINS / "fetch.pl", DOMAINS / "fetch_known.pl")
    assert known.instances("search(r1,c2)") == []


def test_instances_bind_free_parameters_through_the_precondition():
    dom = load_domain(DOMAINS / "containers.pl")
    got = dom.instances("uncover(c3)")
    assert [i.method for i in got] == []        # the robot is not at d2
    got = dom.instances("put_in_pile(c3,p1)")
    assert [i.method for i in got] == ["m2_put_in_pile(r1,c3,p2,d2,p1,d1)"]
