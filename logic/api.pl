:- module(api,
          [ rae_load/2,          % +FilesJSON, -Out
            rae_plan/4,          % +D, +TaskText, +OptionsText, -Out
            rae_trees/2,         % +Ticket, -Out
            rae_forget_trees/2,  % +TicketsJSON, -Out
            rae_instances/3,     % +D, +TaskText, -Out
            rae_validate/5,      % +D, +TaskText, +PlanJSON, +TreesJSON, -Out
            rae_validate_ticket/5, % +D, +TaskText, +PlanJSON, +Ticket, -Out
            rae_describe/2,      % +D, -Out
            rae_ping/1,          % -Out
            rae_symbols/2,       % +D, -Out
            rae_actor_new/2, rae_actor_free/2, rae_actor_candidates/4, rae_actor_push/5,
            rae_actor_push_branch/5, rae_actor_step/5, rae_actor_holds/3,
            rae_actor_observe/3, rae_actor_drop/3, rae_actor_hold/4, rae_actor_inputs/2, rae_actor_state/3,
            rae_sim_start/4, rae_sim_finish/3, rae_sim_exogenous/3, rae_sim_exogenous_times/2,
            rae_actor_plan/4, rae_actor_simulate/3, rae_actor_plan_with/5,
            rae_actor_classify/3, rae_actor_push_command/4, rae_sim_world_choices/2, rae_sim_world_choose/4,
            rae_actor_fork/3, rae_sim_fail/3, rae_ground/3, rae_ground/4, rae_ground_instances/3,
            rae_actor_mark/2, rae_actor_unchanged/2, rae_flat_instances/3, rae_flat_render/4,
            rae_flat_classical/3
          ]).
