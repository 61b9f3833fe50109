% A small dispatch problem (domains/dispatch/model.pl).
type(truck, [t1, t2]).
type(place, [l1, l2, l3, l4]).
type(package, [k1, k2]).
include('dispatch/model.pl').
road(l1, l2). road(l2, l1). road(l2, l3). road(l3, l2). road(l3, l4). road(l4, l3).
init(truck_at(t1), l1). init(truck_at(t2), l4).
init(pkg_at(k1), l2). init(pkg_at(k2), l4).
task(deliver(k1, l3)).
task(deliver(k2, l3)).
