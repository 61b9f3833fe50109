% Fetch with every position known: SeRPE finds a plan.
init(loc(r1), loc0).
init(load(r1), nil).
init(pos(c1), loc1).
init(pos(c2), loc3).
init(pos(c3), loc2).
task(fetch(r1, c2)).
