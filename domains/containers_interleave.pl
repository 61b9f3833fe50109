% The notes' interleaving example (section 3.3): move c1 to p2 with r1 and
% c3 to p1 with r2, over a ring of three docks where a dock holds one robot
% at a time. Neither task can be done first: each robot blocks the dock
% the other must reach. The plans have to be interleaved (r2 loads c3 and
% steps aside to d3, r1 carries c1 to d2, r2 goes round to d1):
%   rae plan domains/containers_interleave.pl --backend asp
% SeRPE plans the tasks one after the other and finds no plan.

type(robot, [r1, r2]).
type(container, [c1, c2, c3]).
type(pile, [p1, p2, p3]).
type(dock, [d1, d2, d3]).

include('containers/actions.pl').

at(p1, d1).  at(p2, d2).  at(p3, d3).
link(d1, d2). link(d2, d3). link(d3, d1).
adj(X, Y) :- link(X, Y) ; link(Y, X).

% put_in_pile(R, C, P1): robot R puts container C into pile P1.
method(m1_put_in_pile(R, C, P1), put_in_pile(R, C, P1), [pile(C) = P1], []).
method(m2_put_in_pile(R, C, P, D, P1, D1), put_in_pile(R, C, P1),
       [pile(C) = P, at(P, D), at(P1, D1), P \= P1, cargo(R) = nil, top(P) = C],
       [ if(loc(R) \= D, [navigate(R, D)]),
         load(R, C, pos(C), P, D),
         if(loc(R) \= D1, [navigate(R, D1)]),
         unload(R, C, top(P1), P1, D1) ]).

% navigate(R, D): any way round the ring (the other robot may be in the way
% of the shortest one).
method(m1_navigate(R, D), navigate(R, D), [loc(R) = D], []).
method(m2_navigate(R, D, Next), navigate(R, D),
       [loc(R) \= D, adj(loc(R), Next), occupied(Next) = f],
       [ move(R, loc(R), Next), navigate(R, D) ]).

% both at once, as one task
method(m_both, both, [],
       [ concurrent([ put_in_pile(r1, c1, p2), put_in_pile(r2, c3, p1) ]) ]).

% s0: c1 on c2 in p1 at d1, c3 alone in p2 at d2; r1 at d1, r2 at d2.
init(loc(r1), d1).  init(loc(r2), d2).
init(cargo(r1), nil). init(cargo(r2), nil).
init(occupied(d1), t). init(occupied(d2), t). init(occupied(d3), f).
init(pos(c1), c2).  init(pos(c2), nil).  init(pos(c3), nil).
init(pile(c1), p1). init(pile(c2), p1). init(pile(c3), p2).
init(top(p1), c1).  init(top(p2), c3).  init(top(p3), nil).

task(put_in_pile(r1, c1, p2)).
task(put_in_pile(r2, c3, p1)).
