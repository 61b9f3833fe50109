% Fetch c1 (position unknown to the robot; the simulated world draws it)
% with half a battery.
init(loc(r1), base).
init(load(r1), nil).
init(pos(c1), unknown).
init(charge(r1), 5).
task(fetch(r1, c1)).
