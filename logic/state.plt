:- begin_tests(state).
:- use_module(domain).
:- use_module(state).
:- use_module(refine).

containers(D, S0) :-
    source_file(state:state_empty(_), F), file_directory_name(F, Dir),
    directory_file_path(Dir, '../domains/containers.pl', File),
    load_domain([File], D, []),
    domain_initial_state(D, S0).

test(eval_nested, [V == c2]) :-
    containers(D, S), eval(D, S, top(pile(c2)), V).
test(eval_arith, [V == 5]) :-
    containers(D, S), eval(D, S, 2 + 3, V).
test(holds_binds, [P == p1]) :-
    containers(D, S), holds_once(D, S, [pile(c1) = P, at(P, d1)]).
test(holds_negation, [fail]) :-
    containers(D, S), holds(D, S, \+ cargo(r1) = nil).
test(enumerate_partial, [Cs == [c1, c3]]) :-
    containers(D, S), findall(C, holds(D, S, pos(C) = nil), Cs).
test(gamma, [V == r1]) :-
    containers(D, S0), gamma(D, S0, load(r1, c1, nil, p1, d1), S, 1),
    state_var_value(D, S, pos(c1), V).
test(gamma_not_applicable, [fail]) :-
    containers(D, S0), gamma(D, S0, load(r1, c2, c3, p2, d2), _, _).
test(persistent_states, [V0-V == c1-nil]) :-
    containers(D, S0), state_assign(S0, top(p1), nil, S),
    state_var_value(D, S0, top(p1), V0), state_var_value(D, S, top(p1), V).
test(body_step_skips_control, [Step == task(uncover(c1))]) :-
    containers(D, S),
    body_step(D, S, [if(loc(r1) \= d1, [navigate(r1, d1)]), uncover(c1)], Step, _).
test(body_step_evaluates_arguments, [Step == command(load(r1, c1, nil, p1, d1))]) :-
    containers(D, S), body_step(D, S, [load(r1, c1, pos(c1), p1, d1)], Step, _).
test(instances_in_order, [Hs == [m2_put_in_pile(r1, c1, p1, d1, p2, d2)]]) :-
    containers(D, S), instances(D, put_in_pile(c1, p2), S, Is),
    findall(H, member(inst(H, _, _, _), Is), Hs).

:- end_tests(state).
