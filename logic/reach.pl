:- module(reach,
          [ assert_goal_reach/2,     % +D, +Actions
            pending_needs/3,         % +D, +Code, -Needs
            deletes_needed/3,        % +D, +Command, +Needs
            body_deletes_needed/3,   % +D, +Body, +Needs
            goal_reach_ok/3,         % +D, +S, +Pending
            reach_relevant/2         % +D, +Command
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(state).
:- use_module(prune, [conjuncts/2]).

/** <module> Goal atoms that can no longer be made true

A problem with a state goal is solved only if the goal holds after the
last task. Depth-first search learns that it does not at the very end, and
backtracks through every choice since the one that spoiled it. This module
notices some of those branches as soon as they are entered.

A boolean state variable that no action effect, no state assignment of a
method and no declared outcome can make true is *monotone*: once false,
false for good (HDDL's bookkeeping facts: Multiarm-Blocksworld's
`goal_on`, deleted when a block is stacked on its target). A method whose
precondition needs a monotone fact that is false can never be applied
again, and the subtasks it would bring in never appear.

A goal atom G that is false now must be made true by some action that can
set it (an *achiever*, from its effects). An achiever can only come from
a task still to be refined: walking up from it, through the methods that
have a step unifying with it (and whose monotone preconditions have a
true instance now), to a pending task. When nothing is pending but the
task being refined and the tasks after it at the top (the task is the
last step of its method, and so on up to the top: SeRPE's tail calls), a
false goal atom none of whose achievers is reachable that way can never
become true: the branch is dead, and SeRPE fails it at once.

This prunes no plan: the walk over-approximates what can appear (any step
of a method body counts, if/while branches included, and a walk deeper
than 16 methods counts as reachable). It is used only on domains where it
can matter (some goal atom's achievers lie below a method with a monotone
precondition) and that have none of what it does not model (goal methods,
`achieve/1` steps, events, outcomes).

Facts written into the domain module D:

    '$reach_goal'(G, Achievers)   a goal atom worth watching, its achievers
    '$reach_sub'(Task, Step, Mono) a method for Task has Step in its body
                                   and needs the monotone facts Mono
    '$reach_mono'(N, A)           N/A is monotone

The answer can only change when a goal atom or a monotone fact becomes
false; SeRPE asks again only after a command that may do that
(reach_relevant/2), or an assignment of a method.
*/

%! assert_goal_reach(+D, +Actions) is det.
%  Actions: a(Head, Pre, Effects, Cost) as declared (the preconditions not
%  compiled yet).
assert_goal_reach(D, As) :-
    retractall(D:'$reach_goal'(_, _)),
    retractall(D:'$reach_sub'(_, _, _)),
    retractall(D:'$reach_mono'(_, _)),
    retractall(D:'$act_needs'(_, _)),
    findall(N/A, D:'$sv'(N, A, _, boolean, default(f)), Bools),
    (   current_predicate(D:outcome/3)
    ->  Mono = []                           % outcomes may set anything
    ;   exclude(made_true(D), Bools, Mono)
    ),
    forall(member(N/A, Mono), assertz(D:'$reach_mono'(N, A))),
    forall(( member(a(H, P, _, _), As), functor(H, N, A),
             \+ ( member(a(H2, _, _, _), As), H2 \== H, functor(H2, N, A) ),
             mono_conds(P, D, Mono, Conds), Conds \== [] ),
           assertz(D:'$act_needs'(H, Conds))),
    (   D:'$goal_atom'(_),
        \+ unmodelled(D),
        Mono \== []
    ->  forall(( D:'$method'(task, T, H, _, B, _, _),
                 D:'$method_src'(task, T, H, P, _),
                 mono_conds(P, D, Mono, Conds),
                 body_steps(B, D, Steps), member(Step, Steps) ),
               assertz(D:'$reach_sub'(T, Step, Conds))),
        forall(( D:'$goal_atom'(G), functor(G, N, A), memberchk(N/A, Bools),
                 \+ memberchk(N/A, Mono), \+ body_writes(D, N, A),
                 findall(H, achiever(D, G, H), Hs),
                 guarded(D, Hs) ),
               assertz(D:'$reach_goal'(G, Hs)))
    ;   true
    ).

%! pending_needs(+D, +Code, -Needs) is det.
%  The monotone facts that the commands Code will certainly run need (its
%  plain steps up to the first control statement; only ground facts of
%  commands with one action model). Once one is false the branch is dead.
pending_needs(D, Code, Needs) :-
    leading_plain(Code, Steps),
    findall(X, ( member(S, Steps), ground(S), D:'$act_needs'(S, Conds),
                 member(X, Conds), ground(X) ), Needs0),
    sort(Needs0, Needs).

plain_step(S) :- callable(S), \+ control(S).

control([]). control([_|_]). control(if(_, _)). control(if(_, _, _)). control(while(_, _)).
control(_ := _). control(achieve(_)). control(concurrent(_)). control(fail). control(true).
control(acquire(_)). control(release(_)).

%! deletes_needed(+D, +Command, +Needs) is semidet.
%  Ground Command, which has one action model, makes one of Needs false.
deletes_needed(D, Cmd, Needs) :-
    functor(Cmd, N, A), D:'$one_model'(N, A),        % (domain.pl)
    D:'$action'(Cmd, _, '$plain_eff'(Pairs, _, _), _), !,
    member(X-f, Pairs), memberchk(X, Needs), !.

%! body_deletes_needed(+D, +Body, +Needs) is semidet.
%  A ground command among Body's plain steps makes one of Needs false.
body_deletes_needed(D, Body, Needs) :-
    leading_plain(Body, Steps),
    member(S, Steps), ground(S), deletes_needed(D, S, Needs), !.

%  leading_plain(+Code, -Steps): the subtasks and commands Code runs before
%  its first control statement (nested sequences flattened).
leading_plain(V, []) :- var(V), !.
leading_plain([], []) :- !.
leading_plain([X|Xs], Steps) :- !,
    (   is_list(X) -> append(X, Xs, L), leading_plain(L, Steps)
    ;   plain_step(X) -> Steps = [X|Steps1], leading_plain(Xs, Steps1)
    ;   Steps = []
    ).
leading_plain(_, []).

%  What the walk does not model: a step that may be planned by classical
%  planning (achieve/1, goal methods), events, declared outcomes.
unmodelled(D) :- D:'$method'(Kind, _, _, _, _, _, _), Kind \== task, !.
unmodelled(D) :- D:'$method'(_, _, _, _, B, _, _), body_has_achieve(B), !.
unmodelled(D) :- current_predicate(D:outcome/3).

body_has_achieve(B) :- sub_term(S, B), nonvar(S), S = achieve(_), !.

%  made_true(+D, +N/A): some effect or body assignment may set N/A to a
%  value other than f.
made_true(D, N/A) :-
    D:'$action'(_, _, E, _), effect_sets(E, X, V),
    (   var(X) -> true ; functor(X, N, A), V \== f ), !.
made_true(D, N/A) :- body_writes(D, N, A).

effect_sets('$plain_eff'(Pairs, _, _), X, V) :- !, member(X-V, Pairs).
effect_sets(Es, X, V) :- is_list(Es), !, member(E, Es), effect_sets(E, X, V).
effect_sets(X := V, X, V) :- !.
effect_sets(forall(_, Es), X, V) :- !, effect_sets(Es, X, V).
effect_sets(if(_, Es), X, V) :- !, effect_sets(Es, X, V).
effect_sets(_, _, _).                      % unknown shape: may set anything

body_writes(D, N, A) :-
    D:'$method'(_, _, _, _, B, _, _), sub_term(S, B), nonvar(S), S = (X := _),
    nonvar(X), functor(X, N, A), !.          % (X unbound: a local variable)

%  The monotone facts a precondition asks for, as a conjunct (an argument
%  that is an expression becomes a fresh variable: any instance will do).
mono_conds(P, D, Mono, Conds) :-
    conjuncts(P, Cs),
    convlist(mono_cond(D, Mono), Cs, Conds).    % (no copy: the variables stay shared)

mono_cond(D, Mono, C, L) :-
    callable(C), functor(C, N, A), memberchk(N/A, Mono),
    generalise(D, C, L).

generalise(D, T, G) :-
    (   compound(T)
    ->  compound_name_arguments(T, N, Args),
        maplist(gen_arg(D), Args, GArgs),
        compound_name_arguments(G, N, GArgs)
    ;   G = T
    ).
gen_arg(D, X, Y) :- ( var(X) -> Y = X ; own_value(D, X) -> Y = X ; true ).

%  body_steps(+Body, +D, -Steps): the subtasks and commands a body may run,
%  anywhere in it.
body_steps(B, D, Steps) :- phrase(steps(B, D), Steps).

steps(V, _) --> { var(V) }, !.
steps([], _) --> !.
steps([X|Xs], D) --> !, steps(X, D), steps(Xs, D).
steps(if(_, T), D) --> !, steps(T, D).
steps(if(_, T, E), D) --> !, steps(T, D), steps(E, D).
steps(while(_, B), D) --> !, steps(B, D).
steps(concurrent(Bs), D) --> !, steps(Bs, D).
steps(_ := _, _) --> !.
steps(true, _) --> !.
steps(fail, _) --> !.
steps(acquire(_), _) --> !.
steps(release(_), _) --> !.
steps(S, D) --> { callable(S), generalise(D, S, G) }, [G].

%  achiever(+D, +G, -H): action H (its arguments bound by G) may make G true.
achiever(D, G, H) :-
    D:'$action'(H0, _, E0, _),
    copy_term(H0-E0, H-E),
    effect_sets(E, X, V),
    nonvar(X), V \== f, X = G.

%  Worth watching: a monotone precondition lies on some way up from an
%  achiever (by task names), or there is no achiever at all.
guarded(_, []) :- !.
guarded(D, Hs) :-
    findall(N/A, ( member(H, Hs), functor(H, N, A) ), Start),
    guarded_(Start, [], D).

guarded_([N/A|Todo], Seen, D) :-
    (   memberchk(N/A, Seen)
    ->  guarded_(Todo, Seen, D)
    ;   functor(P, N, A),
        (   D:'$reach_sub'(_, P, [_|_])
        ->  true
        ;   findall(M/B, ( D:'$reach_sub'(T, P, _), functor(T, M, B) ), Up),
            append(Todo, Up, Todo1),
            guarded_(Todo1, [N/A|Seen], D)
        )
    ).

%! reach_relevant(+D, +Command) is semidet.
%  Ground Command may make a watched goal atom or a monotone fact false.
reach_relevant(D, Cmd) :-
    D:'$action'(Cmd, _, E, _),
    (   E = '$plain_eff'(Pairs, _, _)
    ->  member(X-f, Pairs),
        (   D:'$reach_goal'(X, _) -> true ; functor(X, N, A), D:'$reach_mono'(N, A) )
    ;   true                               % effects that need evaluating
    ), !.

%! goal_reach_ok(+D, +S, +Pending) is semidet.
%  No watched goal atom is false in S with none of its achievers reachable
%  from the Pending tasks (nothing else is still to be refined).
goal_reach_ok(D, S, Pending) :-
    \+ ( D:'$reach_goal'(G, Hs),
         \+ state_var_value(D, S, G, t),
         \+ ( member(H, Hs), \+ \+ reachable(D, S, H, Pending, 16, []) ) ).

reachable(_, _, P, Pending, _, _) :-
    member(T, Pending), \+ T \= P, !.
reachable(_, _, _, _, 0, _) :- !.          % deep enough: assume it is
reachable(D, S, P, Pending, K, Path) :-
    \+ ( member(Q, Path), Q =@= P ),
    K1 is K - 1,
    D:'$reach_sub'(T, P, Conds),
    maplist(cond_true(D, S), Conds),
    reachable(D, S, T, Pending, K1, [P|Path]), !.

cond_true(D, S, C) :-
    (   ground(C) -> state_var_value(D, S, C, t) ; \+ \+ state:true_entries(D, S, C) ).
