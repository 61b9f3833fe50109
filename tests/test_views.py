"""Views (logic/view.pl): scans over a type answered incrementally, with
the same answers, so the same plans, as answering them afresh."""
import pytest

from actor import Status, load_domain
from actor.generate import blocks_problem
from conftest import DOMAINS, plan_both_ways
from examples import EXAMPLES

# A scan whose test reads a pattern (the entries of on(_, X), a state
# variable with no default): its answer can change with entries that do
# not exist yet, so its view is dropped and it is answered afresh; the
# plan must not change.
PATTERN = """
type(box, [{boxes}]).
type(spot, [s1, s2]).
state_var(on(box, spot), boolean).
state_var(done(box), boolean, f).
action(place(B, S), [\\+ on(B, S) = t], [on(B, S) := t]).
action(finish(B), [done(B) = f], [done(B) := t]).
derived(taken(S), [on(_, S) = t]).
method(m_fill, fill, [],
       [ if(some(B, [isa(B, box), done(B) = f, \\+ taken(s1)]), [place(B, s1), finish(B), fill],
            if(some(B2, [isa(B2, box), done(B2) = f]), [finish(B2), fill], [])) ]).
task(fill).
"""


@pytest.mark.parametrize("n,seed", [(150, 1), (300, 2)])
def test_blocks_same_plans_with_and_without_views(tmp_path, n, seed):
    p = tmp_path / "b.pl"
    p.write_text(blocks_problem(n, seed))
    dom = load_domain(DOMAINS / "blocks.pl", p)
    on, off = dom.plan(time_limit=120), dom.plan(time_limit=120, views=False)
    assert on.status is Status.SOLVED and on.valid
    assert on.plan == off.plan
    assert on.stats.nodes == off.stats.nodes


def test_a_scan_that_reads_a_pattern_is_answered_afresh(tmp_path):
    p = tmp_path / "pattern.pl"
    p.write_text(PATTERN.format(boxes=", ".join(f"x{i}" for i in range(1, 301))))
    dom = load_domain(p)
    on, off = dom.plan(), dom.plan(views=False)
    assert on.status is Status.SOLVED and on.valid
    assert on.plan == off.plan
    assert on.plan[:2] == ["place(x1,s1)", "finish(x1)"]
    assert len(on.plan) == 301


@pytest.mark.parametrize("name,domain,problem,task", [e[:4] for e in EXAMPLES],
                         ids=[e[0] for e in EXAMPLES])
def test_examples_same_plans(name, domain, problem, task):
    on, off = plan_both_ways(domain, problem, task, views=False)
    assert on.status == off.status
    assert on.plan == off.plan
