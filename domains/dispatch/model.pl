% Dispatch: trucks on a road map bring packages to their destinations.
% Written the way a precondition is often first written: the type
% generators first, then the tests that tie the objects together. Left to
% right (the Prolog engine) that is a loop over every truck and every pair
% of places; clingo's grounder joins the tests in the order it finds best.
% Instances of deliver/2 on a generated problem:
%   rae generate dispatch 200 -o /tmp/d.pl
%   rae instances /tmp/d.pl --task 'deliver(k1, l2)'                 # Prolog
%   rae instances /tmp/d.pl --task 'deliver(k1, l2)' --backend asp   # clingo
% Problems declare type(truck, ...), type(place, ...), type(package, ...),
% road/2 facts, and init/2 for truck_at/1 and pkg_at/1.

state_var(truck_at(truck), place).
state_var(pkg_at(package), [place | truck]).

action(drive(T, A, B), [truck_at(T) = A, road(A, B)], [truck_at(T) := B]).
action(load(T, K, A), [truck_at(T) = A, pkg_at(K) = A], [pkg_at(K) := T]).
action(unload(T, K, A), [truck_at(T) = A, pkg_at(K) = T], [pkg_at(K) := A]).

% the package is there already
method(m_there(K, Dest), deliver(K, Dest), [pkg_at(K) = Dest], []).

% a truck where the package is, one road from the destination
method(m_direct(K, Dest, T, A), deliver(K, Dest),
       [isa(T, truck), isa(A, place), truck_at(T) = A, pkg_at(K) = A, road(A, Dest)],
       [load(T, K, A), drive(T, A, Dest), unload(T, K, Dest)]).

% a truck one road from the package, which is one road from the destination
method(m_fetch(K, Dest, T, A, B), deliver(K, Dest),
       [isa(T, truck), isa(A, place), isa(B, place),
        truck_at(T) = A, road(A, B), pkg_at(K) = B, road(B, Dest), A \= Dest],
       [drive(T, A, B), load(T, K, B), drive(T, B, Dest), unload(T, K, Dest)]).
