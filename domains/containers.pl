% The containers domain of the notes (section 3.3, "Simple deterministic
% domain"): a robot moves containers between piles at docks.
% Plan with:  rae plan domains/containers.pl --task 'put_in_pile(c1,p2)'

type(robot, [r1]).
type(container, [c1, c2, c3]).
type(pile, [p1, p2, p3]).
type(dock, [d1, d2, d3]).

include('containers/model.pl').

% Rigid relations: where the piles are, and the one-lane ring of docks.
at(p1, d1).  at(p2, d2).  at(p3, d2).
link(d1, d2). link(d2, d3). link(d3, d1).
adj(X, Y) :- link(X, Y) ; link(Y, X).

% s0 of the notes.
init(loc(r1), d1).      init(cargo(r1), nil).
init(occupied(d1), t).  init(occupied(d2), f).  init(occupied(d3), f).
init(pos(c1), nil).     init(pos(c2), c3).      init(pos(c3), nil).
init(pile(c1), p1).     init(pile(c2), p2).     init(pile(c3), p2).
init(top(p1), c1).      init(top(p2), c2).      init(top(p3), nil).
