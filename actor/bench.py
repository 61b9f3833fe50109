"""`rae bench ipc`: the planning competition's total-order problems.

Each problem is planned in a fresh process (a memory limit and a wall-clock
limit around it), its plan checked by our validator, and scored with the
competition's agile score: 1 if solved in under a second, else
1 - log(t) / log(1800) (t in seconds), 0 if unsolved.
"""
from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import re
import resource
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable, Optional

from .hddl import hddl_kind

#  The time counted is reading, translating and planning; the validation
#  that follows is not (the competition validates outside the planner). What
#  is validated is the plan as the competition's format prints it, read
#  back (`rae verify`): the text another verifier would be given.
CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from actor import load_domain
from actor.ipc import ipc_plan
dom = load_domain(sys.argv[1], sys.argv[2])
limit, backend, memory_mb = float(sys.argv[3]), sys.argv[4], int(sys.argv[5])
if backend == "asp":            # clingo in a process of its own, within this one's limit
    from actor.asp import plan_asp
    r = plan_asp(dom, time_limit=limit, validate=False, memory_limit_mb=memory_mb)
elif backend == "portfolio":
    from actor.portfolio import plan_portfolio
    r = plan_portfolio(dom, time_limit=limit)
else:
    r = dom.plan(time_limit=limit, validate=False)
r.flat_trees()   # the decomposition is part of the answer: its text is timed too
seconds = time.perf_counter() - t0
errors = dom.validate_ipc(ipc_plan(r, dom.symbols()))[2] if r.solved else []
print(json.dumps({"status": r.status.value, "length": len(r.plan),
                  "valid": (not errors) if r.solved else None, "errors": errors[:3],
                  "seconds": seconds, "search": r.stats.seconds, "nodes": r.stats.nodes}))
