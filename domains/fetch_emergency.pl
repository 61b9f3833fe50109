% An emergency arrives at loc2 while the robot is fetching c2 (at loc3,
% unknown to the robot).
init(loc(r1), loc0).
init(load(r1), nil).
init(pos(c1), loc1).
init(pos(c2), unknown).
init(pos(c3), loc2).
world(pos(c2), loc3).
task(fetch(r1, c2)).
event(emergency(loc2, i1), 4).
