"""GTPyhop and our SeRPE side by side on the same blocks-world HTN.

The method structure is GTPyhop's own blocks_htn example (m_moveblocks,
m_take, m_put); ours is domains/blocks.pl, written after it. For each size
both plan the same generated problem, each in a fresh process; the script
prints their times (the fastest of --repeat fresh processes each, the two
planners alternating; --small-repeat up to 50 blocks), peak
memory, the ratio, our search's own time (the planning call without the
bridge and the answer's text), and whether the two plans are the same. Needs gtpyhop (`pip install gtpyhop`, or `make bench-gtpyhop`).
Not a test.

    python bench/vs_gtpyhop.py [--sizes 10,20,50,100,200,500,1000] [--seed 1] [--repeat 3]
                               [--small-repeat 10]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

OURS = r"""
import json, resource, sys, tempfile, time
from pathlib import Path
from actor import load_domain
from actor.generate import blocks_problem
n, seed = int(sys.argv[1]), int(sys.argv[2])
with tempfile.TemporaryDirectory() as tmp:
    p = Path(tmp) / "b.pl"
    p.write_text(blocks_problem(n, seed))
    dom = load_domain(sys.argv[3], p)
    t0 = time.perf_counter()
    r = dom.plan(validate=False, time_limit=600)
    secs = time.perf_counter() - t0
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"seconds": secs, "search": r.stats.seconds, "peak_kb": peak, "plan": r.plan,
                  "status": r.status.value}))
"""


def run(cmd: list[str]) -> dict:
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd[:3])}...\n{p.stderr[-800:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def best_pair(g_cmd: list[str], o_cmd: list[str], repeat: int) -> tuple[dict, dict]:
    """The fastest of `repeat` runs of each planner, the two alternating
    (this machine's speed varies from minute to minute, for each planner
    differently; alternating puts both in the same minutes, and the
    minimum is the least disturbed run)."""
    gs, os_ = [], []
    for _ in range(max(1, repeat)):
        gs.append(run(g_cmd))
        os_.append(run(o_cmd))
    return min(gs, key=lambda r: r["seconds"]), min(os_, key=lambda r: r["seconds"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10,20,50,100,200,500,1000")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3,
                    help="fresh processes per size and planner; the fastest counts")
    ap.add_argument("--small-repeat", type=int, default=10,
                    help="the same for sizes up to 50 blocks, where a plan takes milliseconds "
                         "and a disturbed run weighs most")
    args = ap.parse_args()
    try:
        import contextlib
        import io
        with contextlib.redirect_stdout(io.StringIO()):
            import gtpyhop  # noqa: F401
    except ImportError:
        raise SystemExit("gtpyhop is not installed: pip install gtpyhop (or make bench-gtpyhop)")
    print(f"{'blocks':>6} {'actions':>8} {'GTPyhop s':>10} {'SeRPE s':>9} {'speed-up':>9} "
          f"{'search s':>9} {'GTPyhop MB':>10} {'SeRPE MB':>9} {'same plan':>9}")
    for n in map(int, args.sizes.split(",")):
        g, o = best_pair([sys.executable, str(ROOT / "bench" / "gtpyhop_blocks.py"), str(n), str(args.seed)],
                         [sys.executable, "-c", OURS, str(n), str(args.seed),
                          str(ROOT / "domains" / "blocks.pl")],
                         args.small_repeat if n <= 50 else args.repeat)
        print(f"{n:>6} {len(o['plan']):>8} {g['seconds']:>10.3f} {o['seconds']:>9.3f} "
              f"{g['seconds'] / o['seconds']:>8.2f}x {o['search']:>9.3f} {g['peak_kb'] / 1024:>10.1f} "
              f"{o['peak_kb'] / 1024:>9.1f} {str(o['plan'] == g['plan']):>9}")


if __name__ == "__main__":
    main()
