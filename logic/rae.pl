:- module(rae,
          [ actor_new/2,          % +D, -A
            actor_free/1,         % +A
            actor_candidates/4,   % +A, +Task, +Tried, -Heads
            actor_push/4,         % +A, +Id, +Task, +Head
            actor_push_command/3, % +A, +Id, +Task
            actor_push_branch/4,  % +A, +Id, +Parent, +K
            actor_step/4,         % +A, +Id, +Goals, -Result
            actor_holds/2,        % +A, +Test
            actor_observe/2,      % +A, +Pairs
            actor_drop/2,         % +A, +Id
            actor_hold/3,         % +A, +Resource, +Owner
            task_kind/2,          % +Task, -Kind
            actor_inputs/2,       % +A, -Inputs
            sim_start/4,          % +A, +Command, +U, -Start
            sim_finish/3,         % +A, +Command, -Observations
            sim_fail/3,           % +A, +Command, -Observations
            sim_exogenous/3,      % +A, +Time, -Observations
            actor_snapshot/2,     % +A, -S
            actor_simulate/3,     % +A, +Plan, -Result
            world_choices/2,      % +A, -Choices
            world_choose/3,       % +A, +K, +U
            actor_fork/4,         % +A, +Ids, +Us, -B
            actor_mark/1,         % +A
            actor_unchanged/1     % +A
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(state).
:- use_module(refine).

/** <module> The logic of an acting session: Rae's ξ and the simulated world

Rae itself (the Agenda, the refinement stacks, Retry, the input stream, the
clock) runs in Python (actor/rae.py). Every question it asks about the
domain is answered here, one call per step:

  - Instances(M, τ, ξ) \ tried                          actor_candidates/4
  - push (τ, m, nil, tried): keep the body of m          actor_push/4
  - Progress: the goals of the stack, then nextstep      actor_step/4
  - ξ ← observations of the platform                     actor_observe/2

An acting session is a module A (`rae_actor_N`) holding the domain D
(`'$domain'(D)`), the belief ξ as the state `db(A, xi)`, the simulated true
world as `db(A, world)`, and the code still to run of each refinement-stack
element (`'$code'(Id, Code)`: the continuation, with the method's
bindings). The simulated platform's behaviour comes from the domain's rigid
relations, all optional:

    duration(Command, Ticks)            default 1
    failure_probability(Command, P)     chance that a triggered command fails
    fails_if(Command, Test)             the command fails when Test holds in the world
    failure_effect(Command, Effects)    what a failure of the command does to the
                                        world (observed by the actor)
    sense(Command, StateVar, Test)      after Command, ξ learns the world's
                                        value of each StateVar for which Test holds
    exogenous(Time, StateVar, Value)    the world changes at Time (ξ observes it)
    world_choice(StateVar, Values)      the world's value of StateVar is drawn
                                        uniformly from Values at the start of
                                        a run (unless world/2 fixes it)
    ruled_out(StateVar, Value, Test)    for rollouts (UPOM): Value is not
                                        possible once Test holds in ξ
    priority(TaskOrEvent, P)            the priority of its stack (default 0)

A command also fails when its action model's precondition does not hold in
the world; when it succeeds, its model's effects are applied to the world
and observed by the actor.
*/

:- dynamic actor_counter/1.
actor_counter(0).

%  A fresh module for a session over domain D, with its dynamic predicates.
session_module(D, A) :-
    with_mutex(rae_actor, ( retract(actor_counter(N0)), N is N0 + 1, assertz(actor_counter(N)) )),
    format(atom(A), 'rae_actor_~d', [N]),
    set_module(A:class(temporary)),
    forall(member(P, ['$sv_value'/4, '$code'/2, '$branch'/3, '$cand'/3, '$held'/2, '$task_of'/2,
                      '$mark'/1]),
           dynamic(A:P)),
    assertz(A:'$domain'(D)).

%! actor_new(+D, -A) is det.
%  A new acting session over domain D: ξ from init/2, the world from
%  init/2 overridden by world/2.
actor_new(D, A) :-
    session_module(D, A),
    forall(D:'$init'(SV, V), state_assign(db(A, xi), SV, V, _)),
    forall(D:'$init'(SV, V), state_assign(db(A, world), SV, V, _)),
    forall(D:'$world'(SV, V), state_assign(db(A, world), SV, V, _)).

%! actor_fork(+A, +Ids, +Us, -B) is det.
%  B is a new session for a rollout of A (UPOM): ξ is A's ξ; the code of
%  the stack elements Ids is copied; the simulated world is ξ, with a value
%  drawn (from the list of uniform draws Us) for each state variable of a
%  world_choice/2 whose value ξ does not know (its value is not among the
%  choices), leaving out values ruled_out(SV, V, Test) excludes (Test holds
%  in ξ: what the actor has already seen).
actor_fork(A, Ids, Us, B) :-
    domain_of(A, D),
    session_module(D, B),
    state_pairs(db(A, xi), Pairs),
    forall(member(SV-V, Pairs), ( state_assign(db(B, xi), SV, V, _),
                                  state_assign(db(B, world), SV, V, _) )),
    forall(( member(Id, Ids), A:'$code'(Id, C) ), assertz(B:'$code'(Id, C))),
    forall(( member(Id, Ids), A:'$task_of'(Id, T) ), assertz(B:'$task_of'(Id, T))),
    forall(( member(Id, Ids), A:'$branch'(Id, K, C) ), assertz(B:'$branch'(Id, K, C))),
    (   current_predicate(D:world_choice/2)
    ->  findall(SV-Vs, D:world_choice(SV, Vs), Choices),
        draw_unknown(Choices, Us, D, A, B)
    ;   true
    ).

draw_unknown([], _, _, _, _).
draw_unknown([SV-Vs|Cs], Us0, D, A, B) :-
    (   Us0 = [U|Us] -> true ; U = 0.0, Us = [] ),
    (   state_var_value(D, db(A, xi), SV, V0), memberchk(V0, Vs)
    ->  true                                  % the actor knows it
    ;   exclude(ruled_out(D, A, SV), Vs, Possible),
        Possible \== []
    ->  length(Possible, N), I is min(N - 1, floor(U * N)), nth0(I, Possible, V),
        state_assign(db(B, world), SV, V, _)
    ;   true
    ),
    draw_unknown(Cs, Us, D, A, B).

ruled_out(D, A, SV, V) :-
    current_predicate(D:ruled_out/3),
    D:ruled_out(SV, V, Test),
    holds_once(D, db(A, xi), Test), !.

%! actor_free(+A) is det.
actor_free(A) :-
    cand_key(A, K), ( nb_current(K, _) -> nb_delete(K) ; true ),
    forall(member(P, ['$sv_value'/4, '$code'/2, '$branch'/3, '$cand'/3, '$held'/2, '$task_of'/2,
                       '$mark'/1, '$domain'/1]),
           ( P = N/Ar, functor(H, N, Ar), retractall(A:H) )).

domain_of(A, D) :- A:'$domain'(D), !.

%! actor_candidates(+A, +Task, +Tried, -Heads) is det.
%  Heads are the method instances in Instances(M, Task, ξ) not in Tried,
%  in method order.
actor_candidates(A, Task, Tried, Heads) :-
    domain_of(A, D),
    findall(H-Body, ( candidate(D, Task, db(A, xi), inst(H, _, Body, _)),
                      \+ ( member(T, Tried), T =@= H ) ), Cands),
    cand_key(A, K),
    nb_setval(K, Task-Cands),                % one copy, no clauses to compile
    findall(H, member(H-_, Cands), Heads).

cand_key(A, K) :- atom_concat(A, '$cand', K).

%! actor_push(+A, +Id, +Task, +Head) is semidet.
%  Element Id refines Task with the instance Head, applicable in ξ now;
%  its code is the body of Head.
%  The candidates of the last actor_candidates/4 call are kept with their
%  bodies (ξ has not changed since, within one Progress step); otherwise
%  the instance is derived again.
actor_push(A, Id, Task, Head) :-
    (   cand_key(A, K), nb_current(K, T-Cands), T =@= Task,
        member(H-Body, Cands), H =@= Head
    ->  true
    ;   domain_of(A, D),
        candidate(D, Task, db(A, xi), inst(H, _, Body, _)), H =@= Head
    ), !,
    set_code(A, Id, Task, [Body]).

%! actor_push_command(+A, +Id, +Task) is semidet.
%  Element Id runs Task, a command given as a task (no method refines a
%  command): its code is the command alone.
actor_push_command(A, Id, Task) :-
    domain_of(A, D), top_command(D, Task), !,
    set_code(A, Id, Task, [[Task]]).

%  set_code(+A, +Id, +Task, +Code): element Id of task Task runs Code.
set_code(A, Id, Task, Code) :-
    retractall(A:'$code'(Id, _)),
    assertz(A:'$code'(Id, Code)),
    retractall(A:'$task_of'(Id, _)),
    assertz(A:'$task_of'(Id, Task)).

%! actor_push_branch(+A, +Id, +Parent, +K) is det.
%  Element Id runs branch K of the concurrent statement element Parent met.
actor_push_branch(A, Id, Parent, K) :-
    A:'$branch'(Parent, K, Code), !,
    assertz(A:'$code'(Id, Code)),
    assertz(A:'$task_of'(Id, branch)).

%! actor_step(+A, +Id, +Goals, -Result) is det.
%  One Progress step of the stack whose top element is Id. Goals lists
%  GoalId-Test for the goal elements of the stack, bottom first: when one
%  holds in ξ, Result is goal_reached(GoalId). Otherwise Result is the next
%  step of the code of Id (see body_step/5); an assignment is made to ξ
%  here, a concurrent statement keeps its branches for
%  actor_push_branch/4.
actor_step(A, Id, Goals, Result) :-
    domain_of(A, D),
    Xi = db(A, xi),
    (   member(G-Test, Goals), holds_once(D, Xi, Test)
    ->  Result = goal_reached(G)
    ;   A:'$code'(Id, Code0)
    ->  body_step(D, Xi, Code0, Step, Code),
        retractall(A:'$code'(Id, _)),
        assertz(A:'$code'(Id, Code)),
        step_result(Step, A, Id, Result)
    ;   Result = done
    ).

step_result(assign(SV, V), A, _, assign(SV, V)) :- !,
    state_assign(db(A, xi), SV, V, _).
step_result(concurrent(Bs), A, Id, concurrent(N)) :- !,
    retractall(A:'$branch'(Id, _, _)),
    forall(nth1(K, Bs, B), assertz(A:'$branch'(Id, K, [B]))),
    length(Bs, N).
step_result(Step, _, _, Step).

%! actor_holds(+A, +Test) is semidet.
actor_holds(A, Test) :- domain_of(A, D), holds_once(D, db(A, xi), Test).

%! actor_observe(+A, +Pairs) is det.
%  ξ takes the observed values (SV-V pairs).
actor_observe(A, Pairs) :-
    forall(member(SV-V, Pairs), state_assign(db(A, xi), SV, V, _)).

%! actor_hold(+A, +Resource, +Owner) is det.
%  Resource is held by stack Owner (0: by none); `free(R)` tests read it.
actor_hold(A, R, Owner) :-
    retractall(A:'$held'(R, _)),
    (   Owner == 0 -> true ; assertz(A:'$held'(R, Owner)) ).

%! actor_drop(+A, +Id) is det.
actor_drop(A, Id) :-
    retractall(A:'$code'(Id, _)),
    retractall(A:'$task_of'(Id, _)),
    retractall(A:'$branch'(Id, _, _)).

%! actor_inputs(+A, -Inputs) is det.
%  The input stream of the problem: input(Kind, Term, Time, Priority), in
%  order of arrival (tasks in file order at equal times).
actor_inputs(A, Inputs) :-
    domain_of(A, D),
    findall(Time-O-input(Kind, T, Time, P),
            ( D:'$task'(T, Time, O), task_kind(T, Kind), priority(D, T, P) ), Ts),
    findall(Time-0-input(event, E, Time, P),
            ( D:'$event'(E, Time), priority(D, event(E), P0),
              ( P0 =:= 0 -> priority(D, E, P) ; P = P0 ) ), Es),
    append(Ts, Es, All0),
    msort(All0, All),
    findall(I, member(_-_-I, All), Inputs).

%! task_kind(+Task, -Kind) is det.
%  Kind is goal for achieve(G), event for event(E), task otherwise.
task_kind(achieve(_), goal) :- !.
task_kind(event(_), event) :- !.
task_kind(_, task).

priority(D, T, P) :-
    (   rigid(D, priority(T, P0)) -> P = P0 ; P = 0 ).

%  A rigid relation of the domain, if it defines one (current_predicate/1
%  does not consult the autoloader, so a missing relation costs nothing).
rigid(D, Goal) :-
    functor(Goal, N, Ar),
    current_predicate(D:N/Ar), !,
    once(D:Goal).

%! sim_start(+A, +Command, +U, -Start) is det.
%  The simulated platform starts Command; U in [0,1) is the random draw of
%  this trigger. Start is start(Ticks, ok) or start(Ticks, failure(Why)).
sim_start(A, Cmd, U, start(Ticks, Outcome)) :-
    domain_of(A, D),
    W = db(A, world),
    (   rigid(D, duration(Cmd, T0)) -> Ticks = T0 ; Ticks = 1 ),
    (   fails_if_holds(D, W, Cmd)
    ->  Outcome = failure(fails_if)
    ;   action_model(D, Cmd, _, _, _), \+ action_applicable(D, W, Cmd)
    ->  Outcome = failure(precondition)
    ;   rigid(D, failure_probability(Cmd, P)), U < P
    ->  Outcome = failure(chance)
    ;   Outcome = ok
    ).

fails_if_holds(D, W, Cmd) :-
    current_predicate(D:fails_if/2),
    D:fails_if(Cmd, Test),
    holds_once(D, W, Test), !.

%! sim_finish(+A, +Command, -Observations) is det.
%  Command has succeeded: its model's effects change the world, and the
%  actor observes them and what sense/3 reveals (SV-V pairs).
sim_finish(A, Cmd, Obs) :-
    domain_of(A, D),
    W = db(A, world),
    (   gamma_assignments(D, W, Cmd, Pairs) -> true ; Pairs = [] ),
    forall(member(SV-V, Pairs), state_assign(W, SV, V, _)),
    (   current_predicate(D:sense/3)
    ->  findall(SV-V, ( D:sense(Cmd, SV, Test), holds(D, W, Test), ground(SV),
                        state_var_value(D, W, SV, V) ), Sensed)
    ;   Sensed = []
    ),
    append(Pairs, Sensed, Obs0),
    list_to_set(Obs0, Obs).

%! sim_fail(+A, +Command, -Observations) is det.
%  Command has failed: the effects failure_effect(Command, Effects) gives
%  (evaluated in the world) change the world, and the actor observes them.
sim_fail(A, Cmd, Obs) :-
    domain_of(A, D),
    W = db(A, world),
    (   current_predicate(D:failure_effect/2), D:failure_effect(Cmd, Effs)
    ->  effects(Effs, D, W, Pairs0),
        list_to_set(Pairs0, Obs),
        forall(member(SV-V, Obs), state_assign(W, SV, V, _))
    ;   Obs = []
    ).

%! sim_exogenous(+A, +Time, -Observations) is det.
%  The exogenous changes of the world at Time; the actor observes them.
sim_exogenous(A, Time, Obs) :-
    domain_of(A, D),
    (   current_predicate(D:exogenous/3)
    ->  findall(SV-V, D:exogenous(Time, SV, V), Obs),
        forall(member(SV-V, Obs), state_assign(db(A, world), SV, V, _))
    ;   Obs = []
    ).


%! actor_snapshot(+A, -S) is det.
%  S is ξ as a state value (state/2), for planning from what the actor
%  believes now: SeRPE searches over values, never over ξ itself.
actor_snapshot(A, S) :-
    state_pairs(db(A, xi), Pairs),
    state_from_pairs(Pairs, S).

%! actor_mark(+A) is det.
%! actor_unchanged(+A) is semidet.
%  ξ is the same state as when actor_mark/1 was last called (same_state/3:
%  a boolean at its default counts as no entry).
actor_mark(A) :-
    actor_snapshot(A, S),
    retractall(A:'$mark'(_)),
    assertz(A:'$mark'(S)).
actor_unchanged(A) :-
    domain_of(A, D),
    A:'$mark'(S0),
    actor_snapshot(A, S),
    same_state(D, S0, S).

%! actor_simulate(+A, +Plan, -Result) is det.
%  Simulate(Σ, s, τ, π) of the notes with the action models: Result is ok
%  when every action of Plan applies in turn from ξ, else fails_at(K, A)
%  for the first one that does not (K counts from 1). Where the domain
%  declares outcomes (outcome/3), Plan passes when some choice of outcomes
%  lets every action apply (the planner assumed one of them), and K is the
%  furthest step any choice reaches.
actor_simulate(A, Plan, Result) :-
    domain_of(A, D),
    actor_snapshot(A, S0),
    Far = far(0),
    (   simulate(Plan, 1, D, S0, Far)
    ->  Result = ok
    ;   arg(1, Far, K), nth1(K, Plan, Act), Result = fails_at(K, Act)
    ).

simulate([], _, _, _, _).
simulate([Act|Acts], K, D, S0, Far) :-
    (   arg(1, Far, F), K > F -> nb_setarg(1, Far, K) ; true ),
    gamma(D, S0, Act, S1a, _),
    outcome_state(D, Act, S1a, S1),
    K1 is K + 1,
    simulate(Acts, K1, D, S1, Far).

%! world_choices(+A, -Choices) is det.
%  The state variables whose true value the simulated world draws at the
%  start of a run, world_choice(StateVar, Values), with their values; a
%  state variable world/2 fixes is not drawn.
world_choices(A, Choices) :-
    domain_of(A, D),
    (   current_predicate(D:world_choice/2)
    ->  findall(SV-Vs, ( D:world_choice(SV, Vs), \+ D:'$world'(SV, _) ), Choices)
    ;   Choices = []
    ).

%! world_choose(+A, +K, +U) is det.
%  The world takes value number floor(U * N) of the K-th world choice.
world_choose(A, K, U) :-
    world_choices(A, Choices),
    nth1(K, Choices, SV-Vs),
    length(Vs, N), I is min(N - 1, floor(U * N)), nth0(I, Vs, V),
    state_assign(db(A, world), SV, V, _).
