:- module(ground,
          [ ground_program/5          % +D, +S0, +Tasks, +Options, -Program
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(assoc)).
:- use_module(state).
:- use_module(refine).
:- use_module(prune, [conjuncts/2]).

/** <module> The control graph of a refinement problem, as facts for clingo

The ASP engine (logic/refine.lp, driven by actor/asp.py) searches over a
ground *control graph* that this module computes from the domain with the
logic engine's own semantics: every test, expression, body step, method
precondition and action model is evaluated by the same code SeRPE and Rae
use (state.pl, refine.pl), on *partial states*.

A partial state `part(Assoc)` knows the values of some state variables
only. Reading one it does not know throws `sym_need(SV)`; sym_leaves/5
then runs the question again once for every possible value of SV. What
comes out is a decision tree whose leaves are (condition, answer): the
condition is the set of SV = V the evaluation read, and under any full
state that agrees with it the concrete evaluation gives that answer. The
leaves of one question are mutually exclusive and cover every state, so
the ASP encoding can take "the leaf whose condition holds" as the answer
at each time step. First-witness semantics (`some/2`, `if` with a
binding) come out exactly, since the concrete code runs on each branch.

Nodes of the graph are continuations of method bodies (the code still to
run, and whether it belongs to a goal `achieve(G)` whose truth is checked
before each step, as in Progress-to-finish). For each node, its outcomes
are the leaves of one body step; for each reachable task, the method
instances applicable under each condition; for each reachable command,
its applicability, effects and cost under each condition.

Value domains: a state variable with a finite range (a type, a list of
constants and types, boolean, between(L, H)) takes the values of its
range; one with an unbounded range (integer, number, any) takes the values
reachable from the initial state by the effects and assignments met,
computed to a fixpoint (an error names it when that does not end within
Options' value_limit). Everything is numbered: the facts carry integers
only, and the symbol tables turn the answer back into terms.

The fact interface is documented in logic/README-asp.md.
*/

:- dynamic g_dom/2, g_todo/2, g_new_value/2.
:- discontiguous compile/3.

%! ground_program(+D, +S0, +Tasks, +Options, -Program) is det.
%  Program = program(FactsText, Symbols, Stats).
ground_program(D, S0, Tasks, Options, Program) :-
    option_value(value_limit, Options, 200, VLimit),
    option_value(node_limit, Options, 20000, NLimit),
    option_value(instances_only, Options, false, IO),
    option_value(leaf_limit, Options, 5000, LL),
    option_value(deadline, Options, none, Deadline),
    nb_setval(ground_leaf_limit, LL),
    nb_setval(ground_deadline, Deadline),
    b_setval(ground_instances_only, IO),
    reset,
    init_domains(D, S0),
    fixpoint(D, S0, Tasks, VLimit, NLimit, 1),
    program(D, S0, Program),
    reset.

option_value(K, Options, Def, V) :- ( Opt =.. [K, V0], memberchk(Opt, Options) -> V = V0 ; V = Def ).

reset :-
    retractall(g_dom(_, _)), retractall(g_todo(_, _)), retractall(g_new_value(_, _)),
    new_tables.

%  Compile; when an unbounded state variable met a new value, widen its
%  domain and compile again.
fixpoint(D, S0, Tasks, VLimit, NLimit, Round) :-
    retractall(g_todo(_, _)), retractall(g_new_value(_, _)),
    new_tables,
    compile_all(D, S0, Tasks, NLimit),
    (   g_new_value(_, _)
    ->  forall(retract(g_new_value(SV, V)),
               ( ( retract(g_dom(SV, Vs0)) -> true ; Vs0 = ['$undef'] ),   % e.g. clear(table)
                 append(Vs0, [V], Vs1), list_to_set(Vs1, Vs),
                 length(Vs, N),
                 (   N > VLimit
                 ->  format(string(M), "the ASP engine needs finitely many values: ~q takes more than ~w (give it a range such as between(L, H))", [SV, VLimit]),
                     throw(bad_input(M))
                 ;   assertz(g_dom(SV, Vs))
                 ) )),
        Round1 is Round + 1,
        fixpoint(D, S0, Tasks, VLimit, NLimit, Round1)
    ;   true
    ).

% ------------------------------------------------------------ ids

%  The ids and the facts live in two tries (global variables ground_ids,
%  ground_facts), which look a term up as a variant in one walk: no
%  numbering of variables, no hash to compute, no clause to assert (the
%  dynamic predicates they replace cost a quarter of a small graph's time,
%  mostly in assertz/1). A fact's value is its place in the order facts
%  were made, which the output keeps. The counters of each kind of id are
%  the arguments of the global term ground_next.
new_tables :-
    trie_new(Ids), trie_new(Facts),
    nb_setval(ground_ids, Ids), nb_setval(ground_facts, Facts),
    nb_setval(ground_next, next(0, 0, 0, 0, 0, 0, 0, 0)).

kind_arg(node, 1).
kind_arg(task, 2).
kind_arg(action, 3).
kind_arg(cond, 4).
kind_arg(sv, 5).
kind_arg(value, 6).
kind_arg(method, 7).
kind_arg(fact, 8).

%  The last id given of a kind.
last_id(Kind, N) :- nb_getval(ground_next, C), kind_arg(Kind, A), arg(A, C, N).

next_id(Kind, Id) :-
    nb_getval(ground_next, C), kind_arg(Kind, A), arg(A, C, N0),
    Id is N0 + 1, nb_setarg(A, C, Id).

id(Kind, Term, Id) :-
    nb_getval(ground_ids, T),
    (   trie_lookup(T, Kind-Term, Id0) -> Id = Id0
    ;   next_id(Kind, Id),
        trie_insert(T, Kind-Term, Id),
        (   memberchk(Kind, [node, task, action]) -> assertz(g_todo(Kind, Term)) ; true )
    ).

id_of(Kind, Key, Id) :- nb_getval(ground_ids, T), trie_lookup(T, Kind-Key, Id).

%  The ids of a kind: Key-Id pairs, in the order they were given.
ids(Kind, Pairs) :-
    nb_getval(ground_ids, T),
    findall(Id-Key, trie_gen(T, Kind-Key, Id), L),
    keysort(L, Sorted),
    findall(Key-Id, member(Id-Key, Sorted), Pairs).

has_fact(F) :- nb_getval(ground_facts, T), trie_lookup(T, F, _).

fact(F) :-
    nb_getval(ground_facts, T),
    (   trie_lookup(T, F, _) -> true
    ;   next_id(fact, K), trie_insert(T, F, K)
    ).

%  The facts, in the order they were made.
facts(Fs) :-
    nb_getval(ground_facts, T),
    findall(K-F, trie_gen(T, F, K), L),
    keysort(L, Sorted),
    findall(F, member(_-F, Sorted), Fs).

% ------------------------------------------------------------ domains

%  g_dom(SV, Values): the possible values of ground state variable SV;
%  '$undef' stands for "no value" (no default, no initial value).
init_domains(D, S0) :-
    forall(ground_sv(D, SV),
           ( sv_values(D, SV, S0, Vs), assertz(g_dom(SV, Vs)) )).

ground_sv(D, SV) :-
    D:'$sv'(N, A, ArgTypes, _, _),
    length(Args, A),
    maplist(arg_object(D), Args, ArgTypes),
    SV =.. [N|Args].

arg_object(D, X, T) :- D:'$isa'(X, T).

sv_values(D, SV, S0, Vs) :-
    functor(SV, N, A),
    D:'$sv'(N, A, _, Range, Default),
    (   range_values(D, Range, Vs0)        % refine.pl
    ->  true
    ;   Vs0 = []                              % unbounded: what is reached
    ),
    (   state_var_value(D, S0, SV, V0) -> Init = [V0] ; Init = [] ),
    (   Init == [], Default \= default(_) -> Undef = ['$undef'] ; Undef = [] ),
    append([Init, Vs0, Undef], Vs1),
    list_to_set(Vs1, Vs).

domain_of(SV, Vs) :-
    (   g_dom(SV, Vs0) -> Vs = Vs0
    ;   Vs = ['$undef']            % e.g. top(nil): no such state variable, no value
    ).                             % (until an assignment gives it one: fixpoint/6)

%  An assigned value: record it if the domain of SV does not have it.
assigned(SV, V) :-
    (   g_dom(SV, Vs), memberchk(V, Vs) -> true
    ;   g_new_value(SV, V) -> true
    ;   assertz(g_new_value(SV, V))
    ).

% ---------------------------------------------- symbolic evaluation

%! sym_leaves(+Template, +S, +Goal, -Leaves) is det.
%  Leaves = [leaf(Assoc, Answers)]: Answers is findall(Template, Goal)
%  with S bound to a partial state that knows exactly Assoc.
sym_leaves(Tmpl, S, Goal, Leaves) :-
    empty_assoc(A0),
    nb_setval(ground_leaves, 0),
    sym_leaves(A0, Tmpl, S, Goal, Leaves, []).

sym_leaves(A, Tmpl, S, Goal, L0, L) :-
    copy_term(Tmpl-S-Goal, T1-S1-G1),
    S1 = part(A),
    catch(( findall(T1, G1, Ts), R = ok(Ts) ), sym_need(SV), R = need(SV)),
    (   R = ok(Ts)
    ->  L0 = [leaf(A, Ts)|L],
        nb_getval(ground_leaves, N0), N is N0 + 1, nb_setval(ground_leaves, N),
        leaf_limit(N, Goal)
    ;   R = need(SV),
        domain_of(SV, Vs),
        foldl(sym_branch(A, SV, Tmpl, S, Goal), Vs, L0, L)
    ).

%  Building the graph takes part of the plan's time limit (the option
%  deadline(T), a time stamp): past it, ground_time_limit is thrown.
check_deadline :-
    nb_getval(ground_deadline, T),
    (   T \== none, get_time(Now), Now > T
    ->  throw(ground_time_limit)
    ;   true
    ).

