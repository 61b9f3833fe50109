:- module(hreach,
          [ assert_hreach/1,         % +D
            hreach_on/1,             % +D
            hreach_ok/3,             % +D, +S, +Pending
            hreach_goals/2,          % +D, -Goals
            hfeasible_on/1,          % +D
            infeasible_inst/2        % +D, +Inst
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(assoc)).
:- use_module(library(varnumbers)).
:- use_module(library(nb_set)).
:- use_module(library(pairs)).
:- use_module(library(ordsets)).
:- use_module(state).
:- use_module(prune, [conjuncts/2]).
:- use_module(reach, []).

/** <module> Goal atoms the tasks left cannot reach, preconditions included

reach.pl fails a branch when no achiever of a false goal atom can still be
brought in by the tasks left. An achiever that can be brought in may still
be of no use: its precondition may need an atom that nothing left can make
true. Hiking (IPC 2020): a couple that stays behind when the others walk
on can never walk to the last place, since only the walks of later legs
remain, all from later places; the goal says so at the very end, and
depth-first search backtracks through every car and tent of every leg
first.

This module asks the question with preconditions, as relaxed planning
does (delete effects ignored), over the actions the tasks left can bring
in:

- the *reach* of a task: the action patterns its refinements can contain,
  found from the task down through every method whose rigid precondition
  (rigid relations given by facts, types, equalities) has an instance,
  its variables bound by that instance where it has at most 16; a step
  of any branch of a body counts. It depends on the task alone (rigid
  facts never change), so it is kept for each task ('$hr_reach'/2) for
  the whole search;
- a false goal atom is *reachable* when one of those actions can make it
  true (its effect unifies with it) with a precondition whose fluent
  atoms are true now, or reachable in turn, and whose rigid literals have
  an instance: a least fixpoint, computed back from the goal atoms by
  tabling (each atom a ground key, its variables numbered: some instance
  will do, so a question is answered once, yes or no).
  Negative literals, other state variables and anything else are taken
  to hold.

Both over-approximate what can happen, so a branch is failed only when no
plan below it exists: relaxed planning from the state, over a superset
of the actions that can still run, cannot make the atom true. The check
is made where reach.pl makes its own (nothing is pending but the task
entered and the top-level tasks after it), once a command has run since
the last; a question past its budget of tabled keys is answered yes. It is off in
domains where it cannot be sound: a step planned by classical planning
(`achieve/1`, goal methods), events, declared outcomes, effects of state
variables named only when they run, state assignments in method bodies
(an achiever the check would not see).

The same tabled fixpoint, over rigid literals alone, answers a second
question at every candidate: can each step of its body be refined at
all, in any state (infeasible_inst/2)? A method instance with a step
that cannot is dropped: a walk into a dead end of a static map.

Facts in the domain module D:

    '$hr_on'                 the check applies to the problem
    '$hf_on'                 some method could be infeasible (below)
    '$hr_feasible'(Key, Yes) whether a step can be refined at all (below)
    '$hr_reach'(Key, Achs)   the achievers a task can bring in, from its
                             action patterns (achiever_pairs/3), by the
                             variant_sha1/2 of the task; `all` when there
                             were too many patterns to know
*/

%! assert_hreach(+D) is det.
assert_hreach(D) :-
    retractall(D:'$hr_on'),
    retractall(D:'$hr_reach'(_, _)),
    retractall(D:'$hf_on'),
    retractall(D:'$hr_feasible'(_, _)),
    (   \+ reach:unmodelled(D),
        D:'$method'(task, T, H, _, Body, _, _),
        D:'$method_src'(task, T, H, Pre, _),
        plain_steps(Body, D, _),
        conjuncts(Pre, Cs), member(C, Cs), rigid_literal(D, C), C \= isa(_, _)
    ->  assertz(D:'$hf_on')
    ;   true
    ),
    (   D:'$goal_atom'(_),
        \+ reach:unmodelled(D),
        \+ reach:unknown_effects(D),
        \+ reach:unknown_body_writes(D),
        \+ D:'$body_assigns'                  % (a body's assignment would be an
    ->  assertz(D:'$hr_on')                   % achiever the check does not see)
    ;   true
    ).

hreach_on(D) :- D:'$hr_on'.

boolean_sv(D, G) :- functor(G, N, A), D:'$sv'(N, A, _, boolean, _).

%! hreach_goals(+D, -Goals) is det.
%  The goal atoms the check asks about (boolean state variables), in the
%  order a search starts them with (serpe_hreach_order, check/3).
hreach_goals(D, Goals) :- findall(G, ( D:'$goal_atom'(G), boolean_sv(D, G) ), Goals).

%! hreach_ok(+D, +S, +Pending) is semidet.
%  Every goal atom false in S is reachable over the actions the Pending
%  tasks (nothing else is left to refine) can bring in.
hreach_ok(D, S, Pending) :-
    (   pending_achievers(Pending, D, ByName) % (kept for each task: not budgeted)
    ->  catch(( check(D, S, ByName), R = ok ), hr_unreachable, R = unreachable),
        R == ok
    ;   true                                  % (too many to know: anything can come)
    ).

%  pending_achievers(+Tasks, +D, -ByName): the achievers the tasks can
%  bring in, by name (by_name/2); a lone task's kept with its reach.
pending_achievers([T], D, ByName) :- !,
    task_reach(D, T, R), R \== all,
    R = by_name(ByName).
pending_achievers(Ts, D, ByName) :-
    pending_reach(Ts, D, [], Achs),
    by_name(Achs, ByName).

check(D, S, ByName) :-
    b_setval(hreach_ctx, ctx(D, S, ByName)),
    abolish_all_tables,
    nb_getval(serpe_hreach_order, Order),
    (   first_unreachable(Order, D, S, Yes, Culprit)
    ->  abolish_all_tables,
        exclude(==(Culprit), Order, Rest0),
        subtract(Rest0, Yes, Rest),
        append([Culprit|Rest], Yes, Order1),
        nb_setval(serpe_hreach_order, Order1),
        throw(hr_unreachable)
    ;   abolish_all_tables
    ).

%  first_unreachable(+Goals, +D, +S, -Yes, -G): G is a goal atom of
%  Goals false in S that cannot be reached, Yes those answered yes before
%  it. The goal atoms are asked in two rounds, each question within a
%  budget of 100 keys, then of 1,000 for those left open: an atom that
%  cannot be reached usually fails soon, its achievers few, while proving
%  a reachable one can take long. A key past the budget is answered yes
%  unasked, and its table keeps that answer for the rest of the round: a
%  question after it then finds the keys the atoms share answered at once
%  (a no is still a no: an answer yes that was not proved only makes more
%  atoms reachable), and one answered yes after it is left open for the
%  next round, which starts from empty tables. The order of the goal atoms
%  (serpe_hreach_order) puts the last one found unreachable first, then
%  those not asked, then those answered yes. (Hiking p30: 30 couples, each
%  asked within 100 keys and the tables dropped after each question past
%  them, 5,600 keys a check, 0.35 s; now 190 where it prunes. Those
%  answered yes but left open used to stay ahead of those not asked, and
%  were asked again first, one more at each leg: 119 M -> 100 M
%  inferences in all.)
first_unreachable(Goals, D, S, Yes, G) :-
    exclude(true_in(D, S), Goals, False),
    nb_setval(hreach_keys, 0),
    rounds([100, 1000], False, [], Yes0, G),
    reverse(Yes0, Yes1),
    list_to_set(Yes1, Yes).

rounds([B|Bs], Goals, Y0, Y, G) :-
    nb_setval(hreach_hit, false),
    ask(Goals, B, Y0, Y1, Open, Found),
    (   Found = found(G) -> Y = Y1
    ;   Open \== [], Bs \== []
    ->  abolish_all_tables,
        rounds(Bs, Open, Y1, Y, G)
    ).

%  ask(+Goals, +Budget, +Yes0, -Yes, -Open, -Found): each goal atom asked
%  with Budget more keys (reachable_key/1); one found reachable once a key
%  went past a budget in this round (hreach_hit) is asked again in the
%  next round; one found unreachable is not (the budget only adds answers).
ask([], _, Y, Y, [], none).
ask([G|Gs], B, Y0, Y, Open, Found) :-
    nb_getval(hreach_keys, N0), L is N0 + B,
    nb_setval(hreach_limit, L),
    (   reachable(G)
    ->  (   nb_getval(hreach_hit, true)
        ->  Open = [G|Open1], ask(Gs, B, [G|Y0], Y, Open1, Found)
        ;   ask(Gs, B, [G|Y0], Y, Open, Found)
        )
    ;   Y = Y0, Open = [], Found = found(G)
    ).

true_in(D, S, G) :- state_var_value(D, S, G, t).

%  by_name(+Pairs, -ByName): the achievers in an AVL by the name/arity of
%  what they make true, each name's as list(Achs), or, when there are 8
%  or more and an argument position tells them apart (4 or more objects
%  there), as ix(I, ByValue, Open, Achs): ByValue an AVL from the object
%  at position I to the achievers that have it there, Open those with a
%  variable there, both as N-Ach in the order of Achs (N its position),
%  so that an atom with an object at I meets only the achievers that can
%  make it true (Hiking p30: an atom at_person(guy0, place12) among some
%  35 achievers of at_person/2 by leg and person, 40 million steps of a
%  list in a 26 s search).
by_name(Pairs, ByName) :-
    keysort(Pairs, Sorted),
    group_pairs_by_key(Sorted, Groups),
    maplist(index_achievers, Groups, Indexed),
    list_to_assoc(Indexed, ByName).

index_achievers(Key-Achs, Key-E) :-
    (   Key = _/Ar, integer(Ar), Ar > 0,
        length(Achs, Len), Len >= 8,
        best_position(Ar, Achs, I)
    ->  findall(N-A, nth1(N, Achs, A), NAs),
        partition(bound_at(I), NAs, Bound, Open),
        findall(V-NA, ( member(NA, Bound), NA = _-ach(X, _, _), arg(I, X, V) ), VPs),
        keysort(VPs, SortedVPs),
        group_pairs_by_key(SortedVPs, VGroups),
        list_to_assoc(VGroups, ByValue),
        E = ix(I, ByValue, Open, Achs)
    ;   E = list(Achs)
    ).

bound_at(I, _-ach(X, _, _)) :- nonvar(X), arg(I, X, V), atomic(V).

%  best_position(+Arity, +Achs, -I): the argument position where the
%  achievers' effects have the most distinct objects, at least 4.
best_position(Ar, Achs, I) :-
    findall(K-I0, ( between(1, Ar, I0),
                    findall(V, ( member(ach(X, _, _), Achs), nonvar(X), arg(I0, X, V), atomic(V) ), Vs),
                    sort(Vs, Set), length(Set, K0), K is -K0 ), Ks),
    keysort(Ks, [NegK-I|_]),
    NegK =< -4.

%  achievers(+Entry, +G, -Achs): the achievers of an entry of by_name/2
%  whose effect can be G.
achievers(list(Achs), _, Achs).
achievers(ix(I, ByValue, Open, All), G, Achs) :-
    arg(I, G, V),
    (   atomic(V)
    ->  ( get_assoc(V, ByValue, Bound) -> ord_union(Bound, Open, NAs) ; NAs = Open ),
        pairs_values(NAs, Achs)
    ;   Achs = All
    ).

entry_achievers(list(Achs), Achs).
entry_achievers(ix(_, _, _, Achs), Achs).

name_of(A, N/Ar) :- ( compound(A) -> functor(A, N, Ar) ; N = A, Ar = 0 ).

%  pending_reach(+Tasks, +D, +Acts0, -Acts): the union of their reaches;
%  fails when one is `all`.
pending_reach([], _, Acts, Acts).
pending_reach([T|Ts], D, Acts0, Acts) :-
    task_reach(D, T, by_name(BN)),
    assoc_to_list(BN, KEs),
    findall(K-A, ( member(K-E, KEs), entry_achievers(E, As), member(A, As) ), R),
    append(R, Acts0, Acts1),
    pending_reach(Ts, D, Acts1, Acts).

task_reach(D, T0, R) :-
    copy_term(T0, T, _),                      % (no attributes: type checks
    variant_sha1(T, K),                       % waiting on a variable)
    (   D:'$hr_reach'(K, R0)
    ->  R = R0
    ;   empty_nb_set(Seen),
        add_nb_set(T, Seen),
        (   call_with_inference_limit(close_reach([T], D, Seen, [], R0, 0), 2000000, L),
            L \== inference_limit_exceeded
        ->  R1 = R0
        ;   R1 = all                          % (too costly to know)
        ),
        (   R1 == all -> R2 = all ; achiever_pairs(R1, D, Ps), by_name(Ps, BN), R2 = by_name(BN) ),
        assertz(D:'$hr_reach'(K, R2)),
        R = R2
    ).

%  achiever_pairs(+Acts, +D, -Pairs): for each add effect X of an action
%  pattern of Acts, Key-ach(X, Rigid, Fluent), Key X's name/arity (`any`
%  for an effect whose state variable is named only when it runs), Rigid
%  and Fluent the rigid literals and the boolean atoms of its
%  precondition, sharing X's variables.
achiever_pairs(Acts, D, Pairs) :-
    findall(Key-ach(X, Rs, Fs),
            ( member(A0, Acts), copy_term(A0, A),
              D:'$action_src'(A, Pre, Eff, _),
              reach:effect_sets(Eff, X, V),
              (   var(X) -> Key = any ; V \== f, name_of(X, Key) ),
              conjuncts(Pre, Cs),
              include(rigid_literal(D), Cs, Rs0),
              simplify_rigid(Rs0, D, X, Rs),
              convlist(fluent_atom(D), Cs, Fs0),
              partition(ground, Fs0, G, O), append(G, O, Fs) ),   % (ground ones fail soonest)
            Pairs).

