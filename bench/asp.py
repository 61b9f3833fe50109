"""Benchmark: the clingo engine against SeRPE (not a test).

Three tables:

  horizon   the notes' interleaving example (domains/containers_interleave.pl)
            and a generated containers problem: ground size (atoms, rules),
            grounding and solving seconds at each horizon, solved at
            exactly that horizon (the multi-shot solver grows it the same
            way, one part per step)
  engines   generated containers problems with 1 to N put_in_pile tasks:
            SeRPE's time and plan length, the ASP engine's (first plan, the
            first plan by the interleaved search alone, and --optimal),
            their ratio; then the same problems from the command
            line (`rae plan FILE --backend prolog|asp`, start to end)
  dead ends n independent choices checked only at the end: depth-first
            search meets 2^n - 1 failing checks, clingo propagates the check
  instances Instances(M, τ, s0) for put_in_pile on generated problems of
            10 to 200 containers, by the Prolog engine and by clingo (flat
            rules, and the control graph)
  dispatch  Instances of deliver/2 on generated dispatch problems of 10 to
            400 places, whose preconditions list their type generators first
  classical the classical fallback (a goal no method refines, planned with
            the action models) by its two encodings: flat rules
            (logic/flat.pl, SeRPE's default) and the control graph
            (logic/ground.pl, refine.lp's classical frame), on containers
            goals and on generated blocks problems' whole goals

    python bench/asp.py [--max-tasks 4] [--sizes 10,50,100,150,200] [--places 10,25,50,100,200,400]
                        [--blocks 3,4,5,6] [--only classical]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from actor import load_domain  # noqa: E402
from actor.asp import instances_flat, instances_graph, plan_asp, plan_classical  # noqa: E402
from actor.errors import EngineError  # noqa: E402
from actor.generate import blocks_layout, blocks_problem, containers_problem, dispatch_problem  # noqa: E402


def problem(tmp: Path, name: str, text: str):
    """A generated problem written to tmp/name, loaded."""
    f = tmp / name
    f.write_text(text)
    return load_domain(f)


def timed(fn, *args):
    """fn(*args) and the seconds it took."""
    t0 = time.perf_counter()
    out = fn(*args)
    return out, time.perf_counter() - t0


def horizon_table(dom, name: str, horizons) -> None:
    print(f"\n{name}: solved at exactly H steps")
    print(f"{'H':>4} {'status':>12} {'actions':>8} {'atoms':>8} {'rules':>8} {'ground s':>9} {'solve s':>8}")
    for h in horizons:
        r = plan_asp(dom, horizon=h, validate=False, time_limit=60)
        a = r.stats.asp
        size = a.get("ground_size") or {}
        print(f"{h:>4} {r.status.value:>12} {len(r.plan):>8} {size.get('atoms', 0):>8} "
              f"{size.get('rules', 0):>8} {a['grounding_seconds']:>9.3f} {a['solving_seconds']:>8.3f}")


def engines_table(max_tasks: int, tmp: Path) -> None:
    print("\ncontainers with k containers, a put_in_pile task each (seed 7): SeRPE against clingo")
    print(f"{'k':>3} {'serpe s':>8} {'len':>4} {'asp s':>7} {'len':>4} {'ratio':>7} "
          f"{'inter s':>8} {'opt s':>7} {'len':>4} {'proved':>6}")
    for k in range(1, max_tasks + 1):
        dom = problem(tmp, f"c{k}.pl", containers_problem(k, 7))
        s, ts = timed(lambda: dom.plan(validate=False))
        a, ta = timed(lambda: plan_asp(dom, validate=False, time_limit=60))
        _, ti = timed(lambda: plan_asp(dom, validate=False, time_limit=60, sequential=False))
        o, to = timed(lambda: plan_asp(dom, validate=False, optimal=True, time_limit=60))
        print(f"{k:>3} {ts:>8.3f} {len(s.plan):>4} {ta:>7.2f} {len(a.plan):>4} {ta / ts:>7.0f} "
              f"{ti:>8.2f} {to:>7.2f} {len(o.plan):>4} {str(o.stats.asp.get('optimal')):>6}")


def command_line_table(max_tasks: int, tmp: Path) -> None:
    """What a user waits for: `rae plan FILE --backend B` from start to end
    (a fresh Python, the logic engine, the domain read; for asp, clingo in
    its own process under the default memory limit), the least of 2 runs."""
    print("\nthe same problems from the command line (rae plan FILE --backend B; least of 2 runs)")
    print(f"{'k':>3} {'prolog s':>9} {'asp s':>7} {'ratio':>6}")
    for k in range(1, max_tasks + 1):
        f = tmp / f"c{k}.pl"
        f.write_text(containers_problem(k, 7))
        times = []
        for backend in ("prolog", "asp"):
            best = None
            for _ in range(2):
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-m", "actor", "plan", str(f), "--backend", backend,
                                "--time-limit", "60"], capture_output=True, check=False)
                dt = time.perf_counter() - t0
                best = dt if best is None else min(best, dt)
            times.append(best)
        print(f"{k:>3} {times[0]:>9.2f} {times[1]:>7.2f} {times[1] / times[0]:>6.1f}")


def dead_ends_text(n: int) -> str:
    """domains/dead_ends.pl with n choices."""
    text = (ROOT / "domains" / "dead_ends.pl").read_text()
    bits = ", ".join(f"b{i}" for i in range(1, n + 1))
    body = ", ".join(f"choose(b{i})" for i in range(1, n + 1))
    lines = []
    for line in text.splitlines():
        if line.startswith("type(bit,"):
            line = f"type(bit, [{bits}])."
        elif line.startswith("method(m_all,"):
            line = f"method(m_all, all, [], [{body}, check])."
        lines.append(line)
    return "\n".join(lines) + "\n"


def dead_ends_table(sizes, tmp: Path) -> None:
    print("\ndead ends (domains/dead_ends.pl with n choices): SeRPE against clingo, 60 s each")
    print(f"{'n':>3} {'serpe s':>8} {'nodes':>9} {'status':>10} {'asp s':>7} {'status':>8}")
    for n in sizes:
        dom = problem(tmp, f"dead{n}.pl", dead_ends_text(n))
        s, ts = timed(lambda: dom.plan(validate=False, time_limit=60))
        a, ta = timed(lambda: plan_asp(dom, validate=False, time_limit=60))
        print(f"{n:>3} {ts:>8.2f} {s.stats.nodes:>9} {s.status.value:>10} {ta:>7.2f} {a.status.value:>8}")


def instances_sets(instances) -> list:
    return sorted((i.method, sorted(i.bindings.items())) for i in instances)


def instances_table(sizes, tmp: Path) -> None:
    print("\nInstances(M, put_in_pile(c1, p1), s0) on containers with n containers:"
          " Prolog, clingo (flat rules), clingo (control graph)")
    print(f"{'n':>5} {'prolog s':>9} {'flat s':>8} {'graph s':>8} {'same':>5}")
    for n in sizes:
        dom = problem(tmp, f"i{n}.pl", containers_problem(n, 3))
        task = "put_in_pile(c1,p1)"
        p, tp = timed(dom.instances, task)
        a, ta = timed(instances_flat, dom, task)
        try:
            tg = f"{timed(instances_graph, dom, task)[1]:>8.4f}"
        except EngineError:
            tg = f"{'refused':>8}"
        same = instances_sets(p) == instances_sets(a)
        print(f"{n:>5} {tp:>9.4f} {ta:>8.4f} {tg} {str(same):>5}")


def dispatch_table(sizes, tmp: Path) -> None:
    print("\nInstances of the 3 deliver tasks on dispatch problems with n places"
          " (domains/dispatch: type generators first in the preconditions)")
    print(f"{'n':>5} {'instances':>9} {'prolog s':>9} {'flat s':>8} {'speed-up':>9} {'same':>5}")
    for n in sizes:
        text = dispatch_problem(n, 3, tmp)
        dom = problem(tmp, f"d{n}.pl", text)
        tasks = [line[5:-2] for line in text.splitlines() if line.startswith("task(")]
        tp = ta = 0.0
        same, count = True, 0
        for task in tasks:
            p, t = timed(dom.instances, task)
            a, u = timed(instances_flat, dom, task)
            tp, ta = tp + t, ta + u
            same &= instances_sets(p) == instances_sets(a)
            count += len(p)
        print(f"{n:>5} {count:>9} {tp:>9.4f} {ta:>8.4f} {tp / ta:>8.1f}x {str(same):>5}")


def classical_table(blocks_sizes, tmp: Path) -> None:
    print("\nthe classical fallback, achieve(G) with no method: flat rules against the control"
          " graph (program: making it; horizon: actions for flat, stack steps for the graph)")
    print(f"{'goal':>34} {'enc':>5} {'status':>11} {'len':>4} {'H':>3} {'atoms':>7} {'rules':>7} "
          f"{'prog s':>7} {'ground s':>8} {'solve s':>8} {'all s':>7}")
    cont = load_domain(ROOT / "domains" / "containers.pl")
    cases = [(cont, g, g) for g in ("top(p3)=c1", "[top(p1)=c3, top(p3)=c2]",
                                    "[top(p1)=c2, top(p2)=c1]")]
    for n in blocks_sizes:
        _, _, goal = blocks_layout(n, 1)
        g = "[" + ", ".join(f"pos({b})={p}" for b, p in sorted(goal.items())) + "]"
        f = tmp / f"bc{n}.pl"
        f.write_text(blocks_problem(n, 1))
        cases.append((load_domain(ROOT / "domains" / "blocks.pl", f), g, f"blocks {n}: all goal_pos"))
    for dom, goal, name in cases:
        for enc in ("flat", "graph"):
            try:
                r = plan_classical(dom, goal, encoding=enc, time_limit=120)
            except EngineError as e:
                print(f"{name:>34} {enc:>5} refused: {str(e)[:60]}")
                continue
            size = r["ground_size"] or {}
            print(f"{name:>34} {enc:>5} {r['status']:>11} {len(r['plan']):>4} {r['horizon']:>3} "
                  f"{size.get('atoms', 0):>7} {size.get('rules', 0):>7} {r['program_seconds']:>7.3f} "
                  f"{r['grounding_seconds']:>8.3f} {r['solving_seconds']:>8.3f} {r['seconds']:>7.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--max-tasks", type=int, default=4)
    ap.add_argument("--sizes", default="10,50,100,150,200")
    ap.add_argument("--places", default="10,25,50,100,200,400")
    ap.add_argument("--blocks", default="3,4,5,6", help="blocks problems for the classical table")
    ap.add_argument("--only", choices=["classical"], help="print only that table")
    args = ap.parse_args()
    if args.only == "classical":
        with tempfile.TemporaryDirectory() as d:
            classical_table([int(x) for x in args.blocks.split(",")], Path(d))
        return
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        horizon_table(load_domain(ROOT / "domains" / "containers_interleave.pl"),
                      "interleaving example", [4, 6, 8, 9, 12, 16, 20, 30])
        horizon_table(problem(tmp, "c2.pl", containers_problem(2, 7)), "containers, 2 tasks",
                      [5, 9, 10, 15, 20, 30, 40])
        engines_table(args.max_tasks, tmp)
        command_line_table(args.max_tasks, tmp)
        dead_ends_table([8, 12, 16, 18, 20], tmp)
        instances_table([int(x) for x in args.sizes.split(",")], tmp)
        dispatch_table([int(x) for x in args.places.split(",")], tmp)
        classical_table([int(x) for x in args.blocks.split(",")], tmp)


if __name__ == "__main__":
    main()
