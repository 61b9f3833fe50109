"""Generators of scalable problems for benchmarks (seeded)."""
from __future__ import annotations

import os
import random
from pathlib import Path
from typing import Optional


def random_towers(blocks: list[str], rng: random.Random) -> dict[str, str]:
    """A random arrangement of `blocks` in towers: block -> what it is on."""
    order = blocks[:]
    rng.shuffle(order)
    on: dict[str, str] = {}
    below = "table"
    for b in order:
        # start a new tower with probability 1/3, else stack on the last block
        if below != "table" and rng.random() < 1 / 3:
            below = "table"
        on[b] = below
        below = b
    return on


def blocks_layout(n: int, seed: int = 0) -> tuple[list[str], dict[str, str], dict[str, str]]:
    """Blocks b1..bn, a random initial and a random goal arrangement."""
    rng = random.Random(seed)
    blocks = [f"b{i}" for i in range(1, n + 1)]
    return blocks, random_towers(blocks, rng), random_towers(blocks, rng)


def blocks_problem(n: int, seed: int = 0, out_dir: Optional[Path] = None) -> str:
    """A blocks-world problem for domains/blocks.pl with n blocks: random
    initial towers and random goal towers, every block's goal given."""
    blocks, init, goal = blocks_layout(n, seed)
    covered = set(init.values())
    lines = [f"% blocks world, {n} blocks, seed {seed} (rae generate blocks {n} --seed {seed})",
             f"type(block, [{', '.join(blocks)}]).", "init(holding, nil)."]
    for b in blocks:
        lines.append(f"init(pos({b}), {init[b]}). init(clear({b}), {'f' if b in covered else 't'}).")
    for b in blocks:
        lines.append(f"goal_pos({b}, {goal[b]}).")
    lines.append("task(move_blocks).")
    return "\n".join(lines) + "\n"


MODEL = Path(__file__).resolve().parent.parent / "domains" / "containers" / "model.pl"


