% Deliveries: robots carry containers between locations. A scalable model
% for acting benchmarks; problems come from `rae generate deliveries N`
% (they declare the robots, containers and locations, and the tasks with
% their arrival times).

state_var(loc(robot), location).
state_var(load(robot), [nil | container], nil).
state_var(pos(container), [robot | location]).

action(move_to(R, L), [], [loc(R) := L]).
action(take(R, C, L), [load(R) = nil, loc(R) = L, pos(C) = L],
       [load(R) := C, pos(C) := R]).
action(put(R, C, L), [loc(R) = L, pos(C) = R], [load(R) := nil, pos(C) := L]).

% deliver(C, L): a robot brings C to L; the robot is held for the whole
% delivery, so deliveries by one robot never interleave. A robot no other
% stack holds is preferred (free/1); else the first robot, waited for.
method(m_deliver_free(R, C, L), deliver(C, L),
       [pos(C) \= L, isa(R, robot), free(R)],
       [ acquire(R),
         if(loc(R) \= pos(C), [move_to(R, pos(C))]),
         take(R, C, pos(C)),
         if(loc(R) \= L, [move_to(R, L)]),
         put(R, C, L) ]).
method(m_deliver(R, C, L), deliver(C, L),
       [pos(C) \= L, isa(R, robot)],
       [ acquire(R),
         if(loc(R) \= pos(C), [move_to(R, pos(C))]),
         take(R, C, pos(C)),
         if(loc(R) \= L, [move_to(R, L)]),
         put(R, C, L) ]).
method(m_delivered(C, L), deliver(C, L), [pos(C) = L], []).

% The simulated platform: grasping sometimes fails, moves take time.
failure_probability(take(_, _, _), 0.05).
duration(move_to(_, _), 3).