:- use_module(library(http/json)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(domain).
:- use_module(syntax).
:- use_module(state).
:- use_module(refine).
:- use_module(serpe).
:- use_module(validate).
:- use_module(ground).
:- use_module(flat).
:- use_module(rae).

/** <module> The bridge to Python

Every predicate takes text and returns one JSON document as a string, so a
call from Python is one query with one answer. Errors are caught here and
come back as `{"error": ...}`: nothing ever reaches the tracer.

Terms cross the bridge as text in Prolog syntax, written with ~q
(`load(r1,c1,nil,p1,d1)`); refinement trees as flat preorder node lists
(see tree_json/2), so that deep trees need no deep recursion in Python.
*/

:- set_prolog_flag(debug_on_error, false).
:- set_prolog_flag(report_error, false).

reply(G, Out) :-
    catch(( call(G, Dict) -> true ; Dict = _{error: "internal failure"} ),
          E, error_dict(E, Dict)),
    phrase(json(Dict), Pieces),
    atomics_to_string(Pieces, Out).

%  A small JSON writer: the library's json_write_dict/3 is general and
%  costs several times more on the answers of the bridge. The text is
%  made as a list of pieces (atoms and strings) joined once at the end,
%  not written to a stream piece by piece.
json(D) --> { is_dict(D) }, !,
    { dict_pairs(D, _, Pairs) },
    ['{'], json_pairs(Pairs), ['}'].
json(L) --> { is_list(L) }, !, ['['], json_items(L), [']'].
json(S) --> { string(S) }, !, json_string(S).
json(N) --> { number(N) }, !,
    (   { float(N), \+ N =:= N } -> [null]        % NaN
    ;   [N]
    ).
json(raw(Pieces)) --> !, Pieces.                % JSON text made already
json(true) --> !, [true].
json(false) --> !, [false].
json(null) --> !, [null].
json(A) --> { atom(A) }, !, { atom_string(A, S) }, json_string(S).
json(T) --> { format(string(S), "~q", [T]) }, json_string(S).

json_pairs([]) --> [].
json_pairs([K-V|Ps]) -->
    json_key(K), json(V),
    ( { Ps == [] } -> [] ; [','], json_pairs(Ps) ).

%  Keys are the bridge's own names (plain letters and underscores) or, in
%  bindings, parameter names: written as they are when nothing needs escaping.
json_key(K) -->
    (   { plain_key(K) }
    ->  ['"', K, '":']
    ;   { atom_string(K, KS) }, json_string(KS), [':']
    ).

%  plain_key(+K): atom K needs no escaping; known once checked.
:- dynamic plain_key_/1.
plain_key(K) :- plain_key_(K), !.
plain_key(K) :-
    atom(K), \+ sub_atom(K, _, _, _, '"'), \+ sub_atom(K, _, _, _, '\\'),
    assertz(plain_key_(K)).

json_items([]) --> [].
json_items([X|Xs]) --> json(X), ( { Xs == [] } -> [] ; [','], json_items(Xs) ).

json_string(S) -->
    (   { split_string(S, "\"\\\n\t\r", "", [_]) }     % nothing to escape
    ->  ['"', S, '"']
    ;   { string_codes(S, Cs), phrase(json_codes(Cs), Esc), string_codes(E, Esc) },
        ['"', E, '"']
    ).

json_codes([]) --> [].
json_codes([C|Cs]) --> json_code(C), json_codes(Cs).

json_code(0'") --> !, "\\\"".
json_code(0'\\) --> !, "\\\\".
json_code(C) --> { C < 0x20 }, !, { format(codes(U), "\\u~|~`0t~16r~4+", [C]) }, U.
json_code(C) --> [C].

error_dict(bad_input(Msg), _{error: Msg, kind: bad_input}) :- !.
error_dict(too_large(Msg), _{error: Msg, kind: too_large}) :- !.   % a control graph
error_dict(ground_time_limit, _{error: "the time limit ran out while the control graph was built",
                                kind: time_limit}) :- !.
error_dict(flat_unsupported(Msg), _{error: Msg, kind: unsupported}) :- !.
error_dict(error(limit(loop, W), _), _{error: Msg, kind: limit}) :- !,
    format(string(Msg), "~q made no step in 100000 iterations", [W]).
error_dict(error(unbound_parameters(H), _), _{error: Msg, kind: bad_input}) :- !,
    format(string(Msg), "method ~q: a parameter is bound neither by the task, the precondition nor a type", [H]).
error_dict(E, _{error: Msg, kind: error}) :-
    message_to_codes(E, Msg).

message_to_codes(E, Msg) :-
    catch(( '$messages':translate_message(E, Lines, []),
            with_output_to(string(Msg0), print_message_lines(current_output, '', Lines)),
            split_string(Msg0, "", "\n ", [Msg]) ),
          _, format(string(Msg), "~q", [E])).

json_text_term(Text, T) :-
    (   Text == "[]" -> T = []
    ;   atom_string(A, Text), atom_json_term(A, T, [value_string_as(string)])
    ).
json_text_dict(Text, T) :-
    atom_string(A, Text), atom_json_dict(A, T, [value_string_as(string)]).

term_text(T, S) :-
    (   ground(T)
    ->  format(string(S), "~q", [T])
    ;   copy_term(T, T1, _),                    % without waiting checks (freeze, dif)
        term_variables(T1, Vs),
        maplist(=('$VAR'('_')), Vs),            % an unbound parameter shows as _
        format(string(S), "~W", [T1, [quoted(true), numbervars(true)]])
    ).

%! rae_load(+FilesJSON, -Out) is det.
%  The load ends with a garbage collection: the first plan after it then
%  finds its stacks ready (10 blocks, a fresh process: 142 page faults in
%  the first plan and 52 in the second, 2 and 5 now; the plan 2.4-2.7 ms
%  -> 1.9 ms, the collection 0.4 ms of a 30-50 ms load).
rae_load(FilesJSON, Out) :- reply((load_(FilesJSON)), Out), garbage_collect.
load_(FilesJSON, _{domain: DName, diagnostics: Ds}) :-
    json_text_term(FilesJSON, Files0),
    maplist(atom_string_, Files, Files0),
    load_domain(Files, D, Diags),
    (   D == none -> DName = null ; DName = D ),
    maplist(diag_dict, Diags, Ds).
atom_string_(A, S) :- atom_string(A, S).

diag_dict(diag(S, F, L, C, M), _{severity: S, file: F, line: L, col: C, message: M, text: T}) :-
    diagnostic_text(diag(S, F, L, C, M), T).

%! rae_symbols(+D, -Out) is det.
%  The original names of an imported HDDL domain: hddl_symbol/2 facts.
rae_symbols(D, Out) :- reply(symbols_(D), Out).
symbols_(D, _{symbols: Pairs}) :-
    (   current_predicate(D:hddl_symbol/2)
    ->  findall([AT, OT], ( D:hddl_symbol(A, O), atom_string(A, AT), atom_string(O, OT) ), Pairs)
    ;   Pairs = []
    ).

%! rae_ping(-Out) is det.
%  The cheapest call: measures the bridge itself.
rae_ping(Out) :- reply(ping_, Out).
ping_(_{}).


%  Tasks: the text of one task, or "" for the problem's tasks in order.
parse_tasks(D, "", Tasks) :- !,
    findall(O-T, D:'$task'(T, _, O), Pairs),
    keysort(Pairs, Sorted), pairs_values(Sorted, Tasks),
    (   Tasks == [] -> throw(bad_input("no task given: use --task, or task/1 facts in the problem")) ; true ).
parse_tasks(D, Text, Tasks) :-
    catch(read_domain_term(Text, Term, [variable_names(_)]), E,
          ( task_error_text(E, M), format(string(Msg), "bad task ~w: ~w", [Text, M]),
            throw(bad_input(Msg)) )),
    (   ground(Term) -> true ; throw(bad_input("a task must be ground")) ),
    comma_list(Term, Tasks),              % "t1, t2": the tasks in sequence
    maplist(check_task(D), Tasks).

%  A task's text that does not read, in one line: what is wrong and where.
task_error_text(error(syntax_error(What), Ctx), M) :- !,
    (   atom(What) -> atomic_list_concat(Ws, '_', What), atomic_list_concat(Ws, ' ', W)
    ;   format(string(W), "~w", [What])
    ),
    (   Ctx = string(_, Off) -> Col is Off + 1, format(string(M), "syntax error: ~w near character ~w", [W, Col])
    ;   format(string(M), "syntax error: ~w", [W])
    ).
task_error_text(E, M) :- message_to_codes(E, M).

comma_list((A, B), [A|Ts]) :- !, comma_list(B, Ts).
comma_list(T, [T]).

pairs_values([], []).
pairs_values([_-V|Ps], [V|Vs]) :- pairs_values(Ps, Vs).

check_task(_, achieve(_)) :- !.
check_task(D, event(E)) :- !,
    (   D:'$method'(event, E, _, _, _, _, _) -> true
    ;   format(string(M), "no method refines the event ~q", [E]), throw(bad_input(M))
    ).
check_task(D, T) :-
    (   \+ callable(T)
    ->  format(string(M), "not a task: ~q", [T]), throw(bad_input(M))
    ;   functor(T, N, A), functor(P, N, A), D:'$method'(task, P, _, _, _, _, _)
    ->  true
    ;   functor(T, N, A),
        format(string(M), "unknown task ~w/~w: no method refines it", [N, A]),
        throw(bad_input(M))
    ).

%! rae_ground(+D, +TaskText, -Out) is det.
%  The control graph of the tasks, as facts for the ASP engine, with the
%  symbol tables that turn its answers back into terms (ground.pl).
rae_ground(D, TaskText, Out) :- rae_ground(D, TaskText, -1, Out).
%  rae_ground/4: within Seconds (a number; negative: no limit), else the
%  error of kind time_limit.
rae_ground(D, TaskText, Seconds, Out) :-
    (   Seconds >= 0 -> get_time(Now), T is Now + Seconds, Opts = [deadline(T)] ; Opts = [] ),
    reply(ground_(D, TaskText, false, Opts), Out).
%  rae_ground_instances: the task's method instances only (Instances in ASP).
rae_ground_instances(D, TaskText, Out) :- reply(ground_(D, TaskText, true, []), Out).
ground_(D, TaskText, IO, Opts, Dict) :-
    parse_tasks(D, TaskText, Tasks),
    (   IO == true, D:'$lifted'
    ->  throw(bad_input("the ASP engine's Instances are ground method instances: this domain leaves method parameters to later steps (parameters(lifted), an HDDL domain), so use the Prolog engine's"))
    ;   true
    ),
    domain_initial_state(D, S0),
    ground_program(D, S0, Tasks, [instances_only(IO)|Opts], program(Text, symbols(As, Ts, Ms, SVs, Vs), stats(NN, NC, NF))),
    findall([I, AT], ( member(I-A, As), term_text(A, AT) ), AJ),
    findall([I, TT], ( member(I-T, Ts), term_text(T, TT) ), TJ),
    findall([I, HT, TT, BJ], ( member(I-info(H, T, Bs), Ms), term_text(H, HT), term_text(T, TT),
                               findall([N, VT], ( member(N=V, Bs), term_text(V, VT) ), BJ) ), MJ),
    findall([I, ST], ( member(I-SV, SVs), term_text(SV, ST) ), SJ),
    findall([I, VT], ( member(I-V, Vs), term_text(V, VT) ), VJ),
    maplist(term_text, Tasks, TasksT),
    Dict = _{facts: Text, tasks: TasksT, actions: AJ, task_names: TJ, methods: MJ,
             state_vars: SJ, values: VJ, nodes: NN, conditions: NC, facts_count: NF}.

%! rae_flat_instances(+D, +TaskText, -Out) is det.
%  Instances of the task as flat ASP rules over the initial state
%  (flat.pl), for when the control graph is too large.
rae_flat_instances(D, TaskText, Out) :- reply(flat_instances_(D, TaskText), Out).
flat_instances_(D, TaskText, _{program: Text, methods: N}) :-
    parse_tasks(D, TaskText, [Task|_]),
    domain_initial_state(D, S0),
    flat_covered(flat_instances(D, Task, S0, program(Text, N)), "Instances").

%! rae_flat_classical(+D, +GoalText, -Out) is det.
%  The classical fallback's flat rules for goal test GoalText from the
%  initial state (flat_classical/4): {"program": Text, "actions": [A, ...]},
%  occ(I, T) in clingo's answer standing for the I-th action (from 1). For
%  the tests and the benchmark that compare it with the control graph.
rae_flat_classical(D, GoalText, Out) :- reply(flat_classical_(D, GoalText), Out).
flat_classical_(D, GoalText, _{program: Text, actions: AsT}) :-
    parse_text(GoalText, G),
    domain_initial_state(D, S0),
    flat_covered(flat_classical(D, G, S0, program(Text, As)), "the classical fallback"),
    maplist(term_text, As, AsT).

%  flat_covered(:Goal, +What): Goal, a flat translation; one that does not
%  cover the domain says so, naming What and the construct.
flat_covered(Goal, What) :-
    catch(Goal, flat_unsupported(W),
          ( format(string(M), "the flat encoding of ~w does not cover ~q", [What, W]),
            throw(flat_unsupported(M)) )).

%! rae_flat_render(+D, +TaskText, +FoundJSON, -Out) is det.
%  FoundJSON: [[I, [V1, ...]], ...] from clingo's inst/2 atoms (atoms as
%  strings, integers as numbers); Out: the instances, as rae_instances.
rae_flat_render(D, TaskText, FoundJSON, Out) :- reply(flat_render_(D, TaskText, FoundJSON), Out).
flat_render_(D, TaskText, FoundJSON, _{task: TT, instances: Is}) :-
    parse_tasks(D, TaskText, [Task|_]),
    json_text_term(FoundJSON, F0),
    maplist(found_pair, F0, Found),
    flat_render(D, Task, Found, Insts),
    term_text(Task, TT),
    maplist(inst_json, Insts, Is).
found_pair([I, Vs0], I-Vs) :- maplist(found_value, Vs0, Vs).
found_value(V0, V) :- ( string(V0) -> atom_string(V, V0) ; V = V0 ).

%! rae_plan(+D, +TaskText, +OptionsText, -Out) is det.
rae_plan(D, TaskText, OptsText, Out) :- reply((plan_(D, TaskText, OptsText)), Out).
plan_(D, TaskText, OptsText, Dict) :-
    options_text(OptsText, Opts),
    parse_tasks(D, TaskText, Tasks),
    domain_initial_state(D, S0),
    plan_dict(D, S0, Tasks, Opts, Dict).

plan_dict(D, S0, Tasks, Opts, Dict) :-
    serpe_plan(D, S0, Tasks, Opts, result(Status, Plan, Trees, _, stats(N, B, Secs, MaxD))),
    status_text(Status, St),
    maplist(term_text, Plan, PlanT),
    exclude(rest_tree, Trees, OwnTrees),              % REAP's rest of the stack
    trees_out(OwnTrees, TreesJ),
    exclude(rest_task, Tasks, OwnTasks),
    maplist(term_text, OwnTasks, TasksT),
    Dict = _{status: St, tasks: TasksT, plan: PlanT, trees: TreesJ,
             stats: _{nodes: N, backtracks: B, seconds: Secs, depth: MaxD}}.

rest_tree(rest(_)).
rest_task(rest(_, _)).

%  trees_out(+Trees, -Json): an answer's refinement trees stay in the
%  engine until first read, in the global variable '$rae_trees_'Ticket
%  (nb_setval/2 copies without recursion in C; a tree 65,535 tasks deep,
%  Towers p16, is too deep for assertz/1 to compile). The answer carries
%  {"ticket": Ticket}, and rae_trees/2 gives their text once, dropping the
%  copy. A caller who wants only the plan does not pay for the text, a
%  fifth of a 10- to 100-block plan's call (GTPyhop's blocks).
%  rae_forget_trees/2 drops those never read.
trees_out([], []) :- !.
trees_out(Trees, _{ticket: G}) :-
    flag(rae_trees, G, G + 1),
    trees_key(G, K),
    nb_setval(K, Trees).

trees_key(G, K) :- atom_concat('$rae_trees_', G, K).

%! rae_trees(+Ticket, -Out) is det.
%  The trees of the answer that gave Ticket, {"trees": [...]}, as
%  rae_plan/4 gave them before (the flat form, tree_json/2).
rae_trees(G, Out) :- reply(trees_(G), Out).
trees_(G, _{trees: TreesJ}) :-
    (   integer(G), trees_key(G, K), nb_current(K, Trees)
    ->  nb_delete(K),
        maplist(tree_json, Trees, TreesJ)
    ;   throw(bad_input("no refinement trees with that ticket (already read or forgotten)"))
    ).

%! rae_forget_trees(+TicketsJSON, -Out) is det.
rae_forget_trees(TicketsJSON, Out) :- reply(forget_trees_(TicketsJSON), Out).
forget_trees_(TicketsJSON, _{forgotten: N}) :-
    json_text_term(TicketsJSON, Gs),
    count_solutions(( member(G, Gs), integer(G), trees_key(G, K),
                           nb_current(K, _), nb_delete(K) ), N).

%  options_text(+Text, -Opts): the options of a planning call, as the
%  bridge writes them (actor/domain.py, options_text): a list of Key(Value)
%  with the keys below; anything else is refused.
options_text(Text, Opts) :-
    (   catch(term_string(Opts, Text), _, fail), is_list(Opts), maplist(plan_option, Opts)
    ->  true
    ;   throw(bad_input("bad planning options"))
    ).

plan_option(O) :-
    compound(O), compound_name_arity(O, K, 1),
    memberchk(K, [strategy, depth_limit, node_limit, time_limit, horizon, outcomes,
                  prune, reach, classical, views, stack]),
    arg(1, O, V), ground(V).

status_text(solved, solved).
status_text(no_plan, no_plan).
status_text(limit(time), time_limit).
status_text(limit(nodes), node_limit).
status_text(limit(depth), depth_limit).
status_text(limit(memory), memory_limit).
status_text(horizon, horizon).

%  Trees cross the bridge flat, in preorder, so that a tree thousands of
%  levels deep needs no deep recursion in Python or JSON:
%    {"k":"m", "task":T, "method":M, "bindings":{..}, "n":NumberOfChildren}
%    {"k":"a", "action":A}    {"k":"r", "task":T}
%    {"k":"c", "branches":[NumberOfNodesInBranch1, ...]}  then the branches' nodes
%  tree_json(+Tree, -raw(Pieces)) makes that list as JSON text directly (no
%  dicts in between: a quarter less time on trees of 50,000 nodes).
tree_json(Tree, raw(['['|Pieces])) :-
    phrase(flat_json(Tree, ""), Pieces, [']']),
    retractall(text_json_(_, _, _)),
    retractall(node_json_(_, _, _, _)).

flat_json(node(T, inst(H, _, _, Bs), Kids), Sep) --> !,
    { length(Kids, N) },
    [Sep], node_json(T, H, Bs), [N, '}'],
    kids_json(Kids).
flat_json(action(A), Sep) --> !, [Sep, '{"k":"a","action":'], term_json(A), ['}'].
flat_json(reached(T), Sep) --> !, [Sep, '{"k":"r","task":'], term_json(T), ['}'].
flat_json(concurrent(Bs), Sep) --> !,
    { maplist(length, Bs, Ns) },
    [Sep, '{"k":"c","branches":'], json(Ns), ['}'],
    branches_json(Bs).

kids_json([]) --> [].
kids_json([K|Ks]) --> flat_json(K, ","), kids_json(Ks).
branches_json([]) --> [].
branches_json([B|Bs]) --> kids_json(B), branches_json(Bs).

%  node_json(T, H, Bs): a method node's text up to its number of children,
%  remembered for one answer when ground (a long plan refines the same
%  task by the same instance again and again: Towers' rotate and exchange).
node_json(T, H, Bs) --> { ground(T-H-Bs) }, !, { term_hash(T-H, K) },
    (   { node_json_(K, T1, H1, P), T1 == T, H1 == H } -> [P]
    ;   { phrase(node_json_pieces(T, H, Bs), Ps), atomic_list_concat(Ps, P),
          assertz(node_json_(K, T, H, P)) },
        [P]
    ).
node_json(T, H, Bs) --> node_json_pieces(T, H, Bs).

node_json_pieces(T, H, Bs) -->
    { msort(Bs, Sorted) },
    ['{"k":"m","task":'], term_json(T), [',"method":'], term_json(H),
    [',"bindings":{'], bindings_json(Sorted, ""), ['},"n":'].

bindings_json([], _) --> [].
bindings_json([K=V|Bs], Sep) --> [Sep], json_key(K), term_json(V), bindings_json(Bs, ",").

%  term_json(T): T's text (as ~q writes it) as one JSON string piece. An
%  atom's is remembered (the same few objects fill every binding of a large
%  tree), a ground compound term's for one answer (tasks and actions repeat;
%  forgotten by tree_json/2).
term_json(T) --> { atom(T) }, !,
    (   { atom_json_(T, P) } -> [P]
    ;   { json_piece(T, P), assertz(atom_json_(T, P)) }, [P]
    ).
