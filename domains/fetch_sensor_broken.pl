% Fetch with pos(c2) unknown and the sensor known to be broken in advance:
% SeRPE infers that search(r1, c2) cannot succeed, so fetch has no plan.
% The true world (for the simulated platform) has c2 at loc3.
init(loc(r1), loc0).
init(load(r1), nil).
init(pos(c1), loc1).
init(pos(c2), unknown).
init(pos(c3), loc2).
init(sensor(r1), broken).
world(pos(c2), loc3).
task(fetch(r1, c2)).