%  simplify_rigid(+Rs0, +D, +X, -Rs): an achiever's rigid literals as
%  rigid_holds_all/2 would test them once its effect X is bound, without
%  those it never needs to: a ground one is tested now (the achiever is
%  dropped if it fails), and a type test or an inequality whose variables
%  neither X nor an earlier literal can bind holds whenever it is tested
%  (rigid_holds/2: it has nothing to compare). Fails if a ground literal
%  fails. (Hiking: nine literals of walk_together, three left; 16 calls
%  of rigid_holds/2 a key, 5.)
simplify_rigid(Rs0, D, X, Rs) :-
    term_variables(X, Bound0),
    simplify_rigid_(Rs0, D, Bound0, Rs).

simplify_rigid_([], _, _, []).
simplify_rigid_([R|Rs0], D, Bound, Rs) :-
    (   ground(R)
    ->  rigid_holds(D, R),
        simplify_rigid_(Rs0, D, Bound, Rs)
    ;   vacuous(R, Bound)
    ->  simplify_rigid_(Rs0, D, Bound, Rs)
    ;   Rs = [R|Rs1],
        term_variables(R, Vs),
        append(Vs, Bound, Bound1),
        simplify_rigid_(Rs0, D, Bound1, Rs1)
    ).

%  vacuous(+R, +Bound): R holds by rigid_holds/2 whatever its unbound
%  variables are, as long as none of Bound is among them.
vacuous(isa(V, _), Bound) :- var(V), \+ var_member(V, Bound).
vacuous((A \= B), Bound) :- term_variables(A-B, Vs), member(V, Vs), \+ var_member(V, Bound), !.