term_json(T) --> { ground(T) }, !, { term_hash(T, H) },
    (   { text_json_(H, T1, P), T1 == T } -> [P]
    ;   { json_piece(T, P), assertz(text_json_(H, T, P)) }, [P]
    ).
term_json(T) --> { json_piece(T, P) }, [P].

json_piece(T, P) :-
    (   ground(T),                       % the common case, in one format/3:
        format(string(P0), "\"~q\"", [T]),  % a text with no quote or
        sub_string(P0, 1, _, 1, In),     % backslash inside needs no escapes
        \+ sub_string(In, _, _, _, "\""),
        \+ sub_string(In, _, _, _, "\\")
    ->  P = P0
    ;   term_text(T, S), phrase(json_string(S), Ps), atomic_list_concat(Ps, P)
    ).

:- dynamic atom_json_/2, text_json_/3, node_json_/4.

%  The inverse: a flat tree (nodes given by Python) to a tree term.
flat_tree(Flat, Tree) :-
    (   unflat(Tree, Flat, []) -> true ; throw(bad_input("not a refinement tree")) ).

unflat(Tree) --> [J], unflat_node(J, Tree).
unflat_node(J, Tree) -->
    (   { get_dict(k, J, K) } -> [] ; { throw(bad_input("not a refinement tree node")) } ),
    unflat_kind(K, J, Tree).
