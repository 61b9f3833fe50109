"""The `rae` command line.

Exit codes (see the README):
  0 solved / no errors / a valid plan;  10 no plan exists in the search space;
  11 time limit, 12 node limit, 13 depth limit, 14 memory limit reached;
  1 a task of `act` failed, or `verify`'s plan is invalid;
  2 usage error;  20 bad input (domain, problem, task or plan);  30 internal error.
"""
from __future__ import annotations

import json
import math
import os
import signal
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from . import jsonout
from .domain import check_limits, load_domain
from .errors import DomainError, EngineError, RaeError
from .render import result_text, tree_dot, tree_lines
from .results import Status

EXIT_OK = 0
EXIT_NO_PLAN = 10
EXIT_BY_STATUS = {Status.SOLVED: 0, Status.NO_PLAN: 10, Status.TIME_LIMIT: 11,
                  Status.NODE_LIMIT: 12, Status.DEPTH_LIMIT: 13, Status.MEMORY_LIMIT: 14}
EXIT_BAD_INPUT = 20
EXIT_INTERNAL = 30

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Refinement acting and planning: check domains, plan with SeRPE.")

DomainArg = Annotated[Path, typer.Argument(help="Domain file (Prolog terms).", show_default=False)]
ProblemArg = Annotated[Optional[Path], typer.Argument(help="Problem file (optional).", show_default=False)]
TaskOpt = Annotated[Optional[str], typer.Option("--task", "-t",
                    help="Task, e.g. 'put_in_pile(c1,p2)', 'achieve(pos(c2)\\=unknown)' or "
                         "'event(emergency(loc1,i1))'. Default: the problem's task/1 facts.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout.")]


def _fail(message: str, code: int) -> None:
    typer.echo(message, err=True)
    raise typer.Exit(code)


