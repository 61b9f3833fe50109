:- module(state,
          [ state_empty/1,             % -S
            state_from_pairs/2,        % +Pairs, -S
            state_pairs/2,             % +S, -Pairs
            state_var_value/4,         % +D, +S, ?SV, ?V
            state_assign/4,            % +S0, +SV, +V, -S
            state_set/5,               % +D, +S0, +SV, +V, -S
            own_value/2,               % +D, @X
            apply_effects/5,           % +D, +Effects, +S0, -Assigns, -S
            state_var_term/2,          % +D, @Term
            same_state/3,              % +D, +S1, +S2
            state_diff/3,              % +S0, +S, -Diff
            eval/4,                    % +D, +S, +Expr, -Value
            holds/3,                   % +D, +S, +Test
            holds_once/3,              % +D, +S, +Test
            holds_answer/4,            % +D, +S, +Test, -Answer
            action_model/5,            % +D, +A, -Pre, -Eff, -Cost
            action_applicable/3,       % +D, +S, +A
            gamma/5,                   % +D, +S0, +A, -S, -Cost
            gamma_assignments/4,       % +D, +S0, +A, -Pairs
            outcome_state/4,           % +D, +A, +S1, -S
            isa/3,                     % +D, ?Object, ?Type
            effects/4,                 % +Effects, +D, +S, -Assigns
            count_solutions/2          % :Goal, -N
          ]).
