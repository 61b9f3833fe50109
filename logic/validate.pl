:- module(validate,
          [ validate_plan/6          % +D, +S0, +Tasks, +Plan, +Trees, -Errors
          ]).
:- use_module(library(lists)).
:- use_module(state).
:- use_module(refine).

/** <module> The plan validator

Checks a plan and its refinement trees without the search code:

  1. the plan replays from S0: every action has a model whose precondition
     holds, and γ gives the next state;
  2. each tree refines its task from the state where it starts: every
     method node names an instance in Instances(M, τ, s) for its task and
     state; running its body with body_step/5 meets, in order, exactly the
     children the tree lists (commands applicable, subtasks refined by
     their subtrees, goals reached), and a goal holds where its refinement
     ends;
  3. the actions at the leaves of the trees, in order, are the plan;
  4. the problem's goal/1, if any, holds at the end.

Trees use the form SeRPE produces (node/3, action/1, reached/1,
concurrent/1); the method of a node may be an inst/4, just its head, or
'$named'(Names) for a plan that names its methods only (the competition's
format, `rae verify`): then some applicable instance of a method of one of
Names (`any`: of any method) must fit, its parameters found from the task,
the children and the state (named_tree/8).
Errors is a list of strings, empty when the plan is valid.
*/

%! validate_plan(+D, +S0, +Tasks, +Plan, +Trees, -Errors) is det.
%  The plan is valid when its trees, walked one after the other, give it
%  (SeRPE's plans), or, failing that, when the trees' steps can be
%  interleaved so that they give it (the ASP engine's interleaved plans,
%  see interleaving/6).
validate_plan(D, S0, Tasks, Plan, Trees, Errors) :-
    validate_sequential(D, S0, Tasks, Plan, Trees, Errors0),
    (   Errors0 == [] -> Errors = []
    ;   length(Tasks, N), length(Trees, N),
        replay(Plan, 1, D, S0, [], _),
        catch(interleaving(D, S0, Tasks, Plan, Trees, SF), validate_gave_up, fail)
    ->  (   D:'$goal'(G), \+ holds_once(D, SF, G)
        ->  format(string(GM), "the goal ~q does not hold at the end of the plan", [G]), Errors = [GM]
        ;   Errors = []
        )
    ;   Errors = Errors0
    ).

validate_sequential(D, S0, Tasks, Plan, Trees, Errors) :-
    replay(Plan, 1, D, S0, E1, SF),
    (   length(Tasks, N), length(Trees, N)
    ->  catch(( trees(Tasks, Trees, D, S0, Leaves, []), E2 = [] ),
              invalid(Msg), E2 = [Msg]),
        (   E2 == [], Leaves \== Plan
        ->  E3 = ["the actions of the refinement trees are not the plan"]
        ;   E3 = []
        )
    ;   length(Tasks, NT), length(Trees, NR),
        format(string(M2), "~w refinement trees (roots) for ~w tasks: there must be one per task",
               [NR, NT]),
        E2 = [M2], E3 = []
    ),
    (   E1 == [], D:'$goal'(G), \+ holds_once(D, SF, G)
    ->  format(string(GM), "the goal ~q does not hold at the end of the plan", [G]), E4 = [GM]
    ;   E4 = []
    ),
    append([E1, E2, E3, E4], Errors).

%  replay(+Plan, +K, +D, +S0, -Errors, -S): the plan's steps from the K-th
%  applied from S0; S is the state after the last one when Errors is [].
replay([], _, _, S, [], S).
replay([A|As], K, D, S0, Errors, S) :-
    (   \+ action_model(D, A, _, _, _)
    ->  format(string(M), "step ~w: ~q has no action model", [K, A]), Errors = [M]
    ;   gamma(D, S0, A, S1, _)
    ->  K1 is K + 1, replay(As, K1, D, S1, Errors, S)
    ;   format(string(M), "step ~w: ~q is not applicable: its precondition does not hold", [K, A]),
        Errors = [M]
    ).

invalid(Fmt, Args) :- format(string(M), Fmt, Args), throw(invalid(M)).

trees([], [], _, _, L, L).
trees([T|Ts], [Tr|Trs], D, S0, L0, L) :-
    tree(Tr, T, D, S0, S1, L0, L1),
    trees(Ts, Trs, D, S1, L1, L).

tree(reached(achieve(G)), Task, D, S0, S, L, L) :- !,
    (   Task =@= achieve(G), holds_once(D, S0, G) -> S = S0
    ;   invalid("~q is marked as reached but does not hold", [Task])
    ).
tree(node(T, M, Kids), Task, D, S0, S, L0, L) :-
    ( M = inst(classical, _, _, _) ; M == classical ), !,
    (   T =@= Task, Task = achieve(G) -> true
    ;   invalid("a classical refinement of ~q, which is not a goal", [T])
    ),
    (   candidate(D, Task, S0, _)
    ->  invalid("~q is refined by classical planning although a method applies", [Task])
    ;   true
    ),
    classical_kids(Kids, D, S0, S, L0, L),
    (   holds_once(D, S, G) -> true
    ;   invalid("the goal ~q does not hold after its classical plan", [G])
    ).
tree(node(T, M, Kids), Task, D, S0, S, L0, L) :- !,
    (   matches(T, Task) -> true ; invalid("a tree node refines ~q where ~q is expected", [T, Task]) ),
    (   M = inst(Head, _, _, _) -> true ; Head = M ),
    (   nonvar(Head), Head = '$named'(Names)
    ->  named_tree(Names, Task, Kids, D, S0, S, L0, L)
    ;   (   ground(Head), candidate(D, Task, S0, inst(Head, _, Body, _))
        ->  true
        ;   invalid("~q is not an applicable method instance for ~q in its state", [Head, Task])
        ),
        run(Body, Task, Kids, D, S0, S, L0, L, Head)
    ).
tree(action(A), Task, D, S0, S, [A|L], L) :-     % a command among the tasks
    matches(A, Task), top_command(D, Task), !,
    (   gamma(D, S0, A, S, _) -> true
    ;   invalid("~q is not applicable", [A])
    ).
tree(Other, Task, _, _, _, _, _) :-
    invalid("~q is not a refinement of ~q", [Other, Task]).

classical_kids([], _, S, S, L, L).
classical_kids([action(A)|Ks], D, S0, S, [A|L0], L) :- !,
    (   gamma(D, S0, A, S1, _) -> true
    ;   invalid("the classical plan's ~q is not applicable", [A])
    ),
    classical_kids(Ks, D, S1, S, L0, L).
classical_kids([K|_], _, _, _, _, _) :-
    invalid("a classical plan holds actions only, not ~q", [K]).

%  matches(+Given, ?Expected): a step of the tree is the step the body
%  expects. A method named only by its name (below) leaves the parameters
%  that its task does not bind open, and a later step binds them, as
%  HDDL's free method parameters are bound; their types are checked as
%  they are bound (candidate/4's frozen type tests).
matches(Given, Expected) :-
    (   Given =@= Expected -> true
    ;   \+ ground(Expected), subsumes_term(Expected, Given), Expected = Given
    ).

%  named_tree(+Names, +Task, +Kids, ...): a tree node that names its
%  method only (a plan in the competition's format gives the method's
%  name, not its parameters): some applicable instance of a method of one
%  of Names (any method: `any`) must refine Task into Kids. Instances
%  whose bodies are the same (they differ in parameters the precondition
%  alone mentions) are tried once; when none fits, the first one's error
%  is reported.
named_tree(Names, Task, Kids, D, S0, S, L0, L) :-
    Tried = tried([], none),
    (   candidate(D, Task, S0, inst(Head, _, Body, _)),
        named_head(Names, Head),
        arg(1, Tried, Seen),
        \+ ( member(B, Seen), B =@= Body ),
        copy_term(Body, Copy, _),
        nb_setarg(1, Tried, [Copy|Seen]),
        catch(run(Body, Task, Kids, D, S0, S, L0, L, Head), invalid(Msg),
              ( ( arg(2, Tried, none) -> nb_setarg(2, Tried, Msg) ; true ), fail ))
    ->  true
    ;   arg(2, Tried, Msg), Msg \== none
    ->  throw(invalid(Msg))
    ;   Names = [N|_]
    ->  invalid("no method ~w for ~q applies in its state", [N, Task])
    ;   invalid("no method for ~q applies in its state", [Task])
    ).

named_head(any, _) :- !.
named_head(Names, Head) :- functor(Head, N, _), memberchk(N, Names).

%  run(+Code, +Task, +Kids, ...): the body meets the children in order.
run(Code0, Task, Kids, D, S0, S, L0, L, Head) :-
    (   goal_of(Task, G), holds_once(D, S0, G)
    ->  (   Kids == [] -> S = S0, L0 = L
        ;   invalid("~q: the goal holds, so the body stops here, but the tree goes on", [Head])
        )
    ;   body_step(D, S0, Code0, Step, Code),
        run_step(Step, Code, Task, Kids, D, S0, S, L0, L, Head)
    ).

run_step(done, _, Task, Kids, _, S0, S, L0, L, Head) :- !,
    (   Kids \== [] -> invalid("~q: the body ends before the children of the tree", [Head])
    ;   goal_of(Task, G) -> invalid("~q: the goal ~q does not hold at the end of the body", [Head, G])
    ;   S = S0, L0 = L
    ).
run_step(fail, _, _, _, _, _, _, _, _, Head) :- !,
    invalid("~q: the body fails", [Head]).
run_step(assign(X, V), Code, Task, Kids, D, S0, S, L0, L, Head) :- !,
    state_assign(S0, X, V, S1),
    run(Code, Task, Kids, D, S1, S, L0, L, Head).
run_step(command(A), Code, Task, Kids, D, S0, S, [A|L1], L, Head) :- !,
    (   Kids = [action(A1)|Rest], matches(A1, A) -> true
    ;   invalid("~q: the body runs ~q where the tree has ~q", [Head, A, Kids])
    ),
    (   gamma(D, S0, A, S1, _) -> true
    ;   invalid("~q: ~q is not applicable", [Head, A])
    ),
    run(Code, Task, Rest, D, S1, S, L1, L, Head).
run_step(task(T), Code, Task, Kids, D, S0, S, L0, L, Head) :- !,
    sub_tree(T, Kids, Rest, D, S0, S1, L0, L1, Head),
    run(Code, Task, Rest, D, S1, S, L1, L, Head).
run_step(achieve(G), Code, Task, Kids, D, S0, S, L0, L, Head) :- !,
    sub_tree(achieve(G), Kids, Rest, D, S0, S1, L0, L1, Head),
    run(Code, Task, Rest, D, S1, S, L1, L, Head).
run_step(concurrent(Bs), Code, Task, Kids, D, S0, S, L0, L, Head) :- !,
    (   Kids = [concurrent(BKids)|Rest], length(Bs, N), length(BKids, N) -> true
    ;   invalid("~q: the tree does not match concurrent/1", [Head])
    ),
    branches(Bs, BKids, D, S0, S1, L0, L1, Head),
    run(Code, Task, Rest, D, S1, S, L1, L, Head).

run_step(acquire(_), Code, Task, Kids, D, S0, S, L0, L, Head) :- !,
    run(Code, Task, Kids, D, S0, S, L0, L, Head).
run_step(release(_), Code, Task, Kids, D, S0, S, L0, L, Head) :- !,
    run(Code, Task, Kids, D, S0, S, L0, L, Head).

sub_tree(T, Kids, Rest, D, S0, S, L0, L, Head) :-
    (   Kids = [K|Rest] -> tree(K, T, D, S0, S, L0, L)
    ;   invalid("~q: the tree lacks the refinement of ~q", [Head, T])
    ).

branches([], [], _, S, S, L, L, _).
branches([B|Bs], [K|Ks], D, S0, S, L0, L, Head) :-
    run([B], branch, K, D, S0, S1, L0, L1, Head),
    branches(Bs, Ks, D, S1, S, L1, L, Head).


/* Interleaved refinement trees (the notes' IRT, the ASP engine's plans).

Each tree is walked by its own refinement stack, as Rae would run it: a
stack of frames f(Task, Code, Kids, Head) (the code still to run and the
children of the tree still to meet). At each point one walker takes one
step with body_step/5 in the current state; a command must be the next
action of the plan and is applied to the state; a task must be refined by
the next child of the tree, with a method instance applicable in the
current state; concurrent branches become walkers of their own. The plan
is valid if some order of the walkers' steps consumes the plan exactly and
ends every walker; the search for that order is depth first and gives up
after 200,000 steps.
*/
interleaving(D, S0, Tasks, Plan, Trees, S) :-
    findall(w(K, [f(root, [T], [Tr], root)], active),
            ( nth1(K, Tasks, T), nth1(K, Trees, Tr) ), Ws),
    Budget = budget(200000),
    il_search(Ws, D, S0, Plan, Budget, S).

il_search(Ws, D, S0, Plan, Budget, S) :-
    arg(1, Budget, B0), B is B0 - 1, nb_setarg(1, Budget, B),
    (   B < 0 -> throw(validate_gave_up) ; true ),
    (   \+ memberchk(w(_, _, active), Ws), \+ memberchk(w(_, _, wait(_)), Ws)
    ->  Plan == [], S = S0
    ;   select(w(Id, Frames, active), Ws, Others),
        il_step(Frames, Id, D, S0, Plan, S1, Plan1, Frames1, New),
        il_update(Id, Frames1, New, Others, Ws1),
        il_search(Ws1, D, S1, Plan1, Budget, S)
    ).

%  il_update: the walker's new frames (done when none are left), its
%  child walkers, and parents whose children have all ended resumed.
il_update(Id, Frames1, New, Others, Ws) :-
    (   New = [_|_]
    ->  findall(C, member(w(C, _, _), New), Cs),
        W = w(Id, Frames1, wait(Cs))
    ;   Frames1 == []
    ->  W = w(Id, [], done)
    ;   W = w(Id, Frames1, active)
    ),
    append([Others, [W], New], Ws0),
    maplist(il_resume(Ws0), Ws0, Ws).

il_resume(All, w(Id, F, wait(Cs)), W) :- !,
    (   forall(member(C, Cs), memberchk(w(C, _, done), All))
    ->  W = w(Id, F, active)
    ;   W = w(Id, F, wait(Cs))
    ).
il_resume(_, W, W).

il_step([f(achieve(G), '$classical', Kids, H)|Up], _, D, S0, Plan0, S, Plan, Frames, []) :- !,
    (   holds_once(D, S0, G)
    ->  Kids == [], S = S0, Plan = Plan0, Frames = Up
    ;   Kids = [action(A)|Rest], Plan0 = [A1|Plan], A1 =@= A,
        gamma(D, S0, A, S, _),
        Frames = [f(achieve(G), '$classical', Rest, H)|Up]
    ).
il_step([f(Task, Code0, Kids, Head)|Up], Id, D, S0, Plan0, S, Plan, Frames, New) :-
    (   goal_of(Task, G), holds_once(D, S0, G)
    ->  Kids == [], S = S0, Plan = Plan0, Frames = Up, New = []
    ;   body_step(D, S0, Code0, Step, Code),
        il_do(Step, Code, Task, Kids, Head, Up, Id, D, S0, Plan0, S, Plan, Frames, New)
    ).

il_do(done, _, Task, [], _, Up, _, _, S, P, S, P, Up, []) :- \+ goal_of(Task, _).
il_do(assign(X, V), Code, T, Kids, H, Up, _, _, S0, P, S, P, [f(T, Code, Kids, H)|Up], []) :-
    state_assign(S0, X, V, S).
il_do(command(A), Code, T, [action(A1)|Kids], H, Up, _, D, S0, [A2|P], S, P,
      [f(T, Code, Kids, H)|Up], []) :-
    A1 =@= A, A2 =@= A,
    gamma(D, S0, A, S, _).
il_do(task(T1), Code, T, Kids, H, Up, Id, D, S0, P0, S, P, Frames, New) :-
    il_call(T1, Code, T, Kids, H, Up, Id, D, S0, P0, S, P, Frames, New).
il_do(achieve(G), Code, T, Kids, H, Up, Id, D, S0, P0, S, P, Frames, New) :-
    il_call(achieve(G), Code, T, Kids, H, Up, Id, D, S0, P0, S, P, Frames, New).
il_do(concurrent(Bs), Code, T, [concurrent(BKs)|Kids], H, Up, Id, _, S, P, S, P,
      [f(T, Code, Kids, H)|Up], New) :-
    length(Bs, N), length(BKs, N),
    findall(w(Id-K, [f(branch, [B], BK, H)], active),
            ( nth1(K, Bs, B), nth1(K, BKs, BK) ), New).
il_do(acquire(_), Code, T, Kids, H, Up, _, _, S, P, S, P, [f(T, Code, Kids, H)|Up], []).
il_do(release(_), Code, T, Kids, H, Up, _, _, S, P, S, P, [f(T, Code, Kids, H)|Up], []).

il_call(Sub, Code, T, [K|Kids], H, Up, _, D, S, P, S, P, Frames, []) :-
    (   K = reached(achieve(G))
    ->  Sub =@= achieve(G), holds_once(D, S, G),
        Frames = [f(T, Code, Kids, H)|Up]
    ;   K = node(T1, M, Kids1), ( M = inst(classical, _, _, _) ; M == classical )
    ->  T1 =@= Sub, Sub = achieve(_),
        \+ candidate(D, Sub, S, _),
        Frames = [f(Sub, '$classical', Kids1, classical), f(T, Code, Kids, H)|Up]
    ;   K = node(T1, M, Kids1),
        T1 =@= Sub,
        ( M = inst(Head, _, _, _) -> true ; Head = M ),
        ground(Head),
        candidate(D, Sub, S, inst(Head1, _, Body, _)), Head1 =@= Head, !,
        Frames = [f(Sub, [Body], Kids1, Head), f(T, Code, Kids, H)|Up]
    ).
