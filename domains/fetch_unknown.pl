% Fetch with pos(c2) unknown to the robot but a working sensor: what acting
% (Rae) must solve by searching. The true world has c2 at loc3.
init(loc(r1), loc0).
init(load(r1), nil).
init(pos(c1), loc1).
init(pos(c2), unknown).
init(pos(c3), loc2).
world(pos(c2), loc3).
task(fetch(r1, c2)).
