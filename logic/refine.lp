% refine.lp: refinement planning as answer set programming, to a horizon.
%
% The input is the control graph ground.pl computes, with the step windows
% actor/asp.py's step_windows adds (win/3, twin/3, cwin/3: the steps at
% which a node can be visited, a task called, a condition asked); the
% fact interface is documented in logic/README-asp.md. This encoding is
% domain-independent: it runs refinement stacks, one per thread, over time
% steps. A thread is a root task of the problem (r(K)) or a branch of a
% concurrent statement (c(Parent, Node, Outcome, Branch)). At each step one active thread takes
% one step of the code at the top of its stack (the outcome of its node
% whose condition holds), so the threads interleave: a sequential plan is
% one interleaving among others. A task call pushes a frame for a method
% instance applicable at that step (the choice SeRPE makes by
% backtracking); a return pops it. The state is the value of every state
% variable at every step, changed only by action effects and assignments.
%
% Program parts (multi-shot solving, horizon grown one step at a time):
%   base        the threads, time 0: the initial state, the root frames
%   step(t)     the step from t-1 to t
%   check(t)    with the external query(t): every thread has finished at t,
%               and the problem's goal (pgoal/1) holds there
%   seq(t)      (a second search only) the root tasks one after the other
% Constants: maxlevel (stack depth per thread), maxfork (nesting of
% concurrent statements).

#const maxlevel = 40.
#const maxfork = 3.

#program base.

thread(r(K)) :- root(K, _).
tdepth(r(K), 0) :- root(K, _).
thread(c(P, N, I, B)) :- thread(P), tdepth(P, D), D < maxfork, o_branch(N, I, B, _).
tdepth(c(P, N, I, B), D + 1) :- thread(c(P, N, I, B)), tdepth(P, D).

% the root task a thread belongs to (for seq(t) below)
root_of(r(K), K) :- root(K, _).
root_of(c(P, N, I, B), K) :- thread(c(P, N, I, B)), root_of(P, K).

fr(r(K), 1, N, 0) :- root(K, N).
top(r(K), 1, 0) :- root(K, _).
val(S, V, 0) :- init(S, V).

holds(C, 0) :- cond(C), val(S, V, 0) : lit(C, S, V).
haspgoal :- pgoal(_).

% A node whose only step is to return whatever the state (the end of a
% body) is left in the same step that reaches it, and so on down the stack:
% a tail-recursive refinement does not spend a step per level to unwind.
haslit(C) :- lit(C, _, _).
pureret(N) :- out(N, 1, C), o_ret(N, 1), not haslit(C), not out(N, 2, _).

% the conditions under which an instance's body returns at once
eret(M, C) :- entry(M, E), out(E, I, C), o_ret(E, I).
eret(M, C) :- entry(M, E), out(E, I, C), o_goal(E, I).

% the state variables a question may read (for the symmetry breaking below)
nreads(N, I, S) :- out(N, I, C), lit(C, S, _).
areads(A, S) :- aleaf(A, C), lit(C, S, _).
greads(T, S) :- gleaf(T, C), lit(C, S, _).
treads(T, S) :- greads(T, S).
treads(T, S) :- cleaf(T, C, _), lit(C, S, _).

running(Th, 0) :- top(Th, L, 0), L > 0.
waiting(P, 0) :- thread(c(P, N, I, B)), running(c(P, N, I, B), 0).
active(Th, 0) :- running(Th, 0), not waiting(Th, 0).
someactive(0) :- active(_, 0).

% poss/2: the classical fallback's choice of any applicable action
poss(A, 0) :- cl_action(A), aleaf(A, C), holds(C, 0).
app(T, M, 0) :- cleaf(T, C, M), twin(T, 0, _), holds(C, 0).
someapp(T, 0) :- app(T, _, 0).
gtrue(T, 0) :- gleaf(T, C), holds(C, 0).

% Instances(M, τ, s0) for the tasks asked (rae instances --backend asp)
instance(T, M, K) :- query_task(T), cleaf(T, C, M), holds(C, 0), cpos(T, C, M, K).

#program step(t).

