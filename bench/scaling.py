"""Benchmark: SeRPE on the scalable domains, 10 to 1000 objects.

  containers  the notes' containers model, n containers, a put_in_pile task
              for each: the methods look only at what they touch, so the cost
              per action should stay flat as n grows (no copy of the state
              per step, no scans: state reads and writes are O(log n)).
  blocks      GTPyhop's blocks_htn method structure: move_blocks scans the
              clear blocks for one that can move, so the method itself costs
              O(n) per step and, without views (logic/view.pl), the total
              grows quadratically.

Prints, per size: objects, plan length, nodes, planning seconds, microseconds
per action, load seconds and the peak memory of the process that planned
(each size runs in a fresh process). Not a test.

    python bench/scaling.py [--domain containers|blocks|both] [--sizes 10,...,1000]
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = r"""
import json, resource, sys, time
from actor import load_domain
from actor.generate import GENERATORS
n, seed, path, kind = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
open(path, "w").write(GENERATORS[kind](n, seed))
t0 = time.perf_counter()
dom = load_domain(path) if kind == "containers" else load_domain(sys.argv[6], path)
load_s = time.perf_counter() - t0
r = dom.plan(validate=False, time_limit=float(sys.argv[5]))
errors = dom.validate(r.plan, r.trees) if r.solved else []
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"status": r.status.value, "length": len(r.plan), "nodes": r.stats.nodes,
                  "seconds": r.stats.seconds, "load": load_s, "valid": r.solved and not errors,
                  "peak_kb": peak}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10,20,50,100,200,500,1000")
    ap.add_argument("--domain", default="both", choices=["containers", "blocks", "both"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=300)
    args = ap.parse_args()
    kinds = ["containers", "blocks"] if args.domain == "both" else [args.domain]
    for kind in kinds:
        print(f"\n{kind}")
        run(kind, args)


def run(kind: str, args) -> None:
    print(f"{'objects':>7} {'actions':>8} {'nodes':>8} {'plan s':>9} {'us/action':>10} "
          f"{'load s':>7} {'peak MB':>8}  valid")
    with tempfile.TemporaryDirectory() as tmp:
        for n in map(int, args.sizes.split(",")):
            prob = os.path.join(tmp, f"{kind}{n}.pl")
            p = subprocess.run([sys.executable, "-c", CHILD, str(n), str(args.seed), prob, kind,
                                str(args.time_limit), str(ROOT / "domains" / "blocks.pl")],
                               capture_output=True, text=True, cwd=ROOT)
            if p.returncode != 0:
                print(f"{n:>7}  failed: {p.stderr.strip()[-300:]}")
                continue
            d = json.loads(p.stdout)
            per = d["seconds"] / max(d["length"], 1) * 1e6
            print(f"{n:>7} {d['length']:>8} {d['nodes']:>8} {d['seconds']:>9.3f} {per:>10.1f} "
                  f"{d['load']:>7.2f} {d['peak_kb'] / 1024:>8.1f}  {d['valid']}"
                  + ("" if d["status"] == "solved" else f"  ({d['status']})"))


if __name__ == "__main__":
    main()
