"""SeRPE on recursive tasks with unbound arguments: duplicate answers are
not tried again, and a left-recursive call in the same state takes its
ancestor's answers instead of recursing forever (logic/serpe.pl)."""
from actor import Status, load_domain
from test_hddl import BENCH, needs_bench

# get_to(T, L) as in the competition's Transport domain: one road, or a
# route to somewhere else followed by one road (left recursion: the route
# is a get_to(T, L2) with L2 unbound, in the same state), or stay.
ROADS = """
parameters(lifted).
type(place, [a, b, c, d, e, x]). type(truck, [t1, t2]). type(pkg, [p, q]).
state_var(loc(truck), place).
state_var(ploc(pkg), [a, b, c, d, e, x, t1, t2]).
road(a, b). road(b, a). road(b, c). road(c, b). road(c, d). road(d, c). road(d, e). road(e, d).
action(drive(T, L1, L2), [loc(T) = L1, road(L1, L2)], [loc(T) := L2]).
action(noop(T, L), [loc(T) = L], []).
action(pick(T, P, L), [loc(T) = L, ploc(P) = L], [ploc(P) := T]).
action(drop(T, P, L), [loc(T) = L, ploc(P) = T], [ploc(P) := L]).
method(m_deliver(P, L2, T:truck, L1:place), deliver(P, L2), [],
       [get_to(T, L1), pick(T, P, L1), get_to(T, L2), drop(T, P, L2)]).
method(m_drive(T, L1:place, L2), get_to(T, L2), [], [drive(T, L1, L2)]).
method(m_via(T, L2:place, L3), get_to(T, L3), [], [get_to(T, L2), drive(T, L2, L3)]).
method(m_here(T, L), get_to(T, L), [], [noop(T, L)]).
init(loc(t1), a). init(loc(t2), x). init(ploc(p), x). init(ploc(q), a).
"""


def roads(tmp_path):
    f = tmp_path / "roads.pl"
    f.write_text(ROADS)
    return load_domain(f)


def test_a_truck_that_cannot_reach_the_package_is_given_up(tmp_path):
    # t1 comes first and cannot reach x: without sharing answers its
    # routes grow forever; with it they run out and t2 (at x) is used
    r = roads(tmp_path).plan("deliver(p,x)", time_limit=20)
    assert r.status is Status.SOLVED and r.valid
    assert r.plan == ["noop(t2,x)", "pick(t2,p,x)", "noop(t2,x)", "drop(t2,p,x)"]


def test_long_routes_come_from_the_ancestors_answers(tmp_path):
    # depth first in method order, t1 first reaches a again by a round
    # trip (an answer of get_to(t1, L) that the direct drive cannot give),
    # then needs a route of four roads to e
    r = roads(tmp_path).plan("deliver(q,e)", time_limit=20)
    assert r.status is Status.SOLVED and r.valid
    assert r.plan == ["drive(t1,a,b)", "drive(t1,b,a)", "pick(t1,q,a)", "drive(t1,a,b)",
                      "drive(t1,b,c)", "drive(t1,c,d)", "drive(t1,d,e)", "drop(t1,q,e)"]


def test_no_plan_is_proved_not_searched_forever(tmp_path):
    # p is at x, where t2 is; nothing leaves x
    r = roads(tmp_path).plan("deliver(p,c)", time_limit=20)
    assert r.status is Status.NO_PLAN


@needs_bench
def test_transport_p24():
    # packages at city_loc_3, which has no road: only truck_1, already
    # there, can take them (a time_limit at 30 s before answers were shared)
    d = BENCH / "Transport"
    r = load_domain(d / "domain.hddl", d / "pfile24.hddl").plan(time_limit=60)
    assert r.status is Status.SOLVED and r.valid


def grid(tmp_path, n, walled):
    """An n x n grid walk by a tail-recursive method; with `walled`, the
    goal corner is cut off."""
    cells = [f"c{i}_{j}" for i in range(n) for j in range(n)]
    adj = []
    for i in range(n):
        for j in range(n):
            for di, dj in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                a, b = i + di, j + dj
                if 0 <= a < n and 0 <= b < n:
                    if walled and {(a, b), (i, j)} & {(n - 1, n - 1)}:
                        continue
                    adj.append(f"adj(c{i}_{j}, c{a}_{b}).")
    text = f"""
type(cell, [{', '.join(cells)}]).
state_var(at, cell).
{chr(10).join(adj)}
action(move(P, Q), [at = P, adj(P, Q)], [at := Q]).
method(m_done(G), reach(G), [at = G], []).
method(m_step(G, P:cell, Q:cell), reach(G), [at = P, adj(P, Q)], [move(P, Q), reach(G)]).
init(at, c0_0).
"""
    f = tmp_path / "grid.pl"
    f.write_text(text)
    return load_domain(f)


def test_a_tail_recursive_walk_does_not_revisit_a_state_of_its_chain(tmp_path):
    # 6 x 6, goal cut off: without the chain's closed set depth-first search
    # would try every self-avoiding walk (millions); with it, each cell once
    r = grid(tmp_path, 6, walled=True).plan("reach(c5_5)", time_limit=60)
    assert r.status is Status.NO_PLAN
    assert r.stats.nodes < 20000
    r = grid(tmp_path, 6, walled=False).plan("reach(c5_5)", time_limit=60)
    assert r.status is Status.SOLVED and r.valid and r.plan[-1].endswith(",c5_5)")