var_member(V, Vs) :- member(W, Vs), W == V, !.

%  close_reach(+Todo, +D, +Seen, +Acts0, -Acts, +N): the action patterns
%  below the task patterns Todo (Seen: an nb_set of every pattern met, by
%  variant). More than 4,000 patterns, or 2 million inferences
%  (task_reach/3): `all`.
close_reach([], _, _, Acts, Acts, _) :- !.
close_reach(_, _, _, _, all, N) :- N > 4000, !.
close_reach([P|Todo], D, Seen, Acts0, Acts, N) :-
    (   is_command(D, P)
    ->  Acts1 = [P|Acts0], New = []
    ;   findall(S, method_step(D, P, S), Ss),
        include(new_pattern(Seen), Ss, New),
        Acts1 = Acts0
    ),
    append(Todo, New, Todo1),
    length(New, K), N1 is N + K + 1,
    close_reach(Todo1, D, Seen, Acts1, Acts, N1).

new_pattern(Seen, S) :- add_nb_set(S, Seen, true).

is_command(D, P) :-
    (   compound(P) -> functor(P, N, A) ; atom(P), N = P, A = 0 ),
    D:'$command'(N, A).

%  method_step(+D, +P, -Step): a step of a method for task pattern P, with
%  the bindings its rigid precondition makes.
method_step(D, P, Step) :-
    copy_term(P, T, _),
    D:'$method'(task, T, H, _, Body, Types, _),
    D:'$method_src'(task, T, H, Pre, _),
    rigid_bind(D, Pre, Types),
    reach:body_steps(Body, D, Steps),
    member(Step, Steps).