unflat_kind("a", J, action(A)) --> !, { parse_text(J.action, A) }.
unflat_kind("r", J, reached(T)) --> !, { parse_text(J.task, T) }.
unflat_kind("m", J, node(T, M, Kids)) --> !,
    { parse_text(J.task, T), parse_text(J.method, M), N = J.n },
    unflat_n(N, Kids).
unflat_kind("c", J, concurrent(Bs)) --> !, unflat_branches(J.branches, Bs).
unflat_n(0, []) --> !, [].
unflat_n(N, [K|Ks]) --> { N > 0, N1 is N - 1 }, unflat(K), unflat_n(N1, Ks).
unflat_branches([], []) --> [].
unflat_branches([N|Ns], [B|Bs]) --> unflat_n(N, B), unflat_branches(Ns, Bs).

parse_text(Text, T) :-
    catch(read_domain_term(Text, T, []), _, ( format(string(M), "cannot read ~w", [Text]), throw(bad_input(M)) )).

%! rae_instances(+D, +TaskText, -Out) is det.
rae_instances(D, TaskText, Out) :- reply((instances_(D, TaskText)), Out).
instances_(D, TaskText, _{task: TT, instances: Is}) :-
    parse_tasks(D, TaskText, [Task|_]),
    domain_initial_state(D, S0),
    instances(D, Task, S0, Cands),
    term_text(Task, TT),
    maplist(inst_json, Cands, Is).
