:- module(view,
          [ view_spec/5,           % +D, +Test, +Vars, -Spec, -Clauses
            view_answer/6,         % +D, +S, +Id, +Spec, ?Vars, -Answer
            tree_changes/3,        % +T0, +T, -Keys
            noted/2                % +Log, +SV
          ]).
:- use_module(library(assoc)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(ordsets)).

/** <module> Views: scans over a type answered incrementally

A method body often asks for the first object of a type that satisfies
some test of the state, in declaration order:

    if(some(B-D, [isa(B, block), clear(B) = t, movable(B, D)]), ...)

Asked afresh in every state, that scan examines the objects one by one
(GTPyhop's blocks_htn does the same in Python): at 1000 blocks, some 300
status computations for each of the plan's 2,140 steps. Between two
states of one refinement path only a few state variables change, and the
answer for most objects cannot have changed. A *view* keeps, for one such
test, the answer for every object of the type (the first witness, or
none) and the state variables each answer read; asked in a later state,
it finds the entries that differ between the two states' trees
(tree_changes/3, which skips the subtrees the two persistent trees
share, so it costs about the changed entries times the tree's depth),
computes again only the objects whose answers read one of them, and
gives the first object that has a witness.

A test qualifies (view_spec/5, at load time) when it is a conjunction whose
first literal is `isa(X, Type)` for a variable X, or a test `SV = E` of a
state variable with a default whose one variable argument is X (it
enumerates X over the argument's type in the same order), over a type
with at least 16 objects, and its rest does nothing but read the state
(no `free/1`). Its answers are those of the test itself: for each object the
first witness of the rest, the object order that of `'$isa'/2`. The state
variables an answer reads are recorded by evaluating the rest on
`rec(S, Log)`, a state that reads as S does and notes each ground state
variable it is asked for (in failing branches too: the answer depends on
them). A read of a pattern (the entries of `on(_, x)`, say) can change
with entries that did not exist when it was made; a test that makes one
loses its view for good and is evaluated as before.

Views live in the backtrackable global variable `rae_views` (b_setval/2:
no copying, and undone with the search's own backtracking, so a view is
always one made on the current refinement path or an older one);
each records the state tree it answers for, and any state can be brought
up to date from it, near or far. At most 64 views (a test and the values
of its other variables bound when it is asked) are kept per search;
SeRPE's option views(false) turns them off (to measure them; the plans
are the same).
*/

%! view_spec(+D, +Test, +Vars, -Spec, -Clauses) is semidet.
%  Test (with variables Vars, as its compiled clause has them)
%  qualifies for a view: Spec = view(XPos, N, RestId, Bound), the position
%  of the scanned variable in Vars, the number of the type's objects, the
%  id of the compiled clause for the rest of the test, which Clauses holds
%  with the facts '$view_obj'(I, RestId, Object) for the objects in order,
%  and the positions in Vars of the variables that must be bound when the
%  test is asked.
%
%  The scan is `isa(X, Type)` first, or a first literal `SV = E` (or
%  `SV \= E`) whose state variable has a default and has X as its one
%  variable argument: such a read enumerates X over its argument's type in
%  the same order (state_var_value/4), provided the state variable's
%  other arguments are bound when it is asked (Bound), and the literal
%  stays the first of the rest.
view_spec(D, Test, Vars, view(XPos, N, RId, Bound), [('$test'(RId, S, Vars) :- G)|Objs]) :-
    conjuncts(Test, [First|Rest0]),
    scan_generator(First, D, X, Type, Rest0, Rest, Others),
    Rest \== [],
    \+ ( sub_term(T, Rest), nonvar(T), T = free(_) ),
    nth1(XPos, Vars, V), V == X, !,
    findall(P, ( member(O, Others), nth1(P, Vars, W), W == O ), Bound),
    findall(O, D:'$isa'(O, Type), Os0),
    list_to_set(Os0, Os),
    length(Os, N), N >= 16,
    compile:next_id(RId),
    findall('$view_obj'(I, RId, O), nth1(I, Os, O), Objs),
    compile:compile_goal(D, Rest, S, G).

%  scan_generator(+First, +D, -X, -Type, +Rest0, -Rest, -Others): the
%  first literal of a test scans X over Type; Rest is what remains to test
%  for each X, Others the variables that must be bound when it is asked.
scan_generator(isa(X, Type), _, X, Type, Rest, Rest, []) :-
    var(X), atom(Type).