def test_a_refined_task_is_no_longer_an_ancestor_of_its_siblings(tmp_path):
    # t refined in a state, then t again in the same state as the next step:
    # the second is not inside the first, so it is no revisit (the revisit
    # table takes a task's entry out once the task is refined, and puts it
    # back when backtracking goes into that refinement again)
    f = tmp_path / "siblings.pl"
    f.write_text("""
state_var(done, boolean, f).
action(a, [], []).
action(finish, [], [done := t]).
method(m_again, t, [done = t], [a, t]).
method(m_stop, t, [], []).
method(m_top, top, [], [t, t, finish]).
method(m_stop2, u, [], []).
method(m_loop, u, [], [u]).
method(m_top2, top2, [], [u, check]).
method(m_check, check, [done = t], []).
""")
    dom = load_domain(f)
    r = dom.plan("top")
    assert r.status is Status.SOLVED and r.valid and r.plan == ["finish"]
    # check fails after u's first refinement; backtracking into u tries
    # m_loop, whose u is met in u's own state: its entry is back in the
    # table, so that is a cycle, and the search ends (no plan), not deeper
    r = dom.plan("top2", time_limit=20)
    assert r.status is Status.NO_PLAN and r.stats.nodes < 10


def walk_domain(tmp_path, levels):
    """walk(L): L steps left or right, each step after the walk below it
    (no tail call, so no chain of closed states), from pos 0: 2^L
    refinements, and only L + 1 final positions."""
    lv = ", ".join(f"l{i}" for i in range(levels + 1))
    nx = " ".join(f"next(l{i + 1}, l{i})." for i in range(levels))
    f = tmp_path / "walk.pl"
    f.write_text(f"""
type(level, [{lv}]).
{nx}
state_var(pos, integer).
init(pos, 0).
action(left, [], [pos := pos - 1]).
action(right, [], [pos := pos + 1]).
method(m_left(L, L1), walk(L), [next(L, L1)], [walk(L1), left]).
method(m_right(L, L1), walk(L), [next(L, L1)], [walk(L1), right]).
method(m_end, walk(l0), [], []).
method(m_far, far, [], [walk(l{levels}), check_far]).
method(m_check_far, check_far, [pos > 100], []).
method(m_near, near, [], [walk(l{levels}), check_near]).
method(m_check_near, check_near, [pos = {levels - 2}], []).
""")
    return load_domain(f)


def test_a_call_lends_its_answers_to_the_same_call_in_the_same_state(tmp_path):
    # the two methods of walk(L) both call walk(L1) first, in the same
    # state: the second call takes the first's answers (its table); and a
    # call that ends where it ended before fails at once (what came next
    # failed from there already). Nodes to find that `far` has no plan:
    # 278,527 with neither, 115,005 with the second alone; to plan `near`:
    # 139,265, 57,679
    dom = walk_domain(tmp_path, 14)
    r = dom.plan("far", time_limit=60)
    assert r.status is Status.NO_PLAN and r.stats.nodes < 5000
    r = dom.plan("near", time_limit=60)
    assert r.status is Status.SOLVED and r.valid and r.stats.nodes < 5000
    assert r.plan.count("right") == 13 and r.plan.count("left") == 1


def test_a_call_whose_search_depended_on_its_ancestors_lends_nothing(tmp_path):
    # t calls u calls t, in one state. Under ctx_a (twice), t is called
    # inside u, which is pruned there as a cycle: t has no answer. At the
    # top, t's own u may do `a`. t's answers under ctx_a depended on its
    # ancestor u, so they are no table for the t at the top (with one, the
    # search would say "no plan"). burn makes the 100 backtracks after
    # which calls keep their answers.
    bits = [f"b{i}" for i in range(1, 8)]
    f = tmp_path / "cycle.pl"
    f.write_text(f"""
type(bit, [{', '.join(bits)}]).
state_var(v(bit), boolean, f).
state_var(done, boolean, f).
action(set_on(B), [], [v(B) := t]).
action(set_off(B), [], [v(B) := f]).
action(a, [], [done := t]).
method(m_off(B), choose(B), [], [set_off(B)]).
method(m_on(B), choose(B), [], [set_on(B)]).
method(m_burn, burn, [], [{', '.join(f'choose({b})' for b in bits)}, never]).
method(m_never, never, [v(b1) = t, v(b1) = f], []).
method(m_t, t, [], [u]).
method(m_u1, u, [], [t]).
method(m_u2, u, [], [a]).
method(m_nope, nope, [done = f, done = t], []).
method(m_ca1, ctx_a, [], [u, nope]).
method(m_ca2, ctx_a, [], [u, nope]).
method(m_top1, top, [], [burn]).
method(m_top2, top, [], [ctx_a]).
method(m_top3, top, [], [t]).
""")
    r = load_domain(f).plan("top", time_limit=30)
    assert r.status is Status.SOLVED and r.valid and r.plan == ["a"]
    assert r.stats.backtracks > 100
