"""Benchmark: Rae's Progress steps per second over many concurrent stacks.

Runs the deliveries domain (N tasks arriving over time, the stacks of many
robots alive at once) and prints the Progress steps per second (a step is
one call of the logic engine's nextstep for a stack), the bridge calls per
step, and the cost of the bridge itself: the round trip of an empty query
made from the engine thread (how Rae calls) and from another thread.
Target: at least 5,000 steps per second. Not a test.

    python bench/rae_steps.py [--tasks 500] [--seed 1]
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from actor import load_domain
from actor.bridge import PrologBridge
from actor.generate import deliveries_problem
from actor.rae import Rae


class CountingBridge:
    def __init__(self, bridge):
        self.bridge, self.calls = bridge, 0
        self._orig = bridge.call

    def __enter__(self):
        def call(*a):
            self.calls += 1
            return self._orig(*a)
        self.bridge.call = call
        return self

    def __exit__(self, *exc):
        self.bridge.call = self._orig


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=5, help="runs; the median is reported")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "deliveries.pl"
        p.write_text(deliveries_problem(args.tasks, args.seed))
        dom = load_domain(p)
        bridge = PrologBridge.get()
        rates = []
        for _ in range(args.repeat):
            rae = Rae(dom, seed=args.seed)
            with CountingBridge(bridge) as counter:
                t0 = time.perf_counter()
                result = rae.run()
                secs = time.perf_counter() - t0
            rates.append(rae.steps / secs)
        rates.sort()
        median = rates[len(rates) // 2]
    n = 2000
    t0 = time.perf_counter()
    bridge.run_in_engine(lambda: [bridge.call("rae_ping") for _ in range(n)])
    in_engine = (time.perf_counter() - t0) / n * 1e6
    t0 = time.perf_counter()
    for _ in range(n // 4):
        bridge.call("rae_ping")
    cross = (time.perf_counter() - t0) / (n // 4) * 1e6
    ok = sum(t.status.value == "succeeded" for t in result.tasks)
    print(f"tasks {args.tasks}: {ok} succeeded, {result.commands} commands, {result.ticks} ticks, "
          f"{len(result.trace)} trace events")
    print(f"Progress steps        {rae.steps}")
    print(f"seconds               {secs:.3f}")
    print(f"steps per second      {median:,.0f} median of {args.repeat} runs "
          f"(min {rates[0]:,.0f}, max {rates[-1]:,.0f}; target >= 5,000)")
    print(f"bridge calls per step {counter.calls / max(rae.steps, 1):.2f}")
    print(f"bridge round trip     {in_engine:.1f} us from the engine thread (how Rae calls), "
          f"{cross:.1f} us from another thread")
    print(f"time per step         {secs / max(rae.steps, 1) * 1e6:.1f} us, of which bridge calls "
          f"~{counter.calls * in_engine / max(rae.steps, 1):.1f} us")


if __name__ == "__main__":
    main()
