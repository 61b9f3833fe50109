% Recovery methods (the notes' caveat on acting with planning): "fix the
% flat tire, get back on the road". A car drives from town to town; a nail
% flattens a tire on the way. No method of travel applies with a flat tire:
% the recovery method for recover(travel(C, T)) changes the tire, and the
% actor refines travel(C, T) again from where it is.

type(car, [car1]).
type(town, [a, b, c, d]).

state_var(at(car), town).
state_var(tire(car), [ok, flat], ok).
state_var(spare(car), boolean, t).

road(a, b). road(b, c). road(c, d).

action(drive(C, X, Y), [at(C) = X, road(X, Y), tire(C) = ok], [at(C) := Y]).
action(change_tire(C), [tire(C) = flat, spare(C) = t], [tire(C) := ok, spare(C) := f]).

method(m_arrived(C, T), travel(C, T), [at(C) = T], []).
method(m_drive(C, T, Y), travel(C, T), [at(C) \= T, road(at(C), Y), tire(C) = ok],
       [ drive(C, at(C), Y), travel(C, T) ]).

% recovery: applicable only in the unexpected state
method(m_fix_flat(C), recover(travel(C, _)), [tire(C) = flat, spare(C) = t],
       [ change_tire(C) ]).

duration(drive(_, _, _), 3).
duration(change_tire(_), 2).
