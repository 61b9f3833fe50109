"""The registry of example domains and problems with their expected outcomes.

Each entry: (id, domain, problem or None, task or None, expected status,
expected plan or None, methods expected in the refinement tree in
depth-first order, or None).
"""

EXAMPLES = [
    ("containers", "containers.pl", None, "put_in_pile(c1,p2)", "solved",
     ["load(r1,c1,nil,p1,d1)", "move(r1,d1,d2)", "unload(r1,c1,c2,p2,d2)"],
     ["m2_put_in_pile(r1,c1,p1,d1,p2,d2)", "m1_uncover(c1)", "m2_navigate(r1,d2,d2)",
      "m1_navigate(r1,d2)"]),
    ("containers-already-there", "containers.pl", None, "put_in_pile(c2,p2)", "solved",
     [], ["m1_put_in_pile(c2,p2)"]),
    ("containers-uncover", "containers.pl", None, "put_in_pile(c3,p1)", "solved",
     ["move(r1,d1,d2)", "load(r1,c2,c3,p2,d2)", "unload(r1,c2,nil,p3,d2)",
      "load(r1,c3,nil,p2,d2)", "move(r1,d2,d1)", "unload(r1,c3,c1,p1,d1)"], None),
    ("fetch-known", "fetch.pl", "fetch_known.pl", None, "solved",
     ["move_to(r1,loc3)", "take(r1,c2,loc3)"], ["m_fetch(r1,c2)"]),
    ("fetch-sensor-broken", "fetch.pl", "fetch_sensor_broken.pl", None, "no_plan", None, None),
    ("fetch-emergency", "fetch.pl", "fetch_known.pl", "event(emergency(loc2,i1))", "solved",
     ["move_to(r1,loc2)", "address_emergency(r1,loc2,i1)"], ["m_emergency(r1,loc2,i1)"]),
    ("fetch-goal-holds", "fetch.pl", "fetch_known.pl", "achieve(pos(c2)\\=unknown)", "solved",
     [], []),
    ("opendoor-lever", "opendoor.pl", None, "opendoor(r1,d1)", "solved", None,
     ["m_opendoor(r1,d1,hall,h1)", "m1_unlatch(r1,d1,hall,h1)", "m1_throw_wide(r1,d1,hall,h1)"]),
    ("opendoor-knob", "opendoor.pl", None, "opendoor(r1,d2)", "solved", None,
     ["m_opendoor(r1,d2,hall,h2)", "m2_unlatch(r1,d2,hall,h2)", "m2_throw_wide(r1,d2,hall,h2)"]),
    ("opendoor-sliding", "opendoor.pl", None, "opendoor(r1,d3)", "solved", None,
     ["m_opendoor(r1,d3,hall,h3)", "m3_unlatch(d3)", "m3_throw_wide(r1,d3,h3)"]),
    ("blocks-sussman", "blocks.pl", "blocks_sussman.pl", None, "solved",
     ["unstack(c,a)", "putdown(c)", "pickup(b)", "stack(b,c)", "pickup(a)", "stack(a,b)"], None),
]


def each_example(test):
    """Parametrize `test(name, domain, problem, task)` over the registry."""
    import pytest
    return pytest.mark.parametrize("name,domain,problem,task", [e[:4] for e in EXAMPLES],
                                   ids=[e[0] for e in EXAMPLES])(test)