inst_json(inst(H, _, _, Bs), _{method: HT, bindings: BD}) :-
    term_text(H, HT),
    findall(K-V, ( member(K=V0, Bs), term_text(V0, V) ), KVs),
    dict_pairs(BD, _, KVs).

%! rae_validate(+D, +TaskText, +PlanJSON, +TreesJSON, -Out) is det.
rae_validate(D, TaskText, PlanJSON, TreesJSON, Out) :-
    reply((validate_(D, TaskText, PlanJSON, TreesJSON)), Out).
validate_(D, TaskText, PlanJSON, TreesJSON, Dict) :-
    json_text_dict(TreesJSON, TreesJ),
    maplist(flat_tree, TreesJ, Trees),
    validate_trees(D, TaskText, PlanJSON, Trees, Dict).

validate_trees(D, TaskText, PlanJSON, Trees, _{valid: V, errors: Es}) :-
    parse_tasks(D, TaskText, Tasks),
    json_text_term(PlanJSON, PlanT),
    maplist(parse_text, PlanT, Plan),
    domain_initial_state(D, S0),
    validate_plan(D, S0, Tasks, Plan, Trees, Es),
    ( Es == [] -> V = true ; V = false ).

%! rae_validate_ticket(+D, +TaskText, +PlanJSON, +Ticket, -Out) is det.
%  rae_validate/5 on the refinement trees of an answer not read yet
%  (trees_out/2), as they wait in the engine: the same trees, without
%  their text crossing the bridge twice (Towers p14's: 1.1 s of a 2.5 s
%  validation).
rae_validate_ticket(D, TaskText, PlanJSON, G, Out) :-
    reply((validate_ticket_(D, TaskText, PlanJSON, G)), Out).