% one active thread moves
{ move(Th, t-1) : active(Th, t-1) } = 1 :- someactive(t-1).

% A step is a chain of visits: the top frame's node first; a call that
% pushes an instance goes on with that instance's entry in the same step
% (a call changes no state: the instance is chosen in the state its first
% step runs in, no other thread steps between), and so on down. A call
% whose goal holds, or whose chosen instance's body returns at once (its
% entry's outcome here is a return), is not pushed: the chain goes on at
% its return point, at the same level (skip/4). The chain ends with the
% first outcome that is neither (a command, an assignment, a return, a
% fork, a classical frame). So a command under k levels of tasks takes
% one step, and tasks already done take none.
cur(Th, L, N, t-1) :- move(Th, t-1), top(Th, L, t-1), fr(Th, L, N, t-1),
                      win(N, E, U), E < t, t - 1 <= U.
cur(Th, L, cl(T), t-1) :- move(Th, t-1), top(Th, L, t-1), fr(Th, L, cl(T), t-1).
cur(Th, L + 1, E, t-1) :- pick(Th, L, N, M, t-1), entry(M, E), not skip(Th, L, N, t-1).
cur(Th, L, N2, t-1) :- skipto(Th, L, _, N2, t-1).
take(Th, L, N, I, t-1) :- cur(Th, L, N, t-1), out(N, I, C), holds(C, t-1).
% a step ends (not in a loop of calls that return at once)
ended(Th, t-1) :- last(Th, _, t-1).
ended(Th, t-1) :- clpush(Th, _, _, t-1).
:- move(Th, t-1), not ended(Th, t-1).

% fail: the body fails here
:- take(Th, _, N, I, t-1), o_fail(N, I).

% a command: applicable, its effects; the frame goes on
occ(A, t-1) :- take(Th, _, N, I, t-1), o_act(N, I, A, _).
act(Th, A, t-1) :- take(Th, _, N, I, t-1), o_act(N, I, A, _).
applies(A, t-1) :- occ(A, t-1), aleaf(A, C), holds(C, t-1).
:- occ(A, t-1), not applies(A, t-1).
set(S, V, t) :- occ(A, t-1), aleaf(A, C), holds(C, t-1), aeff(A, C, S, V).
fr(Th, L, N2, t) :- take(Th, L, N, I, t-1), o_act(N, I, _, N2).

% a state assignment
set(S, V, t) :- take(Th, _, N, I, t-1), o_set(N, I, S, V, _).
fr(Th, L, N2, t) :- take(Th, L, N, I, t-1), o_set(N, I, _, _, N2).

% a step that changes nothing (acquire, release)
fr(Th, L, N2, t) :- take(Th, L, N, I, t-1), o_nop(N, I, N2).

% a task: the frame keeps its return point; a goal that holds needs no
% method; otherwise one applicable instance is pushed
calling(Th, L, N, T, t-1) :- take(Th, L, N, I, t-1), o_call(N, I, T, _).
reached(Th, T, L, N, t-1) :- calling(Th, L, N, T, t-1), gtrue(T, t-1).
{ pick(Th, L, N, M, t-1) : inst(T, M), app(T, M, t-1) } = 1 :-
    calling(Th, L, N, T, t-1), not gtrue(T, t-1), someapp(T, t-1), L < maxlevel.
:- calling(Th, maxlevel, _, T, t-1), not gtrue(T, t-1).
:- calling(Th, L, N, T, t-1), not gtrue(T, t-1), not someapp(T, t-1), not goal_task(T).
skip(Th, L, N, t-1) :- pick(Th, L, N, M, t-1), eret(M, C), holds(C, t-1).
skip(Th, L, N, t-1) :- reached(Th, _, L, N, t-1).
skipto(Th, L, N, N2, t-1) :- skip(Th, L, N, t-1), take(Th, L, N, I, t-1), o_call(N, I, _, N2).
fr(Th, L, N2, t) :- take(Th, L, N, I, t-1), o_call(N, I, _, N2), not skip(Th, L, N, t-1).
call(Th, T, M, L + 1, t-1) :- pick(Th, L, N, M, t-1), calling(Th, L, N, T, t-1),
                              not skip(Th, L, N, t-1).
