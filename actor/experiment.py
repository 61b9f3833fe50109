"""`rae experiment`: acting modes compared over seeded runs.

For each problem and mode, N runs with seeds seed, seed+1, ...: success
ratio, retries per task, commands, planning time and acting time (ticks),
each as mean and standard deviation. Writes results.csv (one row per run),
summary.csv (one row per problem and mode) and a plot (PNG and SVG).
The same seeds give the same table.
"""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Callable, Optional

from .domain import load_domain
from .rae import Rae, RunResult
from .trace import mean_sd

MODES = ("rae", "reap", "lookahead", "lazy", "concurrent", "upom")


def make_actor(dom, mode: str, seed: int, horizon: Optional[int] = None, *,
               on_trace=None, rollouts: int = 20):
    """The actor of an acting mode (rae act --mode, rae experiment --modes)."""
    if mode == "rae":
        return Rae(dom, seed=seed, on_trace=on_trace)
    if mode == "reap":
        from .reap import PlanningChooser
        return Rae(dom, seed=seed, chooser=PlanningChooser(), on_trace=on_trace)
    if mode == "upom":
        from .upom import RolloutChooser
        return Rae(dom, seed=seed, chooser=RolloutChooser(seed=seed, rollouts=rollouts),
                   on_trace=on_trace)
    if mode in ("lookahead", "lazy"):
        from .lookahead import LookaheadActor
        return LookaheadActor(dom, mode, seed=seed, horizon=horizon, on_trace=on_trace)
    if mode == "concurrent":
        from .concurrent import ConcurrentLookaheadActor
        return ConcurrentLookaheadActor(dom, seed=seed, horizon=horizon, on_trace=on_trace)
    raise ValueError(f"unknown mode {mode!r}")


def run_experiment(domain: Path, problems: list[Path], modes: list[str], runs: int, seed: int,
                   horizon: Optional[int] = None,
                   progress: Optional[Callable[[str], None]] = None,
                   rollouts: int = 20) -> tuple[list[dict], list[dict]]:
    rows: list[dict] = []
    summary: list[dict] = []
    for prob in problems:
        dom = load_domain(domain, prob)
        for mode in modes:
            results: list[RunResult] = []
            for i in range(runs):
                results.append(make_actor(dom, mode, seed + i, horizon, rollouts=rollouts).run())
            for r in results:
                rows.append({"problem": prob.name, "mode": mode, "seed": r.seed,
                             "success_ratio": r.success_ratio, "retries": r.retries,
                             "commands": r.commands, "planning_seconds": r.planning_seconds,
                             "ticks": r.ticks})
            line = {"problem": prob.name, "mode": mode, "runs": runs}
            for key, values in (("success", [r.success_ratio for r in results]),
                                ("retries", [t.retries for r in results for t in r.tasks]),
                                ("commands", [r.commands for r in results]),
                                ("planning_s", [r.planning_seconds for r in results]),
                                ("ticks", [r.ticks for r in results])):
                m, sd = mean_sd(values)
                line[key], line[key + "_sd"] = m, sd
            summary.append(line)
            if progress:
                progress(f"{prob.name} {mode}: success {line['success']:.2f}")
    return rows, summary


def table(summary: list[dict]) -> str:
    head = (f"{'problem':<24} {'mode':<11} {'runs':>4} {'success':>14} {'retries/task':>14} "
            f"{'commands':>15} {'planning s':>15} {'ticks':>15}")
    lines = [head]
    for s in summary:
        def f(k, w=14, p=2):
            return f"{s[k]:.{p}f} ± {s[k + '_sd']:.{p}f}".rjust(w)
        lines.append(f"{s['problem']:<24} {s['mode']:<11} {s['runs']:>4} {f('success')} "
                     f"{f('retries')} {f('commands', 15, 1)} {f('planning_s', 15, 3)} "
                     f"{f('ticks', 15, 1)}")
    return "\n".join(lines)


def write_outputs(out: Path, rows: list[dict], summary: list[dict]) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, data in (("results.csv", rows), ("summary.csv", summary)):
        p = out / name
        with p.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(data[0]))
            w.writeheader()
            w.writerows(data)
        written.append(p)
    written += plot(out, summary)
    return written


def plot(out: Path, summary: list[dict]) -> list[Path]:
    """Success ratio and retries per task by mode, one group per problem."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    problems = list(dict.fromkeys(s["problem"] for s in summary))
    modes = list(dict.fromkeys(s["mode"] for s in summary))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    width = 0.8 / max(len(modes), 1)
    for ax, key, title in ((axes[0], "success", "success ratio"),
                           (axes[1], "retries", "retries per task"),
                           (axes[2], "commands", "commands per run")):
        for j, mode in enumerate(modes):
            xs, ys, es = [], [], []
            for i, prob in enumerate(problems):
                s = next(x for x in summary if x["problem"] == prob and x["mode"] == mode)
                xs.append(i + j * width)
                ys.append(s[key])
                es.append(s[key + "_sd"])
            ax.bar(xs, ys, width, yerr=es, capsize=3, label=mode)
        ax.set_xticks([i + width * (len(modes) - 1) / 2 for i in range(len(problems))])
        ax.set_xticklabels([p.removesuffix(".pl") for p in problems], rotation=15, fontsize=8)
        ax.set_title(title)
        if key == "success":
            ax.set_ylim(0, 1.05)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"acting modes over {summary[0]['runs']} seeded runs per problem and mode")
    fig.tight_layout()
    paths = [out / "experiment.png", out / "experiment.svg"]
    for p in paths:
        fig.savefig(p, dpi=120)
    plt.close(fig)
    return paths