def _bad_input(e: DomainError) -> None:
    for d in e.diagnostics:
        typer.echo(str(d), err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _load(domain: Path, problem: Optional[Path]):
    try:
        dom = load_domain(domain, problem)
    except DomainError as e:
        _bad_input(e)
    for w in dom.warnings:
        typer.echo(str(w), err=True)
    return dom


def _limits(**limits) -> None:
    """check_limits/1 for the command line: a bad limit is a usage error."""
    try:
        check_limits(**limits)
    except RaeError as e:
        _fail(f"error: {e}", 2)


def _writable(path: Optional[Path], what: str) -> None:
    """Refuse, before any work, an output file that cannot be written."""
    if path is None:
        return
    parent = path.resolve().parent
    if path.is_dir():
        _fail(f"error: {what} {path} is a folder, not a file", 2)
    if not parent.is_dir():
        _fail(f"error: cannot write {what} {path}: no folder {parent}", 2)
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        _fail(f"error: cannot write {what} {path}: permission denied", 2)


def _write(path: Path, text: str, what: str) -> None:
    try:
        path.write_text(text)
    except OSError as e:
        _fail(f"error: cannot write {what} {path}: {e.strerror or e}", 2)


def _engine_error(e: RaeError) -> None:
    code = EXIT_BAD_INPUT if getattr(e, "kind", "bad_input") in ("bad_input", "too_large") else EXIT_INTERNAL
    if isinstance(e, EngineError) and e.kind == "limit":
        code = EXIT_BY_STATUS[Status.NODE_LIMIT]
    _fail(f"error: {e}", code)


@app.command()
def check(domain: DomainArg, problem: ProblemArg = None, json_out: JsonOpt = False) -> None:
    """Lint a domain (and problem): every error as file:line:col: error: message.

    Example: rae check domains/containers.pl
    """
    dom = _load(domain, problem)
    info = dom.describe()
    if json_out:
        typer.echo(json.dumps({"ok": True, "warnings": [str(w) for w in dom.warnings], **info}))
        return
    typer.echo(f"{domain}: ok: {info['types']} types, {info['objects']} objects, "
               f"{info['state_vars']} state variables, {info['commands']} commands "
               f"({info['actions']} with action models), {info['methods']} methods for "
               f"{len(info['tasks'])} tasks; {info['init']} initial values, "
               f"{info['problem_tasks']} problem tasks, {info['events']} events")


@app.command()
def plan(domain: DomainArg, problem: ProblemArg = None, task: TaskOpt = None,
         json_out: JsonOpt = False,
         strategy: Annotated[str, typer.Option(help="dfs (depth first in method order) or id "
                                               "(iterative deepening on refinement depth).")] = "dfs",
         time_limit: Annotated[float, typer.Option(help="Seconds.")] = 60.0,
         node_limit: Annotated[Optional[int], typer.Option(help="Refinement-tree nodes.")] = None,
         depth_limit: Annotated[Optional[int], typer.Option(help="Refinement depth (asp: of every "
                                                            "plan it weighs; default 39).")] = None,
         dot: Annotated[Optional[Path], typer.Option(help="Write the refinement tree as Graphviz dot.")] = None,
         fmt: Annotated[str, typer.Option("--format", help="text, json or ipc (the planning "
                                          "competition's plan format).")] = "text",
         backend: Annotated[str, typer.Option(help="prolog (SeRPE), asp (clingo: interleaves "
                                              "tasks and concurrent branches) or portfolio "
                                              "(both at once, the first valid plan).")] = "prolog",
         optimal: Annotated[bool, typer.Option("--optimal", help="asp: least total action cost "
                                               "(over all plans where the control graph "
                                               "bounds their steps, else within the "
                                               "horizon).")] = False,
         horizon: Annotated[Optional[int], typer.Option(help="asp: solve at this many steps "
                                                        "(default: grow until a plan).")] = None,
         max_horizon: Annotated[int, typer.Option(help="asp: grow the horizon up to this "
                                                  "many steps.")] = 200,
         memory_limit: Annotated[int, typer.Option(help="asp: megabytes for clingo (it runs "
                                                   "in its own process; 0: no limit, in this "
                                                   "process).")] = 4096,
         validate: Annotated[bool, typer.Option("--validate/--no-validate",
                                                help="Check the plan and tree with the validator "
                                                "(replay, decomposition, goal) before printing "
                                                "them; exit 30 if it finds an error.")] = True,
         ) -> None:
    """Plan a task with SeRPE (or clingo); print the plan and refinement tree.

    Example: rae plan domains/containers.pl --task 'put_in_pile(c1,p2)'

    Example: rae plan domains/containers_interleave.pl --backend asp --optimal

    Example: rae plan domains/hddl/tiny_domain.hddl domains/hddl/tiny_problem.hddl --format ipc
    """
    if strategy not in ("dfs", "id"):
        _fail(f"error: unknown strategy {strategy!r}: use dfs or id", 2)
    if fmt not in ("text", "json", "ipc"):
        _fail(f"error: unknown format {fmt!r}: use text, json or ipc", 2)
    if backend not in ("prolog", "asp", "portfolio"):
        _fail(f"error: unknown backend {backend!r}: use prolog, asp or portfolio", 2)
    _limits(time_limit=time_limit, node_limit=node_limit, depth_limit=depth_limit, horizon=horizon,
            memory_limit=memory_limit, max_horizon=max_horizon)
    _writable(dot, "the dot file")
    json_out = json_out or fmt == "json"
    if backend == "asp" and memory_limit:
        from .asp import prestart_solver
        prestart_solver()              # clingo's process starts while the domain loads
    dom = _load(domain, problem)
    try:
        if backend == "asp":
            from .asp import plan_asp
            result = plan_asp(dom, task, optimal=optimal, horizon=horizon, time_limit=time_limit,
                              memory_limit_mb=memory_limit or None, validate=validate,
                              max_horizon=max_horizon,
                              **({} if depth_limit is None else {"max_level": depth_limit + 1}))
        elif backend == "portfolio":
            from .portfolio import plan_portfolio
            result = plan_portfolio(dom, task, optimal=optimal, horizon=horizon,
                                    time_limit=time_limit, node_limit=node_limit,
                                    depth_limit=depth_limit, max_horizon=max_horizon)
        else:
            result = dom.plan(task, strategy=strategy, time_limit=time_limit,
                              node_limit=node_limit, depth_limit=depth_limit, validate=validate)
    except RaeError as e:
        _engine_error(e)
    if dot and result.trees:
        _write(dot, tree_dot(result.trees), "the dot file")
    if json_out:
        typer.echo(jsonout.dumps(result.to_json()))
    elif fmt == "ipc":
        from .ipc import ipc_plan

        if result.solved:
            typer.echo(ipc_plan(result, dom.symbols()), nl=False)
        else:
            typer.echo(f"no plan: {result.status.value}", err=True)
    else:
        typer.echo(result_text(result))
    if result.valid is False:
        raise typer.Exit(EXIT_INTERNAL)
    raise typer.Exit(EXIT_BY_STATUS[result.status])


@app.command(name="import")
def import_(domain: Annotated[Path, typer.Argument(help="HDDL domain file.")],
            problem: Annotated[Path, typer.Argument(help="HDDL problem file.")],
            out: Annotated[Optional[Path], typer.Option("-o", "--out", help="Output file (default: stdout).")] = None,
            ) -> None:
    """Translate an HDDL domain and problem into a domain file of ours (a partial order
    becomes one method per order it allows, with a warning).

    Example: rae import domains/hddl/tiny_domain.hddl domains/hddl/tiny_problem.hddl -o /tmp/tiny.pl
    """
    from .hddl import translate_files

    _writable(out, "the output file")
    warnings: list = []
    try:
        text = translate_files(domain, problem, warnings)
    except DomainError as e:
        _bad_input(e)
    for w in warnings:
        typer.echo(str(w), err=True)
    if out:
        _write(out, text, "the output file")
    else:
        typer.echo(text, nl=False)


@app.command()
def verify(domain: DomainArg,
           files: Annotated[list[Path], typer.Argument(
               help="[PROBLEM] PLAN: the problem file (optional) and the plan in the competition's "
                    "format; PLAN - reads standard input.", show_default=False)],
           task: TaskOpt = None, json_out: JsonOpt = False) -> None:
    """Check a plan in the competition's format (ours or another planner's): actions,
    decomposition, method preconditions, goal. Exit 0 valid, 1 invalid.

    Example: rae verify domains/hddl/tiny_domain.hddl domains/hddl/tiny_problem.hddl domains/hddl/tiny_plan.txt
    """
    from .ipc import ANY_METHOD, PlanFormatError

    if len(files) > 2:
        _fail("error: verify takes DOMAIN [PROBLEM] PLAN", 2)
    problem, plan_file = (files[0], files[1]) if len(files) == 2 else (None, files[0])
    name = "<stdin>" if str(plan_file) == "-" else str(plan_file)
    try:
        text = sys.stdin.read() if name == "<stdin>" else plan_file.read_text()
    except (OSError, UnicodeDecodeError) as e:
        _fail(f"error: cannot read the plan {name}: {getattr(e, 'strerror', None) or e}",
              EXIT_BAD_INPUT)
    dom = _load(domain, problem)
    try:
        plan, trees, errors = dom.validate_ipc(text, task)
    except PlanFormatError as e:
        _fail(f"{name}:{e.line}: error: {e}", EXIT_BAD_INPUT)
    except RaeError as e:
        _engine_error(e)
    steps = sum(1 for t in trees for n in t.walk() if n.kind == "method" and n.method != ANY_METHOD)
    if json_out:
        typer.echo(json.dumps({"valid": not errors, "errors": errors, "actions": len(plan),
                               "abstract_steps": steps}))
    elif errors:
        typer.echo(f"{name}: plan invalid", err=True)
        for e in errors:
            typer.echo(f"  {e}", err=True)
    else:
        typer.echo(f"{name}: plan valid ({len(plan)} actions, {steps} refined tasks)")
    raise typer.Exit(1 if errors else 0)


@app.command()
def instances(domain: DomainArg, problem: ProblemArg = None, task: TaskOpt = None,
              json_out: JsonOpt = False,
              backend: Annotated[str, typer.Option(help="prolog or asp.")] = "prolog") -> None:
    """Instances(M, τ, s0): the applicable method instances for a task, in method order.

    Example: rae instances domains/containers.pl --task 'put_in_pile(c1,p2)'
    """
    if backend not in ("prolog", "asp"):
        _fail(f"error: unknown backend {backend!r}: use prolog or asp", 2)
    dom = _load(domain, problem)
    try:
        if backend == "asp":
            from .asp import instances_asp
            found = instances_asp(dom, task or "")
        else:
            found = dom.instances(task or "")
    except RaeError as e:
        _engine_error(e)
    if json_out:
        typer.echo(json.dumps([{"method": i.method, "bindings": i.bindings} for i in found]))
        return
    if not found:
        typer.echo("no applicable method instance")
    for i in found:
        b = ", ".join(f"{k}={v}" for k, v in i.bindings.items())
        typer.echo(f"{i.method}    {b}")


@app.command()
def experiment(domain: DomainArg,
               problems: Annotated[list[Path], typer.Argument(help="Problem files.")],
               modes: Annotated[str, typer.Option(help="Comma-separated: rae, reap, lookahead, "
                                                  "lazy, concurrent, upom.")] = "rae,reap,lazy",
               runs: Annotated[int, typer.Option(help="Seeded runs per problem and mode.")] = 100,
               seed: Annotated[int, typer.Option(help="First seed.")] = 1,
               horizon: Annotated[Optional[int], typer.Option(help="SeRPE-Lookahead horizon.")] = None,
               out: Annotated[Path, typer.Option(help="Folder for the CSV files and the plot.")] = Path("results"),
               rollouts: Annotated[int, typer.Option(help="upom: rollouts per candidate.")] = 20,
               ) -> None:
    """Compare acting modes over seeded runs: a table, CSV files and a plot (PNG, SVG).

    Example: rae experiment domains/fetch_two_searches.pl domains/fetch_sensor_fails.pl --modes rae,reap --runs 3 --out /tmp/rae-experiment
    """
    from .experiment import MODES, run_experiment, table, write_outputs

    wanted = [m.strip() for m in modes.split(",") if m.strip()]
    bad = [m for m in wanted if m not in MODES]
    if bad or not wanted:
        _fail(f"error: unknown mode(s) {', '.join(bad) or '(none)'}: use {', '.join(MODES)}", 2)
    if runs < 1:
        _fail("error: --runs must be at least 1", 2)
    if rollouts < 1:
        _fail("error: --rollouts must be at least 1", 2)
    for p in [domain, *problems]:
        _load(domain, p if p != domain else None)   # bad input: a located error, now
    try:
        rows, summary = run_experiment(domain, problems, wanted, runs, seed, horizon,
                                       lambda s: typer.echo(s, err=True), rollouts=rollouts)
    except RaeError as e:
        _engine_error(e)
    typer.echo(table(summary))
    for p in write_outputs(out, rows, summary):
        typer.echo(f"wrote {p}", err=True)


bench_app = typer.Typer(help="Benchmarks (not tests).", no_args_is_help=True,
                      pretty_exceptions_enable=False)
app.add_typer(bench_app, name="bench")


@bench_app.command("ipc")
def bench_ipc(root: Annotated[Path, typer.Argument(help="A folder of domain folders (domain.hddl and its "
                                                     "problems, or a domain file per problem).")],
              time_limit: Annotated[float, typer.Option(help="Seconds per problem.")] = 30.0,
              out: Annotated[Optional[Path], typer.Option(help="Write the results as CSV.")] = None,
              jobs: Annotated[int, typer.Option(help="Problems planned at once.")] = 1,
              memory: Annotated[float, typer.Option(help="GiB of memory per problem.")] = 8.0,
              domain: Annotated[Optional[str], typer.Option(help="Only domains whose name contains this.")] = None,
              backend: Annotated[str, typer.Option(help="prolog (SeRPE), asp (clingo) or portfolio.")] = "prolog",
              ) -> None:
    """Plan every HDDL problem of a benchmark folder; per domain: solved, time, length, agile score."""
    from .bench import bench_ipc as run, summary

    if backend not in ("prolog", "asp", "portfolio"):
        _fail(f"error: unknown backend {backend!r}: use prolog, asp or portfolio", 2)

    if not root.is_dir():
        _fail(f"error: {root} is not a folder", EXIT_BAD_INPUT)
    _limits(time_limit=time_limit)
    if jobs < 1:
        _fail("error: --jobs must be at least 1", 2)
    if not (memory > 0 and math.isfinite(memory)):
        _fail("error: --memory must be a positive number of GiB", 2)
    _writable(out, "the CSV file")
    rows = run(root, time_limit, out, jobs, memory, domain, lambda s: typer.echo(s, err=True), backend)
    typer.echo(summary(rows))


@app.command()
def generate(kind: Annotated[str, typer.Argument(help="blocks, containers, deliveries or dispatch")],
             size: Annotated[int, typer.Argument(help="Number of objects.")],
             seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
             out: Annotated[Optional[Path], typer.Option("-o", "--out", help="Output file.")] = None,
             ) -> None:
    """Generate a scalable benchmark problem (seeded).

    Example: rae generate blocks 100 --seed 1 -o /tmp/b100.pl
    """
    from .generate import GENERATORS

    if kind not in GENERATORS:
        _fail(f"error: unknown generator {kind!r}; known: {', '.join(GENERATORS)}", 2)
    if size < 1:
        _fail("error: the size must be at least 1", 2)
    _writable(out, "the output file")
    text = GENERATORS[kind](size, seed, out.resolve().parent if out else None)
    if out:
        _write(out, text, "the output file")
    else:
        typer.echo(text, nl=False)


@app.command()
def act(domain: DomainArg, problem: ProblemArg = None,
        seed: Annotated[int, typer.Option(help="Seed of the simulated platform.")] = 0,
        runs: Annotated[int, typer.Option(help="Batch: this many runs, seeds seed, seed+1, ...")] = 1,
        trace: Annotated[Optional[Path], typer.Option(help="Write the trace as JSON lines.")] = None,
        json_out: JsonOpt = False,
        quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No live view.")] = False,
        max_ticks: Annotated[int, typer.Option(help="Stop a run after this many ticks.")] = 100_000,
        mode: Annotated[str, typer.Option(help="rae (first candidate), reap (candidates chosen "
                                          "by SeRPE from the current belief), lookahead "
                                          "(Refine-Lookahead), lazy (Refine-Lazy-Lookahead) or "
                                          "concurrent (Refine-Concurrent-Lookahead) or upom "
                                          "(candidates chosen by Monte-Carlo rollouts).")] = "rae",
        horizon: Annotated[Optional[int], typer.Option(help="SeRPE-Lookahead's horizon "
                                                       "(actions), for lookahead and lazy.")] = None,
        rollouts: Annotated[int, typer.Option(help="upom: rollouts per candidate.")] = 20,
        ) -> None:
    """Act with Rae on the simulated platform: the problem's tasks and events.

    Example: rae act domains/fetch.pl domains/fetch_unknown.pl --seed 7 --quiet
    """
    from .rae import Rae
    from .trace import TraceWriter, batch_summary, batch_text, run_text

    if runs < 1:
        _fail("error: --runs must be at least 1", 2)
    from .experiment import MODES, make_actor
    if mode not in MODES:
        _fail(f"error: unknown mode {mode!r}: use {', '.join(MODES)}", 2)
    if rollouts < 1:
        _fail("error: --rollouts must be at least 1", 2)

    if max_ticks < 1:
        _fail("error: --max-ticks must be at least 1", 2)
    if horizon is not None and horizon < 1:
        _fail("error: --horizon must be at least 1", 2)
    _writable(trace, "the trace file")

    def actor(run_seed, on_trace):
        return make_actor(dom, mode, run_seed, horizon, on_trace=on_trace, rollouts=rollouts)
    dom = _load(domain, problem)
    info = dom.describe()
    if info["problem_tasks"] == 0 and info["events"] == 0:
        _fail(f"error: nothing to act on: {problem or domain} declares no task(...) and no "
              "event(...) (rae plan takes a --task; rae act acts on the problem's own)",
              EXIT_BAD_INPUT)
    results = []
    sink = trace.open("w") if trace else None
    try:
        if runs == 1:
            live = None if (quiet or json_out) else sys.stdout
            r = actor(seed, TraceWriter(sink, live))
            results.append(r.run(max_ticks=max_ticks) if isinstance(r, Rae) else r.run())
        else:
            with typer.progressbar(range(runs), label="acting", file=sys.stderr) as bar:
                for i in bar:
                    r = actor(seed + i, TraceWriter(sink, None) if sink else None)
                    results.append(r.run(max_ticks=max_ticks) if isinstance(r, Rae) else r.run())
    except RaeError as e:
        _engine_error(e)
    finally:
        if sink:
            sink.close()
    if runs == 1:
        res = results[0]
        if json_out:
            typer.echo(jsonout.dumps(res.to_json()))
        else:
            typer.echo(run_text(res))
        ok = all(t.status.value == "succeeded" for t in res.tasks)
        raise typer.Exit(0 if ok else 1)
    summary = batch_summary(results)
    if json_out:
        typer.echo(jsonout.dumps({**summary, "per_run": [r.to_json() for r in results]}))
    else:
        typer.echo(batch_text(summary))


def _interrupted(signum, frame) -> None:
    typer.echo("interrupted", err=True)
    sys.stdout.flush()
    from .child import end_children
    end_children()                # clingo's process, the portfolio's engines
    os._exit(130)                 # the engine's thread may be mid-search: do not wait for it


def main() -> None:
    signal.signal(signal.SIGINT, _interrupted)
    try:
        app()
    except RaeError as e:  # last resort: never a traceback
        typer.echo(f"error: {e}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except Exception as e:  # a bug of ours: say so in one line
        typer.echo(f"internal error: {type(e).__name__}: {e}", err=True)
        sys.exit(EXIT_INTERNAL)