validate_ticket_(D, TaskText, PlanJSON, G, Dict) :-
    (   integer(G), trees_key(G, K), nb_current(K, Trees)
    ->  validate_trees(D, TaskText, PlanJSON, Trees, Dict)
    ;   throw(bad_input("no refinement trees with that ticket (already read or forgotten)"))
    ).

%! rae_describe(+D, -Out) is det.
%  A summary of a loaded domain, for `rae check`.
rae_describe(D, Out) :- reply((describe_(D)), Out).
describe_(D, _{types: NT, objects: NO, state_vars: NS, commands: NC, actions: NA,
               methods: NM, tasks: Ts, init: NI, problem_tasks: NPT, events: NE}) :-
    count_solutions(D:'$type'(_), NT0), NT is NT0 - 1,
    count_solutions(D:'$isa'(_, object), NO),
    count_solutions(D:'$sv'(_, _, _, _, _), NS),
    count_solutions(D:'$command'(_, _), NC),
    count_solutions(D:'$action'(_, _, _, _), NA),
    count_solutions(D:'$method'(_, _, _, _, _, _, _), NM),
    findall(S, ( D:'$method'(task, T, _, _, _, _, _), functor(T, N, A),
                 format(string(S), "~w/~w", [N, A]) ), Ts0),
    sort(Ts0, Ts),
    count_solutions(D:'$init'(_, _), NI),
    count_solutions(D:'$task'(_, _, _), NPT),
    count_solutions(D:'$event'(_, _), NE).

%  ------------------------------------------------------------ acting (Rae)

rae_actor_new(D, Out) :- reply(actor_new_(D), Out).
actor_new_(D, _{actor: A}) :- actor_new(D, A).

rae_actor_free(A, Out) :- reply(actor_free_(A), Out).
actor_free_(A, _{ok: true}) :- actor_free(A).

rae_actor_candidates(A, TaskText, TriedJSON, Out) :-
    reply(actor_candidates_(A, TaskText, TriedJSON), Out).
actor_candidates_(A, TaskText, TriedJSON, _{candidates: Hs}) :-
    parse_text(TaskText, Task),
    json_text_term(TriedJSON, TriedT), maplist(parse_text, TriedT, Tried),
    actor_candidates(A, Task, Tried, Heads),
    maplist(term_text, Heads, Hs).

rae_actor_push(A, Id, TaskText, HeadText, Out) :-
    reply(actor_push_(A, Id, TaskText, HeadText), Out).
actor_push_(A, Id, TaskText, HeadText, _{ok: Ok}) :-
    parse_text(TaskText, Task), parse_text(HeadText, Head),
    ( actor_push(A, Id, Task, Head) -> Ok = true ; Ok = false ).

rae_actor_push_command(A, Id, TaskText, Out) :-
    reply(actor_push_command_(A, Id, TaskText), Out).
actor_push_command_(A, Id, TaskText, _{ok: Ok}) :-
    parse_text(TaskText, Task),
    ( actor_push_command(A, Id, Task) -> Ok = true ; Ok = false ).