scan_generator(First, D, X, Type, Rest0, [First|Rest0], Others) :-
    First =.. [Op, SV, _], memberchk(Op, [=, \=]),
    compound(SV), compound_name_arguments(SV, Name, Args),
    length(Args, A),
    D:'$sv'(Name, A, ArgTypes, _, default(_)),
    include(var, Args, [X]),                  % one argument is a variable
    nth1(K, Args, Y), Y == X, nth1(K, ArgTypes, Type), D:'$type'(Type),
    exclude(==(X), Args, Args1),
    term_variables(Args1, Others),            % bound when asked: not X itself
    \+ ( member(O, Others), O == X ).

%  conjuncts(+Test, -List): the conjuncts of Test, a list, a `,` chain or
%  some(_, Test).
conjuncts(T, _) :- var(T), !, fail.
conjuncts(some(_, T), L) :- !, conjuncts(T, L).
conjuncts([], []) :- !.
conjuncts([A|B], L) :- !, conjuncts(A, LA), conjuncts(B, LB), append(LA, LB, L).
conjuncts((A, B), L) :- !, conjuncts(A, LA), conjuncts(B, LB), append(LA, LB, L).
conjuncts(T, [T]).

%! view_answer(+D, +S, +Id, +Spec, ?Vars, -Answer) is det.
%  Answer is yes (Vars bound to the first answer of compiled test Id in
%  state S) or no; det, so that what a view learnt in a state whose
%  answer is no is kept (a failing test would take it back). When the scanned
%  variable is unbound and every other variable of Vars is ground or
%  unbound, the test is answered afresh, counting what that costs (in
%  inferences), until 8 answers in a row have cost 500 inferences each on
%  average; from then on its view answers it. After 32 answers the view's
%  cost is compared with that of answering afresh (the average before,
%  and one answer afresh made for the comparison): a view that costs more
%  is dropped, and the bar for making it again doubles; one that costs
%  less is compared again after twice as many answers (up to 1,024). A view that
%  reads a pattern is dropped for good.
view_answer(D, S, Id, Spec, Vars, Answer) :-
    S = state(_, _),
    Spec = view(XPos, _, _, Bound),
    el(XPos, Vars, X), var(X),
    bound_ground(Bound, Vars),
    maplist(key_arg, Vars, KeyArgs),
    (   nb_current(rae_views, C) -> C = vc(K, Views0, Mode) ; K = 0, empty_assoc(Views0), Mode = auto ),
    !,                                       % (rae_views = off: no views)
    Key = Id-KeyArgs,
    (   get_assoc(Key, Views0, E0) -> K1 = K
    ;   K < 64 -> K1 is K + 1, first_entry(Mode, E0)
    ;   K1 = K, E0 = never
    ),
    scan(E0, D, S, Id, Spec, Vars, E, Answer),
    (   E == E0
    ->  true
    ;   put_assoc(Key, Views0, E, Views),
        b_setval(rae_views, vc(K1, Views, Mode))
    ).
view_answer(D, S, Id, _, Vars, Answer) :-
    afresh(D, S, Id, Vars, Answer).

