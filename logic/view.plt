:- begin_tests(view).
:- use_module(domain).
:- use_module(state).
:- use_module(serpe).
:- use_module(view).
:- use_module(library(assoc)).
:- use_module(library(random)).
:- use_module(library(lists)).

%  The keys whose entries differ, computed from the two trees' lists.
naive_changes(T0, T, Ks) :-
    assoc_to_list(T0, L0), assoc_to_list(T, L),
    findall(K, ( member(K-V, L0), \+ ( member(K1-V1, L), K1 == K, V1 == V ) ), A),
    findall(K, ( member(K-_, L), \+ ( member(K1-_, L0), K1 == K ) ), B),
    append(A, B, Ks0), sort(Ks0, Ks).

%  A history of trees, each made from the one before by a put, a
%  replacement or a delete (rotations included), keys 1..40.
history(0, T, [T]) :- !.
history(N, T0, [T0|Ts]) :-
    random_between(1, 40, K),
    random_between(1, 3, Op),
    (   Op =:= 3, del_assoc(K, T0, _, T1) -> true
    ;   random_between(1, 5, V), put_assoc(K, T0, V, T1)
    ),
    N1 is N - 1,
    history(N1, T1, Ts).

test(tree_changes_random) :-
    set_random(seed(7)),
    empty_assoc(E),
    forall(between(1, 30, _),
           ( history(60, E, Ts),
             forall(( between(1, 40, _),
                      random_member(A, Ts), random_member(B, Ts) ),
                    ( tree_changes(A, B, Ks0), sort(Ks0, Ks),
                      naive_changes(A, B, Ks1),
                      assertion(Ks == Ks1) )) )).

test(tree_changes_shared, [Ks == [k500]]) :-
    numlist(1, 1000, Ns),
    findall(K-0, ( member(N, Ns), atom_concat(k, N, K) ), Ps),
    list_to_assoc(Ps, T0),
    put_assoc(k500, T0, 1, T),
    tree_changes(T0, T, Ks).

%  A domain with a scan over 300 items: the first ready item is finished,
%  else the first item below level 3 that no finished item blocks is
%  raised; with views and without, the same plan, and a view was made.
items_domain(File) :-
    tmp_file_stream(text, File, Out),
    close(Out),
    numlist(1, 300, Ns),
    findall(I, ( member(N, Ns), atom_concat(i, N, I) ), Is),
    atomic_list_concat(Is, ', ', Items),
    open(File, write, S),
    format(S, "type(item, [~w]).~n", [Items]),
    format(S, "state_var(level(item), between(0, 3)).~n", []),
    format(S, "state_var(done(item), boolean).~n", []),
    forall(( member(N, Ns), nth1(N, Is, I), L is N mod 4 ),
           format(S, "init(level(~w), ~w). init(done(~w), f).~n", [I, L, I])),
    forall(( member(N, Ns), N mod 7 =:= 0, nth1(N, Is, I), M is N - 3, nth1(M, Is, J) ),
           format(S, "blocks(~w, ~w).~n", [I, J])),
    format(S, "action(raise(X), [level(X) = L, L < 3], [level(X) := L + 1]).~n", []),
    format(S, "action(finish(X), [level(X) = 3, done(X) = f], [done(X) := t]).~n", []),
    format(S, "derived(ready(X), [level(X) = 3, done(X) = f]).~n", []),
    format(S, "derived(free_item(X), [\\+ (blocks(Y, X), done(Y) = t)]).~n", []),
    format(S, "method(m_work, work, [], [ if(some(X, [isa(X, item), ready(X)]), [finish(X), work], if(some(Y-L, [isa(Y, item), level(Y) = L, L < 3, free_item(Y)]), [raise(Y), work], [])) ]).~n", []),
    format(S, "task(work).~n", []),
    close(S).

test(views_same_plan) :-
    items_domain(File),
    load_domain([File], D, _),
    domain_initial_state(D, S0),
    flag(rae_views_built, B0, B0),
    serpe_plan(D, S0, [work], [], result(St1, P1, _, _, _)),
    flag(rae_views_built, B1, B1),
    serpe_plan(D, S0, [work], [views(false)], result(St2, P2, _, _, _)),
    flag(rae_views_built, B2, B2),
    delete_file(File),
    assertion(St1 == solved), assertion(St2 == solved),
    assertion(P1 == P2),
    length(P1, Len), assertion(Len > 300),
    assertion(B1 > B0),                  % a view answered some scans
    assertion(B2 == B1).                 % and none without them

%  A scan whose test reads a pattern (on(_, s1), no default): once its view
%  is made, the first evaluation drops it for good; the plan is the same.
pattern_domain(File) :-
    tmp_file_stream(text, File, Out), close(Out),
    numlist(1, 300, Ns),
    findall(B, ( member(N, Ns), atom_concat(x, N, B) ), Bs),
    atomic_list_concat(Bs, ', ', Boxes),
    open(File, write, S),
    format(S, "type(box, [~w]). type(spot, [s1, s2]).~n", [Boxes]),
    format(S, "state_var(on(box, spot), boolean). state_var(done(box), boolean, f).~n", []),
    format(S, "action(place(B, S), [\\+ on(B, S) = t], [on(B, S) := t]).~n", []),
    format(S, "action(finish(B), [done(B) = f], [done(B) := t]).~n", []),
    format(S, "derived(taken(S), [on(_, S) = t]).~n", []),
    format(S, "method(m_fill, fill, [], [ if(some(B, [isa(B, box), done(B) = f, \\+ taken(s1)]), [place(B, s1), finish(B), fill], if(some(B2, [isa(B2, box), done(B2) = f]), [finish(B2), fill], [])) ]).~n", []),
    close(S).

test(pattern_drops_view) :-
    pattern_domain(File),
    load_domain([File], D, _),
    delete_file(File),
    domain_initial_state(D, S0),
    findall(I, D:'$view'(I, _), [V1, V2]),
    serpe_plan(D, S0, [fill], [], result(St, P, _, _, _)),
    findall(I, D:'$view'(I, _), After),
    assertion(St == solved),
    assertion(After == [V2]),            % the first scan's view is gone
    assertion(V1 \== V2),
    length(P, Len), assertion(Len == 301),
    serpe_plan(D, S0, [fill], [views(false)], result(_, P2, _, _, _)),
    assertion(P2 == P).

:- end_tests(view).
