:- module(refine,
          [ instances/4,           % +D, +Task, +S, -Candidates
            candidate/4,           % +D, +Task, +S, -Instance
            task_key/3,            % +Task, -Kind, -Target
            body_step/5,           % +D, +S, +Code0, -Step, -Code
            goal_of/2,             % +Task, -Goal
            top_command/2,         % +D, +Task
            method_name/2,         % +Instance, -Head
            ground_actions/2,      % +D, -Actions
            range_values/3,        % +D, +Range, -Values
            classical_plan/6       % +D, +Goal, +S0, +MaxLength, -Plan, -S
          ]).
:- use_module(library(lists)).
:- use_module(state).

/** <module> Instances(M, τ, s) and the stepping of method bodies

A method instance is `inst(Head, Task, Body, Bindings)`: the ground method
head, the task, event or goal it refines, its body with the parameters
bound, and `Name=Value` pairs for the parameters (names as written).

A *code* is the continuation of a body: a list of statements still to run.
body_step/5 runs the control statements (sequence, `if/2`, `if/3`,
`while/2`, local assignment `X := E`, `true`) and stops at the next
statement that Rae and SeRPE must act on:

  - command(A)        a ground command, state-variable arguments evaluated
  - task(T)           a ground subtask
  - achieve(G)        a goal
  - assign(SV, V)     a state assignment (the caller updates ξ / s)
  - concurrent(Bs)    a list of branches (each a statement or a list)
  - acquire(R)        take resource R for this refinement stack (Rae);
    release(R)        give it back. Planning treats both as no-ops.
  - fail              the body fails
  - done              the body has ended

The same body_step serves SeRPE (Progress-to-finish) and Rae (Progress):
the state is passed in, never changed here.
*/

%! goal_of(+Task, -Goal) is semidet.
goal_of(achieve(G), G).

%! top_command(+D, +Task) is semidet.
%  Task, one of the tasks given to plan, is a command (no method refines
%  a command): it runs as it is (an HDDL initial task network may hold
%  primitive tasks).
top_command(D, T) :- callable(T), functor(T, N, A), D:'$command'(N, A).

%! method_name(+Instance, -Head) is det.
method_name(inst(H, _, _, _), H).

%! candidate(+D, +Task, +S, -Instance) is nondet.
%  Instance is an applicable instance of a method for Task in S, in the
%  domain's method order, each distinct instance once (a precondition
%  whose answers can repeat is compiled with distinct/2 around it:
%  compile:compile_pre/5). Parameters not
%  fixed by Task are bound by the precondition or, if still unbound,
%  enumerated over the objects of their types; in a domain with
%  `parameters(lifted)` they stay unbound, for later steps to bind, and
%  their types are checked when they are bound (freeze/2): a later step
%  may not bind a parameter to an object of another type.
candidate(D, Task, S, inst(Head, Task, Body, Bindings)) :-
    task_key(Task, Kind, T),
    D:'$method'(Kind, T, Head, Pre, Body, Types, Bindings),
    holds(D, S, Pre),
    (   D:'$lifted' -> typed_params(Types, D) ; bind_params(Types, D, Head) ).

%! task_key(+Task, -Kind, -Target) is det.
%  How '$method'/7 files the methods for Task: goal, event or task.
task_key(achieve(G), goal, G) :- !.
task_key(event(E), event, E) :- !.
task_key(T, task, T).

typed_params([], _).
typed_params([V-T|VTs], D) :-
    (   var(V) -> freeze(V, D:'$isa'(V, T))
    ;   D:'$isa'(V, T) -> true
    ),
    typed_params(VTs, D).

bind_params([], _, Head) :-
    (   ground(Head) -> true
    ;   throw(error(unbound_parameters(Head), _))
    ).
bind_params([V-T|VTs], D, Head) :-
    (   var(V) -> D:'$isa'(V, T) ; true ),
    bind_params(VTs, D, Head).

%! instances(+D, +Task, +S, -Candidates) is det.
%  Candidates = Instances(M, τ, s), in method order.
instances(D, Task, S, Cands) :-
    findall(I, candidate(D, Task, S, I), Cands).

