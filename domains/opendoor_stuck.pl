% Door d1 is stuck in the world (the robot does not know it).
world(stuck(d1), t).
task(opendoor(r1, d1)).
