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
concurrent/1); the method of a node may be an inst/4 or just its head.
Errors is a list of strings, empty when the plan is valid.
*/

%! validate_plan(+D, +S0, +Tasks, +Plan, +Trees, -Errors) is det.
validate_plan(D, S0, Tasks, Plan, Trees, Errors) :-
    replay(Plan, 1, D, S0, E1),
    (   length(Tasks, N), length(Trees, N)
    ->  catch(( trees(Tasks, Trees, D, S0, Leaves, []), E2 = [] ),
              invalid(Msg), E2 = [Msg]),
        (   E2 == [], Leaves \== Plan
        ->  E3 = ["the actions of the refinement trees are not the plan"]
        ;   E3 = []
        )
    ;   E2 = ["there is not one refinement tree per task"], E3 = []
    ),
    (   E1 == [], replay_final(Plan, D, S0, SF),
        D:'$goal'(G), \+ holds_once(D, SF, G)
    ->  format(string(GM), "the goal ~q does not hold at the end of the plan", [G]), E4 = [GM]
    ;   E4 = []
    ),
    append([E1, E2, E3, E4], Errors).

replay_final([], _, S, S).
replay_final([A|As], D, S0, S) :- gamma(D, S0, A, S1, _), replay_final(As, D, S1, S).

replay([], _, _, _, []).
replay([A|As], K, D, S0, Errors) :-
    (   \+ action_model(D, A, _, _, _)
    ->  format(string(M), "step ~w: ~q has no action model", [K, A]), Errors = [M]
    ;   gamma(D, S0, A, S1, _)
    ->  K1 is K + 1, replay(As, K1, D, S1, Errors)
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
tree(node(T, M, Kids), Task, D, S0, S, L0, L) :- !,
    (   T =@= Task -> true ; invalid("a tree node refines ~q where ~q is expected", [T, Task]) ),
    (   M = inst(Head, _, _, _) -> true ; Head = M ),
    (   ground(Head), candidate(D, Task, S0, inst(Head, _, Body, _))
    ->  true
    ;   invalid("~q is not an applicable method instance for ~q in its state", [Head, Task])
    ),
    run(Body, Task, Kids, D, S0, S, L0, L, Head).
tree(Other, Task, _, _, _, _, _) :-
    invalid("~q is not a refinement of ~q", [Other, Task]).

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
    (   Kids = [action(A1)|Rest], A1 =@= A -> true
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