"""


def agile(seconds: Optional[float]) -> float:
    if seconds is None:
        return 0.0
    return 1.0 if seconds < 1 else max(0.0, 1 - math.log(seconds) / math.log(1800))


def problems(root: Path) -> list[tuple[str, Optional[Path], Path]]:
    """(domain name, domain file, problem file) for every problem under
    each folder of root, as the competitions lay them out: one domain.hddl
    beside the problems; one domain per problem (domains/dfile01.hddl for
    problems/pfile01.hddl, pfile10-domain.hddl for pfile10.hddl); HDDL in
    .hddl or .pddl files, told apart by their `(define (domain` or
    `(define (problem`. A problem with no domain to pair it with comes with
    None."""
    out = []
    for d in sorted(p for p in root.iterdir() if p.is_dir()):
        files = sorted(f for f in d.rglob("*") if f.is_file() and f.suffix.lower() in (".hddl", ".pddl"))
        kinds = {f: hddl_kind(f) for f in files}
        doms = [f for f in files if kinds[f] == "domain"]
        for prob in (f for f in files if kinds[f] == "problem"):
            out.append((d.name, domain_for(prob, doms), prob))
    return out


def domain_for(problem: Path, domains: list[Path]) -> Optional[Path]:
    """The domain file that goes with `problem` among `domains`."""
    if len(domains) == 1:
        return domains[0]
    stem = problem.stem.lower()
    names = {f"{stem}-domain", f"{stem}_domain", f"domain-{stem}", f"domain_{stem}"}
    if stem.startswith("p"):
        names.add("d" + stem[1:])
    numbers = re.findall(r"\d+", stem)
    by_name = [f for f in domains if f.stem.lower() in names]
    plain = [f for f in domains if f.stem.lower() == "domain"]
    same_digits = [f for f in domains if numbers and re.findall(r"\d+", f.stem) == numbers]
    for group in (by_name, [f for f in plain if f.parent == problem.parent], plain, same_digits):
        if len(group) == 1:
            return group[0]
    return None


def _limit_memory(gib: float) -> Callable[[], None]:
    """The set-up of a problem's process: its memory limit, and (Linux) its
    end when the thread that started it ends, so that a stopped benchmark
    leaves no planner running."""
    def f():
        b = int(gib * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (b, b))
        with contextlib.suppress(OSError, AttributeError):    # not Linux: no such call
            import ctypes
            ctypes.CDLL(None).prctl(1, signal.SIGKILL)    # PR_SET_PDEATHSIG
    return f


def run_one(domain: Path, problem: Path, time_limit: float, memory_gib: float,
            backend: str = "prolog") -> dict:
    t0 = time.perf_counter()
    try:
        # clingo's own limit: three quarters of the problem's, the rest for
        # the logic engine's control graph in this process
        p = subprocess.run([sys.executable, "-c", CHILD, str(domain), str(problem), str(time_limit),
                            backend, str(int(memory_gib * 1024 * 3 / 4))],
                           capture_output=True, text=True, timeout=3 * time_limit + 60,
                           preexec_fn=_limit_memory(memory_gib))
    except subprocess.TimeoutExpired:
        return {"status": "time_limit", "seconds": None, "length": None, "valid": None}
    wall = time.perf_counter() - t0
    try:
        d = json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        err = (p.stderr.strip().splitlines() or ["crashed"])[-1]
        return {"status": "error", "seconds": None, "length": None, "valid": None, "message": err}
    d["wall"] = wall
    if d["status"] != "solved" or d["seconds"] > time_limit:
        d["seconds"] = None if d["status"] != "solved" else d["seconds"]
    return d


def bench_ipc(root: Path, time_limit: float, out: Optional[Path], jobs: int, memory_gib: float,
              only: Optional[str], echo: Callable[[str], None], backend: str = "prolog") -> list[dict]:
    todo = [t for t in problems(root) if not only or only.lower() in t[0].lower()]
    rows: list[dict] = []

    def work(item):
        dom_name, d, p = item
        if d is None:
            return {"domain": dom_name, "problem": p.name, "status": "error", "valid": None,
                    "seconds": None, "length": None, "score": 0.0,
                    "message": "no domain file to pair this problem with"}
        r = run_one(d, p, time_limit, memory_gib, backend)
        solved = r["status"] == "solved" and r.get("valid") is True and r["seconds"] is not None \
            and r["seconds"] <= time_limit
        row = {"domain": dom_name, "problem": p.name, "status": r["status"], "valid": r.get("valid"),
               "seconds": r["seconds"] if solved else None, "length": r.get("length") if solved else None,
               "score": agile(r["seconds"]) if solved else 0.0, "message": r.get("message", "")}
        if r["status"] == "solved" and r.get("valid") is False:
            row["status"] = "invalid"
            row["message"] = "; ".join(r.get("errors", []))
        elif r["status"] == "solved" and not solved:
            # the search finished within its limit, but reading, translating
            # and planning together took longer than the problem's time
            row["status"] = "time_limit"
            row["message"] = f"solved in {r['seconds']:.1f} s, over the {time_limit:g} s limit"
        return row

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for row in pool.map(work, todo):
            rows.append(row)
            echo(f"{row['domain']:<18} {row['problem']:<16} {row['status']:<12} "
                 + (f"{row['seconds']:7.2f}s  length {row['length']}" if row["seconds"] is not None
                    else row["message"][:80]))
    if out:
        with out.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["domain"])
            w.writeheader()
            w.writerows(rows)
    return rows


def summary(rows: list[dict]) -> str:
    lines = [f"{'domain':<18} {'problems':>8} {'solved':>6} {'invalid':>7} {'mean s':>8} "
             f"{'mean length':>11} {'agile':>7}"]
    doms = sorted({r["domain"] for r in rows})
    tot = [0, 0, 0, 0.0]
    for d in doms:
        rs = [r for r in rows if r["domain"] == d]
        solved = [r for r in rs if r["seconds"] is not None]
        invalid = sum(r["status"] == "invalid" for r in rs)
        mean_s = sum(r["seconds"] for r in solved) / len(solved) if solved else float("nan")
        mean_l = sum(r["length"] for r in solved) / len(solved) if solved else float("nan")
        score = sum(r["score"] for r in rs)
        tot[0] += len(rs); tot[1] += len(solved); tot[2] += invalid; tot[3] += score
        lines.append(f"{d:<18} {len(rs):>8} {len(solved):>6} {invalid:>7} {mean_s:>8.2f} "
                     f"{mean_l:>11.1f} {score:>7.2f}")
    lines.append(f"{'total':<18} {tot[0]:>8} {tot[1]:>6} {tot[2]:>7} {'':>8} {'':>11} {tot[3]:>7.2f}")
    return "\n".join(lines)
