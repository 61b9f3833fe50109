:- module(flat,
          [ flat_instances/4,          % +D, +Task, +S0, -Program
            flat_render/4,             % +D, +Task, +Found, -Instances
            flat_classical/4           % +D, +Goal, +S0, -Program
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(state).
:- use_module(refine).

/** <module> Instances(M, τ, s) as flat ASP rules

The control-graph grounder (ground.pl) asks the logic engine every question
on partial states, which is exact for any test but grows with the number of
value combinations a precondition reads: on large object sets it refuses.
This module compiles the method preconditions of one task into rules of
their own instead, one per method, over the facts of the state:

    val(SV, V).          an entry of the state (defaults come from dflt/2)
    isa(O, T).           the objects of each type
    rel(N, Args).        the tuples of each rigid relation the tests use

    inst(I, (X1, ..., Xk)) :- Body.   method I (in method order) applies
                                      with its free parameters X1..Xk

Names and constants are ASP strings, numbers integers, terms tuples
("name", (args...)). clingo's grounder joins the literals of a body in the
order it finds best, so a precondition written as type generators first
(`isa(B, block), isa(C, block), on(B, C) = t`) costs what its join costs,
not the product of the types' sizes, which left-to-right evaluation pays.

The fragment: conjunctions, `some/2`, `\+`, `;`, `forall/2`, (in)equality
and comparisons of integers, `isa/2`, state-variable tests and boolean
state variables, derived predicates whose bodies are in the fragment, rigid
relations given by facts. Anything else (if-then-else, builtins, lifted
domains, floats) throws flat_unsupported(What): the caller then uses the
control graph. The answer is the same set of instances as the Prolog
engine's; they come back in method order, and within a method in the
standard order of their bindings.
*/

%! flat_instances(+D, +Task, +S0, -Program) is det.
%  Program = program(Text, NMethods): the facts and rules as ASP text.
flat_instances(D, Task, S0, program(Text, NM)) :-
    flat_start(D),
    task_key(Task, Kind, Target),
    count_solutions(D:'$method_src'(Kind, _, _, _, _), NM),
    findall(R, method_rules(D, Kind, Target, R), RulesL), append(RulesL, Rules),
    used_names(SVs, Rels, Ders),
    derived_rules(D, Ders, DRules, Rels, Rels1, SVs, SVs1),
    state_facts(D, S0, SVs1, SFacts),
    rel_facts(D, Rels1, RFacts),
    isa_facts(D, IFacts),
    append([SFacts, RFacts, IFacts, DRules, Rules], All),
    atomic_list_concat(All, '\n', Text0),
    atom_string(Text0, Text).

%  flat_start(+D): a program begins: no auxiliary atom, no name used, no
%  time (a lifted domain has none).
flat_start(D) :-
    (   D:'$lifted' -> throw(flat_unsupported('a lifted domain (parameters(lifted))')) ; true ),
    nb_setval(flat_aux, 0),
    b_setval(flat_time, none),
    forall(recorded(flat_used, _, Ref), erase(Ref)).

%  isa_facts(+D, -Facts): the objects of each type.
isa_facts(D, Facts) :-
    findall(F, ( D:'$isa'(O, T), asp_const(O, O1), asp_const(T, T1),
                 format(string(F), "isa(~w,~w).", [O1, T1]) ), Facts).

%! flat_classical(+D, +Goal, +S0, -Program) is det.
%  The classical fallback as flat rules: a plan of ground actions after
%  which test Goal holds, from S0, one action a step, to a horizon grown
%  by multi-shot solving (the parts base, step(t) and check(t), as the
%  control graph's encoding has). Program = program(Text, Actions): the
%  ASP text, whole, and the ground actions, the I-th numbered I (clingo
%  shows occ(I, T): action I at step T). Once the goal holds no action
%  is taken, so a plan may end before the horizon. Each action schema's
%  precondition becomes one rule for poss(I, t) over the state at t-1
%  (value(SV, V, t-1), the derived predicates and the tests' auxiliary
%  atoms with their time), each assignment of its effects one rule for
%  set(SV, V, t) (`if` and `forall` effects add their conditions); the
%  state carries over where nothing is set. Commands with more than one
%  action model (γ takes the first whose precondition holds), costs that
%  are not integers once the parameters are bound, a conditional effect
%  after an assignment, and whatever body/4 does not cover throw
%  flat_unsupported/1: the caller then plans with the control graph.
flat_classical(D, Goal, S0, program(Text, Acts)) :-
    flat_start(D),
    ground_actions(D, Acts),
    findall(F, ( nth1(I, Acts, A), ground_action_tuple(A, AT),
                 action_cost(D, A, C), term_asp(AT, ATT),
                 format(string(F), "cand(~w,~w). cost(~w,~w).", [I, ATT, I, C]) ), CFacts),
    b_setval(flat_time, '(t-1)'),
    findall(R, action_rules(D, R), ARs), append(ARs, ActionRules),
    goal_rules(D, Goal, t, GoalT),
    goal_rules(D, Goal, 0, Goal0),            % (and the time for what follows)
    used_names(_, _, Ders),
    derived_rules(D, Ders, DRules0, [], _, [], _),
    b_setval(flat_time, t),
    derived_rules(D, Ders, DRulesT, [], _, [], _),
    b_setval(flat_time, none),
    used_names(SVs, Rels, _),
    state_facts(D, S0, SVs, SFacts),
    rel_facts(D, Rels, RFacts),
    isa_facts(D, IFacts),
    Base = ["#program base.", "value(S,V,0) :- value(S,V)."],
    Step = ["#program step(t).",
            "{ occ(I,t) : poss(I,t) } = 1 :- not goal(t-1).",  % none once the goal holds
            "changed(S,t) :- set(S,_,t).",
            "value(S,V,t) :- set(S,V,t).",
            "value(S,V,t) :- value(S,V,t-1), not changed(S,t).",
            ":- set(S,V1,t), set(S,V2,t), V1 != V2.",
            "#minimize { C,t : occ(I,t), cost(I,C) }."],
    Check = ["#program check(t).", "#external query(t).", ":- query(t), not goal(t).",
             "#show occ/2."],
    append([Base, SFacts, RFacts, IFacts, CFacts, DRules0, Goal0,
            Step, DRulesT, ActionRules, GoalT, Check], All),
    atomic_list_concat(All, '\n', Text0),
    atom_string(Text0, Text).

%  A ground action as an ASP tuple: its name, then its arguments.
ground_action_tuple(A, tuple([N1|Vs])) :-
    (   compound(A) -> compound_name_arguments(A, N, Args) ; N = A, Args = [] ),
    asp_const(N, N1),
    maplist(action_arg, Args, Vs).

action_arg(X, X) :- var(X), !.
action_arg(X, C) :- atomic(X), !, asp_const(X, C).
action_arg(X, _) :- throw(flat_unsupported(X)).

%  The cost of ground action A, an integer (the first model that applies
%  gives it, as gamma/5 does; a cost that reads the state is not covered).
action_cost(D, A, C) :-
    (   D:'$action_src'(A, _, _, C0), integer(C0) -> C = C0
    ;   throw(flat_unsupported(cost(A)))
    ).

%  The rules of one action schema: its precondition, then its effects.
action_rules(D, Rules) :-
    D:'$action_src'(H0, P0, E0, _),
    copy_term(H0-P0-E0, H-P-E),
    (   functor(H, N, A), D:'$one_model'(N, A) -> true
    ;   throw(flat_unsupported(models(H)))   % (γ takes the first that applies)
    ),
    ground_action_tuple(H, HT),
    body(P, D, PLits, PAux),
    Cand = cand(I, HT),
    rule_text(poss(I), [Cand|PLits], PR),
    % the effects see the parameters the precondition binds (pass(R, D)
    % goes to the room between_rooms/3 gives): its literals, which hold
    % when the action is taken, are in every effect's rule too
    effect_rules(E, D, [occ(I), Cand|PLits], ERs),
    append([PAux, [PR], ERs], Rules).

%  effect_rules(+Effects, +D, +Cond, -Rules): an assignment's rule holds
%  only if no later assignment of the list sets the same state variable
%  (the last one wins, as the assignments are made in order).
effect_rules(Es, D, Cond, Rules) :-
    (   is_list(Es) -> true ; throw(flat_unsupported(Es)) ),
    effect_list(Es, D, Cond, Rules, []).

effect_list([], _, _, Rs, Rs).
effect_list([E|Es], D, Cond, Rs0, Rs) :-
    effect_rule(E, Es, D, Cond, Rs0, Rs1),
    effect_list(Es, D, Cond, Rs1, Rs).

effect_rule(X := E, Later, D, Cond, [R|Rs], Rs) :- !,
    sv_term(X, D, LX, SV), expr(E, D, LE, V),
    later_targets(Later, D, SV, LL),
    append([Cond, LX, LE, LL], L),
    rule_text(set(SV, V), L, R).
effect_rule(if(C, Es), _, D, Cond, Rs0, Rs) :- !,
    body(C, D, LC, Aux),
    append(Cond, LC, Cond1),
    effect_rules(Es, D, Cond1, ERs),
    append(Aux, Rs1, Rs0),            % (append/2 with Rs unbound would
    append(ERs, Rs, Rs1).             % enumerate its length on backtracking)
effect_rule(forall(C, Es), Later, D, Cond, Rs0, Rs) :- !,
    effect_rule(if(C, Es), Later, D, Cond, Rs0, Rs).
effect_rule(E, _, _, _, _, _) :- throw(flat_unsupported(E)).

%  later_targets(+Later, +D, +SV, -Lits): SV differs from the state
%  variable each later assignment sets (one that cannot be the same, by
%  its name or arity, needs no literal).
later_targets([], _, _, []).
later_targets([Y := _|Es], D, SV, L) :- !,
    sv_term(Y, D, LY, SVY),
    (   SV = tuple([N|As]), SVY = tuple([NY|AsY]), N == NY, same_length(As, AsY)
    ->  append(LY, [cmp('!=', SV, SVY)|L1], L)
    ;   L = L1
    ),
    later_targets(Es, D, SV, L1).
later_targets([E|Es], D, SV, L) :-
    (   E = if(_, Inner) -> true ; E = forall(_, Inner) ),
    !,
    (   is_list(Inner), \+ ( member(Y := _, Inner), same_name(Y, SV) ),
        \+ ( member(X, Inner), X \= (_ := _) )
    ->  later_targets(Es, D, SV, L)           % sets other state variables
    ;   throw(flat_unsupported(later(E)))
    ).
later_targets([E|_], _, _, _) :- throw(flat_unsupported(later(E))).

%  same_name(+X, +SV): state variable term X may be SV (an ASP tuple): the
%  same name and arity.
same_name(X, tuple([N|As])) :-
    (   compound(X) -> compound_name_arity(X, XN, XA) ; atom(X), XN = X, XA = 0 ),
    asp_const(XN, N), length(As, XA).

goal_rules(D, Goal, K, Rules) :-
    b_setval(flat_time, K),
    copy_term(Goal, G),
    body(G, D, L, Aux),
    rule_text(goal_at(K), L, R),
    append(Aux, [R], Rules).

at_time(K) :- nb_current(flat_time, K), K \== none.

%  method_rules(+D, +Kind, +Target, -Rules): the rule of the I-th method
%  of the task (none if its task does not unify with Target).
method_rules(D, Kind, Target, Rules) :-
    findall(m(T0, H0, P0, Ty0), D:'$method_src'(Kind, T0, H0, P0, Ty0), Ms),
    nth1(I, Ms, m(T, H, P, Types)),
    copy_term(m(T, H, P, Types), m(T1, H1, P1, Types1)),
    T1 = Target,
    term_variables(H1, Free),
    body(P1, D, Lits, Aux),
    bound_by(Lits, Bound),
    type_lits(Types1, Bound, TypeLits),
    append(Lits, TypeLits, AllLits),
    rule_text(inst(I, tuple(Free)), AllLits, R),
    append(Aux, [R], Rules).

%  type_lits(+VarTypes, +Bound, -Lits): isa/2 literals for the parameters
%  the body leaves unbound (bind_params/3: enumerated over their types).
type_lits([], _, []).
type_lits([V-Ty|VTs], Bound, Lits) :-
    (   var(V), \+ ( member(B, Bound), B == V )
    ->  asp_const(Ty, Ty1), Lits = [isa(V, Ty1)|Lits1]
    ;   Lits = Lits1
    ),
    type_lits(VTs, Bound, Lits1).

%  body(+Test, +D, -Lits, -AuxRules): Lits is a conjunction of ASP body
%  literals (terms printed by lit_text/2) true exactly when Test holds.
body(T, _, _, _) :- var(T), !, throw(flat_unsupported('a variable as a test')).
body('$ct'(_, _), _, _, _) :- !, throw(flat_unsupported('a compiled test')).
body([], _, [], []) :- !.
body(true, _, [], []) :- !.
body([X|Xs], D, L, A) :- !, body(X, D, L1, A1), body(Xs, D, L2, A2),
    append(L1, L2, L), append(A1, A2, A).
body((X, Y), D, L, A) :- !, body([X, Y], D, L, A).
body(some(_, T), D, L, A) :- !, body(T, D, L, A).
body(false, _, [fail], []) :- !.
body(fail, _, [fail], []) :- !.
body(\+ T, D, [not(Aux)], A) :- !, aux_rule(T, D, Aux, A).
body(not(T), D, L, A) :- !, body(\+ T, D, L, A).
body((X ; Y), D, [Aux], A) :- !,
    term_variables(X-Y, Vs), aux_head(Vs, Aux),
    body(X, D, LX, AX), body(Y, D, LY, AY),
    rule_text(Aux, LX, RX), rule_text(Aux, LY, RY),
    append([AX, AY, [RX, RY]], A).
body(forall(C, T), D, L, A) :- !, body(\+ (C, \+ T), D, L, A).
body((_ -> _), _, _, _) :- !, throw(flat_unsupported('if-then-else in a test')).
body(isa(X, T), D, L, []) :- !,
    expr(X, D, LX, VX), asp_const(T, T1), append(LX, [isa(VX, T1)], L).
body(X = Y, D, L, []) :- !, compare_lits(=, X, Y, D, L).
body(X \= Y, D, L, []) :- !, compare_lits('!=', X, Y, D, L).
body(T, D, L, []) :-
    compound(T), compound_name_arguments(T, Op, [X, Y]), asp_op(Op, AOp), !,
    compare_lits(AOp, X, Y, D, L).
body(T, D, L, []) :-
    state_var_term(D, T), !,
    sv_term(T, D, LT, SV), append(LT, [value(SV, '"t"')], L).
body(T, D, L, []) :-
    callable(T), functor(T, N, A), functor(H, N, A), D:'$derived'(H, _), !,
    args_lits(T, D, LA, Args), append(LA, [der(N, Args)], L).
body(T, D, L, []) :-
    callable(T), functor(T, N, A), functor(H, N, A),
    predicate_property(D:H, number_of_clauses(_)), \+ predicate_property(D:H, imported_from(_)), !,
    args_lits(T, D, LA, Args), append(LA, [rel(N, Args)], L).
body(T, _, _, _) :- throw(flat_unsupported(T)).

asp_op(<, <). asp_op(>, >). asp_op(=<, <=). asp_op(>=, >=). asp_op(=:=, =). asp_op(=\=, '!=').

compare_lits(Op, X, Y, D, L) :-
    expr(X, D, LX, VX), expr(Y, D, LY, VY),
    append([LX, LY, [cmp(Op, VX, VY)]], L).

aux_rule(T, D, Aux, Rules) :-
    term_variables(T, Vs), aux_head(Vs, Aux),
    body(T, D, L, A), rule_text(Aux, L, R), append(A, [R], Rules).

aux_head(Vs, aux(K, tuple(Vs))) :-
    nb_getval(flat_aux, K0), K is K0 + 1, nb_setval(flat_aux, K).

%  expr(+E, +D, -Lits, -V): after Lits, V is the value of E.
expr(X, _, [], X) :- var(X), !.
expr(X, _, [], X) :- integer(X), !.
expr(X, _, _, _) :- number(X), !, throw(flat_unsupported(X)).
expr(X, D, L, V) :- atom(X), D:'$sv'(X, 0, _, _, _), !,
    asp_const(X, N), L = [value(tuple([N]), V)].
expr(X, _, [], C) :- atomic(X), !, asp_const(X, C).
expr(X, D, L, V) :- state_var_term(D, X), !,
    sv_term(X, D, LT, SV), append(LT, [value(SV, V)], L).
expr(X, D, L, V) :-
    compound(X), compound_name_arguments(X, N, [A, B]), memberchk(N, [+, -, *, //, mod]), !,
    expr(A, D, LA, VA), expr(B, D, LB, VB),
    ( N == (//) -> N1 = (/) ; N == mod -> N1 = '\\' ; N1 = N ),
    append(LA, LB, L), V = arith(N1, VA, VB).
expr(X, D, L, T) :-                    % a constructed term: a tuple
    compound(X), args_lits(X, D, L, T0), compound_name_arity(X, N, _),
    asp_const(N, N1), T0 = tuple(As), T = tuple([N1|As]).

sv_term(T, D, L, tuple([N1|Vs])) :-
    compound(T), compound_name_arguments(T, N, Args), asp_const(N, N1),
    args_values(Args, D, L, Vs).
sv_term(T, _, [], tuple([N1])) :- atom(T), asp_const(T, N1).

args_lits(T, D, L, tuple(Vs)) :-
    (   compound(T) -> compound_name_arguments(T, _, Args) ; Args = [] ),
    args_values(Args, D, L, Vs).

args_values([], _, [], []).
args_values([X|Xs], D, L, [V|Vs]) :-
    expr(X, D, L1, V), args_values(Xs, D, L2, Vs), append(L1, L2, L).

%  bound_by(+Lits, -Vars): the variables a positive literal binds.
bound_by(Lits, Vars) :-
    include(binding_lit, Lits, Pos),
    term_variables(Pos, Vars).

binding_lit(L) :- L \= not(_), L \= fail, ( L = cmp(Op, _, _) -> Op == (=) ; true ).

%  The derived predicates the rules use, with those their bodies use.
derived_rules(D, Ders0, Rules, Rels0, Rels, SVs0, SVs) :-
    derived_closure(D, Ders0, [], Ders),
    findall(R, ( member(N/A, Ders), functor(H, N, A), D:'$derived'(H, B),
                 copy_term(H-B, H1-B1),
                 args_lits(H1, D, LH, Args),
                 body(B1, D, LB, Aux), append(LH, LB, L),
                 rule_text(der(N, Args), L, R0), append(Aux, [R0], R) ), RL),
    append(RL, Rules),
    used_names(SVs1, Rels1, _),
    union(Rels0, Rels1, Rels), union(SVs0, SVs1, SVs).

derived_closure(_, [], Seen, Seen).
derived_closure(D, [N/A|Ns], Seen, All) :-
    (   memberchk(N/A, Seen)
    ->  derived_closure(D, Ns, Seen, All)
    ;   functor(H, N, A),
        findall(B, D:'$derived'(H, B), Bs),
        findall(M/K, ( member(B, Bs), sub_term(S, B), callable(S), functor(S, M, K),
                       functor(H2, M, K), D:'$derived'(H2, _) ), New),
        append(Ns, New, Ns1),
        derived_closure(D, Ns1, [N/A|Seen], All)
    ).

%  used_names(-SVs, -Rels, -Ders): what the rules made so far refer to
%  (recorded while they are made, see rule_text/3).
used_names(SVs, Rels, Ders) :-
    findall(X, recorded(flat_used, sv(X)), SVs0), sort(SVs0, SVs),
    findall(X, recorded(flat_used, rel(X)), R0), sort(R0, Rels),
    findall(X, recorded(flat_used, der(X)), D0), sort(D0, Ders).

%  The state's entries of the state variables the tests read, and their
%  defaults (dflt(SV, V) for every ground instance without an entry).
state_facts(D, S0, SVNames, Facts) :-
    findall(F, ( member(N/A, SVNames), functor(SV, N, A),
                 state_entry(S0, SV, V),
                 sv_term(SV, D, [], T), value_const(V, VC), term_asp(T, T1),
                 format(string(F), "val(~w,~w).", [T1, VC]) ), F1),
    findall(F, ( member(N/A, SVNames), D:'$sv'(N, A, _, _, default(Def)),
                 value_const(Def, DC),
                 asp_const(N, NC),
                 format(string(F), "dflt(S,~w) :- svdom(~w,S), not has_val(S).", [DC, NC]) ), F2),
    findall(F, ( member(N/A, SVNames), D:'$sv'(N, A, ATs, _, default(_)),
                 length(Vs, A), SV0 =.. [N|Vs], sv_term(SV0, D, [], T),
                 maplist([V, Ty, L]>>(L = isa(V, TyC), asp_const(Ty, TyC)), Vs, ATs, Ls),
                 rule_text(svdom(N, T), Ls, F) ), F3),
    F4 = ["has_val(S) :- val(S,_).", "value(S,V) :- val(S,V).", "value(S,V) :- dflt(S,V)."],
    append([F1, F2, F3, F4], Facts).

state_entry(S0, SV, V) :-
    (   S0 = state(T, _) -> gen_assoc(SV, T, V) ; state_pairs(S0, Ps), member(SV-V, Ps) ).

value_const(V, C) :- ( integer(V) -> C = V ; atomic(V) -> asp_const(V, C)
                     ; throw(flat_unsupported(V)) ).

%  The tuples of the rigid relations the tests use (relations given by
%  facts or by rules that list their solutions with unbound arguments).
rel_facts(D, Rels, Facts) :-
    findall(F, ( member(N/A, Rels), functor(H, N, A),
                 catch(call_with_inference_limit(findall(H, D:H, Hs), 10000000, R), _,
                       throw(flat_unsupported(N/A))),
                 ( R == inference_limit_exceeded -> throw(flat_unsupported(N/A)) ; true ),
                 member(H, Hs),
                 ( ground(H) -> true ; throw(flat_unsupported(N/A)) ),
                 args_lits(H, D, [], Args), asp_const(N, NC),
                 term_asp(Args, AT),
                 format(string(F), "rel(~w,~w).", [NC, AT]) ), Facts).

%  Rule and literal texts. Variables print as X1, X2, ...
rule_text(Head, Lits, Text) :-
    copy_term(Head-Lits, H-Ls),
    note_used(Ls),
    term_variables(H-Ls, Vs), name_vars(Vs, 1),
    term_asp(H, HT),
    (   Ls == []
    ->  format(string(Text), "~w.", [HT])
    ;   maplist(lit_text, Ls, LTs), atomic_list_concat(LTs, ', ', B),
        format(string(Text), "~w :- ~w.", [HT, B])
    ).

note_used(Ls) :-
    forall(( member(L, Ls), sub_term(S, L), nonvar(S) ),
           (   S = value(tuple([N|As]), _), string_name(N, Nm)
           ->  length(As, A), recordz(flat_used, sv(Nm/A))
           ;   S = rel(N, tuple(As)) -> length(As, A), recordz(flat_used, rel(N/A))
           ;   S = der(N, tuple(As)) -> length(As, A), recordz(flat_used, der(N/A))
           ;   true
           )).

string_name(S, N) :- string(S), !, sub_string(S, 1, _, 1, N0), atom_string(N, N0).
string_name(S, N) :- atom(S), sub_atom(S, 0, 1, _, '"'), sub_atom(S, 1, _, 1, N).

name_vars([], _).
name_vars(['$VAR'(N)|Vs], K) :- format(atom(N), 'X~w', [K]), K1 is K + 1, name_vars(Vs, K1).

lit_text(not(L), T) :- !, term_asp(L, LT), format(string(T), "not ~w", [LT]).
lit_text(cmp(Op, X, Y), T) :- !, term_asp(X, XT), term_asp(Y, YT), format(string(T), "~w~w~w", [XT, Op, YT]).
lit_text(fail, "#false") :- !.
lit_text(L, T) :- term_asp(L, T).

term_asp('$VAR'(N), N) :- !.
term_asp(X, X) :- number(X), !.
term_asp(X, X) :- atom(X), !.
term_asp(X, X) :- string(X), !.
term_asp(tuple([X]), T) :- !, term_asp(X, XT), format(atom(T), "(~w,)", [XT]).
term_asp(tuple(Xs), T) :- !, maplist(term_asp, Xs, Ts), atomic_list_concat(Ts, ',', B),
    format(atom(T), "(~w)", [B]).
term_asp(arith(Op, X, Y), T) :- !, term_asp(X, XT), term_asp(Y, YT), format(atom(T), "(~w~w~w)", [XT, Op, YT]).
term_asp(value(S, V), T) :- !, term_asp(S, ST), term_asp(V, VT),
    (   at_time(K) -> format(atom(T), "value(~w,~w,~w)", [ST, VT, K])
    ;   format(atom(T), "value(~w,~w)", [ST, VT])
    ).
term_asp(isa(X, Ty), T) :- !, term_asp(X, XT), format(atom(T), "isa(~w,~w)", [XT, Ty]).
term_asp(rel(N, A), T) :- !, asp_const(N, NC), term_asp(A, AT), format(atom(T), "rel(~w,~w)", [NC, AT]).
term_asp(der(N, A), T) :- !, asp_const(N, NC), term_asp(A, AT),
    (   at_time(K) -> format(atom(T), "der(~w,~w,~w)", [NC, AT, K])
    ;   format(atom(T), "der(~w,~w)", [NC, AT])
    ).
term_asp(inst(I, A), T) :- !, term_asp(A, AT), format(atom(T), "inst(~w,~w)", [I, AT]).
term_asp(aux(K, A), T) :- !, term_asp(A, AT),
    (   at_time(Tm) -> format(atom(T), "aux~w(~w,~w)", [K, AT, Tm])
    ;   format(atom(T), "aux~w(~w)", [K, AT])
    ).
term_asp(cand(I, A), T) :- !, term_asp(I, IT), term_asp(A, AT), format(atom(T), "cand(~w,~w)", [IT, AT]).
term_asp(poss(I), T) :- !, term_asp(I, IT), format(atom(T), "poss(~w,t)", [IT]).
term_asp(occ(I), T) :- !, term_asp(I, IT), format(atom(T), "occ(~w,t)", [IT]).
term_asp(set(S, V), T) :- !, term_asp(S, ST), term_asp(V, VT), format(atom(T), "set(~w,~w,t)", [ST, VT]).
term_asp(goal_at(K), T) :- !, format(atom(T), "goal(~w)", [K]).
term_asp(svdom(N, A), T) :- !, asp_const(N, NC), term_asp(A, AT), format(atom(T), "svdom(~w,~w)", [NC, AT]).

%  asp_const(+Prolog, -ASP): an atom as an ASP string literal.
asp_const(X, X) :- integer(X), !.
asp_const(X, S) :- atom(X), !,
    atom_codes(X, Cs), phrase(esc(Cs), Es), atom_codes(E, Es), format(atom(S), '"~w"', [E]).
asp_const(X, _) :- throw(flat_unsupported(X)).

esc([]) --> [].
esc([0'"|Cs]) --> !, "\\\"", esc(Cs).
esc([0'\\|Cs]) --> !, "\\\\", esc(Cs).
esc([C|Cs]) --> [C], esc(Cs).

%! flat_render(+D, +Task, +Found, -Instances) is det.
%  Found: I-Values pairs from clingo's inst/2 atoms (Values: the free
%  parameters in order, as terms); Instances: inst/4 terms in method order,
%  within a method in the standard order of the values.
flat_render(D, Task, Found, Insts) :-
    task_key(Task, Kind, Target),
    findall(m(T0, H0, _), D:'$method_src'(Kind, T0, H0, _, _), Ms0),
    msort(Found, Sorted),
    findall(inst(H1, Task, [], Bi1),
            ( member(I-Vals, Sorted), nth1(I, Ms0, M),
              copy_term(M, m(T1, H1, _)), T1 = Target,
              method_bindings(D, Kind, T1, H1, Bi1),
              term_variables(H1, Free), Free = Vals ),
            Insts).

method_bindings(D, Kind, T, H, Bi) :-
    D:'$method'(Kind, T, H, _, _, _, Bi), !.
method_bindings(_, _, _, _, []).