scall(Th, T, M, L, N, t-1) :- pick(Th, L, N, M, t-1), calling(Th, L, N, T, t-1),
                              skip(Th, L, N, t-1).

% the classical fallback: a goal with no applicable method gets a frame
% cl(T) that runs any applicable action (cl_action/1) until the goal holds
clvisit(Th, L, N, t-1) :- calling(Th, L, N, T, t-1), goal_task(T), not gtrue(T, t-1),
                           not someapp(T, t-1), L < maxlevel.
clpush(Th, L + 1, T, t-1) :- clvisit(Th, L, N, t-1), calling(Th, L, N, T, t-1).
fr(Th, L, cl(T), t) :- clpush(Th, L, T, t-1).
clcall(Th, T, t-1) :- clpush(Th, _, T, t-1).
clcur(Th, L, T, t-1) :- cur(Th, L, cl(T), t-1).
ret(Th, t-1) :- clcur(Th, _, T, t-1), gtrue(T, t-1).
{ clocc(Th, A, t-1) : cl_action(A), poss(A, t-1) } = 1 :- clcur(Th, _, T, t-1), not gtrue(T, t-1).
occ(A, t-1) :- clocc(_, A, t-1).
act(Th, A, t-1) :- clocc(Th, A, t-1).
fr(Th, L, cl(T), t) :- clcur(Th, L, T, t-1), not gtrue(T, t-1).
% a visit that goes on: a call that pushes or skips, a classical frame
cont(Th, L, N, t-1) :- pick(Th, L, N, _, t-1).
cont(Th, L, N, t-1) :- reached(Th, _, L, N, t-1).
cont(Th, L, N, t-1) :- clvisit(Th, L, N, t-1).

% a return (the body ended, or its goal was reached)
ret(Th, t-1) :- take(Th, _, N, I, t-1), o_ret(N, I).
ret(Th, t-1) :- take(Th, _, N, I, t-1), o_goal(N, I).

% concurrent branches: child threads, the parent waits at its return point
fork(Th, N, I, t-1) :- take(Th, _, N, I, t-1), o_fork(N, I, _).
fr(Th, L, N2, t) :- take(Th, L, N, I, t-1), o_fork(N, I, N2).
:- fork(Th, N, I, t-1), o_branch(N, I, B, _), not thread(c(Th, N, I, B)).
fr(c(Th, N, I, B), 1, E, t) :- fork(Th, N, I, t-1), o_branch(N, I, B, E), thread(c(Th, N, I, B)).
ntop(c(Th, N, I, B), 1, t) :- fork(Th, N, I, t-1), o_branch(N, I, B, _), thread(c(Th, N, I, B)).

% the stack height after the step (the last level of the chain, one more
% for a classical frame pushed, one less for a return), then frames that
% only return are left
last(Th, L, t-1) :- take(Th, L, N, _, t-1), not cont(Th, L, N, t-1).
last(Th, L, t-1) :- clcur(Th, L, _, t-1).
ntop(Th, L, t) :- clpush(Th, L, _, t-1).
ntop(Th, L, t) :- last(Th, L, t-1), not ret(Th, t-1).
ntop(Th, L - 1, t) :- last(Th, L, t-1), ret(Th, t-1).
ntop(Th, L, t) :- top(Th, L, t-1), not move(Th, t-1), not spawned(Th, t-1).
popped(Th, L, t) :- ntop(Th, L, t), L > 0, fr(Th, L, N, t), pureret(N).
popped(Th, L - 1, t) :- popped(Th, L, t), L > 1, fr(Th, L - 1, N, t), pureret(N).
top(Th, L, t) :- ntop(Th, L, t), not popped(Th, L, t).
top(Th, L - 1, t) :- popped(Th, L, t), not popped(Th, L - 1, t).
pop(Th, L, t-1) :- popped(Th, L, t).
spawned(c(Th, N, I, B), t-1) :- fork(Th, N, I, t-1), o_branch(N, I, B, _).

