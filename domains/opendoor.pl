% Opening doors (notes 3.1): one task, opendoor(R, D), and methods for
% unlatching and throwing wide three kinds of door; the precondition of
% each method picks the kind it knows:
%   d1  rotating, hinge on the left, opens toward the robot, lever handle
%   d2  rotating, hinge on the right, opens away from the robot, knob
%   d3  sliding, pull handle

type(robot, [r1]).
type(door, [d1, d2, d3]).
type(location, [hall, room1, room2, room3]).
type(handle, [h1, h2, h3]).

% Rigid relations
adj(hall, d1). adj(hall, d2). adj(hall, d3).
handle(d1, h1). handle(d2, h2). handle(d3, h3).
side(d1, left). side(d2, right). side(d3, left).
door_kind(d1, rotate). door_kind(d2, rotate). door_kind(d3, slide).
toward_side(hall, d1).          % d1 opens toward the hall
away_side(hall, d2).            % d2 opens away from the hall
handle_kind(h1, lever). handle_kind(h2, knob). handle_kind(h3, pull_handle).
leads_to(d1, room1). leads_to(d2, room2). leads_to(d3, room3).

state_var(loc(robot), location).
state_var(door_status(door), [closed, cracked, open], closed).
state_var(latch(door), [latched, unlatched], latched).
state_var(reachable(robot, handle), boolean, f).
state_var(distance(robot, handle), integer, 2).
state_var(grasping(robot), [nil | handle], nil).
state_var(monitoring(robot), [nil | door], nil).

% Commands and their descriptive models
action(move_close(R, H), [distance(R, H) > 0],
       [distance(R, H) := distance(R, H) - 1,
        if(distance(R, H) =< 1, [reachable(R, H) := t])]).
action(monitor_status(R, D), [monitoring(R) = nil], [monitoring(R) := D]).
action(end_monitor_status(R, D), [monitoring(R) = D], [monitoring(R) := nil]).
action(grasp(R, O), [reachable(R, O), grasping(R) = nil], [grasping(R) := O]).
action(ungrasp(R, O), [grasping(R) = O], [grasping(R) := nil]).
action(turn(R, O, _Angle),
       [grasping(R) = O, handle(D, O), handle_kind(O, K), member(K, [lever, knob])],
       [latch(D) := unlatched]).
action(pull(R, _Force),
       [grasping(R) = O, handle(D, O), latch(D) = unlatched],
       [if(door_status(D) = closed, [door_status(D) := cracked])]).
action(push(R, _Force),
       [grasping(R) = O, handle(D, O), latch(D) = unlatched],
       [if(door_status(D) = closed, [door_status(D) := cracked])]).
action(move_by(R, _Distance),
       [grasping(R) = O, handle(D, O), door_status(D) = cracked],
       [door_status(D) := open, grasping(R) := nil]).
action(slide(R, O, _Distance),
       [grasping(R) = O, handle(D, O), door_kind(D, slide)],
       [door_status(D) := open, grasping(R) := nil]).

% m-opendoor, as in the notes
method(m_opendoor(R, D, L, H), opendoor(R, D),
       [loc(R) = L, adj(L, D), handle(D, H)],
       [ while(\+ reachable(R, H), [move_close(R, H)]),
         monitor_status(R, D),
         if(door_status(D) = closed, [unlatch(R, D), throw_wide(R, D)]),
         end_monitor_status(R, D) ]).

% Unlatching
method(m1_unlatch(R, D, L, O), unlatch(R, D),
       [loc(R) = L, toward_side(L, D), side(D, left), door_kind(D, rotate),
        handle(D, O), handle_kind(O, lever)],
       [ grasp(R, O), turn(R, O, alpha1), pull(R, val1),
         if(door_status(D) = cracked, [ungrasp(R, O)], [fail]) ]).
method(m2_unlatch(R, D, L, O), unlatch(R, D),
       [loc(R) = L, away_side(L, D), side(D, right), door_kind(D, rotate),
        handle(D, O), handle_kind(O, knob)],
       [ grasp(R, O), turn(R, O, alpha2), push(R, val1),
         if(door_status(D) = cracked, [ungrasp(R, O)], [fail]) ]).
method(m3_unlatch(D), unlatch(_, D),       % a sliding door has no latch
       [door_kind(D, slide)],
       []).

% Throwing the door wide open
method(m1_throw_wide(R, D, L, O), throw_wide(R, D),
       [loc(R) = L, toward_side(L, D), side(D, left), door_kind(D, rotate),
        handle(D, O), door_status(D) = cracked],
       [ grasp(R, O), pull(R, val1), move_by(R, val2) ]).
method(m2_throw_wide(R, D, L, O), throw_wide(R, D),
       [loc(R) = L, away_side(L, D), side(D, right), door_kind(D, rotate),
        handle(D, O), door_status(D) = cracked],
       [ grasp(R, O), push(R, val1), move_by(R, val2) ]).
method(m3_throw_wide(R, D, O), throw_wide(R, D),
       [door_kind(D, slide), handle(D, O), door_status(D) = closed],
       [ grasp(R, O), slide(R, O, full) ]).

init(loc(r1), hall).

% When the door is stuck, pulling fails; a person can be asked to help,
% which any door kind allows (the fallback a Retry of unlatch finds).
state_var(stuck(door), boolean, f).
action(call_for_help(_R, D), [],
       [latch(D) := unlatched, door_status(D) := cracked, stuck(D) := f]).
method(m4_unlatch(R, D), unlatch(R, D),
       [door_kind(D, rotate), door_status(D) = closed],
       [ if(grasping(R) \= nil, [ungrasp(R, grasping(R))]), call_for_help(R, D) ]).

% The simulated platform: pulling or pushing a stuck door fails.
fails_if(pull(R, _), [grasping(R) = O, handle(D, O), stuck(D) = t]).
fails_if(push(R, _), [grasping(R) = O, handle(D, O), stuck(D) = t]).
