:- module(reach,
          [ assert_goal_reach/2,     % +D, +Actions
            pending_needs/3,         % +D, +Code, -Needs
            deletes_needed/3,        % +D, +Command, +Needs
            body_deletes_needed/3,   % +D, +Body, +Needs
            goal_reach_ok/3,         % +D, +S, +Pending
            assert_static_reach/1,   % +D
            static_reach_ok/6,       % +D, +Task, +S, +Miss, +Seen0, -Seen
            static_reach_on/1,       % +D
            guidance/3,              % +D, +S, -Needs
            guidance_key/4,          % +D, +Needs, +Inst, -Key
            code_misses/4,           % +D, +Code, +Miss0, -Miss
            pending_misses/3,        % +D, +Pending, -Miss
            static_breaks/2,         % +D, +Command
            reach_relevant/2         % +D, +Command
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(ordsets)).
:- use_module(library(ugraphs), [vertices_edges_to_ugraph/3, reachable/3]).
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

%! assert_static_reach(+D) is det.
%  The same question by names alone, for every task and not only when a
%  monotone fact guards the way: a false goal atom none of whose
%  achievers' names can appear below any task still to be refined can
%  never become true. The graph goes from a task name to the names of
%  the steps its methods' bodies have anywhere (if/while branches too);
%  an action name reaches itself. Written into D:
%
%      '$sreach_miss'(N/A, Gs)   the goal atoms Gs (those some name cannot
%                                reach, the others are never asked about)
%                                whose achievers the task or command N/A
%                                cannot bring in
%
%      '$sreach_breaks'(N, A)    a command N/A may make one of them false
%
%      '$sreach_above'(G, Above) G is watched while G and the atoms Above
%                                are false (watched_atoms/3; [] for a goal atom)
%
%      '$sreach_args'(G), '$sreach_ach'(G, H), '$sreach_pat'(G, N/A, P)
%                                G's achievers are the ground actions H, and
%                                a task of N/A can bring one in only if it
%                                unifies with one of its patterns P
%                                (assert_arg_reach/2)
%
%  Monroe (IPC 2020, partially observable): the observations are commands
%  that move an automaton from l1 to l6, the goal; of the ten methods of
%  the top task `tlt`, one leads to the task whose subtasks can run the
%  last observation, and the nine others were searched to the end, every
%  binding of their free parameters, before the goal was found false.
assert_static_reach(D) :-
    retractall(D:'$sreach_miss'(_, _)),
    retractall(D:'$sreach_breaks'(_, _)),
    retractall(D:'$sreach_above'(_, _)),
    retractall(D:'$sreach_args'(_)),
    retractall(D:'$sreach_pat'(_, _, _)),
    retractall(D:'$sreach_ach'(_, _)),
    (   D:'$goal_atom'(_), \+ unmodelled(D), \+ unknown_effects(D), \+ unknown_body_writes(D)
    ->  findall(G, D:'$goal_atom'(G), Goals),
        length(Goals, NG),
        (   NG =< 8                              % (a few goal atoms: the checks
        ->  watched_atoms(D, Goals, Watched)     % below are made at every node)
        ;   findall(G-[], member(G, Goals), Watched)
        ),
        forall(member(G-Above, Watched), assertz(D:'$sreach_above'(G, Above))),
        length(Watched, NW),
        (   NW =< 32
        ->  forall(member(G-_, Watched), assert_arg_reach(D, G))
        ;   true
        ),
        findall(N/A-M/B, ( D:'$method'(task, T, _, _, Body, _, _), functor(T, N, A),
                           body_steps(Body, D, Steps), member(S, Steps), functor(S, M, B) ), Es0),
        sort(Es0, Es),
        findall(N/A, ( D:'$method'(task, T, _, _, _, _, _), functor(T, N, A) ), Ts0),
        findall(N/A, ( D:'$action'(H, _, _, _), functor(H, N, A) ), As0),
        append(Ts0, As0, Ns0), sort(Ns0, Names),
        vertices_edges_to_ugraph(Names, Es, Graph),
        findall(N/A-Rs, ( member(N/A, Names), reachable(N/A, Graph, Rs) ), Reach),
        findall(G-Hs, ( member(G-_, Watched), functor(G, GN, GA), \+ body_writes(D, GN, GA),
                        findall(HN/HA, ( achiever(D, G, H), functor(H, HN, HA) ), Hs0),
                        sort(Hs0, Hs) ), GHs),
        forall(( member(N/A-Rs, Reach),
                 findall(G, ( member(G-Hs, GHs), \+ ( member(H, Hs), ord_memberchk(H, Rs) ) ), Gs0),
                 sort(Gs0, Gs), Gs \== [] ),
               assertz(D:'$sreach_miss'(N/A, Gs))),
        (   static_reach_on(D)
        ->  forall(( D:'$action'(H, _, E, _), \+ ( functor(H, N, A), D:'$sreach_breaks'(N, A) ),
                     effect_sets(E, X, f), nonvar(X),
                     \+ \+ ( ( D:'$sreach_miss'(_, Gs), member(G, Gs) ; D:'$sreach_args'(G) ),
                             G = X ) ),
                   ( functor(H, N, A), assertz(D:'$sreach_breaks'(N, A)) ))
        ;   true
        )
    ;   true
    ).

%  An action whose effects may set a state variable named only when it
%  runs: its achievements are unknown, so nothing is asked.
unknown_effects(D) :-
    D:'$action'(_, _, E, _), effect_sets(E, X, _), var(X), !.

%  A method body with `X := V`, X a variable when compiled: a local
%  variable, or a state variable named only when it runs (X bound by an
%  earlier step), which may be any goal atom; such a domain is not asked
%  (HDDL's have no assignments in bodies).
unknown_body_writes(D) :-
    D:'$method'(_, _, _, _, B, _, _), sub_term(S, B), nonvar(S), S = (X := _), var(X), !.

%! static_reach_on(+D) is semidet.
%  Some task or command can miss a watched atom, by its name or by its
%  arguments: the check has something to ask.
static_reach_on(D) :- ( D:'$sreach_miss'(_, _) -> true ; D:'$sreach_args'(_) ), !.

%  watched_atoms(+D, +Goals, -Watched): G-Above for each goal atom (Above
%  = []), then for each atom X that must become true on the way to a
%  watched atom G while G is false: every action that can make G true
%  needs X (a positive boolean literal of its precondition, ground). X is
%  needed while X, G and the atoms G waits on (Above) are all false; then
%  some achiever of X must still come. Monroe's observations are such a
%  chain: the goal l7 is made true only by the last observation, which
%  needs l6, made true only by the one before, and so on down to l1: the
%  first observation not yet made must still be brought in by the tasks
%  left, not only the last one. At most 64 atoms are watched, and chains
%  are followed only from at most 8 goal atoms; patterns (below) are made
%  for at most 32 watched atoms: the checks are made at every node.
watched_atoms(D, Goals, Watched) :-
    findall(N/A, D:'$sv'(N, A, _, boolean, default(f)), Bools),
    findall(G-[], member(G, Goals), Start),
    watch_chain(Start, D, Bools, Start, Watched).

watch_chain([], _, _, W, W).
watch_chain([G-Above|Todo], D, Bools, W0, W) :-
    length(W0, K),
    (   K < 64,
        ground_achievers(D, G, [H1|Hs1])
    ->  findall(X, ( needs_true(D, Bools, H1, X), X \== G,
                     \+ memberchk(X-_, W0),
                     forall(member(H, Hs1), needs_true(D, Bools, H, X)) ), Xs0),
        sort(Xs0, Xs),
        findall(X-[G|Above], member(X, Xs), New),
        append(W0, New, W1),
        append(Todo, New, Todo1),
        watch_chain(Todo1, D, Bools, W1, W)
    ;   watch_chain(Todo, D, Bools, W0, W)
    ).

%  ground_achievers(+D, +G, -Hs): the actions that can make G true, when
%  there are some, all ground, each with one action model, and no method
%  assigns G.
ground_achievers(D, G, Hs) :-
    functor(G, GN, GA), \+ body_writes(D, GN, GA),
    findall(H, achiever(D, G, H), Hs), Hs \== [],
    maplist(one_model_ground(D), Hs).

one_model_ground(D, H) :- ground(H), functor(H, N, A), D:'$one_model'(N, A).

%  needs_true(+D, +Bools, +H, -X): ground action H's precondition, as
%  written, has the positive boolean literal X (X, or X = t).
needs_true(D, Bools, H, X) :-
    D:'$action_src'(H0, P0, _, _), copy_term(H0-P0, H-P),
    conjuncts(P, Cs), member(C, Cs),
    (   C = (X = V), V == t -> true ; X = C ),
    callable(X), ground(X), functor(X, N, A), memberchk(N/A, Bools).

%  assert_arg_reach(+D, +G): when every achiever of G is a ground action,
%  the tasks that can bring one in, by their arguments too:
%  '$sreach_pat'(G, N/A, Pattern) for each (a term of N/A; its unbound
%  arguments stand for any object), and '$sreach_args'(G). A task that
%  unifies with none of G's patterns cannot bring in an achiever of G,
%  even if its name can (Monroe: the first observation is `call ebs`,
%  made by a method of `ccall(X)` whose precondition needs X = ebs; the
%  ten methods of the top task all reach `ccall` by name, but only one
%  with an argument that can be ebs, since the other callers pass a
%  utility company, typed so). Found from the achievers up, through every
%  method with a step that unifies with a pattern, once its precondition's
%  equalities of variables and constants hold and its variables bound to
%  objects have their types (the method's own type checks, and `isa/2` in
%  its precondition); the method's task with those bindings is a
%  pattern. Over-approximate (nothing else of the precondition is
%  checked), so it prunes no plan. Not asserted for G if the patterns pass
%  2,000 or the walk 200,000 steps.
assert_arg_reach(D, G) :-
    (   ground_achievers(D, G, Hs),
        nb_setval(reach_arg_budget, 200000),
        catch(arg_close(Hs, D, Hs, Pats), reach_arg_budget, fail)
    ->  assertz(D:'$sreach_args'(G)),
        forall(member(H, Hs), assertz(D:'$sreach_ach'(G, H))),
        forall(( member(P, Pats), callable(P), functor(P, N, A),
                 \+ \+ ( D:'$method'(task, T, _, _, _, _, _), functor(T, N, A) ) ),
               assertz(D:'$sreach_pat'(G, N/A, P)))
    ;   true
    ).

%  arg_close(+Todo, +D, +Pats0, -Pats): Pats0 closed under "a method with a
%  step matching a pattern gives its task as a pattern".
arg_close([], _, Pats, Pats).
arg_close([P|Todo], D, Pats0, Pats) :-
    findall(T, arg_up(D, P, T), Ts),
    foldl(add_pattern, Ts, Pats0-[], Pats1-New),
    length(Pats1, K),
    ( K > 2000 -> throw(reach_arg_budget) ; true ),
    append(Todo, New, Todo1),
    arg_close(Todo1, D, Pats1, Pats).

arg_up(D, P, T) :-
    D:'$method'(task, T, MH, _, Body, Types, _),
    D:'$method_src'(task, T, MH, Pre, _),
    nb_getval(reach_arg_budget, B0),
    ( B0 =< 0 -> throw(reach_arg_budget) ; B is B0 - 1, nb_setval(reach_arg_budget, B) ),
    body_steps(Body, D, Steps),
    copy_term(P, P1),
    member(S, Steps), S = P1,
    conjuncts(Pre, Cs),
    maplist(equality_holds(D), Cs),            % (the bindings kept)
    forall(member(V-Ty, Types), bound_isa(D, V, Ty)),
    forall(( member(C, Cs), nonvar(C), C = isa(V, Ty) ), bound_isa(D, V, Ty)).

%  (an equality of two variables or objects is made; any other literal
%  could hold: `holding = B` compares B with a state variable's value)
equality_holds(D, C) :-
    (   nonvar(C), C = (X = Y), simple_arg(D, X), simple_arg(D, Y) -> X = Y ; true ).

simple_arg(D, X) :-
    (   var(X) -> true
    ;   number(X) -> true
    ;   atom(X), own_value(D, X), \+ D:'$derived'(X, _)
    ).

bound_isa(D, V, Ty) :-                  % (only object types: not integer, say)
    ( var(V) -> true ; atom(Ty), D:'$type'(Ty) -> D:'$isa'(V, Ty) ; true ).

%  add_pattern(+T, +Pats0-New0, -Pats-New): T added unless it is a variant
%  of a pattern already there. A pattern that a more general one covers
%  is kept: the search is guided by the most specific one a candidate
%  matches (guidance_key/4).
add_pattern(T, Pats0-New0, Pats-New) :-
    (   member(Q, Pats0), Q =@= T
    ->  Pats = Pats0, New = New0
    ;   copy_term(T, T1),
        Pats = [T1|Pats0], New = [T1|New0]
    ).

%! guidance(+D, +S, -Needs) is semidet.
%  The watched atoms with patterns that the tasks left must still bring
%  an achiever of in from S (false, and not excused), the earliest needed
%  first (the longest chain above it: Monroe's next observation); fails
%  if there are none.
guidance(D, S, Needs) :-
    D:'$sreach_args'(_), !,
    findall(K-G, ( D:'$sreach_args'(G), \+ state_var_value(D, S, G, t), \+ excused(D, S, G),
                   D:'$sreach_above'(G, Above), length(Above, L), K is -L ), KGs),
    KGs \== [],
    keysort(KGs, Sorted), pairs_values(Sorted, Needs).

%! guidance_key(+D, +Needs, +Inst, -Key) is det.
%  How directly method instance Inst leads to an achiever of each atom of
%  Needs, in order, negated (a smaller key is better, keysort/2 keeps
%  ties in order): for each, the best step of its body, 1000 when the
%  step is an achiever, else one more than the constants of the most
%  specific pattern the step is an instance of, 1 when it only unifies
%  with one (an unbound argument may still become anything), 0 when none.
guidance_key(D, Needs, inst(_, _, Body, _), Key) :-
    body_steps(Body, D, Steps),
    maplist(need_key(D, Steps), Needs, Key).

need_key(D, Steps, G, K) :-
    (   aggregate_all(max(Sc), ( member(S, Steps), step_score(D, G, S, Sc) ), M)
    ->  K is -M
    ;   K = 0
    ).

step_score(D, G, S, 1000) :- D:'$sreach_ach'(G, H), \+ H \= S, !.
step_score(D, G, S, Sc) :-
    callable(S), functor(S, N, A),
    D:'$sreach_pat'(G, N/A, P), \+ P \= S,
    (   subsumes_term(P, S)                 % (S an instance of P: its constants
    ->  P =.. [_|As], include(nonvar, As, Cs), length(Cs, Nc), Sc is Nc + 1
    ;   Sc = 1                              % are S's own, not bindings still open)
    ).

%  arg_misses(+D, +Step, +N/A, +Names, +Miss0, -AMiss): the watched atoms
%  of Miss0 (`all`, or an ordered set) with patterns, not among Names (the
%  atoms Step, of N/A, misses by name), that Step cannot bring in by its
%  arguments: it is not one of their achievers (a command that follows)
%  and unifies with none of their patterns; an ordered set.
arg_misses(D, Step, N/A, Names, Miss0, AMiss) :-
    (   D:'$sreach_args'(_)
    ->  findall(G, ( D:'$sreach_args'(G),
                     ( Miss0 == all -> true ; ord_memberchk(G, Miss0) ),
                     \+ ord_memberchk(G, Names),
                     \+ ( D:'$sreach_ach'(G, H), \+ H \= Step ),
                     \+ ( D:'$sreach_pat'(G, N/A, P), \+ P \= Step ) ), AMiss0),
        sort(AMiss0, AMiss)
    ;   AMiss = []
    ).

%! pending_misses(+D, +Tasks, -Misses) is det.
%  For each of the top-level Tasks, the watched goal atoms none of the
%  tasks after it can bring in an achiever of (`all` for the last one):
%  one pass from the end.
pending_misses(_, [], []).
pending_misses(D, [_|Ts], [M|Ms]) :-
    pending_misses(D, Ts, Ms),
    (   Ts = [T|_], Ms = [M1|_]
    ->  step_misses(D, T, M1, M)
    ;   M = all
    ).

name_misses(_, _, [], []) :- !.
name_misses(D, N/A, Miss0, Miss) :-
    (   D:'$sreach_miss'(N/A, Gs)
    ->  ( Miss0 == all -> Miss = Gs ; ord_intersection(Miss0, Gs, Miss) )
    ;   Miss = []
    ).

%! static_reach_ok(+D, +Task, +S, +Miss, +Seen0, -Seen) is semidet.
%  Nothing is left to refine but Task and what follows it, which misses
%  the goal atoms Miss (`all`, or an ordered set): no goal atom false in
%  S is missed by both. Seen0: the goal atoms found true since the last
%  command that may have made one false; they are not looked at again (a
%  chain of tail calls of one task asks once), and Seen adds those found
%  true now.
static_reach_ok(D, Task, S, Miss, Seen0, Seen) :-
    step_misses(D, Task, Miss, Ask0),         % (by name and by arguments)
    ord_subtract(Ask0, Seen0, Ask),
    (   Ask == []
    ->  Seen = Seen0
    ;   \+ ( member(G, Ask), \+ state_var_value(D, S, G, t), \+ excused(D, S, G) ),
        include(true_in(D, S), Ask, True),
        ord_union(Seen0, True, Seen)
    ).

%  excused(+D, +S, +G): G is needed only on the way to a watched atom that
%  holds in S, or to one that waits on an atom that does.
excused(D, S, G) :-
    D:'$sreach_above'(G, Above), member(X, Above), state_var_value(D, S, X, t), !.

true_in(D, S, G) :- state_var_value(D, S, G, t).

%! code_misses(+D, +Code, +Miss0, -Miss) is det.
%  The goal atoms of Miss0 (`all`, or an ordered set) that no step of
%  Code, anywhere in it (both branches of an if, a loop's body), can bring
%  in an achiever of.
code_misses(D, Code, Miss0, Miss) :-
    body_steps(Code, D, Steps),
    foldl(step_misses(D), Steps, Miss0, Miss1),
    ( Miss1 == all -> Miss = [] ; Miss = Miss1 ).   % (no step: nothing is known)

step_misses(_, _, [], []) :- !.
step_misses(D, S, Miss0, Miss) :-
    (   compound(S) -> functor(S, N, A) ; N = S, A = 0 ),
    name_misses(D, N/A, Miss0, Miss1),
    arg_misses(D, S, N/A, Miss1, Miss0, AMiss),
    ord_union(Miss1, AMiss, Miss).

%! static_breaks(+D, +Command) is semidet.
%  Command (by name) may make a watched goal atom false.
static_breaks(D, Cmd) :-
    (   compound(Cmd) -> functor(Cmd, N, A) ; N = Cmd, A = 0 ),
    D:'$sreach_breaks'(N, A).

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
