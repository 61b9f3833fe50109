:- module(domain,
          [ load_domain/3,            % +Files, -D, -Diagnostics
            domain_initial_state/2,   % +D, -S0
            diagnostic_text/2         % +Diag, -String
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(assoc)).
:- use_module(library(occurs)).
:- use_module(state).
:- use_module(syntax).
:- use_module(compile).
:- use_module(prune).
:- use_module(reach).
:- use_module(hreach).
:- use_module(focus).

/** <module> Reading, checking and loading domain and problem files

A domain (and a problem) is a file of Prolog terms. Declarations:

    type(Type, [Object, ...]).            subtype(Sub, Super).
    state_var(Term, Range).               state_var(Term, Range, Default).
    action(Command, Pre, Eff).            action(Command, Pre, Eff, Cost).
    command(Command).
    method(Head, TaskOrEventOrGoal, Pre, Body).
    derived(Head, Test).
    init(StateVar, Value).                world(StateVar, Value).
    task(Task).   task(Task, Time).       event(Event, Time).
    goal(Test).                           (must hold at the end of a plan)
    parameters(lifted).                   (HDDL: method parameters that the task
                                           and precondition leave unbound are
                                           bound by later steps)
    include(File).                        (read File here, path relative)

Every other clause (fact or rule) defines a rigid relation. Files are read
with read_term/3 keeping positions, every clause is checked, and only a
domain without errors is loaded, into a fresh module D that holds
`'$type'/1, '$isa'/2, '$sv'/5, '$command'/2, '$action'/4, '$method'/7,
'$derived'/2, '$init'/2, '$world'/2, '$task'/3, '$event'/2` and the rigid
relations as written; `'$method_src'/5` keeps each method's precondition as
written, before it is compiled, and `'$action_src'/4` each action's
precondition and effects (flat.pl translates them for clingo). Diagnostics are `diag(Severity, File, Line, Col,
Message)`.
*/

:- dynamic loaded_counter/1.
loaded_counter(0).

%! load_domain(+Files, -D, -Diagnostics) is det.
%  Reads and checks Files (a domain and optionally a problem). D is the
%  module the domain was loaded into, or `none` when a diagnostic is an
%  error.
load_domain(Files, D, Diags) :-
    read_files(Files, Clauses, Texts, ReadDiags),
    classify(Clauses, Decls, ClassDiags),
    check_decls(Decls, CheckDiags),
    append([ReadDiags, ClassDiags, CheckDiags], Diags0),
    maplist(resolve_diag(Texts), Diags0, Diags1),
    sort(0, @=<, Diags1, Diags2),
    list_to_set(Diags2, Diags),
    (   memberchk(diag(error, _, _, _, _), Diags)
    ->  D = none
    ;   new_module(D),
        assert_decls(Decls, D)
    ).

new_module(D) :-
    with_mutex(rae_domain, ( retract(loaded_counter(N0)), N is N0 + 1,
                             assertz(loaded_counter(N)) )),
    format(atom(D), 'rae_domain_~d', [N]),
    set_module(D:class(temporary)).

%  ---------------------------------------------------------------- reading

%  A clause read: c(Term, Pos, File, VarNames).
read_files(Files, Clauses, Texts, Diags) :-
    read_files(Files, [], Clauses, Texts, Diags).

%  Seen: the absolute paths being read, against include cycles.
read_files([], _, [], [], []).
read_files([File|Files], Seen, Clauses, Texts, Diags) :-
    read_file(File, Seen, Cs, T, Ds),
    read_files(Files, Seen, Clauses1, Texts1, Diags1),
    append(Cs, Clauses1, Clauses),
    append(T, Texts1, Texts),
    append(Ds, Diags1, Diags).

read_file(File, Seen, Clauses, [File-Text|Texts], Diags) :-
    (   exists_file(File)
    ->  setup_call_cleanup(open(File, read, S, [encoding(utf8)]),
                           read_string(S, _, Text), close(S)),
        setup_call_cleanup(
            open_string(Text, In),
            read_terms(In, File, Cs0, Ds0),
            close(In)),
        absolute_file_name(File, Abs),
        includes(Cs0, File, [Abs|Seen], Clauses, Texts, Ds1),
        append(Ds0, Ds1, Diags)
    ;   Text = "", Clauses = [], Texts = [],
        Diags = [diag(error, File, 0, 0, "cannot read file: no such file")]
    ).

%  include(File) reads File (relative to the including file) in its place.
includes([], _, _, [], [], []).
includes([C|Cs], From, Seen, Clauses, Texts, Diags) :-
    (   C = c(include(F), _, _, _)
    ->  clause_pos(C, Off),
        (   \+ ( atom(F) ; string(F) )
        ->  Clauses = Clauses1, Texts = Texts1,
            Diags = [diag(error, From, Off, 0, "include/1 takes a file name")|Diags1]
        ;   sub_atom(F, _, _, _, '\0')
        ->  Clauses = Clauses1, Texts = Texts1,
            Diags = [diag(error, From, Off, 0, "include/1: a file name cannot hold a NUL character")|Diags1]
        ;   file_directory_name(From, Dir),
            directory_file_path(Dir, F, Path0),
            (   is_absolute_file_name(F) -> Path = F ; Path = Path0 ),
            absolute_file_name(Path, Abs),
            (   memberchk(Abs, Seen)
            ->  Clauses = Clauses1, Texts = Texts1,
                format(string(M), "~w includes itself", [F]),
                Diags = [diag(error, From, Off, 0, M)|Diags1]
            ;   exists_file(Path)
            ->  read_file(Path, Seen, ICs, ITexts, IDs),
                append(ICs, Clauses1, Clauses),
                append(ITexts, Texts1, Texts),
                append(IDs, Diags1, Diags)
            ;   Clauses = Clauses1, Texts = Texts1,
                format(string(M), "cannot include ~w: no such file", [F]),
                Diags = [diag(error, From, Off, 0, M)|Diags1]
            )
        )
    ;   Clauses = [C|Clauses1], Texts = Texts1, Diags = Diags1
    ),
    includes(Cs, From, Seen, Clauses1, Texts1, Diags1).

read_terms(In, File, Cs, Ds) :-
    catch(read_term(In, T, [subterm_positions(P), variable_names(Vs),
                            syntax_errors(error), module(domain_syntax)]),
          E, true),
    (   nonvar(E)
    ->  syntax_diag(E, File, D),
        Ds = [D|Ds1],
        (   E = error(syntax_error(_), _), \+ at_end_of_stream(In)
        ->  read_terms(In, File, Cs, Ds1)
        ;   Cs = [], Ds1 = []
        )
    ;   T == end_of_file
    ->  Cs = [], Ds = []
    ;   Cs = [c(T, P, File, Vs)|Cs1],
        read_terms(In, File, Cs1, Ds)
    ).

syntax_diag(error(syntax_error(What), Ctx), File, diag(error, File, L, C, Msg)) :- !,
    (   Ctx = stream(_, L, LP, _) -> C is LP + 1
    ;   Ctx = string(_, Off) -> L = off(Off), C = 0
    ;   L = 0, C = 0
    ),
    message_to_codes_safe(What, WS),
    format(string(Msg), "syntax error: ~w", [WS]).
syntax_diag(E, File, diag(error, File, 0, 0, Msg)) :-
    message_to_codes_safe(E, S),
    format(string(Msg), "cannot read: ~w", [S]).

message_to_codes_safe(What, S) :-
    (   atom(What) -> atomic_list_concat(Parts, '_', What), atomic_list_concat(Parts, ' ', S)
    ;   format(string(S), "~w", [What])
    ).

%  Diagnostics carry a character offset (off(N)) until the end, where it
%  becomes line and column.
resolve_diag(Texts, diag(S, F, off(Off), _, M), diag(S, F, L, C, M)) :- !,
    (   memberchk(F-Text, Texts) -> offset_line_col(Text, Off, L, C) ; L = 0, C = 0 ).
resolve_diag(_, D, D).

offset_line_col(Text, Off, L, C) :-
    string_length(Text, Len), Off1 is min(Off, Len),
    sub_string(Text, 0, Off1, _, Before),
    split_string(Before, "\n", "", Parts),
    length(Parts, L),
    last(Parts, LastLine),
    string_length(LastLine, C0), C is C0 + 1.

%! diagnostic_text(+Diag, -String) is det.
%  The one-line form `file:line:col: severity: message`.
diagnostic_text(diag(S, F, L, C, M), Text) :-
    format(string(Text), "~w:~w:~w: ~w: ~w", [F, L, C, S, M]).

%  Position of a subterm (found by ==) within a clause, as off(N).
subterm_offset(Term, Pos, Sub, off(Off)) :-
    (   subterm_pos(Term, Pos, Sub, SP) -> pos_from(SP, Off)
    ;   pos_from(Pos, Off)
    ).

pos_from(P, F) :- ( P = F-_ -> true ; arg(1, P, F) ).

subterm_pos(T, P, Sub, P) :- T == Sub, !.
subterm_pos(T, parentheses_term_position(_, _, P), Sub, SP) :- !,
    subterm_pos(T, P, Sub, SP).
subterm_pos(T, term_position(_, _, _, _, ArgPs), Sub, SP) :-
    compound(T), compound_name_arguments(T, _, Args),
    sub_args(Args, ArgPs, Sub, SP).
subterm_pos(T, list_position(_, _, EPs, TP), Sub, SP) :-
    sub_list(T, EPs, TP, Sub, SP).
subterm_pos({A}, brace_term_position(_, _, AP), Sub, SP) :-
    subterm_pos(A, AP, Sub, SP).

sub_args([A|As], [P|Ps], Sub, SP) :-
    (   subterm_pos(A, P, Sub, SP) -> true ; sub_args(As, Ps, Sub, SP) ).

sub_list([X|Xs], [P|Ps], TP, Sub, SP) :- !,
    (   subterm_pos(X, P, Sub, SP) -> true ; sub_list(Xs, Ps, TP, Sub, SP) ).
sub_list(T, [], TP, Sub, SP) :- TP \== none, subterm_pos(T, TP, Sub, SP).

%  ---------------------------------------------------------- classifying

%  Declarations: d(Kind, Args, c(...)). Rigid clauses: d(rigid, Head-Clause, c(...)).
keyword(type, [1, 2]). keyword(subtype, [2]). keyword(state_var, [2, 3]).
keyword(action, [3, 4]). keyword(command, [1]). keyword(method, [4]).
keyword(derived, [2]). keyword(init, [2]). keyword(world, [2]).
keyword(task, [1, 2]). keyword(event, [2]).
keyword(goal, [1]). keyword(parameters, [1]).

classify([], [], []).
classify([C|Cs], Ds, Es) :-
    C = c(T, _, F, _),
    clause_pos(C, Off),
    (   var(T)
    ->  Ds = Ds1, Es = [diag(error, F, Off, 0, "a clause cannot be a variable")|Es1]
    ;   T = (:- _)
    ->  Ds = Ds1, Es = [diag(error, F, Off, 0, "directives are not allowed in domain files")|Es1]
    ;   T = (H :- _), callable(H), functor(H, N, A), keyword(N, _)
    ->  Ds = Ds1,
        format(string(M), "~w/~w is a declaration and cannot have a rule body", [N, A]),
        Es = [diag(error, F, Off, 0, M)|Es1]
    ;   callable(T), functor(T, N, A), keyword(N, Arities)
    ->  (   memberchk(A, Arities)
        ->  T =.. [_|Args], Ds = [d(N/A, Args, C)|Ds1], Es = Es1
        ;   Ds = Ds1,
            atomic_list_concat(Arities, ' or ', As),
            format(string(M), "~w/~w: a ~w declaration takes ~w arguments", [N, A, N, As]),
            Es = [diag(error, F, Off, 0, M)|Es1]
        )
    ;   ( T = (H :- _) -> true ; H = T ), callable(H)
    ->  Ds = [d(rigid, H, C)|Ds1], Es = Es1
    ;   Ds = Ds1,
        format(string(M), "not a declaration or a rule: ~q", [T]),
        Es = [diag(error, F, Off, 0, M)|Es1]
    ),
    classify(Cs, Ds1, Es1).

clause_pos(c(_, P, _, _), off(Off)) :- pos_from(P, Off).

%  --------------------------------------------------------------- checking

%  The environment the checks share.
%  env(Types, Objects, SVs, Commands, Tasks, Rigid, Derived, Events, Subtypes, CmdTypes)
%    Types: list of type names; Objects: Obj-Type; SVs: sv(N, A, ArgTypes, Range, Default)
%    Commands, Tasks, Rigid, Derived, Events: lists of N/A.
build_env(Decls, env(Types, objs(Objs, ObjTypes), SVs, Cmds, Tasks, Rigid, Derived, Events, Subs, CmdTypes)) :-
    findall(T, member(d(type/_, [T|_], _), Decls), Ts0),
    sort([object|Ts0], Types),
    findall(S-P, member(d(subtype/2, [S, P], _), Decls), Subs),
    findall(O-T, ( member(d(type/2, [T, L], _), Decls), is_list(L), member(O, L), atom(O) ), Objs),
    keysort(Objs, ByObj),                     % stable: each object's types in the
    group_pairs_by_key(ByObj, Grouped),       % order declared
    list_to_assoc(Grouped, ObjTypes),
    findall(sv(N, A, ATs, R, Def),
            ( member(d(state_var/Ar, [SV, R|Rest], _), Decls), callable(SV),
              SV =.. [N|ATs], length(ATs, A),
              ( Ar == 3 -> Rest = [V], Def = default(V) ; Def = none ) ), SVs),
    findall(N/A, ( member(d(Kw, [H|_], _), Decls), memberchk(Kw, [action/3, action/4, command/1]),
                   callable(H), functor(H, N, A) ), Cmds0),
    sort(Cmds0, Cmds),
    findall(N/A, ( member(d(method/4, [_, T, _, _], _), Decls), nonvar(T),
                   T \= event(_), T \= achieve(_), callable(T), functor(T, N, A) ), Tasks0),
    sort(Tasks0, Tasks),
    findall(N/A, ( member(d(method/4, [_, event(E), _, _], _), Decls), callable(E), functor(E, N, A) ), Ev0),
    sort(Ev0, Events),
    findall(N/A, ( member(d(rigid, H, _), Decls), functor(H, N, A) ), R0),
    sort(R0, Rigid),
    findall(N/A, ( member(d(derived/2, [H, _], _), Decls), callable(H), functor(H, N, A) ), Dr0),
    sort(Dr0, Derived),
    Env0 = env(Types, objs(Objs, ObjTypes), SVs, Cmds, Tasks, Rigid, Derived, Events, Subs, []),
    findall(N/K-Ty, command_arg_type(Decls, Env0, N, K, Ty), CT0),
    sort(1, @<, CT0, CmdTypes).

%  The type of argument K of command N: from a command/1 declaration that
%  names types, or from the state variables its action model uses it in.
command_arg_type(Decls, Env, N, K, Ty) :-
    member(d(Kw, [H|Rest], _), Decls),
    memberchk(Kw, [action/3, action/4, command/1]),
    callable(H), H =.. [N|Args],
    nth1(K, Args, X),
    (   var(X) -> inferred_type(Env, X, Rest, Ty)
    ;   atom(X), is_type(Env, X) -> Ty = X
    ).

check_decls(Decls, Diags) :-
    build_env(Decls, Env),
    findall(D, ( member(Decl, Decls), check_decl(Decl, Decls, Env, D) ), Ds1),
    findall(D, global_check(Decls, Env, D), Ds2),
    twice_given(Decls, Ds3),
    append([Ds1, Ds2, Ds3], Diags).

%  twice_given(+Decls, -Diags): an init/2 or world/2 value given again for
%  a state variable, the second and later ones (one pass: a problem has
%  tens of thousands of them).
twice_given(Decls, Diags) :-
    empty_assoc(Seen),
    foldl(twice_given_, Decls, Seen-Diags, _-[]).

twice_given_(d(Kw/2, [SV, _], C), Seen0-Ds0, Seen-Ds) :-
    memberchk(Kw, [init, world]), ground(SV), !,
    (   get_assoc(Kw-SV, Seen0, _)
    ->  err(C, SV, "~q is given a value twice by ~w/2", [SV, Kw], D), Ds0 = [D|Ds], Seen = Seen0
    ;   put_assoc(Kw-SV, Seen0, true, Seen), Ds0 = Ds
    ).
twice_given_(_, S-Ds, S-Ds).

err(C, Sub, Fmt, Args, diag(error, F, Off, 0, Msg)) :-
    C = c(T, P, F, _),
    subterm_offset(T, P, Sub, Off),
    format(string(Msg), Fmt, Args).
warn(C, Sub, Fmt, Args, diag(warning, F, Off, 0, Msg)) :-
    err(C, Sub, Fmt, Args, diag(error, F, Off, 0, Msg)).

var_name(c(_, _, _, Vs), V, Name) :-
    (   member(N=X, Vs), X == V -> Name = N ; Name = '_' ).

is_type(env(Ts, _, _, _, _, _, _, _, _, _), T) :- atom(T), memberchk(T, Ts).

%  check_decl(+Decl, +Decls, +Env, -Diag) is nondet: each Diag found.
check_decl(d(type/_, [T|Rest], C), _, _, D) :-
    (   \+ atom(T) -> err(C, T, "a type name must be an atom, not ~q", [T], D)
    ;   Rest = [L], \+ is_list(L) -> err(C, L, "the objects of type ~w must be a list", [T], D)
    ;   Rest = [L], member(O, L), \+ atom(O), err(C, O, "an object must be an atom, not ~q", [O], D)
    ).
check_decl(d(subtype/2, [S, P], C), _, Env, D) :-
    member(X, [S, P]), \+ is_type(Env, X),
    err(C, X, "unknown type ~q in subtype/2", [X], D).
check_decl(d(state_var/_, [SV, R|Rest], C), Decls, Env, D) :-
    (   \+ callable(SV) -> err(C, SV, "a state variable must be an atom or a compound term, not ~q", [SV], D)
    ;   SV =.. [_|ATs], member(AT, ATs), \+ is_type(Env, AT),
        err(C, AT, "unknown type ~q in the arguments of state variable ~q", [AT, SV], D)
    ;   \+ valid_range(Env, R), err(C, R, "not a range: ~q (a type, number, integer, boolean, any, or a list of constants and types)", [R], D)
    ;   Rest = [V], \+ in_range(Env, V, R), err(C, V, "default value ~q is outside the range ~q", [V, R], D)
    ;   functor(SV, N, A), Env = env(_, _, _, Cmds, Tasks, Rigid, Derived, _, _, _),
        member(Kind-L, [command-Cmds, task-Tasks, 'rigid relation'-Rigid, 'derived predicate'-Derived]),
        memberchk(N/A, L),
        err(C, SV, "~w/~w is declared as a state variable and is also a ~w", [N, A, Kind], D)
    ;   functor(SV, N, A),
        earlier_decl(Decls, C, state_var, N/A),
        err(C, SV, "state variable ~w/~w is declared twice", [N, A], D)
    ).
check_decl(d(command/1, [H], C), _, Env, D) :-
    check_command_head(C, H, Env, D).
check_decl(d(action/Ar, [H, Pre, Eff|Cost], C), Decls, Env, D) :-
    (   check_command_head(C, H, Env, D)
    ;   check_test(C, Pre, Env, D)
    ;   \+ is_list(Eff) -> err(C, Eff, "the effects of an action must be a list of assignments", [], D)
    ;   member(E, Eff), check_effect(C, E, Env, D)
    ;   term_variables(H-Pre, Bound), term_variables(Eff-Cost, EVs),
        member(V, EVs), \+ ( member(B, Bound), B == V ), \+ forall_bound(Eff, V),
        var_name(C, V, Name),
        err(C, V, "unbound variable ~w in the effects of ~q (bind it in the command or the precondition)", [Name, H], D)
    ;   Ar == 4, Cost = [CE], check_expr(C, CE, Env, D)
    ;   callable(H), functor(H, N, A),
        earlier_decl(Decls, C, action, N/A),
        warn(C, H, "a second model of ~w/~w; the first whose precondition holds is used", [N, A], D)
    ).
check_decl(d(method/4, [H, T, Pre, Body], C), Decls, Env, D) :-
    (   \+ callable(H) -> err(C, H, "a method head must be a name with parameters, not ~q", [H], D)
    ;   H =.. [_|Ps], member(P, Ps), \+ param(P),
        err(C, P, "a method parameter must be a variable or Var:type, not ~q", [P], D)
    ;   H =.. [_|Ps], member(P, Ps), nonvar(P), P = _:Ty, \+ is_type(Env, Ty),
        err(C, Ty, "unknown type ~q", [Ty], D)
    ;   check_target(C, T, Env, D)
    ;   check_test(C, Pre, Env, D)
    ;   check_body(C, Body, Env, D)
    ;   functor(H, N, A), earlier_decl(Decls, C, method, N/A), !,
        err(C, H, "duplicate method name ~w/~w", [N, A], D)
    ;   strip_head(H, _, Typed),
        H =.. [_|Ps], member(P0, Ps), param_var(P0, V),
        \+ memberchk(V-_, Typed),
        \+ occurs_in(V, T-Pre),
        \+ inferred_type(Env, V, T-Pre-Body, _),
        var_name(C, V, Name),
        err(C, P0, "parameter ~w is bound neither by the task nor by the precondition and its type is unknown (write ~w:type)", [Name, Name], D)
    ).
check_decl(d(derived/2, [H, T], C), _, Env, D) :-
    (   \+ callable(H) -> err(C, H, "a derived predicate must be an atom or compound term", [], D)
    ;   check_test(C, T, Env, D)
    ).
check_decl(d(Kw/2, [SV, V], C), _, Env, D) :-
    memberchk(Kw, [init, world]),
    (   \+ ground(SV-V) -> err(C, SV, "~w/2 needs a ground state variable and value", [Kw], D)
    ;   \+ sv_decl(Env, SV, _) -> undeclared_sv(C, SV, Env, D)
    ;   sv_decl(Env, SV, sv(_, _, ATs, _, _)), SV =.. [_|Args],
        nth1(K, Args, O), nth1(K, ATs, AT), \+ obj_isa(Env, O, AT),
        err(C, O, "~q is not an object of type ~w (argument ~w of ~q)", [O, AT, K, SV], D)
    ;   sv_decl(Env, SV, sv(_, _, _, R, _)), \+ in_range(Env, V, R),
        err(C, V, "value ~q of ~q is outside its range ~q", [V, SV, R], D)
    ).
check_decl(d(task/_, [T|Time], C), _, Env, D) :-
    (   \+ ground(T) -> err(C, T, "a task of the problem must be ground: ~q", [T], D)
    ;   T = achieve(G) -> check_test(C, G, Env, D)
    ;   \+ callable(T) -> err(C, T, "not a task: ~q", [T], D)
    ;   functor(T, N, A), Env = env(_, _, _, Cmds, Tasks, _, _, _, _, _),
        \+ memberchk(N/A, Tasks), \+ memberchk(N/A, Cmds)      % a command runs as it is
    ->  unknown_task(C, T, Env, D)
    ;   Time = [Tm], \+ ( number(Tm), Tm >= 0 ) -> err(C, Tm, "an arrival time must be a number >= 0, not ~q", [Tm], D)
    ).
check_decl(d(event/2, [E, Tm], C), _, Env, D) :-
    (   \+ ( ground(E), callable(E) ) -> err(C, E, "an event must be a ground term: ~q", [E], D)
    ;   functor(E, N, A), Env = env(_, _, _, _, _, _, _, Events, _, _), \+ memberchk(N/A, Events)
    ->  warn(C, E, "no method refines event ~w/~w (Rae will report that it failed to address it)", [N, A], D)
    ;   \+ ( number(Tm), Tm >= 0 ) -> err(C, Tm, "an arrival time must be a number >= 0, not ~q", [Tm], D)
    ).
check_decl(d(goal/1, [G], C), _, Env, D) :- check_test(C, G, Env, D).
check_decl(d(parameters/1, [P], C), _, _, D) :-
    \+ memberchk(P, [lifted, ground]),
    err(C, P, "parameters/1 takes lifted or ground, not ~q", [P], D).
check_decl(d(rigid, H, C), _, Env, D) :-
    acting_relation(C, H, Env, D).
check_decl(d(rigid, H, C), _, Env, D) :-
    functor(H, N, A),
    Env = env(_, _, _, Cmds, Tasks, _, _, _, _, _),
    (   memberchk(N/A, Cmds) -> Kind = command
    ;   memberchk(N/A, Tasks) -> Kind = task
    ),
    err(C, H, "~w/~w is defined as a rigid relation and is also a ~w", [N, A, Kind], D).

%  The relations the simulated platform and the acting planners read
%  (logic/rae.pl, serpe.pl): their arguments, where given, have the
%  shapes those programs expect.
acting_relation(C, world_choice(SV, Vs), Env, D) :- !,
    (   nonvar(SV), \+ is_sv(Env, SV)
    ->  err(C, SV, "world_choice/2: ~q is not a declared state variable", [SV], D)
    ;   nonvar(Vs), \+ ( is_list(Vs), Vs \== [] )
    ->  err(C, Vs, "world_choice/2 takes a non-empty list of values, not ~q", [Vs], D)
    ;   nonvar(SV), is_list(Vs), sv_decl(Env, SV, sv(_, _, _, R, _)),
        member(V, Vs), nonvar(V), \+ in_range(Env, V, R)
    ->  err(C, V, "world_choice/2: value ~q of ~q is outside its range ~q", [V, SV, R], D)
    ).
acting_relation(C, failure_effect(Cmd, Effs), Env, D) :- !,
    (   acting_command(C, failure_effect/2, Cmd, Env, D)
    ;   acting_effects(C, failure_effect/2, Effs, Env, D)
    ).
acting_relation(C, outcome(Cmd, Test, Effs), Env, D) :- !,
    (   acting_command(C, outcome/3, Cmd, Env, D)
    ;   nonvar(Test), check_test(C, Test, Env, D)
    ;   acting_effects(C, outcome/3, Effs, Env, D)
    ).
acting_relation(C, ruled_out(SV, _, Test), Env, D) :- !,
    (   nonvar(SV), \+ is_sv(Env, SV)
    ->  err(C, SV, "ruled_out/3: ~q is not a declared state variable", [SV], D)
    ;   nonvar(Test), check_test(C, Test, Env, D)
    ).
acting_relation(C, failure_probability(Cmd, P), Env, D) :- !,
    (   acting_command(C, failure_probability/2, Cmd, Env, D)
    ;   nonvar(P), \+ ( number(P), P >= 0, P =< 1 )
    ->  err(C, P, "failure_probability/2 takes a probability between 0 and 1, not ~q", [P], D)
    ).
acting_relation(C, fails_if(Cmd, Test), Env, D) :- !,
    (   acting_command(C, fails_if/2, Cmd, Env, D)
    ;   nonvar(Test), check_test(C, Test, Env, D)
    ).

acting_command(C, Rel, Cmd, Env, D) :-
    nonvar(Cmd),
    Env = env(_, _, _, Cmds, _, _, _, _, _, _),
    \+ ( callable(Cmd), functor(Cmd, N, A), memberchk(N/A, Cmds) ),
    err(C, Cmd, "~w: ~q is not a command of the domain", [Rel, Cmd], D).

acting_effects(C, Rel, Effs, Env, D) :-
    nonvar(Effs),
    (   \+ is_list(Effs)
    ->  err(C, Effs, "~w: the effects must be a list of assignments, not ~q", [Rel, Effs], D)
    ;   member(E, Effs), check_effect(C, E, Env, D)
    ).

global_check(Decls, Env, D) :-
    Env = env(_, objs(_, ObjTypes), _, _, _, _, _, _, _, _),
    member(d(type/2, [T, L], C), Decls), is_list(L), member(O, L), atom(O),
    get_assoc(O, ObjTypes, [T2|_]), T2 \== T,
    \+ subtype_of(Env, T, T2), \+ subtype_of(Env, T2, T),
    warn(C, O, "object ~w is declared with types ~w and ~w", [O, T2, T], D).

earlier_decl(Decls, C, Kw, N/A) :-
    C = c(T, _, _, _),
    append(Before, [d(_, _, C1)|_], Decls), C1 = c(T1, _, _, _), T1 == T, !,
    member(d(Kw/_, [H|_], _), Before), callable(H), functor(H, N, A), !.

forall_bound(Eff, V) :-
    sub_term(forall(Cond, _), Eff), term_variables(Cond, Vs),
    member(X, Vs), X == V, !.

param(P) :- var(P), !.
param(V:T) :- var(V), atom(T).
param_var(P, V) :- ( var(P) -> V = P ; P = V:_ ).

%! strip_head(+H, -Plain, -Typed) is det.
%  Plain is the method head without type annotations; Typed the Var-Type
%  pairs of the annotated parameters.
strip_head(H, Plain, Typed) :-
    H =.. [N|Ps],
    foldl(strip_param, Ps, Vs, Typed0, []),
    Plain =.. [N|Vs], Typed = Typed0.
strip_param(P, V, T0, T) :-
    (   nonvar(P), P = V:Ty -> T0 = [V-Ty|T] ; V = P, T0 = T ).

occurs_in(V, T) :- term_variables(T, Vs), member(X, Vs), X == V, !.

%  The type of a variable from its first use as an argument of a state variable.
inferred_type(Env, V, Term, Type) :-
    Env = env(_, _, SVs, _, _, _, _, _, _, CmdTypes),
    sub_term(S, Term), compound(S), compound_name_arguments(S, N, Args), length(Args, A),
    (   memberchk(sv(N, A, ATs, _, _), SVs)
    ->  nth1(K, Args, X), X == V, nth1(K, ATs, Type)
    ;   nth1(K, Args, X), X == V, memberchk(N/K-Type, CmdTypes)
    ), !.

sv_decl(env(_, _, SVs, _, _, _, _, _, _, _), SV, Decl) :-
    callable(SV), functor(SV, N, A), Decl = sv(N, A, _, _, _), memberchk(Decl, SVs).
is_sv(Env, T) :- callable(T), sv_decl(Env, T, _).

subtype_of(_, T, T).
subtype_of(Env, S, T) :-
    Env = env(_, _, _, _, _, _, _, _, Subs, _),
    member(S-P, Subs), subtype_of(Env, P, T).

obj_isa(_, _, object) :- !.
obj_isa(_, _, any) :- !.
obj_isa(Env, O, T) :-
    Env = env(_, objs(_, ObjTypes), _, _, _, _, _, _, _, _),
    get_assoc(O, ObjTypes, Ts), member(T0, Ts), subtype_of(Env, T0, T), !.

valid_range(_, R) :- var(R), !, fail.
valid_range(_, R) :- memberchk(R, [number, integer, boolean, any]), !.
valid_range(Env, R) :- atom(R), is_type(Env, R), !.
valid_range(Env, [X|Xs]) :- !, atomic(X), ( Xs == [] -> true ; valid_range(Env, Xs) ).
valid_range(Env, R) :- atom(R), \+ is_type(Env, R), fail.
valid_range(_, between(L, H)) :- number(L), number(H).

in_range(_, _, any) :- !.
in_range(_, V, number) :- !, number(V).
in_range(_, V, integer) :- !, integer(V).
in_range(_, V, boolean) :- !, memberchk(V, [t, f]).
in_range(_, V, between(L, H)) :- !, number(V), V >= L, V =< H.
in_range(Env, V, [X|Xs]) :- !,
    (   V == X -> true
    ;   atom(X), is_type(Env, X), in_range(Env, V, X) -> true
    ;   Xs \== [], in_range(Env, V, Xs)
    ).
in_range(Env, V, T) :- atom(T), is_type(Env, T), !, atom(V), obj_isa(Env, V, T).
in_range(_, V, T) :- V == T.

check_command_head(C, H, Env, D) :-
    (   \+ callable(H) -> err(C, H, "a command must be an atom or a compound term, not ~q", [H], D)
    ;   functor(H, N, A), Env = env(_, _, _, _, Tasks, _, _, _, _, _), memberchk(N/A, Tasks),
        err(C, H, "~w/~w is both a command and a task refined by methods", [N, A], D)
    ).

check_target(C, T, Env, D) :-
    (   var(T) -> err(C, T, "a method must refine a task, event(E) or achieve(G), not a variable", [], D)
    ;   T = achieve(G) -> check_test(C, G, Env, D)
    ;   T = event(E) -> ( \+ callable(E) -> err(C, E, "not an event: ~q", [E], D) )
    ;   \+ callable(T) -> err(C, T, "not a task: ~q", [T], D)
    ;   is_sv(Env, T) -> err(C, T, "~q is a state variable, not a task", [T], D)
    ).

undeclared_sv(C, SV, Env, D) :-
    functor(SV, N, A), Env = env(_, _, SVs, _, _, _, _, _, _, _),
    (   member(sv(N, A2, _, _, _), SVs), A2 \== A
    ->  err(C, SV, "arity mismatch: state variable ~w has arity ~w, used with ~w arguments", [N, A2, A], D)
    ;   err(C, SV, "undeclared state variable ~q", [SV], D)
    ).

unknown_task(C, T, Env, D) :-
    functor(T, N, A),
    Env = env(_, _, SVs, Cmds, Tasks, _, _, _, _, _),
    (   ( member(N/A2, Cmds) ; member(N/A2, Tasks) ), A2 \== A
    ->  err(C, T, "arity mismatch: ~w/~w is used but ~w/~w is declared", [N, A, N, A2], D)
    ;   memberchk(sv(N, A, _, _, _), SVs)
    ->  err(C, T, "~q is a state variable; a statement must be a task or command (assign with :=)", [T], D)
    ;   err(C, T, "unknown task or command ~w/~w: no method refines it and it is not a command", [N, A], D)
    ).

%  Tests
check_test(C, T, _, D) :- var(T), !, err(C, T, "a test cannot be a variable", [], D).
check_test(_, [], _, _) :- !, fail.
check_test(C, [X|Xs], Env, D) :- !, ( check_test(C, X, Env, D) ; Xs \== [], check_test(C, Xs, Env, D) ).
check_test(C, T, Env, D) :- memberchk(T, [(_, _), (_ ; _), (_ -> _)]), !,
    arg(I, T, X), I =< 2, check_test(C, X, Env, D).
check_test(C, \+ X, Env, D) :- !, check_test(C, X, Env, D).
check_test(C, not(X), Env, D) :- !, check_test(C, X, Env, D).
check_test(C, some(_, X), Env, D) :- !, check_test(C, X, Env, D).
check_test(C, forall(X, Y), Env, D) :- !, ( check_test(C, X, Env, D) ; check_test(C, Y, Env, D) ).
check_test(_, true, _, _) :- !, fail.
check_test(_, false, _, _) :- !, fail.
check_test(C, free(R), Env, D) :- !, check_expr(C, R, Env, D).
check_test(C, isa(X, T), Env, D) :- !,
    (   \+ is_type(Env, T) -> err(C, T, "unknown type ~q", [T], D) ; check_expr(C, X, Env, D) ).
check_test(C, T, Env, D) :-
    compound(T), compound_name_arguments(T, Op, [X, Y]),
    memberchk(Op, [=, \=, <, >, =<, >=, =:=, =\=, ==, \==]), !,
    ( check_expr(C, X, Env, D) ; check_expr(C, Y, Env, D) ).
check_test(C, T, _, D) :-
    \+ callable(T), !, err(C, T, "not a test: ~q", [T], D).
check_test(C, T, Env, D) :-
    functor(T, N, A),
    Env = env(_, _, SVs, Cmds, Tasks, Rigid, Derived, _, _, _),
    (   memberchk(sv(N, A, _, _, _), SVs) -> T =.. [_|Args], member(X, Args), check_expr(C, X, Env, D)
    ;   ( memberchk(N/A, Rigid) ; memberchk(N/A, Derived) ; allowed_builtin(N/A) )
    ->  T =.. [_|Args], member(X, Args), check_expr(C, X, Env, D)
    ;   ( member(sv(N, A2, _, _, _), SVs) ; member(N/A2, Rigid) ; member(N/A2, Derived) ), A2 \== A
    ->  err(C, T, "arity mismatch: ~w/~w is used but ~w/~w is declared", [N, A, N, A2], D)
    ;   ( memberchk(N/A, Cmds) ; memberchk(N/A, Tasks) )
    ->  err(C, T, "~w/~w is a task or command and cannot be used as a test", [N, A], D)
    ;   err(C, T, "unknown relation ~w/~w in a test: not a state variable, rigid relation, derived predicate or builtin", [N, A], D)
    ).

allowed_builtin(N/A) :-
    memberchk(N/A, [member/2, memberchk/2, append/3, nth0/3, nth1/3, last/2, length/2,
                    between/3, succ/2, plus/3, sum_list/2, max_list/2, min_list/2,
                    numlist/3, msort/2, sort/2, atom/1, number/1, integer/1, is/2,
                    ground/1, dif/2, atom_concat/3, sub_atom/5, atom_number/2]).

%  Expressions: check that state-variable names are used with their arity.
check_expr(_, X, _, _) :- \+ compound(X), !, fail.
check_expr(C, X, Env, D) :-
    compound_name_arguments(X, N, Args), length(Args, A),
    Env = env(_, _, SVs, Cmds, Tasks, _, _, _, _, _),
    (   \+ memberchk(sv(N, A, _, _, _), SVs), member(sv(N, A2, _, _, _), SVs), A2 \== A,
        err(C, X, "arity mismatch: state variable ~w has arity ~w, used with ~w arguments", [N, A2, A], D)
    ;   \+ memberchk(sv(N, A, _, _, _), SVs), ( memberchk(N/A, Cmds) ; memberchk(N/A, Tasks) ),
        err(C, X, "~w/~w is a task or command and has no value", [N, A], D)
    ;   member(Y, Args), check_expr(C, Y, Env, D)
    ).

%  Effects of action models
check_effect(C, E, _, D) :- var(E), !, err(C, E, "an effect cannot be a variable", [], D).
check_effect(C, X := V, Env, D) :- !,
    (   var(X) -> err(C, X, "an effect must assign a state variable, not a variable", [], D)
    ;   \+ is_sv(Env, X) -> undeclared_sv(C, X, Env, D)
    ;   X =.. [_|Args], member(Y, [V|Args]), check_expr(C, Y, Env, D)
    ).
check_effect(C, forall(Cond, Effs), Env, D) :- !,
    (   check_test(C, Cond, Env, D)
    ;   \+ is_list(Effs) -> err(C, Effs, "forall/2 effects must be a list", [], D)
    ;   member(E, Effs), check_effect(C, E, Env, D)
    ).
check_effect(C, if(Cond, Effs), Env, D) :- !,
    (   check_test(C, Cond, Env, D)
    ;   \+ is_list(Effs) -> err(C, Effs, "if/2 effects must be a list", [], D)
    ;   member(E, Effs), check_effect(C, E, Env, D)
    ).
check_effect(C, E, _, D) :-
    err(C, E, "not an effect: ~q (write StateVar := Expr)", [E], D).

%  Method bodies
check_body(C, B, _, D) :- var(B), !, err(C, B, "a statement cannot be a variable", [], D).
check_body(_, [], _, _) :- !, fail.
check_body(C, [X|Xs], Env, D) :- !, ( check_body(C, X, Env, D) ; Xs \== [], check_body(C, Xs, Env, D) ).
check_body(_, true, _, _) :- !, fail.
check_body(_, fail, _, _) :- !, fail.
check_body(C, if(T, B), Env, D) :- !, ( check_test(C, T, Env, D) ; check_body(C, B, Env, D) ).
check_body(C, if(T, B1, B2), Env, D) :- !,
    ( check_test(C, T, Env, D) ; check_body(C, B1, Env, D) ; check_body(C, B2, Env, D) ).
check_body(C, while(T, B), Env, D) :- !, ( check_test(C, T, Env, D) ; check_body(C, B, Env, D) ).
check_body(C, achieve(G), Env, D) :- !, check_test(C, G, Env, D).
check_body(C, concurrent(Bs), Env, D) :- !,
    (   \+ is_list(Bs) -> err(C, Bs, "concurrent/1 takes a list of branches", [], D)
    ;   member(B, Bs), check_body(C, B, Env, D)
    ).
check_body(C, acquire(R), Env, D) :- !, check_expr(C, R, Env, D).
check_body(C, release(R), Env, D) :- !, check_expr(C, R, Env, D).
check_body(C, X := E, Env, D) :- !,
    (   var(X) -> check_expr(C, E, Env, D)
    ;   \+ is_sv(Env, X) -> undeclared_sv(C, X, Env, D)
    ;   X =.. [_|Args], member(Y, [E|Args]), check_expr(C, Y, Env, D)
    ).
check_body(C, S, _, D) :- \+ callable(S), !, err(C, S, "not a statement: ~q", [S], D).
check_body(C, S, Env, D) :-
    functor(S, N, A),
    Env = env(_, _, _, Cmds, Tasks, _, _, _, _, _),
    (   ( memberchk(N/A, Cmds) ; memberchk(N/A, Tasks) )
    ->  S =.. [_|Args], member(X, Args), check_expr(C, X, Env, D)
    ;   unknown_task(C, S, Env, D)
    ).

%  ---------------------------------------------------------------- loading

assert_decls(Decls, D) :-
    build_env(Decls, Env),
    Env = env(Types, objs(Objs, _), SVs, Cmds, _, _, _, _, _, _),
    forall(member(T, Types), assertz(D:'$type'(T))),
    findall(O-T, ( member(O-T0, Objs), subtype_of(Env, T0, T) ), IsA0),
    findall(O-object, member(O-_, Objs), IsA1),
    append(IsA0, IsA1, IsA2), list_to_set(IsA2, IsA),
    forall(member(O-T, IsA), assertz(D:'$isa'(O, T))),
    forall(member(sv(N, A, ATs, R, Def), SVs), assertz(D:'$sv'(N, A, ATs, R, Def))),
    forall(member(N/A, Cmds), assertz(D:'$command'(N, A))),
    forall(member(Decl, Decls), assert_decl(Decl, Env, D)),
    ensure_defined(D),
    assert_recursive_tasks(D),
    compile_domain(D),
    catch(domain_initial_state(D, _), _, true).   % made now, not by the first plan

%  '$rigid_set'(N, A): rigid relation N/A is given by facts only, no two
%  the same, so each of its answers comes once (compile.pl).
assert_rigid_sets(D) :-
    retractall(D:'$rigid_set'(_, _)),
    forall(( D:'$rigid'(N, A),
             functor(H, N, A),
             \+ ( clause(D:H, B), B \== true ),
             findall(H, clause(D:H, true), L), msort(L, M), sort(M, M1), length(M, K), length(M1, K) ),
           assertz(D:'$rigid_set'(N, A))).

%  The tests known at load time become clauses (compile.pl).
compile_domain(D) :-
    assert_rigid_sets(D),
    findall(m(K, T, H, P, B, Ty, Bi), D:'$method'(K, T, H, P, B, Ty, Bi), Ms),
    findall(a(H, P, E, C), D:'$action'(H, P, E, C), As),
    findall(H-B, D:'$derived'(H, B), Ds),
    assert_lookahead(D, Ms, As),
    forall(member(H-B, Ds),
           ( compile_goal(D, B, S, G), assertz(D:('$derived_c'(H, S) :- G)) )),
    retractall(D:'$method'(_, _, _, _, _, _, _)),
    retractall(D:'$body_assigns'),
    (   \+ \+ ( member(m(_, _, _, _, Body, _, _), Ms), sub_term(St, Body), nonvar(St),
                St = (X := _), nonvar(X) )
    ->  assertz(D:'$body_assigns')          % a state assignment in a body (serpe.pl)
    ;   true
    ),
    forall(member(m(K, T, H, P, B, Ty, Bi), Ms),
           ( compile_pre(D, P, H, PC, C1), compile_body(D, B, BC, Cs),
             assert_all([C1|Cs], D),
             assertz(D:'$method_src'(K, T, H, P, Ty)),
             assertz(D:'$method'(K, T, H, PC, BC, Ty, Bi)) )),
    retractall(D:'$action'(_, _, _, _)),
    retractall(D:'$action_src'(_, _, _, _)),
    forall(member(a(H, P, E, C), As),
           ( compile_test(D, P, PC, C1), assert_all([C1], D),
             compile_effects(D, E, EC),
             assertz(D:'$action_src'(H, P, E, C)),       % (flat.pl)
             assertz(D:'$action'(H, PC, EC, C)) )),
    retractall(D:'$one_model'(_, _)),
    findall(N/A, ( member(a(H, _, _, _), As), functor(H, N, A) ), NAs0),
    msort(NAs0, NAs), clumped(NAs, Counts),
    forall(member((N/A)-1, Counts), assertz(D:'$one_model'(N, A))),   % (reach.pl)
    assert_goal_reach(D, As),
    assert_static_reach(D),
    assert_hreach(D),
    assert_focus_graph(D).

%  Effects that only assign constants or parameters to state variables
%  with constant or parameter arguments (all of HDDL's) need no
%  evaluation: '$plain_eff'(Pairs, Effects, Ops) holds the SV-Value pairs
%  themselves (state:effects/4 returns them as they are; the original
%  effects stay inside for whoever reads their shape), and Ops the state
%  updates they make, decided here where they can be: del(SV) for `f` to a
%  state variable whose default is f (its entry goes), put(SV, V) for a
%  constant to any other, set(SV, V, Drop) when V is a parameter.
compile_effects(D, E, '$plain_eff'(Pairs, E, Ops)) :-
    is_list(E), maplist(plain_effect(D), E, Pairs), !,
    maplist(effect_op(D), Pairs, Ops).
compile_effects(_, E, E).

effect_op(D, X-V, Op) :-
    functor(X, N, A),
    (   D:'$sv'(N, A, _, _, default(f)) -> Drop = true ; Drop = false ),
    (   var(V) -> Op = set(X, V, Drop)
    ;   V == f, Drop == true -> Op = del(X)
    ;   Op = put(X, V)
    ).

plain_effect(D, X := V, X-V) :-
    own_value(D, V),
    (   atom(X) -> true
    ;   compound(X), X =.. [_|Args], maplist(own_value(D), Args)
    ).

assert_all(Cs, D) :- forall(member(C, Cs), assertz(D:C)).

%  '$recursive'(N, A): task N/A can appear in its own refinement;
%  '$left_recursive'(N, A): as the first step of it, through first steps
%  only (so possibly in the same state).
assert_recursive_tasks(D) :-
    cyclic_tasks(D, sub_term, Rec),
    forall(member(N/A, Rec), assertz(D:'$recursive'(N, A))),
    cyclic_tasks(D, first_statement, LRec),
    forall(member(N/A, LRec), assertz(D:'$left_recursive'(N, A))).

%  cyclic_tasks(+D, +Step, -Tasks): the tasks N/A that reach themselves in
%  the graph whose edges go from a task to the tasks its method bodies
%  name, as call(Step, Sub, Body) finds them.
cyclic_tasks(D, Step, Rec) :-
    findall(N/A-M/B, ( D:'$method'(task, T, _, _, Body, _, _), functor(T, N, A),
                       call(Step, S, Body), callable(S), functor(S, M, B),
                       D:'$method'(task, T2, _, _, _, _, _), functor(T2, M, B) ), Edges0),
    sort(Edges0, Edges),
    findall(N/A, ( member(N/A-_, Edges), reaches(Edges, N/A, N/A) ), Rec0),
    sort(Rec0, Rec).

%  The statement a body runs first (a task there is refined in the state
%  the method starts in).
first_statement(F, B) :- nonvar(B), first_statement_(B, F).
first_statement_([S|_], F) :- !, nonvar(S), first_statement_(S, F).
first_statement_(S, S).

reaches(Edges, From, To) :- reaches(Edges, [From], [], To).
reaches(Edges, [X|Xs], Seen, To) :-
    findall(Y, member(X-Y, Edges), Ys),
    (   memberchk(To, Ys) -> true
    ;   subtract(Ys, Seen, New0), subtract(New0, [X|Xs], New),
        append(Xs, New, Queue),
        reaches(Edges, Queue, [X|Seen], To)
    ).

ensure_defined(D) :-
    forall(member(P, ['$type'/1, '$isa'/2, '$sv'/5, '$command'/2, '$action'/4, '$method'/7,
                      '$derived'/2, '$init'/2, '$init_state'/1, '$world'/2, '$task'/3, '$event'/2,
                      '$goal'/1, '$goal_atom'/1, '$lifted'/0, '$recursive'/2, '$left_recursive'/2, '$ground_actions'/1,
                      '$test'/3, '$view'/2, '$view_obj'/3, '$derived_c'/2, '$method_src'/5, '$action_src'/4, '$lookahead'/3, '$writes'/2, '$answer'/7, '$closed'/5, '$answered'/4, '$table'/4, '$called'/1, '$body_assigns'/0, '$closed_slot'/3, '$closed_slots'/1,
                      '$reach_goal'/2, '$reach_sub'/3, '$reach_mono'/2, '$act_needs'/2, '$link'/2, '$near'/2, '$free_method'/2, '$focus_near'/3,
                      '$rigid'/2, '$rigid_set'/2, '$one_model'/2, '$sreach_miss'/2, '$sreach_breaks'/2,
                      '$sreach_above'/2, '$sreach_args'/1, '$sreach_pat'/3, '$sreach_ach'/2, '$hr_on'/0, '$hr_reach'/2, '$hf_on'/0, '$hr_feasible'/2]),
           ( P = N/A, functor(H, N, A), ( predicate_property(D:H, defined) -> true ; dynamic(D:N/A) ) )).

%  Var-Type for each parameter not in the task, sharing the variables.
param_types([], _, _, _, _, []).
param_types([V|Vs], T, Typed, Env, Where, VTs) :-
    (   \+ occurs_in(V, T),
        (   member(V1-Ty, Typed), V1 == V -> true
        ;   inferred_type(Env, V, Where, Ty)
        )
    ->  VTs = [V-Ty|VTs1]
    ;   VTs = VTs1
    ),
    param_types(Vs, T, Typed, Env, Where, VTs1).

%  Name=Var for each parameter, sharing the variables (no copy).
param_bindings([], _, []).
param_bindings([V|Vs], VNs, Bs) :-
    (   member(N=V1, VNs), V1 == V -> Bs = [N=V|Bs1] ; Bs = Bs1 ),
    param_bindings(Vs, VNs, Bs1).

assert_decl(d(action/3, [H, Pre, Eff], _), _, D) :- !, assertz(D:'$action'(H, Pre, Eff, 1)).
assert_decl(d(action/4, [H, Pre, Eff, Cost], _), _, D) :- !, assertz(D:'$action'(H, Pre, Eff, Cost)).
assert_decl(d(method/4, [H0, T, Pre, Body], C), Env, D) :- !,
    strip_head(H0, H, Typed),
    H =.. [_|Ps],
    param_types(Ps, T, Typed, Env, T-Pre-Body, Types),
    C = c(_, _, _, VNs),
    param_bindings(Ps, VNs, Bindings),
    (   T = event(E) -> Kind = event, Target = E
    ;   T = achieve(G) -> Kind = goal, Target = G
    ;   Kind = task, Target = T
    ),
    assertz(D:'$method'(Kind, Target, H, Pre, Body, Types, Bindings)).
assert_decl(d(derived/2, [H, T], _), _, D) :- !, assertz(D:'$derived'(H, T)).
assert_decl(d(goal/1, [G], _), Env, D) :- !,
    assertz(D:'$goal'(G)),
    (   is_list(G)
    ->  forall(( member(A, G), ground(A), is_sv(Env, A) ), assertz(D:'$goal_atom'(A)))
    ;   true
    ).
assert_decl(d(parameters/1, [lifted], _), _, D) :- !, assertz(D:'$lifted').
assert_decl(d(init/2, [SV, V], _), _, D) :- !, assertz(D:'$init'(SV, V)).
assert_decl(d(world/2, [SV, V], _), _, D) :- !, assertz(D:'$world'(SV, V)).
assert_decl(d(task/1, [T], C), _, D) :- !, clause_pos(C, off(O)), assertz(D:'$task'(T, 0, O)).
assert_decl(d(task/2, [T, Tm], C), _, D) :- !, clause_pos(C, off(O)), assertz(D:'$task'(T, Tm, O)).
assert_decl(d(event/2, [E, Tm], _), _, D) :- !, assertz(D:'$event'(E, Tm)).
assert_decl(d(rigid, H, c(Cl, _, _, _)), _, D) :- !,
    assertz(D:Cl),
    functor(H, N, A),
    (   current_predicate(D:'$rigid'/2), D:'$rigid'(N, A) -> true ; assertz(D:'$rigid'(N, A)) ).
assert_decl(_, _, _).

%! domain_initial_state(+D, -S0) is det.
%  The actor's initial state: the problem's init/2 facts.
%  Made once and kept as '$init_state'/1 ('$init' facts come only from
%  loading): reading it copies a term, where building it puts the entries
%  into a tree one by one (at 100 blocks, 7.8 M instructions against
%  0.3 M, of a planning call's 191 M).
domain_initial_state(D, S) :-
    (   D:'$init_state'(S0)
    ->  S = S0
    ;   findall(SV-V, D:'$init'(SV, V), Pairs),
        state_from_pairs(Pairs, S),
        assertz(D:'$init_state'(S))
    ).
