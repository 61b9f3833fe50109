"""Look-ahead pruning (logic/prune.pl): instances whose later steps are
bound to fail are skipped, with the same plans as without it."""
import pytest

from actor import Status, load_domain
from conftest import plan_both_ways
from examples import each_example
from test_hddl import BENCH, needs_bench

# stow(I, B): the first method prepares the item where it lies (many ways,
# 3 knobs times 3 knobs times 3 knobs) and then needs the bin to be there;
# bins never move (no action writes home/1), so with the item at x and bin
# b2 at y the first method cannot work, whatever the preparation does.
STOW = """
type(item, [a1]). type(bin, [b1, b2]). type(place, [x, y]). type(knob, [k1, k2, k3]).
state_var(loc(item), [x, y]).
state_var(home(bin), [x, y]).
state_var(in(item, bin), boolean, f).
state_var(turned(knob), boolean, f).
action(twiddle(K), [isa(K, knob)], [turned(K) := t]).
action(carry(I, P), [isa(I, item), isa(P, place)], [loc(I) := P]).
action(put(I, B, P), [loc(I) = P, home(B) = P], [in(I, B) := t]).
method(m_here(I, B, P), stow(I, B), [loc(I) = P],
       [prep, prep, prep, at_bin(B, P), put(I, B, P)]).
method(m_carry(I, B, P), stow(I, B), [home(B) = P],
       [carry(I, P), put(I, B, P)]).
method(m_prep(K), prep, [isa(K, knob)], [twiddle(K)]).
method(m_at_bin(B, P), at_bin(B, P), [home(B) = P], []).
init(loc(a1), x). init(home(b1), x). init(home(b2), y).
"""


def stow_domain(tmp_path):
    p = tmp_path / "stow.pl"
    p.write_text(STOW)
    return load_domain(p)


def test_an_instance_bound_to_fail_later_is_not_tried(tmp_path):
    dom = stow_domain(tmp_path)
    on = dom.plan("stow(a1,b2)")
    off = dom.plan("stow(a1,b2)", prune=False)
    assert on.solved and off.solved and on.valid and off.valid
    assert on.plan == off.plan == ["carry(a1,y)", "put(a1,b2,y)"]
    # without pruning every one of the 27 preparations is tried first
    assert off.stats.nodes > 27 * 3
    assert on.stats.nodes <= 4
    assert on.stats.backtracks == 0


def test_a_state_that_actions_change_is_not_checked_ahead(tmp_path):
    # loc/1 is written by carry: the first method must not be dropped for
    # an item that the preparation could still move (here it stays at x).
    dom = stow_domain(tmp_path)
    on = dom.plan("stow(a1,b1)")
    assert on.solved and on.valid
    assert on.plan == ["twiddle(k1)", "twiddle(k1)", "twiddle(k1)", "put(a1,b1,x)"]


@each_example
def test_same_plans_with_and_without_pruning(name, domain, problem, task):
    on, off = plan_both_ways(domain, problem, task, prune=False)
    assert on.status == off.status
    assert on.plan == off.plan
    assert on.stats.nodes <= off.stats.nodes


@needs_bench
@pytest.mark.parametrize("prob", ["p01", "p03", "p05", "p08"])
def test_depots_same_plans_fewer_nodes(prob):
    dom = load_domain(BENCH / "Depots" / "domain.hddl", BENCH / "Depots" / f"{prob}.hddl")
    on, off = dom.plan(time_limit=60), dom.plan(time_limit=60, prune=False)
    assert on.status is Status.SOLVED and on.valid
    assert on.plan == off.plan
    assert on.stats.nodes <= off.stats.nodes


@needs_bench
def test_depots_p26_solved_by_pruning():
    # 100 crates: without pruning SeRPE tries every way of clearing crate30
    # at distributor0 before noticing that pallet18 is at depot3 (30 s, no plan)
    dom = load_domain(BENCH / "Depots" / "domain.hddl", BENCH / "Depots" / "p26.hddl")
    on = dom.plan(time_limit=60)
    assert on.status is Status.SOLVED and on.valid
    off = dom.plan(time_limit=3, prune=False, validate=False)
    assert off.status is Status.TIME_LIMIT


def test_a_zero_ary_state_variable_is_not_a_constant(tmp_path):
    # finish needs holding = nil, false now; drop_it, an earlier step, makes it true
    p = tmp_path / "h.pl"
    p.write_text("""
state_var(holding, [nil, a]).
action(drop_it, [holding = a], [holding := nil]).
action(finish, [nil = holding], []).
action(pick, [], []).
method(m1, job, [], [pick, drop_it, finish]).
init(holding, a).
""")
    r = load_domain(p).plan("job")
    assert r.solved and r.valid and r.plan == ["pick", "drop_it", "finish"]


# go(K): sub(K) then redeem(K), which needs ticket(K); nothing sets a
# ticket, so sub(K) must not spend it. use(K) has two models: in mode
# rough it spends the ticket, in mode safe (this problem) it does not.
TICKET = """
type(key, [k1]).
state_var(mode, [safe, rough]).
state_var(ticket(key), boolean, f).
state_var(used(key), boolean, f).
action(use(K), [mode = safe], [used(K) := t]).
action(use(K), [mode = rough], [used(K) := t, ticket(K) := f]).
action(redeem(K), [ticket(K)], [used(K) := f]).
method(m_go(K), go(K), [], [sub(K), redeem(K)]).
method(m_sub(K), sub(K), [], [use(K)]).
init(mode, safe). init(ticket(k1), t).
"""


def test_what_a_later_command_needs_is_judged_by_the_model_that_applies(tmp_path):
    """A command with several action models may spoil a later command's
    need under one model and not under another: it is not dropped for
    the model that does not apply."""
    p = tmp_path / "ticket.pl"
    p.write_text(TICKET)
    r = load_domain(p).plan("go(k1)")
    assert r.solved and r.valid, r.status
    assert r.plan == ["use(k1)", "redeem(k1)"], r.plan
    p.write_text(TICKET.replace("init(mode, safe)", "init(mode, rough)"))
    assert load_domain(p).plan("go(k1)").status == Status.NO_PLAN
