:- module(serpe,
          [ serpe_plan/5             % +D, +S0, +Tasks, +Options, -Result
          ]).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(state).
:- use_module(refine).
:- use_module(prune).
:- use_module(reach).
:- use_module(hreach).
:- use_module(focus).
:- use_module(library(assoc)).
:- use_module(library(pairs)).
:- use_module(library(apply)).
:- use_module(library(http/json)).
:- use_module(ground).
:- use_module(flat).

/** <module> SeRPE, the Sequential Refinement Planning Engine

SeRPE(M, A, s, τ) and Progress-to-finish(M, A, s, τ, m), as in the notes:

    SeRPE(M, A, s, τ):
        Candidates ← Instances(M, τ, s)
        if Candidates = ∅ then return failure
        nondeterministically choose m ∈ Candidates
        return Progress-to-finish(M, A, s, τ, m)

    Progress-to-finish(M, A, s, τ, m):
        i ← nil; π ← ⟨⟩
        loop
            if τ is a goal and s ⊨ τ then return π
            if i is the last step of m then
                if τ is a goal and s ⊭ τ then return failure
                return π
            i ← nextstep(m, i)
            case type(m[i])
                assignment: update s according to m[i]
                command: a ← descriptive model of m[i] in A
                         if s ⊨ pre(a) then s ← γ(s, a); π ← π.a
                         else return failure
                task or goal: π' ← SeRPE(M, A, s, m[i])
                         if π' = failure then return failure
                         s ← γ(s, π'); π ← π.π'

The nondeterministic choice is Prolog backtracking over candidate/4 (the
candidates in method order); failure anywhere backtracks to the most
recent choice. The recursion stack is the refinement stack, and the proof
tree is the refinement tree:

    node(Task, inst(Head, Task, Body, Bindings), Children)
    action(A)                 a command simulated with its action model
    reached(achieve(G))       a goal that already held
    concurrent([Kids, ...])   the branches of a concurrent/1 statement

`concurrent([B1, ..., Bn])` is planned sequentially: B1 to its end, then
B2, and so on. Running the branches one after another is one of their
interleavings, so a plan found this way is a correct plan for the
concurrent program; plans that need the branches interleaved are the ASP
engine's job.

A goal `achieve(G)` that already holds succeeds at once with an empty
plan, even when no method refines it (Progress-to-finish would return ⟨⟩
on its first iteration; we do not require a candidate first).

Before a candidate is tried, the look-ahead checks of prune.pl drop
instances whose later steps are bound to fail (option prune(false) turns
this off, to measure it). Likewise tables(false) keeps calls from lending
their answers (answer_slot/6), and views(false) has scans over a type
answered afresh in every state instead of by their views (view.pl);
views(always) gives every scan its view from its first answer on and
keeps it (for the tests: the answers are the same either way).

Options: strategy(dfs|id), depth_limit(N), node_limit(N), time_limit(Sec),
horizon(H) (SeRPE-Lookahead: stop at the first H actions of a plan and
return them, status horizon; a plan shorter than H comes back solved).
Result: result(Status, Plan, Trees, FinalState, Stats) with Status one of
solved, no_plan, limit(time), limit(nodes), limit(depth), limit(memory), and Stats
stats(Nodes, Backtracks, Seconds, DepthReached).
*/

%  The search context: ctx(D, DepthBound, NodeLimit, Deadline, Counters)
%  Counters = counters(Nodes, Tried, Cutoff, MaxDepth, Ticks, Horizon,
%  Actions, Alive, Stopped), updated with nb_setarg/3 so that backtracking
%  does not undo them, but for Actions and Alive (setarg/3); backtracks/2
%  gives the backtracks so far.