rae_actor_push_branch(A, Id, Parent, K, Out) :- reply(actor_push_branch_(A, Id, Parent, K), Out).
actor_push_branch_(A, Id, Parent, K, _{ok: true}) :- actor_push_branch(A, Id, Parent, K).

rae_actor_step(A, Id, GoalsJSON, ObsJSON, Out) :- reply(actor_step_(A, Id, GoalsJSON, ObsJSON), Out).
actor_step_(A, Id, GoalsJSON, ObsJSON, Dict) :-
    actor_observe_(A, ObsJSON, _),
    json_text_term(GoalsJSON, GoalsT),
    findall(G-T, ( member(json(KVs), GoalsT), memberchk(id=G, KVs), memberchk(goal=GT, KVs),
                   parse_text(GT, T) ), Goals),
    actor_step(A, Id, Goals, Result),
    step_dict(Result, Dict).

step_dict(goal_reached(G), _{kind: goal_reached, element: G}) :- !.
step_dict(done, _{kind: done}) :- !.
step_dict(fail, _{kind: fail}) :- !.
step_dict(assign(SV, V), _{kind: assign, var: SVT, value: VT}) :- !, term_text(SV, SVT), term_text(V, VT).
step_dict(command(C), _{kind: command, command: CT}) :- !, term_text(C, CT).
step_dict(task(T), _{kind: task, task: TT}) :- !, term_text(T, TT).
step_dict(achieve(G), _{kind: goal, task: TT, goal: GT}) :- !,
    term_text(achieve(G), TT), term_text(G, GT).
step_dict(concurrent(N), _{kind: concurrent, branches: N}) :- !.
step_dict(acquire(R), _{kind: acquire, resource: RT}) :- !, term_text(R, RT).
step_dict(release(R), _{kind: release, resource: RT}) :- !, term_text(R, RT).

rae_actor_holds(A, TestText, Out) :- reply(actor_holds_(A, TestText), Out).
actor_holds_(A, TestText, _{holds: H}) :-
    parse_text(TestText, T), ( actor_holds(A, T) -> H = true ; H = false ).

rae_actor_observe(A, PairsJSON, Out) :- reply(actor_observe_(A, PairsJSON), Out).
actor_observe_(A, PairsJSON, _{ok: true}) :-
    json_text_term(PairsJSON, PT),
    findall(SV-V, ( member([SVT, VT], PT), parse_text(SVT, SV), parse_text(VT, V) ), Pairs),
    actor_observe(A, Pairs).

rae_actor_hold(A, RText, Owner, Out) :- reply(actor_hold_(A, RText, Owner), Out).
actor_hold_(A, RText, Owner, _{ok: true}) :- parse_text(RText, R), actor_hold(A, R, Owner).

rae_actor_drop(A, Id, Out) :- reply(actor_drop_(A, Id), Out).
actor_drop_(A, Id, _{ok: true}) :- actor_drop(A, Id).

rae_actor_inputs(A, Out) :- reply(actor_inputs_(A), Out).
actor_inputs_(A, _{inputs: Is}) :-
    actor_inputs(A, Inputs),
    findall(I,
            ( member(input(K, T, Tm, P), Inputs),
              ( K == event -> term_text(event(T), TT) ; term_text(T, TT) ),
              input_dict(K, T, TT, Tm, P, I) ), Is).

