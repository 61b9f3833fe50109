% The containers model of the notes (section 3.3): the methods, over the
% state variables and action models of actions.pl. Objects, the layout
% (at/2, adj/2) and the state come from the file that includes this one:
% ../containers.pl (the notes' s0) or a generated problem (rae generate
% containers N).

include('actions.pl').

% next_hop(From, To, Next): the first move of a shortest route, a derived
% rigid relation computed by breadth-first search over adj/2.
next_hop(From, To, Next) :- From \== To, bfs([[From]], To, [From], Path), Path = [_, Next|_].
bfs([[To|Rest]|_], To, _, Path) :- !, reverse([To|Rest], Path).
bfs([[X|Rest]|Queue], To, Seen, Path) :-
    findall([Y, X|Rest], (adj(X, Y), \+ memberchk(Y, Seen)), New),
    findall(Y, member([Y|_], New), Ys), append(Seen, Ys, Seen1),
    append(Queue, New, Queue1),
    bfs(Queue1, To, Seen1, Path).

% put_in_pile(C, P1): put container C into pile P1 if it is not there.
method(m1_put_in_pile(C, P1), put_in_pile(C, P1),
       [pile(C) = P1],
       []).
method(m2_put_in_pile(R, C, P, D, P1, D1), put_in_pile(C, P1),
       [pile(C) = P, at(P, D), at(P1, D1), P \= P1, cargo(R) = nil],
       [ if(loc(R) \= D, [navigate(R, D)]),
         uncover(C),
         load(R, C, pos(C), P, D),
         if(loc(R) \= D1, [navigate(R, D1)]),
         unload(R, C, top(P1), P1, D1) ]).

% put_in_pile(C, P1) when a robot already carries C: a state that acting
% reaches (after load, a lookahead actor plans again from there).
method(m3_put_in_pile(R, C, P1, D1), put_in_pile(C, P1),
       [pos(C) = R, isa(R, robot), at(P1, D1)],
       [ if(loc(R) \= D1, [navigate(R, D1)]),
         unload(R, C, top(P1), P1, D1) ]).

% Recovery (see README, "Recovery methods"): a robot that carries another
% container when no method applies puts it down here, on a pile other than
% the one of the container to move.
method(m_put_aside(R, C1, P, D), recover(put_in_pile(C, _)),
       [isa(R, robot), cargo(R) = C1, C1 \= nil, C1 \= C, loc(R) = D, at(P, D),
        pile(C) \= P],
       [ unload(R, C1, top(P), P, D) ]).

% uncover(C): remove everything that is on C.
method(m1_uncover(C), uncover(C),
       [top(pile(C)) = C],
       []).
method(m2_uncover(R, C, P, P1, D), uncover(C),
       [pile(C) = P, top(P) \= C, at(P, D), at(P1, D), P1 \= P,
        loc(R) = D, cargo(R) = nil],
       [ while(top(P) \= C,
               [ C1 := top(P),
                 load(R, C1, pos(C1), P, D),
                 unload(R, C1, top(P1), P1, D) ]) ]).

% navigate(R, D): follow a route to dock D.
method(m1_navigate(R, D), navigate(R, D),
       [loc(R) = D],
       []).
method(m2_navigate(R, D, Next), navigate(R, D),
       [loc(R) \= D, next_hop(loc(R), D, Next)],
       [ move(R, loc(R), Next), navigate(R, D) ]).