%  rigid_bind(+D, +Pre, +Types): Pre's rigid literals (rigid relations
%  given by facts, equalities of objects and variables, inequalities,
%  and the types of bound variables) have an instance; its variables are
%  bound to it when there are at most 16 (else they stay unbound: any one
%  may do). An unbound variable's type is not enumerated: it binds
%  nothing that a fluent atom's match would not.
rigid_bind(D, Pre, Types) :-
    conjuncts(Pre, Cs),
    include(rigid_literal(D), Cs, Rs),
    findall(V-Ty, ( member(V-Ty, Types), atom(Ty), D:'$type'(Ty) ), TyCs),
    bind_instances(Rs-TyCs, ( maplist(rigid_holds(D), Rs), maplist(type_holds(D), TyCs) )).

%  bind_instances(+Term, :Goal): Goal has a solution; Term's variables are
%  bound to each of its solutions in turn when it has at most 16, else
%  left unbound.
bind_instances(T, Goal) :-
    term_variables(T, Vs),
    findnsols(17, Vs, Goal, Sols), !,
    Sols = [_|_],
    length(Sols, K),
    ( K =< 16 -> member(Vs, Sols) ; true ).

rigid_literal(D, C) :-
    nonvar(C),
    (   C = isa(_, _) -> true
    ;   C = (_ = _) -> true
    ;   C = (_ \= _) -> true
    ;   callable(C), functor(C, N, A), D:'$rigid_set'(N, A)
    ).

