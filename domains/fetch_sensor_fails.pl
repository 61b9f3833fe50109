% The notes' example: pos(c2) is unknown to the robot (c2 is at loc3), and
% the sensor fails when the robot perceives (the robot believes it works).
init(loc(r1), loc0).
init(load(r1), nil).
init(pos(c1), loc1).
init(pos(c2), unknown).
init(pos(c3), loc2).
world(pos(c2), loc3).
world(sensor(r1), broken).
task(fetch(r1, c2)).