%  An input as Rae reads it: kind task, goal (with the goal's text) or event.
input_dict(K, T, TT, Tm, P, I) :-
    (   K == goal -> T = achieve(G), term_text(G, GT) ; GT = null ),
    I = _{kind: K, term: TT, time: Tm, priority: P, goal: GT}.

%! rae_actor_classify(+A, +TaskText, -Out) is det.
%  The kind of a task pushed into Rae's input stream (and its goal).
rae_actor_classify(A, TaskText, Out) :- reply(actor_classify_(A, TaskText), Out).
actor_classify_(A, TaskText, I) :-
    parse_text(TaskText, T),
    (   callable(T) -> true ; throw(bad_input("not a task")) ),
    task_kind(T, K),
    term_text(T, TT),
    input_dict(K, T, TT, 0, 0, I0),
    (   rae:domain_of(A, D), top_command(D, T) -> C = true ; C = false ),
    I = I0.put(command, C).

rae_actor_state(A, Which, Out) :- reply(actor_state_(A, Which), Out).
actor_state_(A, Which, _{state: Ps}) :-
    state_pairs(db(A, Which), Pairs),
    findall([SVT, VT], ( member(SV-V, Pairs), term_text(SV, SVT), term_text(V, VT) ), Ps).

%! rae_actor_mark(+A, -Out) is det.
%! rae_actor_unchanged(+A, -Out) is det.
rae_actor_mark(A, Out) :- reply(actor_mark_(A), Out).
actor_mark_(A, _{ok: true}) :- actor_mark(A).
rae_actor_unchanged(A, Out) :- reply(actor_unchanged_(A), Out).
actor_unchanged_(A, _{unchanged: U}) :- ( actor_unchanged(A) -> U = true ; U = false ).

%! rae_actor_fork(+A, +JSON, -Out) is det.
%  JSON: {"ids": [...], "draws": [...]}; a rollout session (actor_fork/4).
rae_actor_fork(A, JSON, Out) :- reply(actor_fork_(A, JSON), Out).
actor_fork_(A, JSON, _{actor: B}) :-
    json_text_dict(JSON, O),
    actor_fork(A, O.ids, O.draws, B).

%! rae_sim_world_choices(+A, -Out) is det.
%  How many state variables the simulated world draws (world_choice/2).
rae_sim_world_choices(A, Out) :- reply(sim_world_choices_(A), Out).
sim_world_choices_(A, _{count: N, all: All}) :-
    world_choices(A, Cs), length(Cs, N),
    rae:domain_of(A, D),
    (   current_predicate(D:world_choice/2) -> count_solutions(D:world_choice(_, _), All)
    ;   All = 0
    ).

%! rae_sim_world_choose(+A, +K, +U, -Out) is det.
rae_sim_world_choose(A, K, U, Out) :- reply(sim_world_choose_(A, K, U), Out).
sim_world_choose_(A, K, U, _{ok: true}) :- world_choose(A, K, U).

pairs_json(Pairs, Js) :-
    findall([SVT, VT], ( member(SV-V, Pairs), term_text(SV, SVT), term_text(V, VT) ), Js).

rae_sim_start(A, CmdText, U, Out) :- reply(sim_start_(A, CmdText, U), Out).
sim_start_(A, CmdText, U, _{ticks: T, outcome: O}) :-
    parse_text(CmdText, Cmd),
    sim_start(A, Cmd, U, start(T, Outcome)),
    ( Outcome == ok -> O = ok ; Outcome = failure(Why), O = Why ).

rae_sim_finish(A, CmdText, Out) :- reply(sim_finish_(A, CmdText), Out).
sim_finish_(A, CmdText, _{observations: Js}) :-
    parse_text(CmdText, Cmd), sim_finish(A, Cmd, Obs), pairs_json(Obs, Js).

rae_sim_fail(A, CmdText, Out) :- reply(sim_fail_(A, CmdText), Out).
sim_fail_(A, CmdText, _{observations: Js}) :-
    parse_text(CmdText, Cmd), sim_fail(A, Cmd, Obs), pairs_json(Obs, Js).

rae_sim_exogenous_times(A, Out) :- reply(sim_exogenous_times_(A), Out).
sim_exogenous_times_(A, _{times: Ts}) :-
    rae:domain_of(A, D),
    (   current_predicate(D:exogenous/3)
    ->  findall(T, D:exogenous(T, _, _), Ts0), sort(Ts0, Ts)
    ;   Ts = []
    ).

rae_sim_exogenous(A, Time, Out) :- reply(sim_exogenous_(A, Time), Out).
sim_exogenous_(A, Time, _{observations: Js}) :-
    sim_exogenous(A, Time, Obs), pairs_json(Obs, Js).

%! rae_actor_plan(+A, +TaskText, +OptionsText, -Out) is det.
%  SeRPE for a task from the actor's current ξ (the planning half of acting
%  with planning): the same answer as rae_plan/4, from another state.
rae_actor_plan(A, TaskText, OptsText, Out) :- reply(actor_plan_(A, TaskText, OptsText), Out).
actor_plan_(A, TaskText, OptsText, Dict) :-
    rae:domain_of(A, D),
    options_text(OptsText, Opts),
    parse_tasks(D, TaskText, Tasks),
    actor_snapshot(A, S0),
    plan_dict(D, S0, Tasks, Opts, Dict).

%! rae_actor_plan_with(+A, +TaskText, +MethodText, +OptionsText, -Out) is det.
%  SeRPE from ξ for a task refined first by the given method instance.
rae_actor_plan_with(A, TaskText, MethodText, OptsText, Out) :-
    reply(actor_plan_with_(A, TaskText, MethodText, OptsText), Out).
%  With "stack": [Id, ...] in the options (the enclosing elements of the
%  refinement stack, innermost first), the plan must also finish what each
%  of them still has to run: a candidate that does its own task but leaves
%  the rest of the stack unable to finish is not chosen.
actor_plan_with_(A, TaskText, MethodText, OptsText, Dict) :-
    rae:domain_of(A, D),
    options_text(OptsText, Opts),
    parse_text(TaskText, Task), parse_text(MethodText, Head),
    option(stack(Ids), Opts, []),
    findall(rest(Code, T), ( member(Id, Ids), A:'$code'(Id, Code), A:'$task_of'(Id, T) ), Rests),
    actor_snapshot(A, S0),
    plan_dict(D, S0, [with_method(Task, Head)|Rests], Opts, Dict).

%! rae_actor_simulate(+A, +PlanJSON, -Out) is det.
rae_actor_simulate(A, PlanJSON, Out) :- reply(actor_simulate_(A, PlanJSON), Out).
actor_simulate_(A, PlanJSON, Dict) :-
    json_text_term(PlanJSON, PlanT), maplist(parse_text, PlanT, Plan),
    actor_simulate(A, Plan, R),
    (   R == ok -> Dict = _{ok: true}
    ;   R = fails_at(K, Act), term_text(Act, AT), Dict = _{ok: false, step: K, action: AT}
    ).