%! body_step(+D, +S, +Code0, -Step, -Code) is det.
%  Step is the next step of Code0 in state S, and Code what remains after
%  it. A loop that makes no step in 100000 iterations raises
%  limit(loop, Where).
body_step(D, S, Code0, Step, Code) :-
    body_step(Code0, D, S, 0, Step, Code).

body_step([], _, _, _, done, []).
body_step([St|Rest], D, S, N, Step, Code) :-
    stmt_step(St, Rest, D, S, N, Step, Code).

stmt_step(St, _, _, _, _, _, _) :- var(St), !,
    throw(error(instantiation_error, body)).
stmt_step([], Rest, D, S, N, Step, Code) :- !, body_step(Rest, D, S, N, Step, Code).
stmt_step([X|Xs], Rest, D, S, N, Step, Code) :- !,
    body_step([X, Xs|Rest], D, S, N, Step, Code).
stmt_step(true, Rest, D, S, N, Step, Code) :- !, body_step(Rest, D, S, N, Step, Code).
stmt_step(if(C, Then), Rest, D, S, N, Step, Code) :- !,
    stmt_step(if(C, Then, []), Rest, D, S, N, Step, Code).
stmt_step(if(C, Then, Else), Rest, D, S, N, Step, Code) :- !,
    holds_answer(D, S, C, Answer),
    (   Answer == yes -> Next = Then ; Next = Else ),
    body_step([Next|Rest], D, S, N, Step, Code).
stmt_step(while(C, B), Rest, D, S, N0, Step, Code) :- !,
    N is N0 + 1,
    (   N > 100000 -> throw(error(limit(loop, while(C)), _)) ; true ),
    copy_term(C-B, C1-B1),
    holds_answer(D, S, C1, Answer),
    (   Answer == yes
    ->  body_step([B1, while(C, B)|Rest], D, S, N, Step, Code)
    ;   body_step(Rest, D, S, N, Step, Code)
    ).
stmt_step(X := E, Rest, D, S, N, Step, Code) :- var(X), !,
    (   once(eval(D, S, E, V))
    ->  X = V,
        body_step(Rest, D, S, N, Step, Code)
    ;   Step = fail, Code = []
    ).
stmt_step(X := E, Rest, D, S, _, Step, Code) :- !,
    (   eval_ground_args(D, S, X, X1), once(eval(D, S, E, V))
    ->  Step = assign(X1, V), Code = Rest
    ;   Step = fail, Code = []
    ).
stmt_step(fail, _, _, _, _, fail, []) :- !.
stmt_step(achieve(G), Rest, _, _, _, achieve(G), Rest) :- !.
stmt_step(concurrent(Bs), Rest, _, _, _, concurrent(Bs), Rest) :- !.
stmt_step(acquire(R), Rest, D, S, _, Step, Rest) :- !,
    ( eval_once(D, S, R, V) -> Step = acquire(V) ; Step = fail ).
stmt_step(release(R), Rest, D, S, _, Step, Rest) :- !,
    ( eval_once(D, S, R, V) -> Step = release(V) ; Step = fail ).
stmt_step(Call, Rest, D, S, _, Step, Code) :-
    (   eval_ground_args(D, S, Call, A)
    ->  (   functor(A, Nm, Ar), D:'$command'(Nm, Ar)
        ->  Step = command(A)
        ;   Step = task(A)
        ),
        Code = Rest
    ;   Step = fail, Code = []
    ).

eval_ground_args(D, S, T, T1) :-
    (   compound(T)
    ->  compound_name_arguments(T, N, Args),
        eval_args(Args, D, S, Vs),
        compound_name_arguments(T1, N, Vs)
    ;   T1 = T
    ).

%  The arguments of a step, as eval/4 gives them (without calling it for
%  those that are their own value).
eval_args([], _, _, []).
eval_args([X|Xs], D, S, [V|Vs]) :-
    (   own_value(D, X) -> V = X ; eval_once(D, S, X, V) ),
    eval_args(Xs, D, S, Vs).

