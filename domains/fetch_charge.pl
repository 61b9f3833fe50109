% Fetch under uncertainty (section 3.4's experiment; after the chargeable
% robot of the RAE/UPOM papers): a robot must find container c1, whose
% position it does not know, and bring it to the base. Every move drains
% the battery by the distance driven; the robot recharges only at the base.
% The sensor misses now and then (perceive fails with probability 0.3), and
% the simulated world puts c1 at a random location in each run.
% Problem: fetch_charge_go.pl.

type(robot, [r1]).
type(container, [c1]).
type(place, [base]).
type(site, [loc1, loc2, loc3, loc4]).
type(location, []).
subtype(place, location).
subtype(site, location).

state_var(loc(robot), location).
state_var(load(robot), [nil | container]).
state_var(pos(container), [unknown, robot | location]).
state_var(view(robot, location), boolean, f).
state_var(charge(robot), integer).

% The sites lie along a corridor from the base.
coord(base, 0). coord(loc1, 1). coord(loc2, 2). coord(loc3, 3). coord(loc4, 4).
dist(A, B, D) :- coord(A, X), coord(B, Y), D is abs(X - Y).
full_charge(10).

action(move_to(R, L), [dist(loc(R), L, D), charge(R) >= D],
       [loc(R) := L, charge(R) := charge(R) - D]).
action(perceive(R, L), [loc(R) = L], [view(R, L) := t]).
action(take(R, C, L), [loc(R) = L, pos(C) = L, load(R) = nil],
       [pos(C) := R, load(R) := C]).
action(put(R, C, L), [loc(R) = L, pos(C) = R], [pos(C) := L, load(R) := nil]).
action(recharge(R), [loc(R) = base, full_charge(F)], [charge(R) := F]).

% What perceiving may show, for a planner that replans when the world
% disagrees: a container whose position is unknown may turn out to be here.
outcome(perceive(_, L), pos(C) = unknown, [pos(C) := L]).

% fetch(R, C): find C, bring it to the base. Method order puts the
% impatient method first: it sets off with whatever charge is left.
method(m_fetch_now(R, C), fetch(R, C), [],
       [ search(R, C), deliver(R, C) ]).
method(m_fetch_charged(R, C), fetch(R, C), [full_charge(F), charge(R) < F],
       [ if(loc(R) \= base, [move_to(R, base)]), recharge(R),
         search(R, C), deliver(R, C) ]).

method(m_deliver(R, C), deliver(R, C), [pos(C) = R],
       [ if(loc(R) \= base, [move_to(R, base)]), put(R, C, base) ]).

% search(R, C): perceive again where the sensor missed, or go and look at a
% site not viewed yet (in corridor order).
method(m_look_again(R, C), search(R, C),
       [pos(C) = unknown, isa(loc(R), site), view(R, loc(R)) = f],
       [ perceive(R, loc(R)), found_or_search(R, C) ]).
method(m_search_at(R, C, L), search(R, C),
       [pos(C) = unknown, isa(L, site), view(R, L) = f],
       [ move_to(R, L), perceive(R, L), found_or_search(R, C) ]).
method(m_search_done(R, C), search(R, C), [pos(C) = R], []).
method(m_go_take(R, C), search(R, C), [isa(pos(C), site)],
       [ if(loc(R) \= pos(C), [move_to(R, pos(C))]), take(R, C, pos(C)) ]).

method(m_found(R, C), found_or_search(R, C), [],
       [ if(pos(C) = loc(R), [take(R, C, loc(R))], [search(R, C)]) ]).

% The simulated platform.
sense(perceive(_, L), pos(C), [pos(C) = L]).
failure_probability(perceive(_, _), 0.3).
world_choice(pos(c1), [loc1, loc2, loc3, loc4]).
duration(move_to(_, _), 2).
% For rollouts (UPOM): a site already viewed does not hide c1.
ruled_out(pos(_), L, [view(r1, L) = t]).
