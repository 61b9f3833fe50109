:- module(compile,
          [ compile_test/4,        % +D, +Test, -Compiled, -Clause
            compile_goal/4,        % +D, +Test, ?S, -Goal
            compile_pre/5,         % +D, +Test, +Head, -Compiled, -Clause
            compile_body/4         % +D, +Body0, -Body, -Clauses
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(solution_sequences)).   % distinct/2, in compiled preconditions
:- use_module(view).

/** <module> Tests compiled into clauses

At load time every test of a domain that is known then (method and action
preconditions, the tests of `if` and `while` in method bodies, derived
predicates) is compiled into a clause of the domain module,

    '$test'(Id, S, Vars) :- Goal.

(asserted into D, so D's own relations are called without a module
qualification) where Goal does what holds/3 would do on that test, with the
dispatch done once: state-variable terms become direct calls of state_var_value/4,
constants stay constants, rigid relations and derived predicates are
called directly. The test itself is replaced by `'$ct'(Id, Vars)` (Vars:
its variables, shared with the method), which holds/3 runs by calling the
clause. Tests that only exist at run time (an `achieve(G)` given as a
task) are still interpreted by holds/3; both give the same answers.
*/

:- dynamic counter/1.
counter(0).

next_id(Id) :-
    with_mutex(rae_compile, ( retract(counter(N0)), Id is N0 + 1, assertz(counter(Id)) )).

%! compile_test(+D, +Test, -Compiled, -Clause) is det.
compile_test(D, Test, '$ct'(Id, Vars), ('$test'(Id, S, Vars) :- Goal)) :-
    next_id(Id),
    term_variables(Test, Vars),
    compile_goal(D, Test, S, Goal).

%! compile_goal(+D, +Test, ?S, -Goal) is det.
%  Goal holds iff Test holds in state S: a compiled test's or derived
%  predicate's body.
compile_goal(D, Test, S, Goal) :-
    ct(Test, D, S, Goal0),
    untrue(Goal0, Goal1),
    shared_reads(Goal1, Goal2),
    inline_reads(Goal2, Goal).

%! inline_reads(+G0, -G) is det.
%  ct/4 marks each read of a state variable with a term of its own,
%  state:sv_value(D, S, Default, SV, V) (V is SV's value) or, for a
%  boolean whose default is f, state:true_f(S, D, SV) (SV is true), which
%  shared_reads/2 finds; here each is written out in the clause: a ground
%  term in a search state is looked up in its AVL tree at once (the C
%  search library(assoc) uses, when this SWI-Prolog has it), its default
%  taken when it has no entry; anything else (a term not ground, a
%  partial or acting state) is left to state_var_value/4 and
%  holds_state_var/3. Reads are most of what a test does. A view's
%  state `rec(S, Log)` (view.pl) is read the same way, each ground term
%  noted in Log first.
inline_reads(G, G) :- var(G), !.
inline_reads(G0, G) :- sub_goals(G0, Parts0, G, Parts), !, maplist(inline_reads, Parts0, Parts).
inline_reads(state:sv_value(D, S, Def, X, V),
             (   S = state(T, _), Ground -> Lookup
             ;   S = rec(state(T, _), Log), Ground -> view:noted(Log, X), Lookup
             ;   state:state_var_value(D, S, X, V)
             )) :- !,
    ground_check(X, Ground),
    absent_value(Def, V, Absent),
    tree_lookup(T, X, V, Absent, Lookup).
inline_reads(state:true_f(S, D, X),          % a boolean whose default is f
             (   S = state(T, _) -> ( Ground -> Lookup ; state:matching(X, T, t) )
             ;   S = rec(state(T, _), Log), Ground -> view:noted(Log, X), Lookup
             ;   state:holds_state_var(D, S, X)
             )) :- !,
    ground_check(X, Ground),
    tree_lookup(T, X, t, fail, Lookup).
inline_reads(G, G).

%  ground_check(+X, -Goal): Goal succeeds only where state-variable term X
%  is ground, and does where X's variables are bound to atoms or numbers
%  (objects): nothing for a term ground already, atomic/1 on each variable
%  that is an argument of its own (a test the compiler puts in the clause,
%  not a call: ground/1 was one inference a read, 5% of a blocks plan's),
%  ground/1 otherwise. A term it does not pass (an argument bound to a
%  compound) is read by the general case after it, with the same answer.
ground_check(X, true) :- ground(X), !.
ground_check(X, Goal) :-
    compound(X),
    X =.. [_|Args],
    term_variables(X, Vs),
    forall(member(V, Vs), ( member(A, Args), A == V )),
    !,
    foldl([V, G0, G]>>conj(G0, atomic(V), G), Vs, true, Goal).
ground_check(X, ground(X)).

%  absent_value(+Default, ?V, -Goal): Goal gives V the value of a state
%  variable with no entry (its default; none: no value).
absent_value(default(DV), V, V = DV) :- !.
absent_value(_, _, fail).

:- if(current_predicate(system:'$btree_find_node'/5)).
tree_lookup(T, X, V, Absent,
            ( T \== t, '$btree_find_node'(X, T, 0x010405, N, =) -> arg(2, N, V) ; Absent )).
:- else.
tree_lookup(T, X, V, Absent, ( get_assoc(X, T, V0) -> V = V0 ; Absent )).
:- endif.

%! shared_reads(+G0, -G) is det.
%  A state variable read more than once in one test (is_done(B) reads
%  pos(B) under a negation and in both branches of a disjunction) is read
%  once, when the clause is entered, if its term is ground then: each read
%  takes that value (`nonvar(P) -> V = P`), and reads the state itself
%  only if the term was not ground at entry (or had no value).
shared_reads(G0, G) :-
    sv_reads(G0, Reads, []),              % not findall/3: it would copy the terms
    repeated(Reads, Rep),
    (   Rep == []
    ->  G = G0
    ;   cache_reads(Rep, G0, G1),
        foldl(hoist, Rep, G1, G)
    ).

%  hoist(+Read-P, +G0, -G): G0 after reading Read's term into P, if ground
%  and the state a search state (in the ASP grounder's partial states a read
%  the test would not have made would split its answer on one more state
%  variable).
hoist((state:sv_value(_, S, Def, X, _))-P, G0,
      (( S = state(T, _), Ground, Lookup -> true ; true ), G0)) :-
    ground_check(X, Ground),
    absent_value(Def, P, Absent),
    tree_lookup(T, X, P, Absent, Lookup).

%  sub_goals(?G, ?Parts, ?G1, ?Parts1): G is a control construct of the
%  compiled tests with the goals Parts; G1 the same with Parts1.
sub_goals((A, B), [A, B], (A1, B1), [A1, B1]).
sub_goals((A ; B), [A, B], (A1 ; B1), [A1, B1]).
sub_goals((A -> B), [A, B], (A1 -> B1), [A1, B1]).
sub_goals(\+ A, [A], \+ A1, [A1]).

%  sv_reads(+G, -Reads, ?Tail): the sv_value/5 goals of G, in order.
sv_reads(G, Rs0, Rs) :- var(G), !, Rs0 = Rs.
sv_reads(G, Rs0, Rs) :- sub_goals(G, Parts, _, _), !, foldl(sv_reads, Parts, Rs0, Rs).
sv_reads(G, [G|Rs], Rs) :- G = state:sv_value(_, _, _, X, _), compound(X), !.
sv_reads(_, Rs, Rs).

%  repeated(+Reads, -Rep): Read-P for each term read more than once (==),
%  P a fresh variable for its value.
repeated([], []).
repeated([R|Rs], Rep) :-
    R = state:sv_value(_, _, _, X, _),
    (   member(state:sv_value(_, _, _, Y, _), Rs), Y == X
    ->  exclude(reads(X), Rs, Rest), Rep = [R-_|Rep1]
    ;   Rest = Rs, Rep = Rep1
    ),
    repeated(Rest, Rep1).

reads(X, state:sv_value(_, _, _, Y, _)) :- Y == X.

cache_reads(_, G, G) :- var(G), !.
cache_reads(Rep, G0, G) :- sub_goals(G0, Parts0, G, Parts), !,
    maplist(cache_reads(Rep), Parts0, Parts).
cache_reads(Rep, state:sv_value(D, S, Def, X, V),
            ( nonvar(P) -> V = P ; state:sv_value(D, S, Def, X, V) )) :-
    member((state:sv_value(_, _, _, Y, _))-P, Rep), Y == X, !.
cache_reads(_, G, G).

%! compile_pre(+D, +Test, +Head, -Compiled, -Clause) is det.
%  compile_test/4 for the precondition of a method instance Head: each
%  way it holds that binds Head's variables the same way counts once
%  (Instances is a set). Only where answers can repeat is that checked
%  (distinct/2 keeps a table per call, alive as long as the call's choice
%  point: on a long depth-first refinement path, most of the live data);
%  elsewhere every answer is new already.
compile_pre(D, Test, Head, Compiled, (H :- G)) :-
    compile_test(D, Test, Compiled, (H :- G0)),
    (   unique_answers(D, Test, Head)
    ->  G = G0
    ;   term_variables(Head, W),
        G = distinct(W, G0)
    ).

%  distinct/2 links the library predicates it needs on its first call
%  (autoloading, several milliseconds); done when this module loads, so
%  that the first plan does not pay for it.
:- initialization(forall(distinct(X, member(X, [a, a])), true)).

%  unique_answers(+D, +Test, +Head): no two answers of Test bind the
%  variables of Head the same way: Test has no variable of its own, and is
%  a conjunction of tests each of whose answers is new: a state variable
%  (its entries are unique), a comparison, a type test, a test that binds
%  nothing (negation, forall), an if-then-else of such, or a rigid
%  relation given by distinct facts ('$rigid_set'/2). A disjunction, a
%  derived predicate or a rigid relation with rules may repeat an answer.
unique_answers(D, Test, Head) :-
    term_variables(Test, TV),
    term_variables(Head, HV),
    forall(member(V, TV), ( member(W, HV), W == V )),
    ua(Test, D).

ua(T, _) :- var(T), !, fail.
ua([], _) :- !.
ua([X|Xs], D) :- !, ua(X, D), ua(Xs, D).
ua((A, B), D) :- !, ua(A, D), ua(B, D).
ua((C -> T ; E), D) :- !, ua(C, D), ua(T, D), ua(E, D).
ua((C -> T), D) :- !, ua(C, D), ua(T, D).
ua((_ ; _), _) :- !, fail.
ua(\+ _, _) :- !.
ua(not(_), _) :- !.
ua(forall(_, _), _) :- !.
ua(true, _) :- !.
ua(false, _) :- !.
ua(isa(_, _), _) :- !.
ua(some(_, _), _) :- !, fail.
ua(free(_), _) :- !.
ua(T, _) :- compound(T), compound_name_arity(T, Op, 2),
    ( memberchk(Op, [=, \=]) ; state:compare_op(Op) ), !.
ua(T, D) :- state:state_var_term(D, T), !.
ua(T, D) :- callable(T), functor(T, N, A), D:'$rigid_set'(N, A).

%  untrue(+G0, -G): G0 without the `true` conjuncts ct/4 leaves (each
%  would be one more call per test).
untrue((A0, B0), G) :- !, untrue(A0, A), untrue(B0, B), conj(A, B, G).
untrue((C0 -> T0 ; E0), (C -> T ; E)) :- !, untrue(C0, C), untrue(T0, T), untrue(E0, E).
untrue((C0 -> T0), (C -> T)) :- !, untrue(C0, C), untrue(T0, T).
untrue((A0 ; B0), (A ; B)) :- !, untrue(A0, A), untrue(B0, B).
untrue(\+ A0, \+ A) :- !, untrue(A0, A).
untrue(G, G).

%! compile_body(+D, +Body0, -Body, -Clauses) is det.
%  Body with the tests of its if/2, if/3 and while/2 statements compiled.
compile_body(D, B0, B, Cs) :- cb(B0, D, B, Cs, []).

cb(V, _, V, Cs, Cs) :- var(V), !.
cb([], _, [], Cs, Cs) :- !.
cb([X|Xs], D, [Y|Ys], Cs0, Cs) :- !, cb(X, D, Y, Cs0, Cs1), cb(Xs, D, Ys, Cs1, Cs).
cb(if(C, T), D, if(CC, T1), [Cl|Cs0], Cs) :- !,
    compile_scan(D, C, CC, Cl, Cs0, Cs1), cb(T, D, T1, Cs1, Cs).
cb(if(C, T, E), D, if(CC, T1, E1), [Cl|Cs0], Cs) :- !,
    compile_scan(D, C, CC, Cl, Cs0, Cs1), cb(T, D, T1, Cs1, Cs2), cb(E, D, E1, Cs2, Cs).
cb(while(C, B), D, while(CC, B1), [Cl|Cs0], Cs) :- !,
    compile_scan(D, C, CC, Cl, Cs0, Cs1), cb(B, D, B1, Cs1, Cs).
cb(concurrent(Bs), D, concurrent(Bs1), Cs0, Cs) :- is_list(Bs), !,
    cb(Bs, D, Bs1, Cs0, Cs).
cb(S, _, S, Cs, Cs).

%  compile_scan(+D, +C, -CC, -Clause, -Cs0, ?Cs): compile_test/4 for the
%  condition of an if or while, whose first answer is all it is asked
%  for; a scan over a type gets a view too (view.pl): the fact
%  '$view'(Id, Spec) and the clause of the scan's rest, in Cs0-Cs.
compile_scan(D, C, CC, Cl, Cs0, Cs) :-
    compile_test(D, C, CC, Cl),
    CC = '$ct'(Id, Vars),
    (   view_spec(D, C, Vars, Spec, VCs)
    ->  append(['$view'(Id, Spec)|VCs], Cs, Cs0)
    ;   Cs0 = Cs
    ).

%  ct(+Test, +D, ?S, -Goal): Goal holds iff holds(D, S, Test).
ct(T, D, S, state:holds(D, S, T)) :- var(T), !.
ct([], _, _, true) :- !.
ct([X|Xs], D, S, (G1, G2)) :- !, ct(X, D, S, G1), ct(Xs, D, S, G2).
ct((A, B), D, S, (G1, G2)) :- !, ct(A, D, S, G1), ct(B, D, S, G2).
ct((C -> T ; E), D, S, (GC -> GT ; GE)) :- !,
    ct(C, D, S, GC), ct(T, D, S, GT), ct(E, D, S, GE).
ct((C -> T), D, S, (GC -> GT)) :- !, ct(C, D, S, GC), ct(T, D, S, GT).
ct((A ; B), D, S, (G1 ; G2)) :- !, ct(A, D, S, G1), ct(B, D, S, G2).
ct(\+ A, D, S, \+ G) :- !, ct(A, D, S, G).
ct(not(A), D, S, \+ G) :- !, ct(A, D, S, G).
ct(some(_, T), D, S, G) :- !, ct(T, D, S, G).
ct(forall(C, T), D, S, \+ (GC, \+ GT)) :- !, ct(C, D, S, GC), ct(T, D, S, GT).
ct(true, _, _, true) :- !.
ct(false, _, _, fail) :- !.
ct(X = Y, D, S, (GX, GY, VX = VY)) :- !, ce(X, D, S, VX, GX), ce(Y, D, S, VY, GY).
ct(X \= Y, D, S, (GX, GY, Differ)) :- !, ce(X, D, S, VX, GX), ce(Y, D, S, VY, GY),
    differ(VX, VY, Differ).
ct(isa(X, T), D, S, (GX, ( nonvar(VX) -> ( '$isa'(VX, T) -> true ) ; '$isa'(VX, T) ))) :- !, ce(X, D, S, VX, GX).
ct(free(R), D, S, state:holds(D, S, free(R))) :- !.
ct(T, D, S, (GX, GY, state:compare_values(Op, T, VX, VY))) :-
    compound(T), compound_name_arguments(T, Op, [X, Y]), state:compare_op(Op), !,
    ce(X, D, S, VX, GX), ce(Y, D, S, VY, GY).
ct(T, D, S, (GA, Test)) :-
    state:state_var_term(D, T), !,
    ca(T, D, S, T1, GA),
    functor(T, N, A),
    (   D:'$sv'(N, A, _, _, default(f))    % only its entries can be true
    ->  Test = state:true_f(S, D, T1)
    ;   Test = state:holds_state_var(D, S, T1)
    ).
ct(T, D, S, (GA, '$derived_c'(T1, S))) :-
    callable(T), functor(T, N, A), functor(H, N, A), D:'$derived'(H, _), !,
    ca(T, D, S, T1, GA).
ct(T, D, S, (GA, T1)) :-                   % a rigid relation of D itself
    ca(T, D, S, T1, GA).

%  differ(?X, ?Y, -Goal): Goal is X \= Y. Values are mostly atoms or
%  numbers, which \== compares in the clause itself; \=/2 is a call (one
%  inference; 4% of a blocks plan's), kept for the others.
differ(X, Y, ( atomic(X), atomic(Y) -> X \== Y ; X \= Y )).

%  ca(+T, +D, ?S, -T1, -Goal): T1 is T with its arguments evaluated.
ca(T, D, S, T1, G) :-
    (   compound(T)
    ->  compound_name_arguments(T, N, Args),
        foldl(ce_arg(D, S), Args, Vs, true, G),
        compound_name_arguments(T1, N, Vs)
    ;   T1 = T, G = true
    ).

ce_arg(D, S, X, V, G0, G) :- ce(X, D, S, V, GX), conj(G0, GX, G).

conj(true, G, G) :- !.
conj(G, true, G) :- !.
conj(A, B, (A, B)).

%  ce(+E, +D, ?S, -V, -Goal): after Goal, V is a value of E (eval/4).
ce(X, _, _, X, true) :- var(X), !.
ce(X, _, _, X, true) :- number(X), !.
ce(X, D, S, V, G) :- atom(X), !,
    (   D:'$sv'(X, 0, _, _, Def) -> G = state:sv_value(D, S, Def, X, V) ; V = X, G = true ).
ce(X, _, _, X, true) :- atomic(X), !.
ce(X, D, S, V, G) :-
    compound_name_arguments(X, N, Args), length(Args, A),
    foldl(ce_arg(D, S), Args, Vs, true, GA),
    compound_name_arguments(X1, N, Vs),
    (   D:'$sv'(N, A, _, _, Def)
    ->  conj(GA, state:sv_value(D, S, Def, X1, V), G)
    ;   state:arith(N, A)
    ->  conj(GA, state:arith_value(X, X1, V), G)
    ;   G = GA, V = X1
    ).
