:- begin_tests(state).
:- use_module(domain).
:- use_module(state).
:- use_module(refine).
:- use_module(serpe).
:- use_module(library(assoc)).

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

%  state_diff/3 against a reference made from the two entry lists, on
%  states reached from a common one by random assignments and deletions
%  (which rebalance the trees, so that their shapes differ); and
%  serpe:chain_diff/4, which says a difference again from an earlier one.
reference_diff(state(T0, _), state(T1, _), Diff) :-
    assoc_to_list(T0, L0), assoc_to_list(T1, L1),
    findall(K-V, ( member(K-V, L1), \+ ( member(K0-V0, L0), K0 == K, V0 == V ) ), New),
    findall(K-'$gone', ( member(K-_, L0), \+ ( member(K1-_, L1), K1 == K ) ), Gone),
    append(New, Gone, D0), msort(D0, Diff).

random_steps(S, 0, S) :- !.
random_steps(S0, N, S) :-
    random_between(1, 40, I), random_member(F, [p, q]), K =.. [F, I],
    random_member(Op, [t, t, f, del, v]),
    (   Op == del
    ->  S0 = state(T0, H0), ( del_assoc(K, T0, _, T) -> S1 = state(T, H0) ; S1 = S0 )
    ;   state_assign(S0, K, Op, S1)
    ),
    N1 is N - 1, random_steps(S1, N1, S).

test(state_diff_matches_entry_lists) :-
    set_random(seed(11)),
    forall(between(1, 3000, _),
           ( state_empty(E), random_between(0, 60, N0), random_steps(E, N0, Base),
             random_between(0, 25, N1), random_steps(Base, N1, S),
             state_diff(Base, S, Diff), reference_diff(Base, S, Ref),
             assertion(Diff == Ref) )).

test(chain_diff_from_an_earlier_difference) :-
    set_random(seed(12)),
    forall(between(1, 3000, _),
           ( state_empty(E), random_between(0, 60, N0), random_steps(E, N0, Base),
             random_between(0, 25, N1), random_steps(Base, N1, Last),
             random_between(0, 8, N2), random_steps(Last, N2, S),
             state_diff(Base, Last, LastDiff),
             serpe:chain_diff(Base, Last-LastDiff, S, Diff), state_diff(Base, S, Ref),
             assertion(Diff == Ref) )).

%  Compiled tests (compile.pl) against holds/3 interpreting the same
%  test: the same answers, in the same order, in random states of a
%  domain whose values may be atoms, numbers or compound terms (the
%  compiled inequality compares atomic values with ==/2 in the clause and
%  leaves the others to \=/2; a read's groundness test is atomic/1 on
%  the term's variables).
mixed(D) :-
    tmp_file_stream(text, File, Out),
    format(Out, "~w~n", ["type(obj, [a, b, c]).
state_var(v(obj), any).
state_var(w, any).
state_var(on(obj, obj), boolean, f).
init(v(a), f(1)). init(v(b), b). init(v(c), 3). init(w, g(a))."]),
    close(Out),
    load_domain([File], D, []),
    delete_file(File).

mixed_tests([ [v(X) \= b], [v(a) \= f(1)], [v(a) \= f(_)], [w \= g(_)],
              [isa(X, obj), v(X) \= X], [isa(X, obj), isa(Y, obj), v(X) \= v(Y)],
              [isa(X, obj), v(X) \= 3], [isa(X, obj), \+ v(X) \= b],
              [isa(X, obj), isa(Y, obj), on(X, Y), X \= Y], [on(a, X), v(X) \= f(1)],
              [isa(X, obj), w \= g(X)], [isa(X, obj), v(X) \= f(_)],
              [isa(X, obj), ( v(X) = b ; v(X) = 3 )],            % read twice: hoisted
              [on(a, X), \+ v(X) = f(1), v(X) \= 3],
              [v(a) = f(Z), ( v(b) = Z ; v(c) = Z )] ]).

mixed_state(D, S) :-
    domain_initial_state(D, S0),
    random_between(0, 10, N),
    length(L, N), foldl(mixed_step(D), L, S0, S).
mixed_step(D, _, S0, S) :-
    random_member(O, [a, b, c]), random_member(P, [a, b, c]),
    random_member(V, [a, b, c, 3, 4, f(1), f(2), g(a), g(b)]),
    random_member(Which, [v, w, on, off]),
    (   Which == v -> state_set(D, S0, v(O), V, S)
    ;   Which == w -> state_set(D, S0, w, V, S)
    ;   Which == on -> state_set(D, S0, on(O, P), t, S)
    ;   state_set(D, S0, on(O, P), f, S)
    ).

test(compiled_tests_answer_as_interpreted) :-
    mixed(D), mixed_tests(Ts),
    set_random(seed(21)),
    forall(member(T, Ts),
           ( copy_term(T, T1), compile:compile_test(D, T1, CT, Clause), assertz(D:Clause),
             forall(between(1, 60, _),
                    ( mixed_state(D, S),
                      findall(T, holds(D, S, T), Want),
                      findall(T1, holds(D, S, CT), Got),
                      assertion(Got =@= Want) )) )).

:- end_tests(state).