% frames below the top stay; a thread that did not move keeps its stack
% (keep/3 walks down the levels once, so that a frame's inertia is one
% rule, not one for every height the stack may have)
keep(Th, L - 1, t-1) :- move(Th, t-1), top(Th, L, t-1), L > 1.
keep(Th, L, t-1) :- top(Th, L, t-1), L > 0, not move(Th, t-1), not spawned(Th, t-1).
keep(Th, L - 1, t-1) :- keep(Th, L, t-1), L > 1.
fr(Th, L, N, t) :- fr(Th, L, N, t-1), keep(Th, L, t-1).

% the state: inertia, except where set
changed(S, t) :- set(S, _, t).
val(S, V, t) :- set(S, V, t).
val(S, V, t) :- val(S, V, t-1), not changed(S, t).

% a condition is evaluated at t only where a question may ask it then (its
% window cwin/3, from actor/asp.py's step_windows)
holds(C, t) :- cwin(C, E, U), E <= t, t <= U, val(S, V, t) : lit(C, S, V).
running(Th, t) :- top(Th, L, t), L > 0.
waiting(P, t) :- thread(c(P, N, I, B)), running(c(P, N, I, B), t).
active(Th, t) :- running(Th, t), not waiting(Th, t).
someactive(t) :- active(_, t).
poss(A, t) :- cl_action(A), aleaf(A, C), holds(C, t).
app(T, M, t) :- cleaf(T, C, M), twin(T, E, U), E <= t, t <= U, holds(C, t).
someapp(T, t) :- app(T, _, t).
gtrue(T, t) :- gleaf(T, C), holds(C, t).

% Symmetry: two steps in a row by different threads that do not touch
% what the other reads or writes can be done in either order; only the one
% with the smaller thread first is kept (every plan has such a form, so no
% plan is lost, and the solver does not prove every ordering impossible).
% What a step reads is over-approximated by what its questions may read
% (the state variables of all their leaves: base's nreads/3, areads/2,
% treads/2), first projected on the node, action and task, so that a read
% is one rule per state variable, not one per thread, level and leaf.
taken(N, I, t-1) :- take(_, _, N, I, t-1).
called(T, t-1) :- calling(_, _, _, T, t-1).
picked(M, t-1) :- pick(_, _, _, M, t-1).
reads(S, t-1) :- taken(N, I, t-1), nreads(N, I, S).
reads(S, t-1) :- occ(A, t-1), areads(A, S).
reads(S, t-1) :- called(T, t-1), treads(T, S).
reads(S, t-1) :- picked(M, t-1), entry(M, E), nreads(E, _, S).
reads(S, t-1) :- clcur(_, _, T, t-1), greads(T, S).
wrote(S, t-1) :- set(S, _, t).
dep(t-2) :- wrote(S, t-2), reads(S, t-1), t > 1.
dep(t-2) :- reads(S, t-2), wrote(S, t-1), t > 1.
dep(t-2) :- wrote(S, t-2), wrote(S, t-1), t > 1.
dep(t-2) :- move(Th, t-1), not active(Th, t-2), t > 1.
:- move(Th1, t-2), move(Th2, t-1), Th2 < Th1, not dep(t-2), t > 1.

% cost of the plan (plan length when actions have the default cost 1)
cost(A, K, t-1) :- occ(A, t-1), aleaf(A, C), holds(C, t-1), acost(A, C, K).
#minimize { K, A, t-1 : cost(A, K, t-1) }.

% seq(t), grounded with step(t) by a second search only (actor/asp.py,
% for a first plan with several tasks): the root tasks one after the
% other, in order (their concurrent branches still interleave).
#program seq(t).
:- move(Th, t-1), root_of(Th, K), running(r(K2), t-1), K2 < K.

#program check(t).
#external query(t).
finished(t) :- not running(_, t), not haspgoal.
finished(t) :- not running(_, t), pgoal(C), holds(C, t).
:- query(t), not finished(t).

#show act/3.
#show call/5.
#show reached/5.
#show scall/6.
#show skipto/5.
#show ret/2.
#show pop/3.
#show fork/4.
#show clcall/3.