%  first_entry(+Mode, -Entry): a key's entry before its first answer;
%  in mode always (SeRPE's option views(always)) the bar is 0 and the
%  comparison window never ends, so the view is made at once and kept.
first_entry(auto, plain(0, 0, 500)).
first_entry(always, plain(8, 0, 0)).

%  scan(+Entry0, +D, +S, +Id, +Spec, ?Vars, -Entry, -Answer): Answer (yes,
%  with Vars bound, or no) and the key's entry after it:
%  plain(Answers, Inferences, Bar), v(View, AfreshCost, Answers,
%  Inferences, Bar, Window), or never.
scan(never, D, S, Id, _, Vars, never, Answer) :-
    afresh(D, S, Id, Vars, Answer).
scan(plain(Q, Inf, Bar), D, S, Id, Spec, Vars, E, Answer) :-
    (   Q >= 8, Inf >= Bar * Q
    ->  Spec = view(XPos, N, RId, _),
        build(D, S, XPos, N, RId, Vars, View),
        flag(rae_views_built, B, B + 1),     % (counted for the tests)
        Cost is Inf / Q,
        (   Bar =:= 0 -> W = inf ; W = 32 ),
        viewed(View, D, S, Id, Vars, v(View, Cost, 0, 0, Bar, W), E, Answer)
    ;   costed_afresh(D, S, Id, Vars, Answer, Cost),
        (   Q >= 8 -> E = plain(1, Cost, Bar) ; Q1 is Q + 1, Inf1 is Inf + Cost, E = plain(Q1, Inf1, Bar) )
    ).
scan(v(View0, Cost, UQ, UI, Bar, W), D, S, Id, view(XPos, _, RId, _), Vars, E, Answer) :-
    S = state(Tree, _),
    statistics(inferences, I0),
    (   View0 = view(T0, _, _, _, _), same_term(T0, Tree)
    ->  View = View0
    ;   update(D, S, XPos, RId, Vars, View0, View)
    ),
    statistics(inferences, I1),
    UQ1 is UQ + 1, UI1 is UI + I1 - I0,
    (   ( W == inf ; UQ1 < W )
    ->  E1 = v(View, Cost, UQ1, UI1, Bar, W)
    ;   statistics(inferences, I2),          % what afresh costs now
        \+ \+ afresh(D, S, Id, Vars, _),
        statistics(inferences, I3),
        Cost1 is (Cost + I3 - I2) / 2,
        % dropped when its upkeep costs more than twice what answering
        % afresh would: the afresh cost is one state's sample averaged
        % with the last estimate, and a view dropped too soon is built
        % again over every object (1000 blocks: a view dropped at an
        % upkeep of 834 inferences an answer against an estimate of
        % 607, built again 166,000 inferences later; 1.42 G -> 1.48 G
        % instructions a plan, where its estimate had been 1,725 before
        % the tests' reads got cheaper)
        (   UI1 > 2 * Cost1 * UQ1
        ->  Bar1 is Bar * 2, E1 = plain(0, 0, Bar1)
        ;   W1 is min(1024, 2 * W),          % compared less often as it keeps winning
            E1 = v(View, Cost1, 0, 0, Bar, W1)
        )
    ),
    viewed(View, D, S, Id, Vars, E1, E, Answer).

costed_afresh(D, S, Id, Vars, Answer, Cost) :-
    statistics(inferences, I0),
    afresh(D, S, Id, Vars, Answer),
    statistics(inferences, I1),
    Cost is I1 - I0.

%  viewed(+View, ...): the answer from View, or afresh if it had to be
%  dropped.
viewed(off, D, S, Id, Vars, _, never, Answer) :- !,
    retractall(D:'$view'(Id, _)),
    afresh(D, S, Id, Vars, Answer).
viewed(view(_, Sol, _, _, Ans), _, _, _, Vars, E, E, Answer) :-
    (   Sol =\= 0
    ->  I is lsb(Sol), arg(I, Ans, yes(A)), copy_term(A, Vars), Answer = yes
    ;   Answer = no
    ).

afresh(D, S, Id, Vars, Answer) :-
    (   D:'$test'(Id, S, Vars) -> Answer = yes ; Answer = no ).

%  el(+I, +List, -X): X is the I-th element of List (nth1/3 without its
%  argument checks: a view's answer and every evaluation take one).
el(1, [X|_], X) :- !.
el(I, [_|T], X) :- I1 is I - 1, el(I1, T, X).

bound_ground([], _).
bound_ground([P|Ps], Vars) :- el(P, Vars, B), ground(B), bound_ground(Ps, Vars).

key_arg(V, K) :- var(V), !, K = '$free'.
key_arg(V, V) :- ground(V).

%  build(...): the view of the test in state S: every object evaluated.
%  A view is view(Tree, Sol, Dep, Reads, Answers): the state tree it
%  answers for; Sol, an integer whose bit I is set when the object at
%  position I has an answer (the first is its lowest bit set, lsb/1: an
%  AVL of the positions cost 20 inferences an update); Dep, a hash table
%  (dep_get/3) from the term hash of each state variable read to the
%  positions of the objects that read it; Reads and Answers, one argument
%  per object: what it read (an ordered set of term hashes) and its
%  answer (yes(Vars) or no). Dep, Reads and Answers change
%  in place (setarg/3): backtracking undoes that too, in step with the
%  view's Tree and the search's state.
build(D, S, XPos, N, RId, Vars, View) :-
    S = state(Tree, _),
    (   eval_all(1, N, D, S, XPos, RId, Vars, SolPs, RdL, AnsL, DepPs)
    ->  foldl(set_bit, SolPs, 0, Sol),
        Reads =.. [rd|RdL],
        Answers =.. [ans|AnsL],
        msort(DepPs, DepPs1),
        group_pairs_by_key(DepPs1, DepGs),
        dep_from_pairs(DepGs, Dep),
        View = view(Tree, Sol, Dep, Reads, Answers)
    ;   View = off
    ).

set_bit(I, S0, S) :- S is S0 \/ (1 << I).

eval_all(I, N, _, _, _, _, _, [], [], [], []) :- I > N, !.
eval_all(I, N, D, S, XPos, RId, Vars, Sol0, [Rs|Reads], [Res|Ans], Dep0) :-
    eval_at(D, S, XPos, RId, Vars, I, Res, Rs),
    (   Res = yes(_) -> Sol0 = [I|Sol] ; Sol0 = Sol ),
    dep_pairs(Rs, I, Dep0, Dep),
    I1 is I + 1,
    eval_all(I1, N, D, S, XPos, RId, Vars, Sol, Reads, Ans, Dep).

dep_pairs([], _, Ps, Ps).
dep_pairs([SV|SVs], I, [SV-I|Ps0], Ps) :- dep_pairs(SVs, I, Ps0, Ps).

%  eval_at(...): the answer for the I-th object (yes(Vars) with its first
%  witness, or no) and the state variables it read; fails if it read a
%  pattern. The evaluation is undone by backtracking, which takes back
%  everything it made but the answer and the reads it noted (see
%  log_new/1), copied out by nb_setarg/3 (findall/3 cost a tenth more: its
%  bag). Reads past the 32nd that an evaluation cut short by an
%  exception left in the recorded database are taken by the next one that
%  has as many: extra dependencies, which cost a needless evaluation at
%  most.
eval_at(D, S, XPos, RId, Vars, I, Res, Reads) :-
    D:'$view_obj'(I, RId, O),
    Out = out(none),
    \+ ( eval_rec(D, S, XPos, RId, Vars, O, R, Rs), !, nb_setarg(1, Out, R-Rs), fail ),
    arg(1, Out, Res-Reads).                  % (none if it failed: so does this)

eval_rec(D, S, XPos, RId, Vars, O, Res, Reads) :-
    copy_term(Vars, V1),
    el(XPos, V1, O),
    log_new(Log),
    (   D:'$test'(RId, rec(S, Log), V1) -> Res = yes(V1) ; Res = no ),
    arg(1, Log, ok),
    log_reads(Log, Rs0),
    sort(Rs0, Reads).

%  The log of an evaluation: log(Status, N, H1, ..., H32), Status ok or
%  pattern, N the reads so far, Hi the term_hash/2 of the i-th (a read is
%  known by its hash: two state variables that share one only cost a
%  needless evaluation). Reads past the 32nd go to the recorded database.
%  Slots set with nb_setarg/3 and integers: backtracking leaves them, and
%  nothing is copied to the stacks (a compound value would keep them from
%  being taken back).
log_new(Log) :-
    functor(Log, log, 34), nb_setarg(1, Log, ok), nb_setarg(2, Log, 0).

log_reads(Log, Rs) :-
    arg(2, Log, N),
    (   N =< 32
    ->  slots(3, N, Log, Rs, [])
    ;   slots(3, 32, Log, Rs, More),
        findall(H, ( recorded(rae_view_reads, H, Ref), erase(Ref) ), More)
    ).

slots(I, N, Log, Rs0, Rs) :-
    (   I > N + 2 -> Rs0 = Rs
    ;   arg(I, Log, H), Rs0 = [H|Rs1], I1 is I + 1, slots(I1, N, Log, Rs1, Rs)
    ).

%! noted(+Log, +SV) is det.
%  A read of state variable SV noted for the evaluation in progress, in a
%  way backtracking does not undo (in failing branches too: the answer
%  depends on them). A read of a term that is not ground counts as a
%  pattern's.
noted(Log, SV) :-
    term_hash(SV, H),
    (   integer(H)
    ->  arg(2, Log, N0), N is N0 + 1, nb_setarg(2, Log, N),
        (   N =< 32 -> I is N + 2, nb_setarg(I, Log, H) ; recordz(rae_view_reads, H) )
    ;   nb_setarg(1, Log, pattern)
    ).

%  update(...): the view brought from its state to S: the objects whose
%  answers read a state variable that differs are evaluated again.
update(D, S, XPos, RId, Vars, view(T0, Sol0, Dep, Rd, Ans), View) :-
    S = state(T, _),
    tree_changes(T0, T, Ks),
    affected(Ks, Dep, Rd, Is0),
    sort(Is0, Is),
    (   foldl(reeval(D, S, XPos, RId, Vars, Dep, Rd, Ans), Is, Sol0, Sol)
    ->  View = view(T, Sol, Dep, Rd, Ans)
    ;   View = off
    ).

%  affected(+Keys, +Dep, +Rd, -Is): the objects that read one of Keys.
%  Dep may list objects that no longer read a key (reeval/11 adds to it
%  and never takes away); they are dropped from its list here.
affected([], _, _, []).
affected([K|Ks], Dep, Rd, Is) :-
    term_hash(K, H),
    (   dep_get(Dep, H, L0)
    ->  include(reads(Rd, H), L0, L),
        ( L == L0 -> true ; dep_put(Dep, H, L) ),
        append(L, Is1, Is)
    ;   Is = Is1
    ),
    affected(Ks, Dep, Rd, Is1).

reads(Rd, K, I) :- arg(I, Rd, R), ord_memberchk(K, R).

reeval(D, S, XPos, RId, Vars, Dep, Rd, Ans, I, Sol0, Sol) :-
    eval_at(D, S, XPos, RId, Vars, I, Res, New),
    arg(I, Ans, Res0),
    (   Res =@= Res0
    ->  Sol = Sol0
    ;   setarg(I, Ans, Res),
        (   Res = yes(_) -> Sol is Sol0 \/ (1 << I)
        ;   Sol is Sol0 /\ \ (1 << I)
        )
    ),
    arg(I, Rd, Old),
    (   New == Old
    ->  true
    ;   setarg(I, Rd, New),
        ord_subtract(New, Old, Came),
        maplist(depend(Dep, I), Came)
    ).

depend(Dep, I, H) :-
    (   dep_get(Dep, H, L0)
    ->  ( memberchk(I, L0) -> true ; dep_put(Dep, H, [I|L0]) )
    ;   dep_put(Dep, H, [I])
    ).

%  Dep, the reverse index: dep(Mask, Buckets), Buckets a term of 2^k
%  arguments (at least twice as many as the state variables first read),
%  each a list of H-Positions, H the term_hash/2 of a state variable read
%  (see log_new/1), whose bucket is H masked. A
%  bucket changes with setarg/3, so backtracking takes it back. It has no
%  resizing: the state variables read later are few (a view is made once
%  every object has been evaluated). library(hashtable), which it
%  replaces, cost a fifth of keeping a 1000-block view up to date (its
%  argument checks and its resizing, on every call).
dep_from_pairs(Groups, dep(Mask, B)) :-
    length(Groups, N),
    bucket_count(16, N, Size),
    Mask is Size - 1,
    length(Empty, Size), maplist(=([]), Empty),
    B =.. [buckets|Empty],
    maplist(dep_add(Mask, B), Groups).

bucket_count(S0, N, S) :- ( S0 >= 2 * N -> S = S0 ; S1 is 2 * S0, bucket_count(S1, N, S) ).

dep_add(Mask, B, H-L) :-
    I is (H /\ Mask) + 1,
    arg(I, B, Bucket), setarg(I, B, [H-L|Bucket]).

dep_get(dep(Mask, B), H, L) :-
    I is (H /\ Mask) + 1,
    arg(I, B, Bucket),
    bucket_get(Bucket, H, L).

bucket_get([K-V|Ps], H, L) :- ( K =:= H -> L = V ; bucket_get(Ps, H, L) ).

dep_put(dep(Mask, B), H, L) :-
    I is (H /\ Mask) + 1,
    arg(I, B, Bucket0),
    bucket_put(Bucket0, H, L, Bucket),
    setarg(I, B, Bucket).

bucket_put([], H, L, [H-L]).
bucket_put([K-V|Ps], H, L, Out) :-
    (   K =:= H -> Out = [H-L|Ps] ; Out = [K-V|Out1], bucket_put(Ps, H, L, Out1) ).

%! tree_changes(+T0, +T, -Keys) is det.
%  Keys are the keys whose entries differ between AVL trees T0 and T
%  (library(assoc)): present in one only, or with values not ==. Subtrees
%  the two trees share (same_term/2) are skipped, so two trees made one
%  from the other by k updates cost about k times their depth, rotations
%  included. A key may be listed more than once.
tree_changes(T0, T, Ks) :- tc(T0, T, Ks, []).

tc(A, B, Ks0, Ks) :- ( same_term(A, B) -> Ks0 = Ks ; tc_(A, B, Ks0, Ks) ).

%  tc_(+A, +B, ...): A and B are not the same term; a shared child is
%  skipped before a call (most are).
tc_(t(K, VA, _, LA, RA), t(KB, VB, _, LB, RB), Ks0, Ks) :- K == KB, !,
    (   same_term(LA, LB) -> Ks1 = Ks0 ; tc_(LA, LB, Ks0, Ks1) ),
    (   VA == VB -> Ks1 = Ks2 ; Ks1 = [K|Ks2] ),
    (   same_term(RA, RB) -> Ks2 = Ks ; tc_(RA, RB, Ks2, Ks) ).
tc_(A, B, Ks0, Ks) :- it([A], [B], Ks0, Ks).

%  it(+As, +Bs, ...): two in-order sequences of subtrees and entries
%  (e(K, V)), from the same position on, compared.
it([], [], Ks, Ks) :- !.
it([t|As], Bs, Ks0, Ks) :- !, it(As, Bs, Ks0, Ks).
it(As, [t|Bs], Ks0, Ks) :- !, it(As, Bs, Ks0, Ks).
it([], Bs, Ks0, Ks) :- !, all_keys(Bs, Ks0, Ks).
it(As, [], Ks0, Ks) :- !, all_keys(As, Ks0, Ks).
it([A|As], [B|Bs], Ks0, Ks) :- same_term(A, B), !, it(As, Bs, Ks0, Ks).
it([e(KA, VA)|As], [e(KB, VB)|Bs], Ks0, Ks) :- !,
    compare(O, KA, KB),
    (   O == (=)
    ->  ( VA == VB -> Ks1 = Ks0 ; Ks0 = [KA|Ks1] ),
        it(As, Bs, Ks1, Ks)
    ;   O == (<)
    ->  Ks0 = [KA|Ks1], it(As, [e(KB, VB)|Bs], Ks1, Ks)
    ;   Ks0 = [KB|Ks1], it([e(KA, VA)|As], Bs, Ks1, Ks)
    ).
it([A|As], [B|Bs], Ks0, Ks) :-
    (   A = e(_, _)
    ->  expand(B, Bs, Bs1), it([A|As], Bs1, Ks0, Ks)
    ;   B = e(_, _)
    ->  expand(A, As, As1), it(As1, [B|Bs], Ks0, Ks)
    ;   A = t(KA, VA, _, LA, RA), B = t(KB, VB, _, LB, RB), KA == KB
    ->  tc(LA, LB, Ks0, Ks1),                % same key: same ranges each side
        (   VA == VB -> Ks1 = Ks2 ; Ks1 = [KA|Ks2] ),
        it([RA|As], [RB|Bs], Ks2, Ks)
    ;   on_left_spine(A, B)                  % B, shared, starts where A does
    ->  expand(A, As, As1), it(As1, [B|Bs], Ks0, Ks)
    ;   on_left_spine(B, A)
    ->  expand(B, Bs, Bs1), it([A|As], Bs1, Ks0, Ks)
    ;   expand(A, As, As1), expand(B, Bs, Bs1), it(As1, Bs1, Ks0, Ks)
    ).

expand(t(K, V, _, L, R), Rest, [L, e(K, V), R|Rest]).

on_left_spine(t(_, _, _, L, _), B) :-
    (   same_term(L, B) -> true ; L = t(_, _, _, _, _), on_left_spine(L, B) ).

all_keys([], Ks, Ks).
all_keys([X|Xs], Ks0, Ks) :-
    (   X = e(K, _) -> Ks0 = [K|Ks1]
    ;   X == t -> Ks0 = Ks1
    ;   X = t(_, _, _, _, _), assoc_to_keys(X, L), append(L, Ks1, Ks0)
    ),
    all_keys(Xs, Ks1, Ks).
