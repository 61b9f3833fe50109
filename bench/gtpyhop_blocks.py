"""GTPyhop side of the blocks-world comparison: plans one generated problem
with GTPyhop's own blocks_htn domain and prints one JSON line.

    python bench/gtpyhop_blocks.py N SEED
Run by bench/vs_gtpyhop.py in a fresh process per size (gtpyhop is a
benchmark-only dependency: pip install gtpyhop).
"""
import contextlib
import io
import json
import resource
import sys
import time

from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from actor.generate import blocks_layout  # noqa: E402

with contextlib.redirect_stdout(io.StringIO()):
    import gtpyhop
    from gtpyhop.examples import blocks_htn  # noqa: F401  (declares the domain)


def main() -> None:
    n, seed = int(sys.argv[1]), int(sys.argv[2])
    blocks, init, goal = blocks_layout(n, seed)
    with contextlib.redirect_stdout(io.StringIO()):
        gtpyhop.current_domain = gtpyhop.find_domain_by_name("blocks_htn") \
            if hasattr(gtpyhop, "find_domain_by_name") else gtpyhop.current_domain
        gtpyhop.verbose = 0
    s = gtpyhop.State("s")
    s.pos = dict(init)
    s.clear = {b: True for b in blocks}
    for b in blocks:
        if init[b] != "table":
            s.clear[init[b]] = False
    s.holding = {"hand": False}
    g = gtpyhop.Multigoal("g")
    g.pos = dict(goal)
    sys.setrecursionlimit(1_000_000)
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        plan = gtpyhop.find_plan(s, [("achieve", g)])
    secs = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"length": len(plan) if plan else None, "seconds": secs, "peak_kb": peak,
                      "plan": [f"{a[0]}({','.join(map(str, a[1:]))})" for a in plan or []]}))


if __name__ == "__main__":
    main()
