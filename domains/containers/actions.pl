% The state variables and action models of the containers domain (section
% 3.3), shared by model.pl (the notes' methods) and ../containers_interleave.pl.

state_var(loc(robot), dock).
state_var(cargo(robot), [nil | container]).
state_var(occupied(dock), boolean).
state_var(pos(container), [nil, robot | container]).   % on a container, on a robot, or at the bottom of a pile
state_var(pile(container), [nil | pile]).
state_var(top(pile), [nil | container]).

% Descriptive action models of the commands.
action(load(R, C, C1, P, D),
       [at(P, D), cargo(R) = nil, loc(R) = D, pos(C) = C1, top(P) = C],
       [cargo(R) := C, pile(C) := nil, pos(C) := R, top(P) := C1]).
action(unload(R, C, C1, P, D),
       [at(P, D), pos(C) = R, loc(R) = D, top(P) = C1],
       [cargo(R) := nil, pile(C) := P, pos(C) := C1, top(P) := C]).
action(move(R, D, D1),
       [adj(D, D1), loc(R) = D, occupied(D1) = f],
       [loc(R) := D1, occupied(D) := f, occupied(D1) := t]).
