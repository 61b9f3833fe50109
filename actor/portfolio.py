"""The portfolio: SeRPE and the ASP engine at once, each in its own process;
the first valid plan wins and the other engine is stopped. With `optimal`,
the first plan proven optimal wins (only the ASP engine proves it); when
none is, the ASP engine's valid plan (the least cost it found within its
horizon), else SeRPE's.

Each engine runs in a spawned process with its own SWI-Prolog (pyswip is
single-threaded) that reads the domain files itself. An answer that is not
a valid plan (a proof of no plan, a limit) waits for the other engine;
when neither finds one, the more informative answer is returned (no_plan
from SeRPE's exhausted search before a limit).
"""
from __future__ import annotations

import multiprocessing as mp
import time
from multiprocessing.connection import wait
from typing import Optional

from .results import FlatTrees, PlanResult, Stats, Status


def _engine(conn, engine: str, files: list[str], task: Optional[str], opts: dict) -> None:
    from .child import end_with_parent
    end_with_parent()
    try:
        from .domain import load_domain
        dom = load_domain(*files)
        if engine == "prolog":
            r = dom.plan(task, time_limit=opts.get("time_limit"), node_limit=opts.get("node_limit"),
                         depth_limit=opts.get("depth_limit"))
        else:
            from .asp import plan_asp
            depth = opts.get("depth_limit")
            r = plan_asp(dom, task, optimal=opts.get("optimal", False), horizon=opts.get("horizon"),
                         time_limit=opts.get("time_limit"), max_horizon=opts.get("max_horizon", 200),
                         **({} if depth is None else {"max_level": depth + 1}))
        conn.send(("ok", engine, _to_wire(r)))
    except Exception as e:  # reported by the parent
        conn.send(("error", engine, f"{type(e).__name__}: {e}"))


def _to_wire(r: PlanResult) -> dict:
    return {"status": r.status.value, "tasks": r.tasks, "plan": r.plan,
            "trees": r.flat_trees(), "stats": vars(r.stats),
            "valid": r.valid, "errors": r.validation_errors}


def _from_wire(d: dict) -> PlanResult:
    return PlanResult(status=Status(d["status"]), tasks=d["tasks"], plan=d["plan"],
                      trees=FlatTrees(d["trees"]), stats=Stats(**d["stats"]),
                      valid=d["valid"], validation_errors=d["errors"])


def _proven(r: PlanResult) -> bool:
    """An answer of the ASP engine whose cost it proved the least."""
    return r.stats.engine == "asp" and bool((r.stats.asp or {}).get("optimal"))


def plan_portfolio(domain, task: Optional[str] = None, **opts) -> PlanResult:
    """Both engines on `task`; the first valid plan (with `optimal`, the
    first proven optimal, see above). stats.asp (or a `portfolio` entry in
    it) says which engine answered and why."""
    ctx = mp.get_context("spawn")
    files = [str(f) for f in domain.files]
    t0 = time.perf_counter()
    procs, conns = {}, {}
    for engine in ("prolog", "asp"):
        mine, theirs = ctx.Pipe(duplex=False)
        p = ctx.Process(target=_engine, args=(theirs, engine, files, task, opts), daemon=True)
        p.start()
        theirs.close()
        procs[engine], conns[mine] = p, engine
    answers: dict[str, PlanResult] = {}
    errors: dict[str, str] = {}
    winner: Optional[str] = None
    why = "answered first"
    try:
        while conns and winner is None:
            for c in wait(list(conns)):
                engine = conns.pop(c)
                try:
                    kind, _, payload = c.recv()
                except EOFError:
                    errors[engine] = "the engine's process ended without an answer"
                    continue
                if kind == "error":
                    errors[engine] = payload
                    continue
                r = _from_wire(payload)
                answers[engine] = r
                if r.solved and r.valid and (not opts.get("optimal") or _proven(r)):
                    winner = engine
                    if opts.get("optimal"):
                        why = "answered with a plan proven optimal"
                    break
    finally:
        for p in procs.values():
            if p.is_alive():
                p.terminate()
            p.join(timeout=5)
    if winner is None:
        valid = [e for e in ("asp", "prolog") if e in answers and answers[e].solved
                 and answers[e].valid]
        winner = valid[0] if valid else None
        why = ("answered with a plan not proven optimal" if valid
               else "gave the more informative answer: neither found a plan")
    if winner is None:
        if not answers:
            from .errors import EngineError
            raise EngineError("; ".join(f"{k}: {v}" for k, v in errors.items()))
        order = [Status.SOLVED, Status.NO_PLAN, Status.TIME_LIMIT, Status.NODE_LIMIT,
                 Status.DEPTH_LIMIT, Status.MEMORY_LIMIT]
        winner = min(answers, key=lambda e: order.index(answers[e].status)
                     if answers[e].status in order else len(order))
    r = answers[winner]
    other = "asp" if winner == "prolog" else "prolog"
    extra = {"winner": winner, "why": why, "seconds": time.perf_counter() - t0,
             "other": answers[other].status.value if other in answers else
             ("error: " + errors[other] if other in errors else "stopped")}
    r.stats.asp = {**(r.stats.asp or {}), "portfolio": extra}
    return r
