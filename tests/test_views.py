"""Views (logic/view.pl): scans over a type answered incrementally, with
the same answers, so the same plans, as answering them afresh."""
import random

import pytest

from actor import Status, load_domain
from actor.generate import blocks_problem
from conftest import DOMAINS, plan_both_ways
from examples import each_example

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


@each_example
def test_examples_same_plans(name, domain, problem, task):
    on, off = plan_both_ways(domain, problem, task, views=False)
    assert on.status == off.status
    assert on.plan == off.plan


def random_scans_domain(seed: int) -> str:
    """A seeded domain whose method scans items with a random test of the
    state: levels, flags, links from item to item read through (so that
    an answer reads other objects' state), derived predicates, negation,
    disjunction and a rigid relation; then a while loop whose scan has a
    bound variable (the tag it sweeps) and a witness. A scan's generator
    is the type or a state variable with a default (`flag(Y) = f`,
    `owner(W) = T`), whose read enumerates the items in the same order. Every step raises a
    level or sets a flag, so the refinement ends."""
    rng = random.Random(seed)
    n = rng.randint(16, 40)
    items = [f"i{k}" for k in range(1, n + 1)]
    lines = [f"type(item, [{', '.join(items)}]).",
             "state_var(lvl(item), between(0, 3)).",
             "state_var(flag(item), boolean, f).",
             "state_var(link(item), [none | item]).",
             "action(raise(X), [lvl(X) = L, L < 3], [lvl(X) := L + 1]).",
             "action(mark(X), [flag(X) = f], [flag(X) := t]).",
             "action(relink(X, Y), [], [link(X) := Y]).",
             "derived(good(X), [(lvl(X) >= 2 ; flag(X) = t)]).",
             "derived(hot(X), [link(X) = Y, Y \\= none, lvl(Y) > lvl(X)]).",
             "derived(deep(X), [link(X) = Y, Y \\= none, good(Y)])."]
    for it in items:
        link = rng.choice(["none"] + items)
        lines.append(f"init(lvl({it}), {rng.randint(0, 3)}). init(link({it}), {link}).")
        if rng.random() < 0.3:
            lines.append(f"init(flag({it}), t).")
    for _ in range(n):
        lines.append(f"rel({rng.choice(items)}, {rng.choice(items)}).")
    lits = ["lvl(X) = 0", "lvl(X) < 2", "\\+ good(X)", "good(X)", "hot(X)", "\\+ hot(X)",
            "deep(X)", "\\+ deep(X)", "(rel(X, Z), lvl(Z) < 3)", "\\+ rel(X, _)",
            "(flag(X) = t ; lvl(X) = 1)", "link(X) \\= none"]

    def test(var, last, gen=None):
        picked = rng.sample(lits, rng.randint(0, 2))
        return ", ".join([gen or f"isa({var}, item)"] + [p.replace("X", var) for p in picked]
                         + [last])

    first = test("X", "lvl(X) < 3")
    # the second scan's generator is either the type or the state variable
    # flag(Y) (it has a default, so its read enumerates the items in order)
    second = test("Y", "flag(Y) = f", rng.choice([None, "flag(Y) = f"]))
    relink = rng.choice(items)
    lines.append(
        "method(m_work, work, [], "
        f"[ if(some(X, [{first}]), [raise(X), work], "
        f"if(some(Y, [{second}]), [mark(Y), relink({relink}, Y), work], [])) ]).")
    # a while loop whose scan has a bound key (the tag) and a witness (L)
    lines.append("type(tag, [t1, t2]).")
    lines.append("state_var(owner(item), tag, t1).")
    for it in items:
        if rng.random() < 0.5:
            lines.append(f"init(owner({it}), t2).")
    third = test("W", "lvl(W) = L, L < 3", rng.choice([None, "owner(W) = T"]))
    if "owner(W) = T" not in third:
        third += ", owner(W) = T"
    lines.append(f"method(m_sweep(T), sweep(T), [], [ while(some(W-L, [{third}]), [raise(W)]) ]).")
    lines.append("task(work). task(sweep(t1)). task(sweep(t2)).")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("seed", range(30))
def test_random_scans_same_plans_with_views_always(tmp_path, seed):
    p = tmp_path / "scans.pl"
    p.write_text(random_scans_domain(seed))
    dom = load_domain(p)
    on, off = dom.plan(views="always"), dom.plan(views=False)
    assert on.status is Status.SOLVED and on.valid
    assert on.plan == off.plan
