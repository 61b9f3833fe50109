% The fetch domain of the notes (section 3.2): a robot fetches a container
% whose position may be unknown, searching locations it has not viewed yet.
% Problems: fetch_known.pl, fetch_unknown.pl, fetch_sensor_broken.pl,
% fetch_sensor_fails.pl, fetch_emergency.pl. Variants that add methods:
% fetch_goals.pl (fetch through the goal pos(C) \= unknown) and
% fetch_two_searches.pl (a second way to search).

type(robot, [r1]).
type(container, [c1, c2, c3]).
type(location, [loc0, loc1, loc2, loc3]).
type(incident, [i1, i2]).

state_var(loc(robot), location).
state_var(load(robot), [nil | container]).
state_var(pos(container), [unknown, robot | location]).
state_var(view(robot, location), boolean, f).      % has r looked at l?
state_var(sensor(robot), [working, broken], working).
state_var(emergency_handling(robot), boolean, f).
state_var(addressed(incident), boolean, f).

% Descriptive models of the commands.
action(take(R, O, L),
       [load(R) = nil, loc(R) = L, pos(O) = L],
       [load(R) := O, pos(O) := R]).
action(put(R, O, L),
       [loc(R) = L, pos(O) = R],
       [load(R) := nil, pos(O) := L]).
action(move_to(R, L),
       [],
       [loc(R) := L]).
% perceive needs a working sensor. The model cannot say what will be seen
% (if we knew that, perceiving would not be needed): it only records the
% view. So SeRPE can plan through search only when the container's
% position is already known.
action(perceive(R, L),
       [loc(R) = L, sensor(R) = working],
       [view(R, L) := t]).
% What perceiving may show, for planners that replan when the world
% disagrees (acting with planning): a container whose position is unknown
% may be at the place perceived. `rae plan` does not assume it.
outcome(perceive(_, L), pos(C) = unknown, [pos(C) := L]).
action(address_emergency(R, L, I),
       [loc(R) = L],
       [addressed(I) := t, emergency_handling(R) := f]).

% fetch(R, C): bring container C onto robot R. The robot is a resource:
% while one stack drives it, another waits (or preempts, if its priority
% is higher); it is released when the method's element ends.
method(m_fetch(R, C), fetch(R, C),
       [],
       [ acquire(R),
         if(pos(C) = unknown,
            [search(R, C)],
            if(loc(R) = pos(C),
               [take(R, C, pos(C))],
               [move_to(R, pos(C)), take(R, C, pos(C))])) ]).

% search(R, C): look at the locations not viewed yet, one by one.
method(m_search(R, C), search(R, C),
       [pos(C) = unknown],
       [ if(some(L, view(R, L) = f),
            [ move_to(R, L),
              perceive(R, L),
              if(pos(C) = L, [take(R, C, L)], [search(R, C)]) ],
            [fail]) ]).

% m-find-where: a method for the goal pos(C) \= unknown.
method(m_find_where(R, C), achieve(pos(C) \= unknown),
       [],
       [ while(some(L, view(R, L) = f),
               [ move_to(R, L), perceive(R, L) ]) ]).

% m-emergency: a method for the event emergency(L, I). R is bound by the
% precondition (any robot not already handling an emergency).
method(m_emergency(R, L, I), event(emergency(L, I)),
       [emergency_handling(R) = f],
       [ acquire(R),
         emergency_handling(R) := t,
         if(load(R) \= nil, [put(R, load(R), loc(R))]),
         move_to(R, L),
         address_emergency(R, L, I) ]).

% The simulated platform (used by `rae act`): perceiving at L reveals the
% containers the world has at L; an emergency outranks fetching.
sense(perceive(_, L), pos(C), [pos(C) = L]).
priority(event(emergency(_, _)), 10).
duration(move_to(_, _), 2).