rigid_holds(D, C) :-
    (   C = isa(X, Ty) -> ( var(X) -> true ; atom(Ty), D:'$type'(Ty) -> D:'$isa'(X, Ty) ; true )
    ;   C = (X = Y) -> ( simple(D, X), simple(D, Y) -> X = Y ; true )
    ;   C = (X \= Y) -> ( ground(X-Y) -> X \== Y ; true )
    ;   D:C
    ).

type_holds(D, V-Ty) :- ( var(V) -> true ; D:'$isa'(V, Ty) ).

simple(D, X) :- ( var(X) -> true ; number(X) -> true ; atom(X), state:own_value(D, X), \+ D:'$derived'(X, _) ).

%  reachable(+G): some instance of boolean atom G (partly bound) is true
%  in the state of the check or can be made true by one of its achievers
%  from atoms that are reachable in turn (hreach_ctx: ctx(D, S, ByName)).
%  The question is a ground key (G with its variables numbered), tabled:
%  the least fixpoint, cycles included, each key answered once a check.
%  Below the top no cut or negation touches a tabled call, which would
%  take the answers of a table still open in a cycle as final.
reachable(G) :-
    copy_term_nat(G, K),                      % (attributes left behind)
    numbervars(K, 0, _),
    reachable_key(K).

:- table reachable_key/1.

reachable_key(K) :-
    (   within_budget
    ->  reachable_key_(K)
    ;   nb_setval(hreach_hit, true)           % (past the budget: yes, not asked)
    ).

%  within_budget: one more tabled key fits the question's budget
%  (hreach_keys counted against hreach_limit).
within_budget :-
    nb_getval(hreach_keys, N0), N is N0 + 1, nb_setval(hreach_keys, N),
    nb_getval(hreach_limit, L),
    N =< L.

reachable_key_(K) :-
    b_getval(hreach_ctx, ctx(D, S, ByName)),
    varnumbers(K, G),
    (   (   ground(G) -> state_var_value(D, S, G, t)
        ;   \+ \+ state:true_entries(D, S, G)  % (defaults included)
        )
    ->  true
    ;   achieved(D, ByName, G)
    ).

achieved(D, ByName, G) :-
    name_of(G, Key),
    (   get_assoc(Key, ByName, E), achievers(E, G, Achs)
    ;   get_assoc(any, ByName, E), entry_achievers(E, Achs)
    ),
    member(Ach0, Achs),
    \+ \+ ( Ach0 = ach(X0, _, _), ( var(X0) -> true ; X0 = G ) ),
    copy_term(Ach0, ach(X, Rs, Fs)),
    ( var(X) -> true ; X = G ),
    rigid_holds_all(D, Rs),
    maplist(reachable, Fs).                   % (no cut, no negation: the
                                              % tables of a cycle complete)