%  The decision tree of one question (a body step, a task's Instances, an
%  action's model) has more leaves than the limit: the question reads too
%  many state variables for a ground control graph.
leaf_limit(N, Goal) :-
    (   N mod 64 =:= 0 -> check_deadline ; true ),
    nb_getval(ground_leaf_limit, Max),
    (   N > Max
    ->  question(Goal, Q),
        format(string(M), "the ASP engine cannot ground this problem: ~w depends on more than ~w combinations of state-variable values (the Prolog engine evaluates it in one state at a time)", [Q, Max]),
        throw(too_large(M))
    ;   true
    ).

question(node_step(_, _, _, Code, _), Q) :- !, format(string(Q), "the body step ~q", [Code]).
question(candidate(_, T, _, _), Q) :- !, format(string(Q), "Instances for ~q", [T]).
question(action_answer(_, _, A, _), Q) :- !, format(string(Q), "the action model of ~q", [A]).
question(_, "a test").

sym_branch(A, SV, Tmpl, S, Goal, V, L0, L) :-
    put_assoc(SV, A, V, A1),
    sym_leaves(A1, Tmpl, S, Goal, L0, L).

%  The condition of a leaf as an id, with its literals as facts.
cond_id(A, C) :-
    assoc_to_list(A, Pairs),
    id(cond, Pairs, C),
    (   has_fact(cond(C)) -> true
    ;   fact(cond(C)),
        forall(member(SV-V, Pairs), ( sv_id(SV, I), value_id(V, J), fact(lit(C, I, J)) ))
    ).

sv_id(SV, I) :- id(sv, SV, I).
value_id(V, I) :- id(value, V, I).

% ------------------------------------------------------------ compile

compile_all(D, S0, Tasks, NLimit) :-
    (   b_getval(ground_instances_only, true)
    ->  forall(member(T, Tasks), ( id(task, T, TI), fact(query_task(TI)) ))
    ;   D:'$lifted', Tasks = [_, _|_]
    ->  node_id(none, Tasks, N),            % HDDL: the tasks are a total order,
        fact(root(1, N))                    % one body, a single thread
    ;   forall(nth1(K, Tasks, T),
               ( root_node(T, N), fact(root(K, N)) ))
    ),
    (   D:'$goal'(_) -> compile_problem_goal(D) ; true ),
    work(D, NLimit),
    S0 = _.

root_node(T, N) :- node_id(none, [T], N).

node_id(Owner, Code, N) :- id(node, Owner-Code, N).

work(D, NLimit) :-
    (   retract(g_todo(Kind, Key))
    ->  (   b_getval(ground_instances_only, true), Kind == node
        ->  work(D, NLimit)                 % Instances: the task's methods only
        ;
        (   Kind == node, last_id(node, NN), NN > NLimit
        ->  format(string(M), "the control graph has more than ~w nodes (a problem too large to ground, or a body that builds ever new continuations): the ASP engine cannot ground it; the Prolog engine plans it one state at a time", [NLimit]),
            throw(bad_input(M))
        ;   true
        ),
        check_deadline,
        compile(Kind, Key, D),
        work(D, NLimit)
        )
    ;   true
    ).

compile(node, Key, D) :-
    id_of(node, Key, N),
    copy_term(Key, Owner-Code),
    sym_leaves(R, S, node_step(D, S, Owner, Code, R), Leaves),
    forall(nth1(I, Leaves, leaf(A, [R1|_])),
           ( cond_id(A, C), fact(out(N, I, C)), outcome(R1, N, I, Owner, D) )).
compile(task, Key, D) :-
    id_of(task, Key, TI),
    copy_term(Key, T),
    (   T = achieve(G)
    ->  fact(goal_task(TI)), Owner = goal(G),
        classical_actions(D),
        sym_leaves(yes, S, holds_once(D, S, G), GL),
        forall(member(leaf(A, [yes]), GL), ( cond_id(A, C), fact(gleaf(TI, C)) ))
    ;   Owner = none
    ),
    (   D:'$lifted'
    ->  lifted_instances(D, T, TI, Owner)
    ;   sym_leaves(I, S, candidate(D, T, S, I), Leaves),
        forall(member(leaf(A, Insts), Leaves),
               ( cond_id(A, C),
                 forall(nth1(Pos, Insts, Inst), instance_leaf(TI, T, C, Inst, Pos, Owner)) ))
    ).

instance_leaf(TI, T, C, inst(H, _, Body, Bs), Pos, Owner) :-
    ground_instance(H),
    id(method, T-H, M),
    (   has_fact(inst(TI, M)) -> true
    ;   fact(inst(TI, M)),
        fact(method_info(M, H, T, Bs)),
        node_id(Owner, [Body], E), fact(entry(M, E))
    ),
    fact(cleaf(TI, C, M)), fact(cpos(TI, C, M, Pos)).

%  In a lifted (HDDL) domain a method's parameters that the task leaves
%  free are typed: each binding of them is a question of its own (does
%  its precondition hold?), with the leaves of its own reads. One question
%  for all of a task's instances, as above, would have a leaf for every
%  combination of their conditions (Childsnack's serve: far beyond the
%  leaf limit, where one instance reads two or three state variables).
%  The bindings are those of the precondition as written with every
%  state-variable test taken as true for any value (relaxed/2: the rigid
%  relations and types bind, a state variable's arguments range over
%  their types), the parameters still free over their types: a superset
%  of the bindings any state allows, each then asked exactly. An
%  instance's position is its id, given in the order of this enumeration
%  (method order, then the objects' order).
lifted_instances(D, T, TI, Owner) :-
    task_key(T, Kind, T0),
    forall(( D:'$method'(Kind, T0, H, Pre, Body, Types, Bs),
             D:'$method_src'(Kind, T0, H, Src, _),
             conjuncts(Src, Cs),
             relaxed(Cs, D),
             typed_free(Types, D) ),
           ( sym_leaves(inst(H, T, Body, Bs), S, holds(D, S, Pre), Leaves),
             forall(( member(leaf(A, Insts), Leaves), Insts \== [] ),
                    ( cond_id(A, C),
                      forall(member(Inst, Insts),
                             ( Inst = inst(H1, _, _, _),
                               ground_instance(H1), id(method, T-H1, Pos),
                               instance_leaf(TI, T, C, Inst, Pos, Owner) )) )) )).

%  relaxed(+Tests, +D): the rigid relations first (they bind), then the
%  types and the arguments of the state variables tested, then the
%  negated rigid facts that are ground by then; any other test is left to
%  the exact question.
relaxed(Cs, D) :-
    relaxed_pass(rigid, Cs, D),
    relaxed_pass(typed, Cs, D),
    relaxed_pass(negated, Cs, D).

relaxed_pass(_, [], _).
relaxed_pass(P, [C|Cs], D) :-
    (   var(C) -> true
    ;   relaxed_test(P, C, D, G) -> call(G)
    ;   true
    ),
    relaxed_pass(P, Cs, D).

relaxed_test(rigid, C, D, D:C) :-
    rigid_atom(D, C).
relaxed_test(typed, isa(X, Ty), D, D:'$isa'(X, Ty)).
relaxed_test(typed, C, D, enum_args(Args, ATs, D)) :-
    (   C = (SV = _), nonvar(SV) -> true ; SV = C ),
    callable(SV), functor(SV, N, A), D:'$sv'(N, A, ATs, _, _),
    SV =.. [_|Args].
relaxed_test(negated, \+ C, D, \+ D:C) :-
    nonvar(C), rigid_atom(D, C), ground(C).

rigid_atom(D, C) :-
    callable(C), C \= isa(_, _), functor(C, N, A), D:'$rigid_set'(N, A).

enum_args([], [], _).
enum_args([X|Xs], [Ty|Tys], D) :-
    (   var(X), D:'$type'(Ty) -> D:'$isa'(X, Ty) ; true ),   % not a type: left free
    enum_args(Xs, Tys, D).

%  The typed parameters still free, bound to each object of their type.
typed_free([], _).
typed_free([V-Ty|VTs], D) :-
    (   var(V) -> D:'$isa'(V, Ty) ; true ),
    typed_free(VTs, D).

compile(action, A, D) :-
    id_of(action, A, AI),                     % commands are ground
    sym_leaves(R, S, action_answer(D, S, A, R), Leaves),
    forall(member(leaf(Cd, [R1|_]), Leaves),
           (   R1 = ok(Pairs, Cost)
           ->  cond_id(Cd, C), fact(aleaf(AI, C)),
               asp_cost(Cost, CostI),
               fact(acost(AI, C, CostI)),
               forall(member(SV-V, Pairs),
                      ( assigned(SV, V), sv_id(SV, I), value_id(V, J), fact(aeff(AI, C, I, J)) ))
           ;   true
           )).

%  A goal may have no applicable method: the encoding then plans for it
%  with any ground action (the classical fallback), so all are compiled.
classical_actions(D) :-
    (   has_fact(cl_actions_done) -> true
    ;   fact(cl_actions_done),
        ground_actions(D, As),
        forall(member(A, As), ( id(action, A, AI), fact(cl_action(AI)) ))
    ).

%  clingo sums integers: a fractional cost is rounded.
asp_cost(Cost, Cost) :- integer(Cost), !.
asp_cost(Cost, C) :- number(Cost), C is round(Cost), C >= 0, !.
asp_cost(_, _) :- throw(bad_input("the ASP engine needs integer action costs")).

ground_instance(H) :-
    (   ground(H) -> true
    ;   format(string(M), "method instance ~q has unbound parameters: the ASP engine plans ground instances only", [H]),
        throw(bad_input(M))
    ).


%  One step of a node's code, as SeRPE's Progress-to-finish takes it: a
%  goal's truth first, then body_step/5.
node_step(D, S, Owner, Code, R) :-
    (   Owner = goal(G), holds_once(D, S, G)
    ->  R = goal_reached
    ;   body_step(D, S, Code, Step, Code1),
        R = step(Step, Code1)
    ).

action_answer(D, S, A, R) :-
    (   action_model(D, A, Pre, Eff, C0), holds_once(D, S, Pre)
    ->  effects(Eff, D, S, Pairs0),
        last_wins(Pairs0, Pairs),
        once(eval(D, S, C0, Cost)),
        R = ok(Pairs, Cost)
    ;   R = no
    ).

%  Two assignments to one state variable: the later one stands (as γ's
%  foldl over the assignments gives).
last_wins(Pairs0, Pairs) :-
    reverse(Pairs0, R), last_wins_(R, [], Pairs1), Pairs = Pairs1.
last_wins_([], Acc, Acc).
last_wins_([SV-V|Ps], Acc, Out) :-
    (   memberchk(SV-_, Acc) -> last_wins_(Ps, Acc, Out) ; last_wins_(Ps, [SV-V|Acc], Out) ).

outcome(goal_reached, N, I, _, _) :- fact(o_goal(N, I)).
outcome(step(done, _), N, I, Owner, _) :-
    (   Owner = goal(_) -> fact(o_fail(N, I)) ; fact(o_ret(N, I)) ).
outcome(step(fail, _), N, I, _, _) :- fact(o_fail(N, I)).
outcome(step(command(A), C1), N, I, Owner, _) :-
    id(action, A, AI), node_id(Owner, C1, N2), fact(o_act(N, I, AI, N2)).
outcome(step(task(T), C1), N, I, Owner, _) :-
    id(task, T, TI), node_id(Owner, C1, N2), fact(o_call(N, I, TI, N2)).
outcome(step(achieve(G), C1), N, I, Owner, _) :-
    id(task, achieve(G), TI), node_id(Owner, C1, N2), fact(o_call(N, I, TI, N2)).
outcome(step(assign(SV, V), C1), N, I, Owner, _) :-
    assigned(SV, V), sv_id(SV, SI), value_id(V, VI),
    node_id(Owner, C1, N2), fact(o_set(N, I, SI, VI, N2)).
outcome(step(concurrent(Bs), C1), N, I, Owner, _) :-
    node_id(Owner, C1, N2), fact(o_fork(N, I, N2)),
    forall(nth1(K, Bs, B), ( node_id(none, [B], E), fact(o_branch(N, I, K, E)) )).
outcome(step(acquire(_), C1), N, I, Owner, _) :- node_id(Owner, C1, N2), fact(o_nop(N, I, N2)).
outcome(step(release(_), C1), N, I, Owner, _) :- node_id(Owner, C1, N2), fact(o_nop(N, I, N2)).

compile_problem_goal(D) :-
    findall(G, D:'$goal'(G), Gs),
    sym_leaves(yes, S, forall(member(G, Gs), holds_once(D, S, G)), Leaves),
    forall(member(leaf(A, [yes]), Leaves), ( cond_id(A, C), fact(pgoal(C)) )).

% ------------------------------------------------------------ output

program(D, S0, program(Text, Symbols, Stats)) :-
    % the initial state and the value domains of the state variables met
    ids(sv, SVIds),
    forall(member(SV-I, SVIds),
           ( ( state_var_value(D, S0, SV, V0) -> true ; V0 = '$undef' ),
             value_id(V0, J), fact(init(I, J)),
             domain_of(SV, Vs),
             forall(member(V, Vs), ( value_id(V, K), fact(value(I, K)) )) )),
    facts(All),
    findall(F, ( member(F, All), F \= method_info(_, _, _, _), F \== cl_actions_done ), Fs),
    with_output_to(string(Text), forall(member(F, Fs), ( write_canonical(F), write('. ') ))),
    ids(action, AIds), findall(I-A, member(A-I, AIds), As),
    ids(task, TIds), findall(I-T, member(T-I, TIds), Ts),
    findall(M-info(H, T, Bs), member(method_info(M, H, T, Bs), All), Ms),
    ids(sv, SVIds2), findall(I-SV, member(SV-I, SVIds2), SVs),
    ids(value, VIds), findall(I-V, member(V-I, VIds), Vals),
    Symbols = symbols(As, Ts, Ms, SVs, Vals),
    last_id(node, NN),
    last_id(cond, NC),
    length(Fs, NF),
    Stats = stats(NN, NC, NF).
