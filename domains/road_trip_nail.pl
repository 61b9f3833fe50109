% Drive from a to d; a nail flattens a tire while the car drives to b.
init(at(car1), a).
task(travel(car1, d)).
exogenous(2, tire(car1), flat).
