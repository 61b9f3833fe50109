% A spring door (section 3.4's experiment): it closes unless a second robot
% holds it. Every command uses a unit of the acting robot's battery, and
% opening or holding the door fails now and then, so an attempt that could
% not work wastes what later attempts need. Problem: spring_door_go.pl.

type(robot, [r1, r2, r3]).
type(room, [hall, lab]).
type(door, [d1]).

state_var(at(robot), room).
state_var(door_open(door), boolean, f).
state_var(held(door), boolean, f).
state_var(battery(robot), integer, 0).

between_rooms(d1, hall, lab).

% The models know the spring: passing needs the door held open.
action(open_door(R, D), [battery(R) > 0], [door_open(D) := t, battery(R) := battery(R) - 1]).
action(hold(H, D), [battery(H) > 0, door_open(D) = t],
       [held(D) := t, battery(H) := battery(H) - 1]).
action(pass(R, D), [battery(R) > 0, door_open(D) = t, held(D) = t, between_rooms(D, A, B), at(R) = A],
       [at(R) := B, battery(R) := battery(R) - 1]).
action(let_go(H, D), [held(D) = t], [held(D) := f, door_open(D) := f]).

% go_through(R, D): the first method in method order does not know the
% spring. Both are written to work from any state (a door already open is
% not opened again), as lookahead needs.
method(m_push_through(R, D), go_through(R, D), [],
       [ if(door_open(D) = f, [open_door(R, D)]), pass(R, D) ]).
method(m_with_helper(R, H, D), go_through(R, D),
       [isa(H, robot), H \= R, at(H) = at(R), battery(H) > 0],
       [ if(door_open(D) = f, [open_door(R, D)]),
         if(held(D) = f, [hold(H, D)]),
         pass(R, D), let_go(H, D) ]).

% The simulated platform: the door springs shut unless held; opening and
% holding fail now and then.
fails_if(pass(_, D), [held(D) = f]).
failure_probability(open_door(_, _), 0.15).
failure_probability(hold(_, _), 0.15).
% A failed attempt uses the battery too, and a robot that pushes through
% alone lets the door spring shut.
failure_effect(pass(R, D), [door_open(D) := f, battery(R) := battery(R) - 1]).
failure_effect(open_door(R, _), [battery(R) := battery(R) - 1]).
failure_effect(hold(H, _), [battery(H) := battery(H) - 1]).