eval_once(D, S, X, V) :- once(eval(D, S, X, V)).


/* The classical-planning fallback (the notes' caveat on SeRPE: when no
method applies to a goal, "fall back on classical planning until it finds
something that matches a method").

SeRPE meets achieve(G) with no applicable method: it searches for a
sequence of commands, with their action models, after which G holds
(iterative deepening up to MaxLength actions, no state twice on a path).
The refinement tree records it as a node for achieve(G) with the method
`classical` and the actions as children; the validator checks that no
method applied, that the actions apply in turn and that G holds after
them. The ASP engine does the same search inside its encoding.
*/

%! ground_actions(+D, -Actions) is det.
%  Every ground instance of the domain's action models: each parameter
%  ranges over the type of the first state-variable argument it is, else
%  over the range of a state variable it is compared with, else over all
%  objects. Computed once per domain.
ground_actions(D, As) :-
    (   D:'$ground_actions'(As0) -> As = As0
    ;   findall(H, ( D:'$action'(H, Pre, Eff, _), bind_action(D, H, Pre-Eff) ), As1),
        list_to_set(As1, As),
        assertz(D:'$ground_actions'(As))
    ).

bind_action(D, H, Where) :-
    term_variables(H, Vs),
    maplist(bind_action_var(D, Where), Vs),
    ground(H).

bind_action_var(D, Where, V) :-
    (   nonvar(V) -> true
    ;   sv_arg_type(D, V, Where, T) -> D:'$isa'(V, T)
    ;   compared_range(D, V, Where, Vals) -> member(V, Vals)
    ;   D:'$isa'(V, _)
    ).

sv_arg_type(D, V, Where, T) :-
    sub_term(S, Where), compound(S), compound_name_arguments(S, N, Args),
    length(Args, A), D:'$sv'(N, A, ATs, _, _),
    nth1(K, Args, X), X == V, nth1(K, ATs, T), D:'$type'(T), !.

compared_range(D, V, Where, Vals) :-
    sub_term(C, Where), compound(C), C =.. [Op, X, Y], memberchk(Op, [=, :=]),
    (   Y == V, compound(X) -> SV = X ; X == V, compound(Y) -> SV = Y ),
    functor(SV, N, A), D:'$sv'(N, A, _, Range, _),
    range_values(D, Range, Vals), !.

%! range_values(+D, +Range, -Values) is semidet.
%  The values of a finite range (boolean, between(L, H), a type, a list of
%  constants and types); fails for an unbounded one (integer, number, any).
range_values(_, boolean, [t, f]) :- !.
range_values(_, between(L, H), Vs) :- !, integer(L), integer(H), numlist(L, H, Vs).
range_values(D, T, Vs) :- atom(T), D:'$type'(T), !, findall(O, D:'$isa'(O, T), Vs).
range_values(_, [], []) :- !.
range_values(D, [X|Xs], Vs) :- !,
    (   atom(X), D:'$type'(X) -> findall(O, D:'$isa'(O, X), V1) ; V1 = [X] ),
    range_values(D, Xs, V2), append(V1, V2, Vs).

%! classical_plan(+D, +Goal, +S0, +MaxLength, -Plan, -S) is semidet.
%  A shortest sequence of at most MaxLength ground actions after which
%  Goal holds (iterative deepening; no state repeated on a path).
classical_plan(D, G, S0, Max, Plan, S) :-
    ground_actions(D, As),
    between(0, Max, K),
    length(Plan, K),
    classical_dfs(Plan, D, G, As, S0, [S0], S), !.

classical_dfs([], D, G, _, S, _, S) :- holds_once(D, S, G).
classical_dfs([A|Plan], D, G, As, S0, Seen, S) :-
    member(A, As),
    gamma(D, S0, A, S1, _),
    \+ ( member(S2, Seen), same_state(D, S1, S2) ),
    classical_dfs(Plan, D, G, As, S1, [S1|Seen], S).
