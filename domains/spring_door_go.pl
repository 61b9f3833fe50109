% r1 must get from the hall into the lab; r2 and r3 can hold the door.
init(at(r1), hall). init(at(r2), hall). init(at(r3), hall).
init(battery(r1), 5). init(battery(r2), 2). init(battery(r3), 2).
task(go_through(r1, d1)).