:- use_module(library(assoc)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(view).

:- meta_predicate count_solutions(0, -).

%! count_solutions(:Goal, -N) is det.
%  N is the number of solutions of Goal: aggregate_all(count, Goal, N)
%  without library(aggregate), which is loaded when first called and
%  costs 11 ms then (a search's first goal-protection check, a second
%  planning call's forget_trees).
count_solutions(Goal, N) :-
    C = count(0),
    (   call(Goal), arg(1, C, N0), N1 is N0 + 1, nb_setarg(1, C, N1), fail
    ;   arg(1, C, N)
    ).

/** <module> States ξ, expressions, tests and the action models γ

A state assigns values to ground state-variable terms. It is represented
as `state(Tree, Hash)`: Tree is an AVL tree (library(assoc)) from the
ground state-variable term to its value. Reads and updates cost O(log n);
keys are in standard order, so the entries of one state variable (same
name and arity), and those with the same leading arguments, are contiguous
and a partly bound pattern visits only their subtree; a state is a persistent value, so SeRPE keeps
every state it passes through without copying it, and backtracking simply
returns to an older state. Hash is a Zobrist-style hash of the entries
(the xor of term_hash(SV-V) over entries whose value is not `f`), kept up
to date in O(1) by each assignment, so that SeRPE can notice that it is
back in a state it has seen (two states with equal hashes are compared
before anything is concluded).

A third, `part(Assoc)`, is a partial state for the ASP engine's grounder
(ground.pl): reading a state variable it does not know throws
`sym_need(SV)`.

A second representation, `db(M, K)`, keeps the values as facts
`M:'$sv_value'(K, Hash, SV, V)` of a module M: it is the state of an
acting session (Rae's ξ, the simulated world), updated in place between
calls from Python. state_assign/4 on it is destructive (not undone on
backtracking), so search works on `state/1` values only.

A state variable with no entry takes its declared default (if any), so a
domain need not list, say, `view(r1, l) = f` for every location.

Everything here takes the domain D (the module a domain was loaded into)
explicitly; there is no global "current domain". The domain's facts are
`'$sv'(Name, Arity, ArgTypes, Range, Default)`, `'$action'/4`,
`'$derived'/2` and `'$isa'/2`, written by domain.pl.
*/

%! state_empty(-S) is det.
state_empty(state(T, 0)) :- empty_assoc(T).

%! state_from_pairs(+Pairs, -S) is det.
%  Pairs is a list of SV-Value with ground SV.
state_from_pairs(Pairs, S) :-
    state_empty(S0),
    foldl(put_pair, Pairs, S0, S).
put_pair(SV-V, S0, S) :- state_assign(S0, SV, V, S).

%! state_pairs(+S, -Pairs) is det.
%  All explicit entries of S in standard order of their state variables.
state_pairs(db(M, K), Pairs) :- !,
    findall(SV-V, M:'$sv_value'(K, _, SV, V), Pairs0),
    msort(Pairs0, Pairs).
state_pairs(state(T, _), Pairs) :-
    assoc_to_list(T, Pairs).

%! state_assign(+S0, +SV, +V, -S) is det.
%  S is S0 with ground state variable SV set to V.
state_assign(db(M, K), SV, V, S) :- !,
    S = db(M, K),
    term_hash(SV, H),
    retractall(M:'$sv_value'(K, H, SV, _)),
    assertz(M:'$sv_value'(K, H, SV, V)).
state_assign(state(T0, H0), SV, V, S) :-
    (   entry_value(T0, SV, Old)
    ->  (   Old == V
        ->  S = state(T0, H0)             % unchanged: the same state, so that
        ;   entry_hash(SV, Old, HO),      % comparing it with its parent is
            rehash(H0, HO, SV, V, H),     % one identity test
            replace_entry(T0, SV, V, T),  % the shape stays: no rebalancing
            S = state(T, H)
        )
    ;   assign_new(T0, H0, 0, SV, V, S)
    ).

%  entry_value(+T, +Key, -V): Key's value in AVL T, by the tree search in C
%  that get_assoc/3 makes, without its call. (A walk in Prolog that finds
%  the old value as it replaces it costs twice for a new key, which most
%  assignments of the HDDL domains are: Towers 12.05 M -> 12.61 M
%  inferences.)
:- if(current_predicate(system:'$btree_find_node'/5)).
entry_value(T, Key, V) :-
    T \== t, '$btree_find_node'(Key, T, 0x010405, N, =), arg(2, N, V).
:- else.
entry_value(T, Key, V) :- get_assoc(Key, T, V).
:- endif.

%  replace_entry(+T0, +Key, +V, -T): T is AVL T0, which has Key, with V
%  as Key's value. The shape does not change, so nothing is rebalanced
%  (put_assoc/4 on a key it has rebalances a path that needs none). One
%  call a level: the comparison's three cases in the clause itself, not in
%  a second predicate (a third fewer inferences, 0.47 -> 0.32 s for 200,000
%  replacements in a tree of 2,000 keys).
replace_entry(t(K, V0, B, L, R), Key, V, T) :-
    compare(O, Key, K),
    (   O == (<) -> T = t(K, V0, B, L1, R), replace_entry(L, Key, V, L1)
    ;   O == (>) -> T = t(K, V0, B, L, R1), replace_entry(R, Key, V, R1)
    ;   T = t(K, V, B, L, R)
    ).

assign_new(T0, H0, HO, SV, V, state(T, H)) :-
    rehash(H0, HO, SV, V, H),
    put_assoc(SV, T0, V, T).

%  rehash(+H0, +HOld, +SV, +V, -H): the state hash once SV's entry, whose
%  hash was HOld (0 for none), becomes SV = V.
rehash(H0, HO, SV, V, H) :-
    entry_hash(SV, V, HN),
    H is H0 xor HO xor HN.

%! state_set(+D, +S0, +SV, +V, -S) is det.
%  state_assign/4 knowing the domain: setting a state variable whose
%  default is f to f removes its entry, so that the entries of a
%  state variable that many actions make false (at/2, on/2 in HDDL
%  domains) do not pile up in the tree, and a partly bound pattern visits
%  only the true ones. Lookups give the same values either way.
state_set(D, S0, SV, V, S) :-
    (   V == f, S0 = state(_, _),
        functor(SV, N, A), D:'$sv'(N, A, _, _, default(f))
    ->  drop_entry(S0, SV, S)
    ;   state_assign(S0, SV, V, S)
    ).

%  drop_entry(+S0, +SV, -S): S0 = state(T, H) without SV's entry.
drop_entry(state(T0, H0), SV, S) :-
    (   del_assoc(SV, T0, Old, T)
    ->  entry_hash(SV, Old, HO), H is H0 xor HO, S = state(T, H)
    ;   S = state(T0, H0)
    ).

entry_hash(_, f, 0) :- !.
entry_hash(SV, V, H) :- term_hash(SV-V, H).

%! same_state(+D, +S1, +S2) is semidet.
%  S1 and S2 give every state variable the same value: equal hashes and
%  the same entries, an entry `f` of a boolean with default f counting as
%  no entry.
same_state(D, state(T1, H), state(T2, H)) :-
    (   T1 == T2                          % the same tree (shape and entries)
    ->  true
    ;   assoc_to_list(T1, L1), assoc_to_list(T2, L2),
        (   L1 == L2                      % the same entries, another shape
        ->  true
        ;   ( memberchk(_-f, L1) ; memberchk(_-f, L2) )
        ->  significant(D, T1, E), significant(D, T2, E)   % f entries may
        )                                 % stand for no entry
    ).

significant(D, T, Entries) :-
    findall(SV-V, ( gen_assoc(SV, T, V), functor(SV, N, A),
                    \+ ( V == f, D:'$sv'(N, A, _, _, default(f)) ) ), Entries).

%! state_diff(+S0, +S, -Diff) is det.
%  Diff: the entries of S that differ from S0's, in key order, SV-V, and
%  SV-'$gone' for an entry of S0 that S has not. Equal states give equal
%  diffs from the same S0 (whatever the shapes of their trees; an entry
%  `f` and no entry count as different here, so two states that differ
%  only in that get different diffs). Subtrees the two share are skipped
%  at once: a state a few steps from S0 costs a few paths, also where
%  insertions and deletions rebalanced the tree (a rotation gives a
%  subtree a new root but keeps its children).
state_diff(state(T0, _), state(T1, _), Diff) :-
    stream_diff([T0], [T1], Diff, []).

%  stream_diff(+A, +B, -D0, ?D): A and B are the rest of an in-order walk
%  of each tree: subtrees not yet opened and entries e(K, V). Two equal
%  items are skipped whole (a subtree both trees share is one identity
%  test); otherwise a subtree is opened, of the two the one whose root key
%  is greater, since the other may be a subtree on its left.
stream_diff([], B, D0, D) :- !, stream_entries(B, new, D0, D).
stream_diff(A, [], D0, D) :- !, stream_entries(A, gone, D0, D).
stream_diff([X|A], [Y|B], D0, D) :-
    (   X == Y -> stream_diff(A, B, D0, D)
    ;   X == t -> stream_diff(A, [Y|B], D0, D)
    ;   Y == t -> stream_diff([X|A], B, D0, D)
    ;   X = t(KX, VX, _, LX, RX)
    ->  (   Y = t(KY, VY, _, LY, RY)
        ->  compare(O, KX, KY),
            (   O == (=)
            ->  stream_diff([LX, e(KX, VX), RX|A], [LY, e(KY, VY), RY|B], D0, D)
            ;   O == (<)
            ->  stream_diff([X|A], [LY, e(KY, VY), RY|B], D0, D)
            ;   stream_diff([LX, e(KX, VX), RX|A], [Y|B], D0, D)
            )
        ;   stream_diff([LX, e(KX, VX), RX|A], [Y|B], D0, D)
        )
    ;   Y = t(KY, VY, _, LY, RY)
    ->  stream_diff([X|A], [LY, e(KY, VY), RY|B], D0, D)
    ;   X = e(KX, VX), Y = e(KY, VY),
        compare(O, KX, KY),
        (   O == (=)
        ->  ( VX == VY -> D0 = D1 ; D0 = [KY-VY|D1] ),
            stream_diff(A, B, D1, D)
        ;   O == (<)
        ->  D0 = [KX-'$gone'|D1], stream_diff(A, [Y|B], D1, D)
        ;   D0 = [KY-VY|D1], stream_diff([X|A], B, D1, D)
        )
    ).

%  stream_entries(+Items, +How, -D0, ?D): the entries of Items in order,
%  as SV-V (new) or SV-'$gone' (gone).
stream_entries([], _, D, D).
stream_entries([X|Xs], How, D0, D) :-
    (   X == t -> D1 = D0
    ;   X = e(K, V) -> entry_out(How, K, V, D0, D1)
    ;   X = t(K, V, _, L, R),
        stream_entries([L], How, D0, D2),
        entry_out(How, K, V, D2, D3),
        stream_entries([R], How, D3, D1)
    ),
    stream_entries(Xs, How, D1, D).

entry_out(new, K, V, [K-V|D], D).
entry_out(gone, K, _, [K-'$gone'|D], D).

%! state_var_term(+D, @Term) is semidet.
%  Term is an instance of a state variable declared in D.
state_var_term(D, T) :-
    (   atom(T) -> D:'$sv'(T, 0, _, _, _)
    ;   compound(T), compound_name_arity(T, N, A), D:'$sv'(N, A, _, _, _)
    ).

%! state_var_value(+D, +S, ?SV, ?V) is nondet.
%  SV has value V in S. A partly instantiated SV enumerates the matching
%  state variables: over the objects of its argument types when it has a
%  default, else over the explicit entries of S.
state_var_value(D, S, SV, V) :-
    functor(SV, N, A),
    D:'$sv'(N, A, ArgTypes, _, Default),
    (   ground(SV)
    ->  entry(S, SV, Default, V0), V = V0
    ;   Default = default(_), enumerable(D, SV, ArgTypes)
    ->  enumerate_args(D, SV, ArgTypes),
        entry(S, SV, Default, V)
    ;   S = part(_)
    ->  part_entries(D, S, SV, ArgTypes, Default, V)
    ;   explicit_entry(S, SV, V)
    ).

%  entry(+S, +SV, +Default, -V): the value of ground SV in either
%  representation, its default when it has no entry.
entry(state(T, _), SV, Default, V) :- lookup(T, SV, Default, V).
entry(part(A), SV, _, V) :-              % a partial state (ground.pl)
    (   get_assoc(SV, A, V0)
    ->  V0 \== '$undef', V = V0
    ;   throw(sym_need(SV))
    ).
entry(db(M, K), SV, Default, V) :-
    term_hash(SV, H),
    (   M:'$sv_value'(K, H, SV, V0) -> V = V0 ; Default = default(V) ).
entry(rec(S, Log), SV, Default, V) :-    % a state that notes its reads (view.pl)
    view:noted(Log, SV),
    entry(S, SV, Default, V).

%  explicit_entry(+S, ?SV, ?V): the entries of S that unify with SV.
explicit_entry(state(T, _), SV, V) :- matching(SV, T, V).
explicit_entry(db(M, K), SV, V) :- M:'$sv_value'(K, _, SV, V).
explicit_entry(rec(S, Log), SV, V) :-    % a pattern: no view can follow it
    nb_setarg(1, Log, pattern),
    explicit_entry(S, SV, V).

%  part_entries: the state variables matching SV in standard order (the
%  order a state's AVL gives), each read from the partial state.
part_entries(D, S, SV, ArgTypes, Default, V) :-
    findall(SV, enumerate_args(D, SV, ArgTypes), L0),
    msort(L0, L),
    member(SV, L),
    entry(S, SV, Default, V).

lookup(T, SV, Default, V) :-
    (   get_assoc(SV, T, V0)
    ->  V = V0
    ;   Default = default(V)
    ).

enumerable(D, SV, Types) :-
    SV =.. [_|Args],
    forall(( nth1(K, Args, X), var(X) ), ( nth1(K, Types, Ty), D:'$type'(Ty) )).

enumerate_args(D, SV, Types) :-
    SV =.. [_|Args],
    enum_args(Args, Types, D).
enum_args([], [], _).
enum_args([X|Xs], [T|Ts], D) :-
    (   var(X) -> D:'$isa'(X, T) ; true ),
    enum_args(Xs, Ts, D).

%  true_entries(+D, +S, ?SV): SV (partly bound) has the value t in S. For
%  a state variable whose default is not t, only the explicit entries can
%  be t, so only they are visited.
true_entries(D, S, SV) :-
    functor(SV, N, A),
    D:'$sv'(N, A, _, _, Default),
    (   Default == default(t)
    ->  state_var_value(D, S, SV, t)
    ;   S = state(T, _)
    ->  matching(SV, T, t)
    ;   state_var_value(D, S, SV, t)
    ).

%  matching(?Pattern, +AVL, ?V): the entries whose key unifies with the
%  compound Pattern, visiting only the subtrees whose keys can: compound
%  terms are ordered by arity, then name, then arguments left to right,
%  so the name, arity and bound leading arguments of Pattern bound the
%  search.
matching(P, T, V) :-
    compound_name_arguments(P, N, Args),
    length(Args, A),
    leading_bound(Args, Prefix),
    (   Prefix == []
    ->  match_name(T, P, A, N, V)
    ;   match_avl(T, P, A, N, Prefix, V)
    ).

%  match_name(?Pattern, +AVL, +A, +N, ?V): match_avl/6 when no leading
%  argument is bound: every key of name N and arity A is visited, so only
%  the name and arity are compared (towertop(R, t1), clear(B)); a key of
%  another name is compared with the pattern itself, which comes before
%  every key of its name (its first argument is unbound, and a variable
%  comes before anything in the standard order).
match_name(t, _, _, _, _) :- !, fail.
match_name(t(K, V0, _, L, R), P, A, N, V) :-
    (   compound(K), compound_name_arity(K, NK, A), NK == N
    ->  (   match_name(L, P, A, N, V)
        ;   K = P, V0 = V
        ;   match_name(R, P, A, N, V)
        )
    ;   compare(Order, P, K),
        (   Order == (<) -> match_name(L, P, A, N, V) ; match_name(R, P, A, N, V) )
    ).

leading_bound([], []).
leading_bound([X|Xs], P) :- ( var(X) -> P = [] ; P = [X|P1], leading_bound(Xs, P1) ).

%  match_avl(?Pattern, +AVL, +A, +N, +Prefix, ?V): the keys of name N and
%  arity A whose leading arguments are Prefix are contiguous, and the
%  pattern comes before all of them (its argument after Prefix is
%  unbound): a key before the pattern is left of them; one after it is
%  among them or right of them, which its leading arguments tell.
match_avl(t, _, _, _, _, _) :- !, fail.
match_avl(t(K, V0, _, L, R), P, A, N, Prefix, V) :-
    compare(Order, K, P),
    (   Order == (<)
    ->  match_avl(R, P, A, N, Prefix, V)
    ;   compound(K), compound_name_arity(K, N, A), has_prefix(Prefix, 1, K)
    ->  (   match_avl(L, P, A, N, Prefix, V)
        ;   K = P, V0 = V
        ;   match_avl(R, P, A, N, Prefix, V)
        )
    ;   match_avl(L, P, A, N, Prefix, V)
    ).

has_prefix([], _, _).
has_prefix([X|Xs], I, K) :-
    arg(I, K, KI), KI == X,
    I1 is I + 1,
    has_prefix(Xs, I1, K).

%! isa(+D, ?Object, ?Type) is nondet.
isa(D, O, T) :- D:'$isa'(O, T).

%! own_value(+D, @X) is semidet.
%  X evaluates to itself in every state: a variable, a number, a string,
%  or an atom that names no 0-ary state variable (`holding` is read from
%  the state, `nil` is not).
own_value(_, X) :- var(X), !.
own_value(D, X) :- atom(X), !, \+ D:'$sv'(X, 0, _, _, _).
own_value(_, X) :- atomic(X).

%! eval(+D, +S, +Expr, -Value) is nondet.
%  Value is the value of Expr in S: state-variable terms are replaced by
%  their values (innermost first), arithmetic over numbers is computed,
%  other terms keep their shape with evaluated arguments. Unbound
%  variables stay unbound. Enumerates when a state variable is only partly
%  instantiated.
eval(_, _, X, V) :- var(X), !, V = X.
eval(_, _, X, V) :- number(X), !, V = X.
eval(D, S, X, V) :- atom(X), !,
    (   D:'$sv'(X, 0, _, _, _) -> state_var_value(D, S, X, V) ; V = X ).
eval(_, _, X, V) :- atomic(X), !, V = X.          % [], strings
eval(D, S, X, V) :-
    compound_name_arguments(X, N, Args),
    eval_list(Args, D, S, Vs),
    compound_name_arguments(X1, N, Vs),
    length(Args, A),
    (   D:'$sv'(N, A, _, _, _)
    ->  state_var_value(D, S, X1, V)
    ;   arith(N, A), numbers(Vs)
    ->  catch(V is X1, error(E, _), throw(error(eval_error(X, E), _)))
    ;   V = X1
    ).

eval_list([], _, _, []).
eval_list([X|Xs], D, S, [V|Vs]) :- eval(D, S, X, V), eval_list(Xs, D, S, Vs).

numbers([]).
numbers([X|Xs]) :- number(X), numbers(Xs).

arith(+, 2). arith(-, 2). arith(*, 2). arith(/, 2). arith(//, 2).
arith(mod, 2). arith(rem, 2). arith(min, 2). arith(max, 2). arith(-, 1).
arith(abs, 1). arith(**, 2). arith(^, 2). arith(sqrt, 1).

%  Helpers of the compiled tests (compile.pl): the same steps as eval/4 and
%  holds/3 take, one at a time.
arith_value(X, X1, V) :-
    X1 =.. [_|Vs],
    (   numbers(Vs)
    ->  catch(V is X1, error(E, _), throw(error(eval_error(X, E), _)))
    ;   V = X1
    ).

compare_values(Op, T, VX, VY) :-
    (   number(VX), number(VY)
    ->  compare_numbers(Op, VX, VY)
    ;   throw(error(type_error(number, T), _))
    ).

holds_state_var(D, S, T1) :-
    (   ground(T1) -> state_var_value(D, S, T1, t) ; true_entries(D, S, T1) ).

%! holds(+D, +S, +Test) is nondet.
%  Test is true in S. Tests: lists and `,` (conjunction), `;`
%  (disjunction), `(If -> Then ; Else)` (the first way If holds decides),
%  `\+`/`not` (negation), `some(Vars, T)` (existential;
%  the witness stays bound), `forall(Cond, T)`, comparisons `= \= < > =<
%  >= =:= =\=` between expressions, `isa(X, Type)`, `free(R)` (no
%  refinement stack holds resource R; always true in planning), a boolean state
%  variable (true when its value is `t`), a derived predicate, or a rigid
%  relation (a predicate of the domain, called with evaluated arguments).
holds(_, _, T) :- var(T), !, throw(error(instantiation_error, test)).
holds(D, S, '$ct'(Id, Vars)) :- !, D:'$test'(Id, S, Vars).      % compiled
holds(_, _, []) :- !.
holds(D, S, [T|Ts]) :- !, holds(D, S, T), holds(D, S, Ts).
holds(D, S, (A, B)) :- !, holds(D, S, A), holds(D, S, B).
holds(D, S, (C -> T ; E)) :- !,
    (   holds(D, S, C) -> holds(D, S, T) ; holds(D, S, E) ).
holds(D, S, (C -> T)) :- !, holds(D, S, C), !, holds(D, S, T).
holds(D, S, (A ; B)) :- !, ( holds(D, S, A) ; holds(D, S, B) ).
holds(D, S, \+ A) :- !, \+ holds(D, S, A).
holds(D, S, not(A)) :- !, \+ holds(D, S, A).
holds(D, S, some(_, T)) :- !, holds(D, S, T).
holds(D, S, forall(C, T)) :- !, \+ ( holds(D, S, C), \+ holds(D, S, T) ).
holds(_, _, true) :- !.
holds(_, _, false) :- !, fail.
holds(D, S, X = Y) :- !, eval(D, S, X, V), eval(D, S, Y, V).
holds(D, S, X \= Y) :- !,
    eval(D, S, X, VX), eval(D, S, Y, VY), VX \= VY.
holds(D, S, isa(X, T)) :- !, eval(D, S, X, V), D:'$isa'(V, T).
holds(D, S, free(R)) :- !,                  % resource R is held by no stack (Rae)
    (   S = db(M, _) -> eval(D, S, R, V), \+ M:'$held'(V, _) ; true ).
holds(D, S, T) :-
    compound(T), compound_name_arguments(T, Op, [X, Y]), compare_op(Op), !,
    eval(D, S, X, VX), eval(D, S, Y, VY),
    (   number(VX), number(VY)
    ->  compare_numbers(Op, VX, VY)
    ;   throw(error(type_error(number, T), _))
    ).
holds(D, S, T) :-
    state_var_term(D, T), !,
    (   ground(T)
    ->  eval(D, S, T, t)
    ;   eval_args(D, S, T, T1),
        true_entries(D, S, T1)
    ).
holds(D, S, T) :-
    functor(T, N, A), functor(H, N, A), D:'$derived'(H, _), !,
    eval_args(D, S, T, T1),
    D:'$derived'(T1, Body),
    holds(D, S, Body).
holds(D, S, T) :-
    eval_args(D, S, T, T1),
    D:T1.

eval_args(D, S, T, T1) :-
    (   compound(T)
    ->  compound_name_arguments(T, N, Args),
        eval_list(Args, D, S, Vs),
        compound_name_arguments(T1, N, Vs)
    ;   T1 = T
    ).

compare_op(<). compare_op(>). compare_op(=<). compare_op(>=).
compare_op(=:=). compare_op(=\=).

compare_numbers(<, X, Y) :- X < Y.
compare_numbers(>, X, Y) :- X > Y.
compare_numbers(=<, X, Y) :- X =< Y.
compare_numbers(>=, X, Y) :- X >= Y.
compare_numbers(=:=, X, Y) :- X =:= Y.
compare_numbers(=\=, X, Y) :- X =\= Y.

%! holds_once(+D, +S, +Test) is semidet.
%  Test is true in S; the first witness is kept.
%  A compiled test with a view (view.pl) is answered from it.
holds_once(D, S, T) :-
    T = '$ct'(Id, _), D:'$view'(Id, _), !,
    holds_answer(D, S, T, Answer),
    Answer == yes.
holds_once(D, S, T) :- once(holds(D, S, T)).

%! holds_answer(+D, +S, +Test, -Answer) is det.
%  holds_once/3 as an answer, yes (the first witness kept) or no, for the
%  tests of if and while: a view learns from a test whose answer is no as
%  well (view.pl), which a failing call would take back.
holds_answer(D, S, '$ct'(Id, Vars), Answer) :- D:'$view'(Id, Spec), !,
    view:view_answer(D, S, Id, Spec, Vars, Answer).
holds_answer(D, S, T, Answer) :-
    (   once(holds(D, S, T)) -> Answer = yes ; Answer = no ).

%! action_model(+D, +A, -Pre, -Eff, -Cost) is nondet.
%  The descriptive model of ground command A, in the domain's order.
action_model(D, A, Pre, Eff, Cost) :- D:'$action'(A, Pre, Eff, Cost).

%! action_applicable(+D, +S, +A) is semidet.
action_applicable(D, S, A) :-
    action_model(D, A, Pre, _, _), holds_once(D, S, Pre), !.

%! gamma(+D, +S0, +A, -S, -Cost) is semidet.
%  S = γ(S0, A): the first model of A whose precondition holds in S0.
%  All right-hand sides are evaluated in S0, then assigned.
%  Fails when A has no model or no model's precondition holds.
gamma(D, S0, A, S, Cost) :-
    action_model(D, A, Pre, Eff, Cost0),
    holds_once(D, S0, Pre), !,
    apply_effects(D, Eff, S0, _, S),
    once(eval(D, S0, Cost0, Cost)).

%! gamma_assignments(+D, +S0, +A, -Pairs) is semidet.
%  Pairs (SV-V) are the assignments γ(S0, A) makes.
gamma_assignments(D, S0, A, Assigns) :-
    action_model(D, A, Pre, Eff, _),
    holds_once(D, S0, Pre), !,
    effects(Eff, D, S0, Assigns).

%! outcome_state(+D, +A, +S1, -S) is nondet.
%  S1 is γ(s, A) with the model's effects; S is S1 with one of the
%  outcomes the domain declares for A (outcome/3), else S1 itself (last).
outcome_state(D, A, S1, S) :-
    (   current_predicate(D:outcome/3)
    ->  (   D:outcome(A, Test, Effs),
            holds(D, S1, Test),
            apply_effects(D, Effs, S1, _, S)
        ;   S = S1
        )
    ;   S = S1
    ).

effects('$plain_eff'(Pairs, _, _), _, _, As) :- !, As = Pairs.   % domain.pl
effects([], _, _, []).
effects([E|Es], D, S, As) :- effect(E, D, S, As, As1), effects(Es, D, S, As1).

effect(X := E, D, S, [X1-V|As], As) :- !,
    eval_args(D, S, X, X1),
    once(eval(D, S, E, V)).
effect(forall(C, Effs), D, S, As0, As) :- !,
    findall(A, ( holds(D, S, C), effects(Effs, D, S, L), member(A, L) ), New),
    append(New, As, As0).
effect(if(C, Effs), D, S, As0, As) :- !,
    (   holds_once(D, S, C) -> effects(Effs, D, S, New) ; New = [] ),
    append(New, As, As0).

%! apply_effects(+D, +Effects, +S0, -Assigns, -S) is det.
%  S is S0 after the assignments Effects give in S0 (all right-hand sides
%  evaluated in S0 first).
apply_effects(_, '$plain_eff'(Pairs, _, Ops), S0, Assigns, S) :- !,
    Assigns = Pairs,
    apply_ops(Ops, S0, S).
apply_effects(D, Effs, S0, Assigns, S) :-
    effects(Effs, D, S0, Assigns),
    foldl(assign_pair(D), Assigns, S0, S).

%  apply_ops(+Ops, +S0, -S): the updates of compile_effects/3 (domain.pl),
%  as state_set/5 would make them, with what it looks up done at load time.
apply_ops([], S, S).
apply_ops([Op|Ops], S0, S) :- apply_op(Op, S0, S1), apply_ops(Ops, S1, S).

apply_op(del(SV), S0, S) :-
    (   S0 = state(_, _) -> drop_entry(S0, SV, S) ; state_assign(S0, SV, f, S) ).
apply_op(put(SV, V), S0, S) :- state_assign(S0, SV, V, S).
apply_op(set(SV, V, Drop), S0, S) :-         % Drop: its default is f
    (   V == f, Drop == true -> apply_op(del(SV), S0, S) ; state_assign(S0, SV, V, S) ).

assign_pair(D, X-V, S0, S) :- state_set(D, S0, X, V, S).