def containers_problem(n: int, seed: int = 0, out_dir: Optional[Path] = None) -> str:
    """A containers problem (the notes' model, domains/containers/model.pl)
    with n containers in piles at three docks on a ring, one robot, and a
    task put_in_pile for every container, to a random pile. The model is
    included by a path relative to `out_dir` (absolute without it)."""
    model = os.path.relpath(MODEL, out_dir) if out_dir else str(MODEL)
    rng = random.Random(seed)
    docks = ["d1", "d2", "d3"]
    piles = [f"p{i}" for i in range(1, max(6, (n + 3) // 4) + 1)]
    conts = [f"c{i}" for i in range(1, n + 1)]
    stacks: dict[str, list[str]] = {p: [] for p in piles}
    for c in conts:
        stacks[rng.choice(piles)].append(c)  # bottom first
    lines = [f"% containers, {n} containers, seed {seed} (rae generate containers {n} --seed {seed})",
             "type(robot, [r1]).",
             f"type(container, [{', '.join(conts)}]).",
             f"type(pile, [{', '.join(piles)}]).",
             "type(dock, [d1, d2, d3]).",
             f"include('{model}').",
             "link(d1, d2). link(d2, d3). link(d3, d1).",
             "adj(X, Y) :- link(X, Y) ; link(Y, X)."]
    lines += [f"at({p}, {docks[i % 3]})." for i, p in enumerate(piles)]
    lines += ["init(loc(r1), d1).", "init(cargo(r1), nil).", "init(occupied(d1), t).",
              "init(occupied(d2), f).", "init(occupied(d3), f)."]
    for p, cs in stacks.items():
        lines.append(f"init(top({p}), {cs[-1] if cs else 'nil'}).")
        for i, c in enumerate(cs):
            lines.append(f"init(pile({c}), {p}). init(pos({c}), {cs[i - 1] if i else 'nil'}).")
    order = conts[:]
    rng.shuffle(order)
    for c in order:
        lines.append(f"task(put_in_pile({c}, {rng.choice(piles)})).")
    return "\n".join(lines) + "\n"


DELIVERIES = Path(__file__).resolve().parent.parent / "domains" / "deliveries" / "model.pl"


def deliveries_problem(n: int, seed: int = 0, out_dir: Optional[Path] = None) -> str:
    """An acting problem for domains/deliveries/model.pl: n delivery tasks
    arriving over time (one every tick or two), max(2, n // 25) robots,
    containers at random locations."""
    rng = random.Random(seed)
    model = os.path.relpath(DELIVERIES, out_dir) if out_dir else str(DELIVERIES)
    robots = [f"r{i}" for i in range(1, max(2, n // 25) + 1)]
    locs = [f"l{i}" for i in range(1, 11)]
    conts = [f"c{i}" for i in range(1, n + 1)]
    lines = [f"% deliveries, {n} tasks, seed {seed} (rae generate deliveries {n} --seed {seed})",
             f"type(robot, [{', '.join(robots)}]).",
             f"type(container, [{', '.join(conts)}]).",
             f"type(location, [{', '.join(locs)}]).",
             f"include('{model}')."]
    lines += [f"init(loc({r}), {rng.choice(locs)})." for r in robots]
    lines += [f"init(pos({c}), {rng.choice(locs)})." for c in conts]
    t = 0
    for c in conts:
        lines.append(f"task(deliver({c}, {rng.choice(locs)}), {t}).")
        t += rng.choice([0, 1, 2])
    return "\n".join(lines) + "\n"


DISPATCH = Path(__file__).resolve().parent.parent / "domains" / "dispatch" / "model.pl"


def dispatch_problem(n: int, seed: int = 0, out_dir: Optional[Path] = None) -> str:
    """A dispatch problem (domains/dispatch/model.pl) with n places on a
    ring with random chords (about 3 roads each), n // 4 trucks and n // 2
    packages at random places; for the first three packages a deliver task
    to a neighbouring place, with a truck one road away on the other side."""
    rng = random.Random(seed)
    model = os.path.relpath(DISPATCH, out_dir) if out_dir else str(DISPATCH)
    places = [f"l{i}" for i in range(1, n + 1)]
    trucks = [f"t{i}" for i in range(1, max(1, n // 4) + 1)]
    pkgs = [f"k{i}" for i in range(1, max(1, n // 2) + 1)]
    roads = set()
    for i in range(n):
        a, b = places[i], places[(i + 1) % n]
        roads |= {(a, b), (b, a)}
        c = rng.choice(places)
        if c != a:
            roads |= {(a, c), (c, a)}
    lines = [f"% dispatch, {n} places, seed {seed} (rae generate dispatch {n} --seed {seed})",
             f"type(truck, [{', '.join(trucks)}]).",
             f"type(place, [{', '.join(places)}]).",
             f"type(package, [{', '.join(pkgs)}]).",
             f"include('{model}')."]
    lines += [f"road({a}, {b})." for a, b in sorted(roads)]
    near = {a: sorted(b for x, b in roads if x == a) for a in places}
    at = {k: rng.choice(places) for k in pkgs}
    truck_at = {t: rng.choice(places) for t in trucks}
    tasks = []
    for i, k in enumerate(pkgs[:3]):      # one road on, a truck one road back
        dest = rng.choice(near[at[k]])
        tasks.append(f"task(deliver({k}, {dest})).")
        back = [b for b in near[at[k]] if b != dest]
        if back and i < len(trucks):
            truck_at[trucks[i]] = rng.choice(back)
    lines += [f"init(truck_at({t}), {p})." for t, p in truck_at.items()]
    lines += [f"init(pkg_at({k}), {at[k]})." for k in pkgs]
    lines += tasks
    return "\n".join(lines) + "\n"


GENERATORS = {"blocks": blocks_problem, "containers": containers_problem,
              "deliveries": deliveries_problem, "dispatch": dispatch_problem}