%  rigid_holds_all(+D, +Rs): rigid_bind/3 on literals already picked.
rigid_holds_all(_, []) :- !.
rigid_holds_all(D, Rs) :-
    (   ground(Rs)                            % (a test: nothing to bind)
    ->  maplist(rigid_holds(D), Rs)
    ;   bind_instances(Rs, maplist(rigid_holds(D), Rs))
    ).

%  fluent_atom(+D, +C, -L): literal C of a precondition asks that boolean
%  state variable L be true (C is L or L = t).
fluent_atom(D, C, L) :-
    nonvar(C),
    (   C = (L = V) -> V == t ; L = C ),
    callable(L), \+ L = (_ = _), \+ L = (\+ _),
    functor(L, N, A), D:'$sv'(N, A, _, boolean, _).

%! hfeasible_on(+D) is semidet.
%  Some method has a rigid literal in its precondition and a body that is
%  a plain sequence of steps: infeasible_inst/2 has something to find.
hfeasible_on(D) :- D:'$hf_on'.

%! infeasible_inst(+D, +Inst) is semidet.
%  Method instance Inst has a plain body one of whose steps can never be
%  refined: no finite refinement of it has every method's rigid
%  precondition and every command's hold (infeasible/2). Such an instance
%  is no candidate in any state. Hiking (IPC 2020): of the two ways on
%  from the first place, the walk to place1 through place10 was tried,
%  every leg of it with every car and tent, though no way leads back.
infeasible_inst(D, inst(_, _, Body, _)) :-
    plain_steps(Body, D, Steps),
    member(S, Steps),
    infeasible(D, S), !.

%  infeasible(+D, +Step): no instance of Step (a task or a command) has a
%  finite refinement whose rigid literals hold. Kept for each step
%  ('$hr_feasible'(Key, Yes)); found by the least fixpoint over ground
%  keys (feasible_key/1, tabled: a step's variables numbered, some
%  instance will do), within 2,000 keys (a key past them is feasible,
%  unasked: no exception runs through the tables).
%  A top-level tabled call completes its tables before it answers, so
%  committing to its first answer is safe.
infeasible(D, S) :-
    copy_term(S, K, _), numbervars(K, 0, _),
    variant_sha1(K, H),
    (   D:'$hr_feasible'(H, Yes)
    ->  Yes == false
    ;   b_setval(hreach_dom, D),
        nb_setval(hreach_keys, 0), nb_setval(hreach_limit, 2000),
        ( feasible_key(K) -> Yes = true ; Yes = false ),
        assertz(D:'$hr_feasible'(H, Yes)),
        abolish_all_tables,
        Yes == false
    ).

:- table feasible_key/1.

feasible_key(K) :-
    (   within_budget -> feasible_key_(K) ; true ).   % (past the budget: feasible, not asked)

feasible_key_(K) :-
    b_getval(hreach_dom, D),
    varnumbers(K, S),
    (   is_command(D, S)
    ->  copy_term(S, A),
        D:'$action_src'(A, Pre, _, _),
        rigid_bind(D, Pre, [])
    ;   copy_term(S, T),
        D:'$method'(task, T, H, _, Body, Types, _),
        D:'$method_src'(task, T, H, Pre, _),
        rigid_bind(D, Pre, Types),
        (   plain_steps(Body, D, Steps)
        ->  maplist(step_feasible, Steps)
        ;   true                              % (a body with control: not judged)
        )
    ).

step_feasible(S) :- copy_term(S, K), numbervars(K, 0, _), feasible_key(K).

%  plain_steps(+Body, +D, -Steps): Body is a sequence of subtasks and
%  commands only (nested sequences flattened); fails for any other
%  statement (a branch, a loop, an assignment, `achieve`, `fail`, ...).
plain_steps(B, D, Steps) :- phrase(plain(B, D), Steps).

plain(V, _) --> { var(V) }, !, { fail }.
plain([], _) --> !.
plain([X|Xs], D) --> !, plain(X, D), plain(Xs, D).
plain(S, D) --> { callable(S), \+ reach:control(S), reach:generalise(D, S, G) }, [G].