%! serpe_plan(+D, +S0, +Tasks, +Options, -Result) is det.
%  Plans the tasks of the list Tasks in sequence from S0.
serpe_plan(D, S0, Tasks, Options, Result) :-
    option(strategy(Strategy), Options, dfs),
    option(depth_limit(DL), Options, 1000000),
    option(node_limit(NL), Options, inf),
    option(time_limit(TL), Options, inf),
    get_time(T0),
    (   TL == inf -> Deadline = inf ; Deadline is T0 + TL ),
    option(horizon(HZ), Options, inf),
    (   option(classical(prolog), Options)
    ->  b_setval(serpe_classical, prolog)
    ;   option(classical(graph), Options)     % (the control graph's encoding only)
    ->  b_setval(serpe_classical, graph)
    ;   b_setval(serpe_classical, asp)
    ),
    (   option(prune(false), Options)
    ->  b_setval(serpe_prune, false)
    ;   b_setval(serpe_prune, true)
    ),
    (   option(outcomes(true), Options), current_predicate(D:outcome/3)
    ->  b_setval(serpe_outcomes, true)
    ;   b_setval(serpe_outcomes, false)
    ),
    (   HZ == inf, b_getval(serpe_outcomes, false)
    ->  b_setval(serpe_repeats, true)        % repeated answers: fresh_answer/10
    ;   b_setval(serpe_repeats, false)
    ),
    (   option(reach(false), Options)          % (no reachability checks or
    ->  Reach = false                            % guidance: to compare)
    ;   Reach = true
    ),
    (   Reach == true, D:'$sreach_args'(_)      % (the guidance has patterns)
    ->  b_setval(serpe_guide, true)
    ;   b_setval(serpe_guide, false)
    ),
    (   Reach == true, D:'$reach_goal'(_, _), maplist(plain_task, Tasks)
    ->  b_setval(serpe_reach, true)
    ;   b_setval(serpe_reach, false)
    ),
    (   Reach == true, static_reach_on(D), maplist(plain_task, Tasks)
    ->  b_setval(serpe_sreach, true),
        pending_misses(D, Tasks, PMs),
        b_setval(serpe_pending_misses, PMs),
        (   count_solutions(D:'$goal_atom'(_), NG), NG =< 32
        ->  b_setval(serpe_sreach_few, true)
        ;   b_setval(serpe_sreach_few, false)
        )
    ;   b_setval(serpe_sreach, false)
    ),
    (   Reach == true, hreach_on(D), maplist(plain_task, Tasks)
    ->  b_setval(serpe_hreach, true),       % (preconditions too: hreach.pl)
        nb_setval(serpe_hreach_use, use(0, 0, 0)),
        hreach_goals(D, GOrder),
        nb_setval(serpe_hreach_order, GOrder)
    ;   b_setval(serpe_hreach, false)
    ),
    b_setval(serpe_hreach_dirty, true),
    (   Reach == true, hfeasible_on(D)
    ->  b_setval(serpe_hfeas, true),        % (steps that can never be refined)
        nb_setval(serpe_hfeas_use, use(0, 0, 0))
    ;   b_setval(serpe_hfeas, false)
    ),
    (   ( b_getval(serpe_reach, true) ; b_getval(serpe_sreach, true) ; b_getval(serpe_hreach, true) )
    ->  b_setval(serpe_lastness, true)      % (not_last/2 keeps track)
    ;   b_setval(serpe_lastness, false)
    ),
    b_setval(serpe_pending, []),
    b_setval(serpe_reach_dirty, true),
    (   Reach == true, D:'$act_needs'(_, _) -> b_setval(serpe_needs, true) ; b_setval(serpe_needs, false) ),
    (   D:'$link'(_, _) -> b_setval(serpe_focus, none) ; b_setval(serpe_focus, off) ),
    (   b_getval(serpe_repeats, true), b_getval(serpe_needs, false),
        b_getval(serpe_reach, false), \+ option(tables(false), Options),
        Strategy == dfs, DL >= 1000000       % (a table's answers are not cut off)
    ->  b_setval(serpe_tables, true)         % tables of calls: answer_slot/6
    ;   b_setval(serpe_tables, false)
    ),
    (   option(views(false), Options)     % scans answered by views (view.pl)
    ->  b_setval(rae_views, off)
    ;   option(views(always), Options)    % (every scan, from its first answer on)
    ->  empty_assoc(NoViews), b_setval(rae_views, vc(0, NoViews, always))
    ;   empty_assoc(NoViews), b_setval(rae_views, vc(0, NoViews, auto))
    ),
    nb_setval(serpe_low, 1000000000),
    (   D:'$body_assigns' -> b_setval(serpe_replay, false) ; b_setval(serpe_replay, true) ),
    Counters = counters(0, 0, false, 0, 0, HZ, [], 0, none),
    forget_answers(D),
    reset_closed(D),
    nb_setval(serpe_closed_cells, 0),
    empty_revisits(Revisits),
    b_setval(serpe_revisits, Revisits),
    catch(search(Strategy, D, S0, Tasks, DL, NL, Deadline, Counters, Status, Plan, Trees, S),
          Limit,
          (   Limit = serpe_horizon(Plan)
          ->  Status = horizon, Trees = [], S = S0
          ;   limit_status(Limit, Which), Status = limit(Which), Plan = [], Trees = [], S = S0
          )),
    forget_answers(D),
    forget_closed(D),
    get_time(T1), Secs is T1 - T0,
    Counters = counters(Nodes, _, _, MaxD, _, _, _, _, Stopped),
    (   Stopped == none -> backtracks(Counters, Backtracks) ; Backtracks = Stopped ),
    Result = result(Status, Plan, Trees, S, stats(Nodes, Backtracks, Secs, MaxD)).

limit_status(serpe_limit(Which), Which) :- !.
limit_status(error(resource_error(_), _), memory) :- !.   % the Prolog stacks are full
limit_status(E, _) :- throw(E).

search(dfs, D, S0, Tasks, DL, NL, Deadline, Counters, Status, Plan, Trees, S) :-
    Ctx = ctx(D, DL, NL, Deadline, Counters),
    (   serpe_tasks(Tasks, Ctx, S0, S, Plan, [], Trees0)
    ->  Status = solved, expand_trees(Trees0, Trees), ground_unused(D, Trees)
    ;   arg(3, Counters, true)
    ->  Status = limit(depth), Plan = [], Trees = [], S = S0
    ;   Status = no_plan, Plan = [], Trees = [], S = S0
    ).
search(id, D, S0, Tasks, DL, NL, Deadline, Counters, Status, Plan, Trees, S) :-
    id_search(1, D, S0, Tasks, DL, NL, Deadline, Counters, Status, Plan, Trees, S).

%  ground_unused(+D, +Trees): a method parameter that nothing in the
%  refinement bound (HDDL allows parameters that occur in neither the
%  task, the precondition nor the subtasks) takes the first object of its
%  type, so that the tree is ground; any object of that type would do.
ground_unused(D, Trees) :- maplist(ground_unused_(D), Trees).

ground_unused_(D, node(_, inst(H, T, _, _), Kids)) :- !,
    (   ground(H) -> true ; bind_unused(D, H, T) ),
    maplist(ground_unused_(D), Kids).
ground_unused_(D, concurrent(Bs)) :- !, maplist(maplist(ground_unused_(D)), Bs).
ground_unused_(D, rest(Kids)) :- !, maplist(ground_unused_(D), Kids).
ground_unused_(_, _).

bind_unused(D, H, T) :-
    (   task_key(T, Kind, Target),
        copy_term(H-Target, H1-T1),
        D:'$method'(Kind, T1, H1, _, _, Types, _),
        H1 =@= H, H1 = H
    ->  maplist(bind_type(D), Types)
    ;   true
    ).

%  (the first object of the type that every type check waiting on V accepts)
bind_type(D, V-Ty) :- ( var(V), D:'$isa'(O, Ty), V = O -> true ; true ).

%  Iterative deepening on the refinement depth: bound 1, 2, ... DL.
id_search(Bound, D, S0, Tasks, DL, NL, Deadline, Counters, Status, Plan, Trees, S) :-
    nb_setarg(3, Counters, false),
    Ctx = ctx(D, Bound, NL, Deadline, Counters),
    (   serpe_tasks(Tasks, Ctx, S0, S1, Plan1, [], Trees1)
    ->  Status = solved, Plan = Plan1, expand_trees(Trees1, Trees), S = S1, ground_unused(D, Trees)
    ;   arg(3, Counters, false)
    ->  Status = no_plan, Plan = [], Trees = [], S = S0
    ;   Bound >= DL
    ->  Status = limit(depth), Plan = [], Trees = [], S = S0
    ;   Bound1 is Bound + 1,
        id_search(Bound1, D, S0, Tasks, DL, NL, Deadline, Counters, Status, Plan, Trees, S)
    ).

serpe_tasks([], ctx(D, _, _, _, _), S, S, P, P, []) :-
    forall(D:'$goal'(G), holds_once(D, S, G)).
serpe_tasks([T|Ts], Ctx, S0, S, P0, P, [Tree|Trees]) :-
    empty_anc(Anc),
    b_setval(serpe_pending, Ts),
    Ctx = ctx(D, _, _, _, _),
    (   b_getval(serpe_sreach, true)
    ->  b_getval(serpe_pending_misses, [PMiss|PMs]),   % (made by search/12)
        b_setval(serpe_pending_misses, PMs),
        b_setval(serpe_pending_miss, PMiss),
        b_setval(serpe_sreach_seen, [])
    ;   true
    ),
    (   top_command(D, T)       % a command among the tasks (an HDDL initial task
    ->  progress_to_finish([T], T, Ctx, S0, 0, Anc, S1, P0, P1, [Tree])  % network
    ;   serpe(Ctx, S0, T, 0, Anc, S1, P0, P1, Tree)   % may hold one): its tree
    ),                                                % is its action
    serpe_tasks(Ts, Ctx, S1, S, P1, P, Trees).

%! serpe(+Ctx, +S0, +Task, +Depth, +Anc, -S, -Plan0, ?Plan, -Tree) is nondet.
%  Plan0-Plan is a plan for Task from S0 that ends in S. Anc is what the
%  refinement knows of its ancestors (empty_anc/1). The ground recursive
%  tasks on the path from the root are in the revisit table with their
%  states (revisit_check/9): one met again in the same state as an
%  ancestor is a cycle, and is not refined again (a plan through it is a
%  plan for the ancestor too). A task with unbound
%  arguments is not checked: the outer occurrence may need bindings that
%  only the deeper refinement produces.
serpe(ctx(D, _, _, _, _), S0, achieve(G), _, _, S, P0, P, reached(achieve(G))) :-
    holds_once(D, S0, G), !,
    S = S0, P0 = P.
serpe(Ctx, S0, rest(Code, Task), Depth, Anc, S, P0, P, rest(Kids)) :- !,
    % what an enclosing element still has to run (REAP plans a candidate
    % together with the rest of the refinement stack)
    progress_to_finish(Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids).
serpe(Ctx, S0, with_method(Task, Head), Depth, Anc, S, P0, P, Tree) :- !,
    % Task refined by the given method instance only (REAP asks whether a
    % candidate can finish)
    Ctx = ctx(D, _, _, _, Counters),
    Depth1 is Depth + 1,
    max_depth(Counters, Depth1),
    Tree = node(Task, Inst, Kids),
    candidate(D, Task, S0, Inst), Inst = inst(H, _, Body, _), H =@= Head, !,
    count_node(Ctx),
    progress_to_finish(Body, Task, Ctx, S0, Depth1, Anc, S, P0, P, Kids).
serpe(Ctx, S0, achieve(G), _, _, S, P0, P, node(achieve(G), Inst, Kids)) :-
    Ctx = ctx(D, _, _, _, _),
    \+ candidate(D, achieve(G), S0, _), !,
    % no method applies to the goal: classical planning with the action
    % models, as the notes suggest
    Inst = inst(classical, achieve(G), [], []),
    count_node(Ctx),
    classical(Ctx, G, S0, Acts, S),
    findall(action(A), member(A, Acts), Kids),
    append(Acts, P, P0).
serpe(Ctx, S0, Task, _, Anc, S, P0, P, Tree) :-
    Ctx = ctx(D, _, _, _, _),
    consumer(Anc, D, Task, S0, Seen), !,
    consume(D, Seen, S0, 0, answer(Task, S, Plan, Tree)),
    count_node(Ctx),
    forall(member(A, Plan), horizon_step(Ctx, A)),
    append(Plan, P, P0).
serpe(Ctx, S0, Task, Depth, Anc0, S, P0, P, Tree) :-
    Ctx = ctx(D, Bound, _, _, Counters),
    (   Depth >= Bound
    ->  nb_setarg(3, Counters, true), fail
    ;   true
    ),
    task_class(D, Task, Class),
    answers(Class, D, Task, Seen),
    arg(1, Counters, Stamp),                 % when: nodes so far (taint/1)
    chain_check(Class, D, Bound, Stamp, Counters, Task, S0, Anc0, Anc1),
    revisit_check(Class, D, Stamp, Task, S0, Seen, Anc1, Anc, Mark),
    (   b_getval(serpe_lastness, true)      % (one of the checks is on)
    ->  reach_check(Class, D, Task, S0, Anc),
        static_reach_check(D, Task, S0, Anc),
        hreach_check(D, Task, S0, Anc)
    ;   true
    ),
    set_focus(Class, Task),
    Depth1 is Depth + 1,
    max_depth(Counters, Depth1),
    answer_slot(Class, D, Counters, Task, S0, Slot),
    (   Slot = tabled(Id)
    ->  count_node(Ctx),                      % the answers of an earlier call
        table_answer(D, Id, S0, S, Plan, Tree),
        revisit_exit(Mark),
        append(Plan, P, P0)
    ;   region_enter(Slot),
        refine_task(Slot, Ctx, Task, S0, Depth1, Anc, Mark, Seen, Stamp, S, P0, P, Tree)
    ).

%  refine_task(+Slot, +Ctx, +Task, +S0, +Depth1, +Anc, +Mark, +Seen, +Stamp,
%  -S, ?P0, ?P, -Tree): Task refined by its candidates in turn. Only a
%  table's region needs to hear that every candidate failed
%  (region_done/5); elsewhere nothing waits for that, and a task with one
%  candidate whose refinement leaves no alternative leaves no choice point:
%  a long plan of such tasks (Towers) no longer keeps one per node, and
%  with it the node's frames. (Backtracks are counted without one, by
%  tried_node/1.)
refine_task(table(I, Act), Ctx, Task, S0, Depth1, Anc, Mark, Seen, Stamp, S, P0, P, Tree) :- !,
    Ctx = ctx(D, _, _, _, _),
    (   refine_task_(table(I, Act), Ctx, Task, S0, Depth1, Anc, Mark, Seen, S, P0, P, Tree)
    ;   region_done(table(I, Act), D, Stamp, Task, S0),
        fail
    ).
refine_task(Slot, Ctx, Task, S0, Depth1, Anc, Mark, Seen, _, S, P0, P, Tree) :-
    refine_task_(Slot, Ctx, Task, S0, Depth1, Anc, Mark, Seen, S, P0, P, Tree).

refine_task_(Slot, Ctx, Task, S0, Depth1, Anc, Mark, Seen, S, P0, P, Tree) :-
    Ctx = ctx(D, _, _, _, Counters),
    ordered_candidate(D, Task, S0, Inst),
    \+ noop_cycle(D, Task, S0, Inst),
    feasible_candidate(D, Inst),
    \+ ( anc_needs(Anc, Needs), Inst = inst(_, _, Body, _),
         body_deletes_needed(D, Body, Needs) ),
    count_node(Ctx),
    tried_node(Counters),
    Inst = inst(_, _, Body, _),
    progress_to_finish(Body, Task, Ctx, S0, Depth1, Anc, S, P0, P, Kids),
    revisit_exit(Mark),
    fresh_answer(Slot, D, Counters, Task, S0, S, P0, P, node(Task, Inst, Kids), Tree),
    new_answer(Seen, D, Task, S0, S, P0, P, Tree),
    region_exit(Slot).

%  classical(+Ctx, +G, +S0, -Acts, -S): a shortest sequence of actions
%  after which G holds. By clingo when the engine runs under Python (the
%  bridge gives user:rae_asp_solve/3), which grows the horizon by
%  multi-shot solving; the actions are replayed with γ here. clingo gets
%  the action models as flat rules (flat.pl, flat_classical/4), which its
%  grounder instantiates; where they do not cover the domain (or with the
%  option classical(graph)), the control graph of the goal from S0
%  (ground.pl; the encoding plans it in a classical frame, since no
%  method applies), as for `--backend asp`. Otherwise (plain SWI-Prolog,
%  a lifted domain, a domain the grounder refuses, or the option
%  classical(prolog)), iterative deepening over the ground actions in
%  Prolog, up to 8 actions (refine.pl).
classical(Ctx, G, S0, Acts, S) :-
    Ctx = ctx(D, _, _, Deadline, _),
    (   Deadline == inf -> TL = null
    ;   get_time(Now), TL is max(0.0, Deadline - Now)
    ),
    b_getval(serpe_classical, How),
    (   How == asp,
        current_predicate(user:rae_asp_solve/3),
        catch(call_with_inference_limit(flat_classical(D, G, S0, program(Text, As)),
                                        20000000, Made), _, fail),   % (not covered)
        Made \== inference_limit_exceeded,          % (a runaway translation: the graph)
        classical_solve(Text, TL, ', "encoding": "flat"', Answer),
        get_dict(status, Answer, St), St \== error     % (clingo refused it: the graph)
    ->  classical_answer(Answer, occ, As, Ctx, S0, Acts, S)
    ;   memberchk(How, [asp, graph]),
        current_predicate(user:rae_asp_solve/3),
        \+ D:'$lifted',
        catch(ground_program(D, S0, [achieve(G)], [], program(Text, symbols(As, _, _, _, _), _)),
              _, fail)
    ->  classical_solve(Text, TL, '', Answer),
        classical_answer(Answer, act, As, Ctx, S0, Acts, S)
    ;   classical_plan(D, G, S0, 8, Acts, S)
    ).

%  classical_solve(+Text, +TimeLimit, +MoreOptions, -Answer): clingo's
%  answer for a classical program: the least cost at the first horizon
%  with a plan, up to 16.
classical_solve(Text, TL, More, Answer) :-
    format(string(Opts), '{"time_limit": ~w, "max_horizon": 16, "optimal": true, "slack": 0~w}', [TL, More]),
    user:rae_asp_solve(Text, Opts, Out),
    atom_json_dict(Out, Answer, [value_string_as(atom)]).

%  classical_answer(+Answer, +Shown, +As, +Ctx, +S0, -Acts, -S): the actions
%  of clingo's answer, in step order: act(Thread, I, T) atoms of the
%  control graph's encoding (I-A pairs in As), or occ(I, T) atoms of the
%  flat rules (A the I-th of As); replayed with the action models.
classical_answer(Answer, Shown, As, ctx(D, _, _, _, Counters), S0, Acts, S) :-
    get_dict(status, Answer, Status),
    (   Status == solved
    ->  (   Shown == act
        ->  findall(T-A, ( member([act, [_, I, T]], Answer.symbols), memberchk(I-A, As) ), TAs)
        ;   findall(T-A, ( member([occ, [I, T]], Answer.symbols), nth1(I, As, A) ), TAs)
        ),
        keysort(TAs, Sorted), pairs_values(Sorted, Acts),
        foldl(replay(D), Acts, S0, S)
    ;   Status == time_limit
    ->  stop(Counters, serpe_limit(time))
    ;   Status == error
    ->  throw(error(classical_planning(Answer.error), _))
    ;   fail                                   % no plan within the horizon
    ).

replay(D, A, S0, S) :- gamma(D, S0, A, S, _).

%  Answers of a recursive task with unbound arguments. Backtracking into
%  such a task asks it for another refinement; one that binds the
%  arguments the same way and ends in the same state as an earlier one of
%  the same call is of no use, since what follows depends on nothing else
%  and has already failed with the earlier one (Transport: the many routes
%  of a truck to the same place). Each call gets an id and a count
%  (seen(Id, N), N updated with nb_setarg/3, which backtracking does not
%  undo); its answers are facts '$answer'(Id, K, Hash, Task, S, Plan, Ref)
%  of the domain module (S as kept_state/3 keeps it; Ref: Task-Tree in the
%  recorded database), removed
%  when the search ends, which a recursive
%  call may consume (see consume/5). Only left-recursive tasks (which can
%  meet themselves before any command) are recorded; a ground task's
%  cycles are revisits (revisit_check/9).
answers(Class, D, Task, Seen) :-
    (   Class = open(N, A), compound(Task), D:'$left_recursive'(N, A)
    ->  flag(serpe_call, Id, Id + 1),
        Seen = seen(Id, 0)
    ;   Seen = none
    ).

%  task_class(+D, +Task, -Class): what the checks of a task node ask of
%  Task, found once: `ground_rec(N, A)` for a ground task of a recursive
%  name (the revisit, chain, reachability and focus checks), `open(N, A)`
%  for a task with unbound arguments (left-recursive answers), `other`
%  else.
task_class(D, Task, Class) :-
    (   compound(Task) -> functor(Task, N, A) ; N = Task, A = 0 ),
    (   \+ ground(Task) -> Class = open(N, A)
    ;   D:'$recursive'(N, A) -> Class = ground_rec(N, A)
    ;   Class = other
    ).

new_answer(none, _, _, _, _, _, _, _) :- !.
new_answer(Seen, D, Task, S0, S, P0, P, Tree) :-
    Seen = seen(Id, K),
    S = state(_, H),
    \+ ( D:'$answer'(Id, _, H, T1, Kept1, Plan1, _), T1 =@= Task,
         answer_state(D, S0, Plan1, Kept1, S1), same_state(D, S, S1) ),
    (   nb_getval(serpe_closed_cells, C0), C0 < 50000000
    ->  segment(P0, P, Plan),
        kept_state(Plan, S, Kept),           % (the plan gives S back from S0)
        '$term_size'(Kept-Plan-Tree, _, N), C is C0 + N, nb_setval(serpe_closed_cells, C),
        % the tree goes to the recorded database: assertz/1 cannot compile
        % one tens of thousands of levels deep
        recordz(serpe_answer, Task-Tree, Ref),
        assertz(D:'$answer'(Id, K, H, Task, Kept, Plan, Ref)),
        K1 is K + 1,
        nb_setarg(2, Seen, K1)
    ;   true                                   % out of room: not recorded
    ).

forget_answers(D) :-
    retractall(D:'$answer'(_, _, _, _, _, _, _)),
    forall(recorded(serpe_answer, _, Ref), erase(Ref)).

segment(P0, P, []) :- P0 == P, !.
segment([A|P0], P, [A|As]) :- segment(P0, P, As).

%  A recursive task with unbound arguments met again, in the same state,
%  inside its own refinement (left recursion: get_to(V, L) refined by
%  get_to(V, L2) then drive(V, L2, L)) would be refined again forever.
%  Instead it takes the answers its ancestor has found so far, and those
%  the ancestor finds later, one by one (the ancestor's count grows as it
%  goes): a semi-naive fixpoint, as tabling computes it. Every answer is
%  a refinement of the task from this very state, so the plan stays
%  valid; an answer the ancestor can only find through this call comes
%  back here through the list.
consume(D, Seen, S0, K, Ans) :-
    Seen = seen(Id, N),
    K < N,
    (   D:'$answer'(Id, K, _, Task, Kept, Plan, Ref), recorded(serpe_answer, Task-Tree, Ref),
        answer_state(D, S0, Plan, Kept, S),  % S0: the same state as the call's
        Ans = answer(Task, S, Plan, Tree)
    ;   K1 is K + 1, consume(D, Seen, S0, K1, Ans)
    ).

consumer(Anc, D, Task, S0, Seen) :-
    compound(Task), \+ ground(Task),
    S0 = state(_, H),
    Anc = anc(_, _, _, Cons),
    get_assoc(H, Cons, Entries),
    member(cons(Pat, SA, Seen, K), Entries), Pat =@= Task,
    same_state(D, S0, SA), !,
    taint(K).

%  noop_cycle(+D, +Task, +S0, +Inst): Inst's body is a command that
%  changes nothing in S0, then Task itself, and nothing more (a method
%  that marks a block done that is done already, then recurses: the
%  competition's blocks domains). Refining it would meet Task again in S0,
%  which the revisit check prunes (Task is a ground recursive task, and
%  revisit_check/9 filed it with S0): the candidate is dropped before it
%  costs a node. A second step with an argument that is its own value
%  and differs from Task's (move(S, P2, G) under move(S, P, G)) can never
%  be Task: that is known without running the command.
noop_cycle(D, Task, S0, inst(_, _, Body, _)) :-
    Body = [_, T1], callable(T1),                 % the shape first: cheap
    callable(Task), functor(Task, N, A), functor(T1, N, A),
    ground(Task), D:'$recursive'(N, A),
    \+ own_arg_differs(D, T1, Task),
    \+ task_key(Task, goal, _),
    \+ b_getval(serpe_outcomes, true),
    body_step(D, S0, [Body], command(C), Rest),
    ground(C),                       % a lifted step may bind to a useful action
    gamma(D, S0, C, S1, _), S1 == S0,
    body_step(D, S1, Rest, task(T2), Rest2), T2 == Task,
    body_step(D, S1, Rest2, done, _), !.

own_arg_differs(D, T1, Task) :-
    compound(T1),
    arg(I, T1, X), nonvar(X), own_value(D, X),
    arg(I, Task, Y), X \== Y, !.

%  The choice of a candidate. In method order (the book's default), except
%  in a problem with a goal/1 whose atoms are state variables: there the
%  candidates whose first command would make goal atoms false that hold
%  now are tried after the others, fewest broken first, ties broken by
%  settled_breaks/4 (goal protection; the order changes, the set of
%  candidates does not). Candidates are found two at a time, so that a
%  lone candidate, the common case, is tried without being judged; the
%  others are tried as they are found, the deferred ones at the end.
ordered_candidate(D, Task, S0, Inst) :-
    ordered_candidate_(D, Task, S0, Inst),
    (   b_getval(serpe_prune, true) -> lookahead_ok(D, S0, Inst) ; true ).

ordered_candidate_(D, Task, S0, Inst) :-
    (   D:'$goal_atom'(_)
    ->  Deferred = deferred([], first),      % changed with nb_setarg/3: kept on backtracking
        protected_candidate(D, Task, S0, Deferred, Inst)
    ;   focus_candidate(D, Task, S0, Inst)
    ).

%  protected_candidate(+D, +Task, +S0, +Deferred, -Inst): the candidates in
%  the order of goal protection. A first candidate found with no choice
%  point left is the only one: it is taken without being judged and with
%  no choice point left behind, which a long plan of lone candidates
%  (Towers) kept one of for every node, and with it the node's frames.
%  (The candidates used to be found two at a time, findnsols/4 copying
%  each, to see a lone one: a tenth of a Towers search. A lone candidate
%  whose search leaves a choice point is judged, and tried as before.)
protected_candidate(D, Task, S0, Deferred, Inst) :-
    call_cleanup(guided_candidate(D, Task, S0, I), Det = true),
    (   Det == true, arg(2, Deferred, first)
    ->  !, Inst = I                       % the only candidate: nothing to order
    ;   nb_setarg(2, Deferred, later),
        protection_key(D, S0, I, K1),
        (   K1 > 0
        ->  arg(1, Deferred, L0),
            nb_setarg(1, Deferred, [K1-(Task-I)|L0]),
            fail
        ;   Inst = I
        )
    ).
protected_candidate(D, Task, S0, Deferred, Inst) :-
    arg(1, Deferred, L),
    reverse(L, InOrder),
    keysort(InOrder, ByKey),              % fewest goal atoms broken first, stable
    group_pairs_by_key(ByKey, Groups),
    member(_-Group, Groups),
    tie_broken(Group, D, S0, Ranked),
    member(Task-Inst, Ranked).            % a copy: its Task unifies back

%  guided_candidate(+D, +Task, +S0, -Inst): focus_candidate/4, but where
%  watched atoms have task patterns (reach.pl) and some must still be
%  brought in, the instances whose bodies lead most directly to the
%  achiever of the one needed first come first (guidance_key/4; Monroe:
%  of the places a riot may be quelled at, the one the observed police
%  van is driven to; of the two methods of `cnavegate_vehicle`, the one
%  whose step is the observation). An order only: every instance is
%  still tried. The instances are ordered 64 at a time.
guided_candidate(D, Task, S0, Inst) :-
    (   b_getval(serpe_guide, true),
        guidance(D, S0, Needs)
    ->  solutions(64, Task-I, S, focus_candidate(D, Task, S, I), S0, Cands),
        (   Cands = [_, _|_]
        ->  map_list_to_pairs(guided_key(D, Needs), Cands, Keyed),
            keysort(Keyed, Sorted),
            member(_-(Task-Inst), Sorted)
        ;   member(Task-Inst, Cands)
        )
    ;   focus_candidate(D, Task, S0, Inst)
    ).

guided_key(D, Needs, _-I, Key) :- guidance_key(D, Needs, I, Key).

%  focus_candidate(+D, +Task, +S0, -Inst): candidate/4, the instances of
%  each method nearest the focus first (focus.pl) when there is a focus
%  and the instances may differ in what they bind (the task has unbound
%  arguments, or a method free parameters; not for a left-recursive task:
%  its answers are shared as they come). The candidates are enumerated and
%  ordered 64 at a time, so that a task with very many costs no more than
%  that before its first is tried.
focus_candidate(D, Task, S0, Inst) :-
    (   current_focus(F),
        compound(Task), functor(Task, N, A),
        ( \+ ground(Task) -> true ; D:'$free_method'(N, A) ),
        \+ D:'$left_recursive'(N, A)
    ->  solutions(64, Task-I, S, candidate(D, Task, S, I), S0, Cands),  % 64 at a time
        focus_instances(D, F, Cands, Ordered),
        member(Task-Inst, Ordered)
    ;   candidate(D, Task, S0, Inst)
    ).

%  solutions(+N, +Template, -S, :Goal, +S0, -Chunk): findnsols/4 on Goal
%  with its variable S bound to the state S0, without copying S0:
%  findnsols/4 copies its goal, and a state of a few hundred entries made
%  that copy 14% of a SharpSAT search (IPC 2023). S0 reaches the copy
%  through a backtrackable global variable, read once as the goal starts
%  (calls within it may set the variable again).
solutions(N, Template, S, Goal, S0, Chunk) :-
    b_setval(serpe_goal_state, S0),
    findnsols(N, Template, with_state(Goal, S), Chunk).

with_state(Goal, S) :-
    b_getval(serpe_goal_state, S),
    call(Goal).

%  protection_key(+D, +S0, +Inst, -K): how many goal atoms that hold in
%  S0 the first command of Inst makes false (that first command being the
%  body's first step, or, through up to two levels of first subtasks, the
%  first command of every instance of that subtask: Multiarm-Blocksworld's
%  unstack-block begins with acquire_abstract, whose one applicable method
%  unstacks). Unstacking a block from where the goal wants it breaks two
%  atoms (on and clear), unstacking any other clear block one (clear).
protection_key(D, S0, Inst, K) :-
    (   broken_goals(D, S0, Inst, 3, K0) -> K = K0 ; K = 0 ).

broken_goals(D, S0, inst(_, _, Body, _), Depth, K) :-
    body_step(D, S0, [Body], Step, _),
    (   Step = command(A)
    ->  copy_term(A, A1),
        action_model(D, A1, Pre, Eff, _),
        once(holds(D, S0, Pre)),
        effects(Eff, D, S0, Assigns),
        count_solutions(( member(SV-f, Assigns), D:'$goal_atom'(SV),
                               holds_once(D, S0, SV) ), K)
    ;   Step = task(T), Depth > 1, ground(T)
    ->  Depth1 is Depth - 1,
        findall(KI, ( candidate(D, T, S0, I), broken_goals(D, S0, I, Depth1, KI) ), Ks),
        Ks \== [],
        min_list(Ks, K)
    ).

%  tie_broken(+Group, +D, +S0, -Ranked): candidates that break as many
%  goal atoms, ordered by settled_breaks/4 (computed only when there is a
%  tie to break: a lone deferred candidate costs no greedy refinement);
%  only the first 32 are ranked, the rest follow in their order (a greedy
%  refinement for each of a thousand clear blocks, Blocksworld-HPDDL, cost
%  more than it sorted: 248.6 M -> 230.8 M inferences at 1000 blocks, the
%  same nodes; Multiarm's groups are smaller).
tie_broken([C], _, _, [C]) :- !.
tie_broken(Group, D, S0, Ranked) :-
    length(Prefix, 32),
    (   append(Prefix, Rest, Group) -> First = Prefix ; First = Group, Rest = [] ),
    findall(K-C, ( member(C, First), C = _-I, settled_breaks(D, S0, I, K) ), Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Ranked0),
    append(Ranked0, Rest, Ranked).

%  settled_breaks(+D, +S0, +Inst, -K): among candidates that break the
%  same number of goal atoms with their first command, those whose body,
%  refined greedily (each subtask by its first applicable instance, up to
%  4 commands, stopping where the task recurses or a step does not
%  apply), leaves fewer of the goal atoms true in S0 false go first:
%  picking up a block whose `clear` the goal wants is undone when it is put
%  down again, unstacking one from where the goal wants it is not
%  (Multiarm-Blocksworld, generated problems of 10-18 blocks: 16 of 18
%  plan within 10 s, 10 without this; 4 commands, not 3 (11 of 18) or 8
%  (as many, and Blocksworld-GTOHP p30 1.7 times slower)).
settled_breaks(D, S0, inst(_, Task, Body, _), K) :-
    (   callable(Task) -> functor(Task, N, A) ; N = Task, A = 0 ),
    greedy([Body], D, N/A, S0, 4, _, [], SVs, S),
    sort(SVs, Written),
    count_solutions(( member(G, Written), D:'$goal_atom'(G),
                           holds_once(D, S0, G), \+ holds_once(D, S, G) ), K).

%  greedy(+Code, +D, +Stop, +S0, +Budget0, -Budget, +SVs0, -SVs, -S): S
%  after running Code with the first applicable instance of each subtask;
%  SVs the state variables its commands wrote (only they can have changed).
greedy(Code, D, Stop, S0, B0, B, V0, V, S) :-
    (   B0 =< 0
    ->  B = B0, V = V0, S = S0
    ;   catch(body_step(D, S0, Code, Step, Rest), _, fail)
    ->  greedy_step(Step, Rest, D, Stop, S0, B0, B, V0, V, S)
    ;   B = B0, V = V0, S = S0
    ).

greedy_step(command(A), Rest, D, Stop, S0, B0, B, V0, V, S) :- !,
    (   action_model(D, A, Pre, Eff, _), holds_once(D, S0, Pre)
    ->  apply_effects(D, Eff, S0, Assigns, S1),
        written(Assigns, V0, V1),
        B1 is B0 - 1,
        greedy(Rest, D, Stop, S1, B1, B, V1, V, S)
    ;   B = B0, V = V0, S = S0
    ).
greedy_step(task(T), Rest, D, Stop, S0, B0, B, V0, V, S) :-
    callable(T), functor(T, N, A), N/A \== Stop,
    candidate(D, T, S0, inst(_, _, Body, _)), !,
    greedy([Body], D, Stop, S0, B0, B1, V0, V1, S1),
    greedy(Rest, D, Stop, S1, B1, B, V1, V, S).
greedy_step(_, _, _, _, S0, B, B, V, V, S0).

written([], V, V).
written([SV-_|As], V0, V) :- written(As, [SV|V0], V).

%  chain_check(+Class, +D, +Bound, +Stamp, +Counters, +Task, +S0, +Anc0, -Anc):
%  tail calls. A subtask
%  that is the last step of its method, in a task that is not a goal,
%  continues exactly as its parent would: a chain of such tail calls
%  (Logistics' achieve-at0 by load then achieve-at0, Assembly's
%  connect-devices by connect then connect-devices) shares one
%  continuation. A ground recursive task of a chain met again in a state it
%  already had in the same chain, on this path or an earlier one, has
%  nothing new to offer: whatever it can do from there, with that very
%  continuation, has been tried (depth-first search exhausts a subtree
%  before it leaves it) or is being tried. The chain's visits are facts
%  '$closed'(Hash, Chain, Task, Diff, Stamp) (Diff: the state's difference
%  from the chain's first, state_diff/3; the whole state was most of the
%  budget of copies: 67 of 84 million cells in a Minecraft search), removed
%  when the search ends; a
%  chain starts at a call that is not a tail call (its first recursive task
%  gives it an id, the first field of Anc; a call that is not a tail call
%  marks it `new`). Not with a depth bound (a state cut off deeper may succeed
%  shallower). States are recorded only once the search has backtracked
%  more than 100 times: before that no branch has been left to come back
%  to, and a search that never backtracks (Towers) pays only for the ids
%  (states visited before are not recorded; fewer prunings, never a wrong
%  one). The ids are given from the start, so that a chain that began
%  before then is still one chain (Lamps' play, a turn then play again:
%  without that, every play below the point where recording began started
%  a chain of its own and shared no visits with its siblings).
chains(ctx(_, Bound, _, _, _)) :- Bound >= 1000000.

chain_check(Class, D, Bound, Stamp, Counters, Task, S0, Anc0, Anc) :-
    (   Class = ground_rec(N, A),
        chains(ctx(D, Bound, _, _, Counters))
    ->  Anc0 = anc(Chain0, NotLast, Needs, Cons),
        (   Chain0 = chain(Id, Base, Last, LastDiff)
        ->  true
        ;   flag(serpe_chain, Id, Id + 1),     % the chain's first state: its
            Base = S0, Last = S0, LastDiff = []    % visits keep their
        ),                                         % difference from it
        (   backtracks(Counters, Backtracks), Backtracks > 100
        ->  closed_visit(D, N, A, Id, Base, Last-LastDiff, Stamp, Task, S0, Diff)
        ;   Diff = none
        ),
        (   Diff \== none, at_most(64, Diff)   % the refinement below starts
        ->  Anc = anc(chain(Id, Base, S0, Diff), NotLast, Needs, Cons)
        ;   Anc = anc(chain(Id, Base, Last, LastDiff), NotLast, Needs, Cons)
        )
    ;   Anc = Anc0
    ).

%  closed_visit(+D, +N, +A, +Id, +Base, +Last, +Stamp, +Task, +S0, -Diff):
%  fails if chain Id has met Task in S0 before; else records it, and Diff
%  is S0's difference from Base (`none` where nothing is recorded). Each recursive task name N/A keeps
%  a count of the visits it recorded and of those that pruned (use/2 in
%  the global serpe_closed_use, changed with nb_setarg/3). Once it has
%  recorded over 256 more visits than 64 per pruning, it records and
%  checks no more in this search: a visit cost a copy of the state (5-50
%  microseconds; now its difference from the chain's first state), and
%  where none comes back that was most of the time
%  (SharpSAT of IPC 2023: 13,201 visits, no pruning, 39% of the search;
%  Rover-GTOHP p30 7,401 and 30%). Where visits do come back they come
%  back often: 6-16% in Lamps and Minecraft, more than one per visit in
%  Logistics, Assembly and Factories.
closed_visit(D, N, A, Id, Base, Last, Stamp, Task, S0, Diff) :-
    (   D:'$closed_slot'(N, A, I)
    ->  nb_getval(serpe_closed_use, Use),
        arg(I, Use, U),
        U = use(Recorded, Pruned),
        S0 = state(_, H),
        (   Recorded - 64 * Pruned > 256
        ->  Diff = none
        ;   chain_diff(Base, Last, S0, Diff),
            (   D:'$closed'(H, Id, T1, Diff1, K), T1 == Task, Diff1 == Diff
            ->  Pruned1 is Pruned + 1, nb_setarg(2, U, Pruned1),
                taint(K),
                fail
            ;   Recorded1 is Recorded + 1, nb_setarg(1, U, Recorded1),
                record_closed(D, '$closed'(H, Id, Task, Diff, Stamp), Diff)
            )
        )
    ;   Diff = none
    ).

%  chain_diff(+Base, +Last-LastDiff, +S, -Diff): Diff is state_diff(Base,
%  S), from LastDiff, state_diff(Base, Last), where Last is the chain's
%  state when its last visit was recorded, a few steps before S: only
%  the entries S changed since Last are looked at again (the difference
%  from Base grows along a chain, and walking it whole at every visit was a
%  fifth of a Snake search).
chain_diff(Base, Last-LastDiff, S, Diff) :-
    (   Last == Base
    ->  state_diff(Base, S, Diff)
    ;   state_diff(Last, S, Changes),
        Base = state(BT, _),
        rebase(Changes, LastDiff, BT, Diff)
    ).

%  at_most(+N, +List): List has at most N elements. A difference kept in
%  Anc stays alive for the whole refinement below it, at every level of a
%  chain; only short ones are kept (a Snake search's are under 50), so
%  that a deep chain far from its first state does not hold a long list
%  at each level (the next visit then starts from an earlier one).
at_most(N, L) :- ( L == [] -> true ; N > 0, L = [_|T], N1 is N - 1, at_most(N1, T) ).

%  rebase(+Changes, +Diff0, +BaseTree, -Diff): Diff0 with the entries of
%  Changes (key order, as state_diff/3 gives them) said again against
%  the base: an entry that now has its base value leaves the difference.
rebase([], Diff, _, Diff) :- !.
rebase([K-V|Cs], Ds, BT, Diff) :-
    (   Ds = [K0-V0|Ds1], compare(>, K, K0)           % K0 unchanged since Last
    ->  Diff = [K0-V0|Diff1], rebase([K-V|Cs], Ds1, BT, Diff1)
    ;   ( Ds = [K0-_|Ds1], K0 == K -> Rest = Ds1 ; Rest = Ds ),
        rebased_entry(K, V, BT, Diff, Diff1), rebase(Cs, Rest, BT, Diff1)
    ).

%  rebased_entry(+K, +V, +BaseTree, -D0, ?D): K's entry in the difference
%  from the base, given that K's value is now V ('$gone': no entry).
rebased_entry(K, V, BT, D0, D) :-
    (   get_assoc(K, BT, B)
    ->  ( V == B -> D0 = D ; D0 = [K-V|D] )
    ;   V == '$gone' -> D0 = D
    ;   D0 = [K-V|D]
    ).

%  answer_slot(+Class, +D, +Counters, +Task, +S0, -Slot): what a call of
%  a recursive task keeps of its answers. `none`: nothing. slot(I, act(Id)):
%  their end states, for fresh_answer/10 (Id `none` until the first is
%  recorded). table(I, act(Id, Low, Outer, Ok)): a ground call that keeps
%  its answers whole (plan, tree, end state: kept_state/3), so that once it has given
%  them all, and nothing outside it decided what it could do, a later call
%  of the same task in the same state takes them instead of searching
%  again (region_done/5). tabled(Id): that later call. Only a call whose
%  task and state (by hash: '$called'/1) were met before keeps a table:
%  keeping one costs copies of every answer's state and plan, and most
%  calls never come again (Logistics-Learned, held out: 6,850 tables, 1,613
%  of them used).
answer_slot(Class, D, Counters, Task, S0, Slot) :-
    (   Class \== other,
        b_getval(serpe_repeats, true),
        arg(1, Class, N), arg(2, Class, A),
        D:'$closed_slot'(N, A, I)
    ->  (   Class = ground_rec(_, _),
            b_getval(serpe_tables, true),
            backtracks(Counters, Backtracks), Backtracks > 100,
            nb_getval(serpe_table_use, Use), arg(I, Use, U),
            U = use(Made, Reused), Made - 64 * Reused =< 256
        ->  S0 = state(_, H), term_hash(Task, TH), Key is H xor TH,
            (   D:'$table'(Key, T1, S1, Id), T1 == Task, same_state(D, S0, S1)
            ->  Reused1 is Reused + 1, nb_setarg(2, U, Reused1),
                Slot = tabled(Id)
            ;   D:'$called'(Key)                 % called before: may come again
            ->  flag(serpe_call, Id, Id + 1),
                Slot = table(I, act(Id, 1000000000, 1000000000, ok))
            ;   assertz(D:'$called'(Key)),       % the first call of its kind
                Slot = slot(I, act(none))
            )
        ;   Slot = slot(I, act(none))
        )
    ;   Slot = none
    ).

%  fresh_answer(+Slot, +D, +Counters, +Task, +S0, +S, +P0, +P, +Node, -Tree):
%  fails if this call of Task has given an answer before that ended in S
%  with the same bindings. A call gives another answer only when what follows it
%  failed from the answers before (the search wants one plan, and goes
%  depth first), and what follows depends on the state it starts in and
%  the bindings alone: an answer that repeats them would fail the same way
%  (Minecraft-Player: of 24,696 answers of findway and the other recursive
%  tasks in 100,000 nodes, 13,741 repeated an earlier answer of their
%  call). Not with a horizon (a longer plan to the same state may reach
%  the horizon where a shorter one did not) nor with outcomes. Answers are
%  facts '$answered'(Call, Hash, Task, ans(Plan, State, Ref)) (State: see
%  kept_state/3), recorded as the chains' visits are: only once the search
%  has backtracked more than 100 times, and, per task name, no longer once
%  over 256 more answers were recorded than 64 per repeat caught; a table's
%  call records each whole (Ref: the tree Node in the recorded database,
%  key serpe_table; `none` for the others), and its caller gets the tree
%  as tref(Ref): each node of a tree is copied once, not once more by
%  every table above it (expand_trees/2 puts the trees in place when the
%  search ends).
fresh_answer(none, _, _, _, _, _, _, _, Tree, Tree) :- !.
fresh_answer(table(_, Act), D, _, Task, S0, S, P0, P, Node, Tree) :- !,
    S = state(_, H),
    arg(1, Act, Id),
    segment(P0, P, Plan),
    \+ repeated(D, Id, H, Task, S0, S),
    nb_getval(serpe_closed_cells, C0),
    (   C0 < 50000000,
        ground(Plan)                         % (else the tree's variables are
    ->  kept_state(Plan, S, Kept),           % the plan's): no table of this
        '$term_size'(Kept-Plan-Node, _, N), C is C0 + N, nb_setval(serpe_closed_cells, C),
        recordz(serpe_table, Node, Ref),     % call; nor out of room
        assertz(D:'$answered'(Id, H, Task, ans(Plan, Kept, Ref))),
        Tree = tref(Ref)                     % the tree waits in the database
    ;   nb_setarg(4, Act, incomplete),
        Tree = Node
    ).
fresh_answer(slot(I, Act), D, Counters, Task, S0, S, P0, P, Tree, Tree) :-
    backtracks(Counters, Backtracks),
    nb_getval(serpe_answer_use, Use),
    arg(I, Use, U),
    U = use(Recorded, Repeats),
    (   (   Backtracks =< 100
        ;   Recorded - 64 * Repeats > 256
        )
    ->  true
    ;   S = state(_, H),
        arg(1, Act, Id0),
        (   Id0 == none
        ->  flag(serpe_call, Id, Id + 1), nb_setarg(1, Act, Id)
        ;   Id = Id0
        ),
        segment(P0, P, Plan),
        (   repeated(D, Id, H, Task, S0, S)
        ->  Repeats1 is Repeats + 1, nb_setarg(2, U, Repeats1),
            fail
        ;   Recorded1 is Recorded + 1, nb_setarg(1, U, Recorded1),
            kept_state(Plan, S, Kept),
            record_closed(D, '$answered'(Id, H, Task, ans(Plan, Kept, none)), Kept-Plan)
        )
    ).

%  repeated(+D, +Id, +H, +Task, +S0, +S): call Id (of Task, from S0) has
%  given an answer before that ended in S (hash H) with the same bindings.
repeated(D, Id, H, Task, S0, S) :-
    D:'$answered'(Id, H, T1, ans(Plan, Kept, _)), T1 =@= Task,
    answer_state(D, S0, Plan, Kept, S1),
    same_state(D, S, S1), !.

%  kept_state(+Plan, +S, -Kept): what an answer keeps of its end state:
%  nothing (`none`) where the state follows from the call's own and the
%  plan (a ground plan, in a domain whose method bodies assign no state
%  variable: answer_state/5 runs the plan again), else a copy. A state of
%  a few hundred entries is a thousand cells and more, the plan of a
%  recursive call's answer often a few actions (Minecraft: the copies
%  filled the 50 million cells of the budget within 300,000 nodes).
kept_state(Plan, S, Kept) :-
    (   b_getval(serpe_replay, true), ground(Plan) -> Kept = none ; Kept = S ).

answer_state(D, S0, Plan, none, S) :- !, foldl(replay(D), Plan, S0, S).
answer_state(_, _, _, S, S).

%  A table's call is a region of the search: what its refinement could do
%  must not depend on anything outside it, else its answers hold for its
%  own context only. What can: a revisit of a task above it (pruned as a
%  cycle), a visit its chain of tail calls recorded before it began
%  (closed sets), the answers of a left-recursive call above it (with needs
%  and reach checks, which look at what comes after, no call is tabled).
%  Each revisit entry, chain visit and left-recursive call carries the
%  number of nodes made when it was filed (its stamp); each of those
%  prunings marks the stamp of what it looked at (taint/1) in the global
%  serpe_low, the least such stamp within the open region. A call whose
%  region saw none older than itself, in all the time it was searched,
%  gets a table. The region opens when the call starts, closes at each
%  answer (its mark joins the enclosing region's) and opens again when
%  backtracking comes back into it; region_done/5 closes it when the call
%  has no more answers.
taint(K) :-
    nb_getval(serpe_low, L),
    (   K < L -> nb_setval(serpe_low, K) ; true ).

region_enter(table(_, Act)) :- !,
    nb_getval(serpe_low, Outer), nb_setarg(3, Act, Outer),
    nb_setval(serpe_low, 1000000000).
region_enter(_).

region_exit(table(_, Act)) :- !,
    region_close(Act),
    (   true
    ;   nb_getval(serpe_low, Outer), nb_setarg(3, Act, Outer),   % back in
        nb_setval(serpe_low, 1000000000),
        fail
    ).
region_exit(_).

region_close(Act) :-
    nb_getval(serpe_low, L),
    arg(2, Act, Low0), ( L < Low0 -> nb_setarg(2, Act, L) ; true ),
    arg(3, Act, Outer), L1 is min(Outer, L), nb_setval(serpe_low, L1).

region_done(table(I, Act), D, Stamp, Task, S0) :- !,
    region_close(Act),
    (   arg(2, Act, Low), Low >= Stamp, arg(4, Act, ok)
    ->  S0 = state(_, H), arg(1, Act, Id),
        term_hash(Task, TH), Key is H xor TH,
        record_closed(D, '$table'(Key, Task, S0, Id), S0),
        nb_getval(serpe_table_use, Use), arg(I, Use, U),
        arg(1, U, Made), Made1 is Made + 1, nb_setarg(1, U, Made1)
    ;   true
    ).
region_done(_, _, _, _, _).

%  table_answer(+D, +Id, +S0, -S, -Plan, -Tree): the answers of call Id (of
%  the same task, from a state the same as S0), in the order it gave them.
table_answer(D, Id, S0, S, Plan, tref(Ref)) :-
    D:'$answered'(Id, _, _, ans(Plan, Kept, Ref)),
    answer_state(D, S0, Plan, Kept, S).

%  expand_trees(+Trees0, -Trees): Trees0 with each tref(Ref) replaced by
%  the tree it stands for.
expand_trees(Trees0, Trees) :- maplist(expand_tree, Trees0, Trees).

expand_tree(T, T) :- var(T), !.
expand_tree(tref(Ref), T) :- !,
    recorded(serpe_table, T0, Ref),
    expand_tree(T0, T).
expand_tree(node(Task, Inst0, Kids0), node(Task, Inst, Kids)) :- !,
    answer_inst(Inst0, Inst),
    expand_trees(Kids0, Kids).
expand_tree(concurrent(Bs0), concurrent(Bs)) :- !,
    maplist(expand_trees, Bs0, Bs).
expand_tree(rest(Kids0), rest(Kids)) :- !,
    expand_trees(Kids0, Kids).
expand_tree(T, T).

%  answer_inst(+Inst0, -Inst): a method instance as an answer's tree keeps
%  it, without its body: nothing reads a finished tree's bodies (the
%  validator takes each from its method), and copying them out of the
%  search (api.pl keeps the trees until read) was half the copy.
answer_inst(inst(H, T, _, Bs), Inst) :- !, Inst = inst(H, T, [], Bs).
answer_inst(Inst, Inst).

%  reset_closed(+D): no visits recorded; a slot for each recursive task
%  name, its counts at 0.
reset_closed(D) :-
    forget_closed(D),
    (   D:'$closed_slots'(K)                 % the slots, made at the first search
    ->  true
    ;   findall(N/A, D:'$recursive'(N, A), Names),
        foldl(closed_slot(D), Names, 1, K1),
        K is K1 - 1,
        assertz(D:'$closed_slots'(K))
    ),
    findall(use(0, 0), between(1, K, _), Uses),
    Use =.. [use|Uses],
    nb_setval(serpe_closed_use, Use),     % findall made the use/2 terms distinct
    nb_setval(serpe_answer_use, Use),     % (copies: counted apart)
    nb_setval(serpe_table_use, Use).

closed_slot(D, N/A, I, I1) :- assertz(D:'$closed_slot'(N, A, I)), I1 is I + 1.

%  forget_closed(+D): the chains' visits, the calls' answers and tables.
forget_closed(D) :-
    retractall(D:'$closed'(_, _, _, _, _)),
    retractall(D:'$answered'(_, _, _, _)),
    retractall(D:'$table'(_, _, _, _)),
    retractall(D:'$called'(_)),
    forall(recorded(serpe_table, _, Ref), erase(Ref)).

%  new_chain(+Ctx, +Anc0, -Anc): a call that is not a tail call starts a
%  chain of its own.
new_chain(Ctx, Anc0, Anc) :-
    (   chains(Ctx), Anc0 = anc(Chain, NotLast, Needs, Cons), Chain \== new
    ->  Anc = anc(new, NotLast, Needs, Cons)
    ;   Anc = Anc0
    ).

%  The closed sets, tables and answers keep copies (of states, their
%  differences, plans and trees): at most 50 million cells (some 400 MB)
%  in all; past that no more are recorded (those recorded still prune, and
%  are still consumed). Sized: the part of Fact that counts, sized by
%  '$term_size'/3, which term_size/2 calls (library(terms), whose loading
%  at a process's first table cost 6 ms).
record_closed(D, Fact, Sized) :-
    nb_getval(serpe_closed_cells, C0),
    (   C0 < 50000000
    ->  '$term_size'(Sized, _, N),
        C is C0 + N, nb_setval(serpe_closed_cells, C),
        assertz(D:Fact)
    ;   true
    ).

%  revisit_check(+Class, +D, +Stamp, +Task, +S0, +Seen, +Anc0, -Anc, -Mark):
%  fails if the ground recursive Task is an ancestor of itself in the same
%  state (marking that ancestor's stamp: taint/1); else files it, with its
%  stamp, in the revisit table, a term of 4096 buckets (by state
%  hash) in the global variable serpe_revisits, extended with setarg/3,
%  which backtracking undoes; revisit_exit(Mark) takes the entry out when
%  Task is refined (and backtracking into its refinement puts it back).
%  Every level of a path 131,071 tasks deep (Towers p17) used to copy a
%  path of an AVL of all the ancestors: most of the live data, and most
%  of the garbage collector's work. A task with unbound arguments that
%  records its answers (Seen) is filed in Anc for its consumers instead.
revisit_check(Class, D, Stamp, Task, S0, Seen, Anc0, Anc, Mark) :-
    (   Class = ground_rec(_, _)
    ->  Anc = Anc0,
        S0 = state(_, H),
        b_getval(serpe_revisits, Table),
        I is H /\ 4095 + 1,
        arg(I, Table, Old),
        (   member(e(H, T, S1, K), Old), T == Task, same_state(D, S0, S1)
        ->  taint(K), fail
        ;   true
        ),
        setarg(I, Table, [e(H, Task, S0, Stamp)|Old]),
        Mark = left(I, Old)
    ;   Seen \== none                        % unbound arguments may bind
    ->  S0 = state(_, H),                    % differently: not a revisit,
        copy_term(Task, Pat),                % but its answers can be shared
        Anc0 = anc(Chain, NotLast, Needs, Cons0),
        (   get_assoc(H, Cons0, Entries) -> true ; Entries = [] ),
        put_assoc(H, Cons0, [cons(Pat, S0, Seen, Stamp)|Entries], Cons),
        Anc = anc(Chain, NotLast, Needs, Cons),
        Mark = none
    ;   Anc = Anc0, Mark = none
    ).

%  empty_revisits(-Table): a table of 4096 empty buckets, copied from a
%  fact made once (building it costs 8,000 inferences, copying it one).
:- dynamic empty_revisits/1.
:- initialization(( length(Bs, 4096), maplist(=([]), Bs), T =.. ['$revisits'|Bs],
                    assertz(empty_revisits(T)) )).

%  What a task's refinement knows of its ancestors:
%    anc(Chain, NotLast, Needs, Cons)
%  Chain: chain(Id, Base, Last, LastDiff), the chain of tail calls it
%  belongs to, the state the chain began in, and the chain's state at its
%  last recorded visit with that state's difference from Base (chain_check/9,
%  chain_diff/4), `new` where a chain starts;
%  NotLast: `false` when every ancestor is the last step of its method
%  (reach_check/4 applies), else `true`, or after(Miss) when the steps
%  still to come above it are known to miss the goal atoms Miss
%  (static_reach_check/4, not_last/4); Needs: the monotone facts the
%  commands after it need (with_needs/5); Cons: an AVL from state hash to
%  the left-recursive calls whose answers it may consume (consumer/5). One
%  term, so that setting a field costs one small term, not a path of a
%  tree (the revisits of ground tasks are in a table of their own).
empty_anc(anc(new, false, [], t)).

anc_needs(anc(_, _, Needs, _), Needs) :- Needs \== [].

%  revisit_exit(+Mark): the task is refined, so it is no longer an
%  ancestor of what comes next: its entry leaves the table.
revisit_exit(none).
revisit_exit(left(I, Old)) :-
    b_getval(serpe_revisits, Table),
    setarg(I, Table, Old).

%  reach_check(+D, +Task, +S0, +Anc): when nothing but Task and the top-level
%  tasks after it is left to refine (Task is a last step, and so is every
%  ancestor), every goal atom that is false must still have an achiever
%  they can bring in (reach.pl). Checked on recursive tasks only, where
%  search goes round and round.
reach_check(Class, D, Task, S0, Anc) :-
    (   Class \== other,
        b_getval(serpe_reach, true),
        b_getval(serpe_reach_dirty, true),
        Anc = anc(_, false, _, _),
        (   Class = open(N, A) -> D:'$recursive'(N, A) ; true )
    ->  b_getval(serpe_pending, Ts),
        goal_reach_ok(D, S0, [Task|Ts]),
        b_setval(serpe_reach_dirty, false)  % (asked again once a command
    ;   true                                % may have changed the answer)
    ).

%  static_reach_check(+D, +Task, +S0, +Anc): the same by task names, at
%  every task (reach.pl, static_reach_ok/6): what still follows it is in
%  Anc's second field, `false` (nothing but the top-level tasks after),
%  after(Miss) (the steps still to come in the bodies above miss the goal
%  atoms Miss, with the top-level tasks after) or `true` (not known: the
%  check is off). What it prunes depends on what comes after the call, so
%  a pruning taints the open regions (no table is made of a call it
%  pruned inside).
static_reach_check(D, Task, S0, Anc) :-
    (   b_getval(serpe_sreach, true),
        Anc = anc(_, After, _, _), After \== true,
        b_getval(serpe_pending_miss, PMiss),
        PMiss \== []                        % (else the tasks after cover all)
    ->  followers_miss(After, PMiss, Miss),
        b_getval(serpe_sreach_seen, Seen0),
        (   static_reach_ok(D, Task, S0, Miss, Seen0, Seen)
        ->  b_setval(serpe_sreach_seen, Seen)
        ;   taint(0), fail
        )
    ;   true
    ).

%  feasible_candidate(+D, +Inst): no step of Inst's body can never be
%  refined (hreach.pl, infeasible_inst/2: by rigid literals alone, so in
%  no state). Until it drops one, it is asked of 1,000 candidates within
%  300,000 inferences at most in a search (Barman's largest problem spent
%  half its search on the question, for nothing); after that, within
%  300,000 inferences, and past them while it drops one candidate in 100.
feasible_candidate(D, Inst) :-
    (   b_getval(serpe_hfeas, true),
        nb_getval(serpe_hfeas_use, use(Asked, Dropped, Cost)),
        (   Dropped =:= 0 -> Asked < 1000, Cost < 300000
        ;   Cost < 300000 -> true
        ;   Dropped * 100 >= Asked
        )
    ->  Asked1 is Asked + 1,
        metered(infeasible_inst(D, Inst), Infeasible, C),
        Cost1 is Cost + C,
        (   Infeasible == true
        ->  Dropped1 is Dropped + 1, nb_setval(serpe_hfeas_use, use(Asked1, Dropped1, Cost1)),
            fail
        ;   nb_setval(serpe_hfeas_use, use(Asked1, Dropped, Cost1))
        )
    ;   true
    ).

%  metered(:Goal, -Succeeded, -Inferences): Goal run once; whether it
%  succeeded (true or false) and the inferences it took.
metered(G, R, N) :-
    statistics(inferences, I0),
    ( call(G) -> R = true ; R = false ),
    statistics(inferences, I1),
    N is I1 - I0.

%  hreach_check(+D, +Task, +S0, +Anc): the goal atoms false in S0 can
%  still be made true, preconditions included, by what the tasks left can
%  bring in (hreach.pl): asked where reach_check/5 asks (nothing pending
%  in the bodies above Task), with at most three top-level tasks after it,
%  once a command has run since the last question. A check that prunes taints the open regions, as
%  static_reach_check/4 does (hreach_affordable/2: how often).
hreach_check(D, Task, S0, Anc) :-
    (   b_getval(serpe_hreach, true),
        b_getval(serpe_hreach_dirty, true),
        Anc = anc(_, false, _, _),
        b_getval(serpe_pending, Ts),
        length(Ts, NT), NT < 4,                % (the reach of many tasks is most
        nb_getval(serpe_hreach_use, use(Asked, Pruned, Cost)),   % often all: not asked)
        hreach_affordable(Asked, Pruned, Cost)
    ->  Asked1 is Asked + 1,
        metered(hreach_ok(D, S0, [Task|Ts]), Ok, C),
        Cost1 is Cost + C,
        (   Ok == true
        ->  nb_setval(serpe_hreach_use, use(Asked1, Pruned, Cost1)),
            b_setval(serpe_hreach_dirty, false)
        ;   Pruned1 is Pruned + 1,
            nb_setval(serpe_hreach_use, use(Asked1, Pruned1, Cost1)),
            taint(0), fail
        )
    ;   true
    ).

%  hreach_affordable(+Asked, +Pruned, +Cost): hreach_check/4 asks 20
%  questions, within 5 million inferences, before the first that prunes;
%  after one has, it goes on within 5 million, and past that while one
%  question in 20 prunes (Rover, Blocksworld-GTOHP and Towers, whose
%  goals their tasks keep reachable, paid up to 40 million inferences for
%  nothing in their largest problems; in Hiking, held out, the questions
%  are most of the search, and what saves it).
hreach_affordable(Asked, Pruned, Cost) :-
    (   Pruned =:= 0 -> Asked < 20, Cost < 5000000
    ;   Cost < 5000000 -> true
    ;   Pruned * 20 >= Asked
    ).

%  followers_miss(+After, +PendingMiss, -Miss): the goal atoms that
%  nothing after the task can bring in, from Anc's second field (not
%  `true`) and what the top-level tasks after miss.
followers_miss(false, PMiss, PMiss).
followers_miss(after(Miss), _, Miss).

%  static_reach_note(+D, +Command): Command may make a watched goal atom
%  false, so static_reach_check/4 looks at all of them again.
static_reach_note(D, A) :-
    (   b_getval(serpe_sreach, true), static_breaks(D, A)
    ->  b_setval(serpe_sreach_seen, [])
    ;   true
    ).

%  reach_note(+D, +Command): Command may change reach_check/4's answer.
reach_note(D, A) :-
    (   b_getval(serpe_reach, true), reach_relevant(D, A)
    ->  b_setval(serpe_reach_dirty, true)
    ;   true
    ).

%  with_needs(+Ctx, +Code, +S0, +Anc0, -Anc): the monotone facts the
%  commands after the subtask (Code) need are added to what the subtree
%  must not make false ('$needs' in Anc; reach.pl): a command or a method
%  instance that would is a dead end at once, not when the command comes.
%  One that is false already fails the subtask now.
with_needs(ctx(D, _, _, _, _), Code, S0, Anc0, Anc) :-
    (   b_getval(serpe_needs, true),
        pending_needs(D, Code, New), New \== []
    ->  forall(member(X, New), state_var_value(D, S0, X, t)),
        Anc0 = anc(Chain, NotLast, Old, Cons),
        append(New, Old, All),
        Anc = anc(Chain, NotLast, All, Cons)
    ;   Anc = Anc0
    ).

%  not_last(+D, +Code, +Anc0, -Anc): the subtask is not the last step of
%  its method, Code follows it (something waits for it), so reach_check/4
%  does not apply below it; static_reach_check/4 does, knowing what Code
%  and what followed before can bring in (after(Miss), or `true` when that
%  is everything or the checks are off). not_last(+Anc0, -Anc): what
%  follows is not known (a branch of `concurrent`).
not_last(D, Code, Anc0, Anc) :-
    (   b_getval(serpe_lastness, true)
    ->  Anc0 = anc(Chain, After0, Needs, Cons),
        (   After0 \== true,
            b_getval(serpe_sreach, true),
            b_getval(serpe_pending_miss, PMiss), PMiss \== [],
            followers_miss(After0, PMiss, Miss0),  % at most 32 goal atoms, so that
            ( Miss0 == all -> b_getval(serpe_sreach_few, true) ; at_most(32, Miss0) )
        ->  code_misses(D, Code, Miss0, Miss),     % a subtask costs a few lookups
            ( Miss == [] -> After = true ; After = after(Miss) )
        ;   After = true
        ),
        Anc = anc(Chain, After, Needs, Cons)
    ;   Anc = Anc0
    ).

not_last(Anc0, Anc) :-
    (   b_getval(serpe_lastness, true)
    ->  Anc0 = anc(Chain, _, Needs, Cons),
        Anc = anc(Chain, true, Needs, Cons)
    ;   Anc = Anc0
    ).

plain_task(T) :- \+ T = rest(_, _), \+ T = with_method(_, _), \+ T = achieve(_).

%! progress_to_finish(+Code, +Task, +Ctx, +S0, +Depth, +Anc, -S, -P0, ?P, -Kids) is nondet.
progress_to_finish(Code0, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids) :-
    Ctx = ctx(D, _, _, _, _),
    (   goal_of(Task, G), holds_once(D, S0, G)
    ->  S = S0, P0 = P, Kids = []
    ;   tick(Ctx),
        body_step(D, S0, Code0, Step, Code),
        ptf_step(Step, Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids)
    ).

ptf_step(done, _, Task, _, S0, _, _, S, P0, P, []) :-
    \+ goal_of(Task, _),           % an unreached goal fails at the end
    S = S0, P0 = P.
ptf_step(assign(X, V), Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids) :-
    Ctx = ctx(D, _, _, _, _),
    b_setval(serpe_reach_dirty, true),
    state_set(D, S0, X, V, S1),
    progress_to_finish(Code, Task, Ctx, S1, Depth, Anc, S, P0, P, Kids).
ptf_step(command(A), Code, Task, Ctx, S0, Depth, Anc, S, [A|P1], P, [action(A)|Kids]) :-
    Ctx = ctx(D, _, _, _, _),
    (   ground(A)
    ->  gamma(D, S0, A, S1a, _)
    ;   gamma_binding(D, S0, A, S1a)      % lifted: the precondition binds A
    ),
    assumed_outcome(D, A, S1a, S1),
    \+ ( anc_needs(Anc, Needs), deletes_needed(D, A, Needs) ),
    (   b_getval(serpe_lastness, true)
    ->  reach_note(D, A),
        static_reach_note(D, A),
        b_setval(serpe_hreach_dirty, true)
    ;   true
    ),
    count_node(Ctx),
    horizon_step(Ctx, A),
    progress_to_finish(Code, Task, Ctx, S1, Depth, Anc, S, P1, P, Kids).
ptf_step(task(T), Code, Task, Ctx, S0, Depth, Anc, S, P0, P, [Tree|Kids]) :-
    (   empty_code(Code), \+ goal_of(Task, _)     % T's continuation is Task's
    ->  AncT = Anc
    ;   new_chain(Ctx, Anc, AncT0),
        Ctx = ctx(D, _, _, _, _),
        not_last(D, Code, AncT0, AncT1),
        with_needs(Ctx, Code, S0, AncT1, AncT)
    ),
    serpe(Ctx, S0, T, Depth, AncT, S1, P0, P1, Tree),
    progress_to_finish(Code, Task, Ctx, S1, Depth, Anc, S, P1, P, Kids).
ptf_step(achieve(G), Code, Task, Ctx, S0, Depth, Anc, S, P0, P, [Tree|Kids]) :-
    serpe(Ctx, S0, achieve(G), Depth, Anc, S1, P0, P1, Tree),
    progress_to_finish(Code, Task, Ctx, S1, Depth, Anc, S, P1, P, Kids).
ptf_step(concurrent(Bs), Code, Task, Ctx, S0, Depth, Anc, S, P0, P, [concurrent(BKids)|Kids]) :-
    branches(Bs, Ctx, S0, Depth, Anc, S1, P0, P1, BKids),
    progress_to_finish(Code, Task, Ctx, S1, Depth, Anc, S, P1, P, Kids).
ptf_step(acquire(_), Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids) :-
    progress_to_finish(Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids).
ptf_step(release(_), Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids) :-
    progress_to_finish(Code, Task, Ctx, S0, Depth, Anc, S, P0, P, Kids).
% ptf_step(fail, ...) has no clause: the body fails.

%  empty_code(+Code): nothing is left of Code but empty blocks (a task that
%  ends an if's branch at the end of its body is followed by [[]]): the step
%  before it is a last step. (GTPyhop's move_blocks, the last step of a
%  branch, started a chain of its own at every turn: 1,071 calls of flag/3,
%  which takes a mutex, in a 1000-block plan.)
empty_code([]).
empty_code([C|Cs]) :- C == [], empty_code(Cs).

branches([], _, S, _, _, S, P, P, []).
branches([B|Bs], Ctx, S0, Depth, Anc, S, P0, P, [K|Ks]) :-
    new_chain(Ctx, Anc, AncB0),              % the branches after it follow
    not_last(AncB0, AncB),
    progress_to_finish([B], branch, Ctx, S0, Depth, AncB, S1, P0, P1, K),
    branches(Bs, Ctx, S1, Depth, Anc, S, P1, P, Ks).

%! assumed_outcome(+D, +A, +S1, -S) is nondet.
%  With the option outcomes(true) (planning for an actor), the planner may
%  assume any outcome the domain declares for A with
%  outcome(Command, Test, Effects): each way Test holds after the model's
%  effects gives a state with Effects applied too (the all-outcomes
%  determinization of FF-Replan). The declared outcomes are tried first,
%  the model's plain effects last: an actor that replans when the world
%  disagrees (Simulate) finds out at once whether the assumption held.
assumed_outcome(D, A, S1, S) :-
    (   b_getval(serpe_outcomes, true)
    ->  state:outcome_state(D, A, S1, S)
    ;   S = S1
    ).

%  A command with unbound arguments (lifted parameters): each way its
%  precondition holds is a choice.
gamma_binding(D, S0, A, S) :-
    action_model(D, A, Pre, Eff, _),
    (   current_focus(F),
        term_variables(A, Vs), Vs = [_|_]
    ->  findall(Vs, ( holds(D, S0, Pre), ground(A) ), Sols0),
        focus_order(D, F, Sols0, Sols),      % nearest the task at hand first
        member(Vs, Sols)
    ;   holds(D, S0, Pre),
        ground(A)
    ),
    apply_effects(D, Eff, S0, _, S).

%  current_focus(-F): the task commands are ordered nearest to (focus.pl):
%  serpe_focus is `off` in a domain without static links, `none` until a
%  ground recursive task is met.
current_focus(F) :- b_getval(serpe_focus, F), F \== off, F \== none.

%  set_focus(+D, +Task): a ground recursive task is the focus of the
%  commands below it (focus.pl).
set_focus(Class, Task) :-
    (   Class = ground_rec(_, _), compound(Task),
        b_getval(serpe_focus, F), F \== off
    ->  b_setval(serpe_focus, Task)
    ;   true
    ).

count_node(ctx(_, _, NL, Deadline, Counters)) :-
    arg(1, Counters, N0), N is N0 + 1, nb_setarg(1, Counters, N),
    (   NL \== inf, N > NL -> stop(Counters, serpe_limit(nodes)) ; true ),
    (   Deadline \== inf, N /\ 255 =:= 0, get_time(Now), Now > Deadline
    ->  stop(Counters, serpe_limit(time))
    ;   true
    ).

%  Every step of a body checks the clock now and then, so that a loop of
%  assignments is stopped by the time limit too.
tick(ctx(_, _, _, Deadline, Counters)) :-
    arg(5, Counters, N0), N is N0 + 1, nb_setarg(5, Counters, N),
    (   Deadline \== inf, N /\ 1023 =:= 0, get_time(Now), Now > Deadline
    ->  stop(Counters, serpe_limit(time))
    ;   true
    ).

%  SeRPE-Lookahead: with horizon(H), the search ends as soon as the plan
%  needs an action beyond the H-th, returning the first H (status horizon);
%  a plan of at most H actions comes back whole (solved). The actions so
%  far are kept with setarg/3, so backtracking takes them back.
horizon_step(ctx(_, _, _, _, Counters), A) :-
    arg(6, Counters, H),
    (   H == inf
    ->  true
    ;   arg(7, Counters, L0), L = [A|L0], setarg(7, Counters, L),
        length(L, N),
        (   N > H -> L = [_|Prefix], reverse(Prefix, Plan), stop(Counters, serpe_horizon(Plan)) ; true )
    ).

%  Backtracks: the candidates tried (a count that backtracking keeps,
%  field 2) less those still in the refinement at hand (a count that
%  backtracking takes back, field 8): a candidate leaves the second as
%  its refinement fails, when the search used to count it as a backtrack.
%  stop/2 keeps the difference (field 9) before a limit unwinds the search.
tried_node(Counters) :-
    arg(2, Counters, T0), T is T0 + 1, nb_setarg(2, Counters, T),
    arg(8, Counters, A0), A is A0 + 1, setarg(8, Counters, A).

backtracks(Counters, B) :-
    arg(2, Counters, T), arg(8, Counters, A), B is T - A.

stop(Counters, Ball) :-
    backtracks(Counters, B), nb_setarg(9, Counters, B),
    throw(Ball).

max_depth(Counters, D) :-
    (   arg(4, Counters, M), D > M -> nb_setarg(4, Counters, D) ; true ).
