"""Generators of scalable problems for benchmarks (seeded)."""
from __future__ import annotations

import random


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


def blocks_problem(n: int, seed: int = 0) -> str:
    """A blocks-world problem for domains/blocks.pl with n blocks: random
    initial towers and random goal towers, every block's goal given."""
    rng = random.Random(seed)
    blocks = [f"b{i}" for i in range(1, n + 1)]
    init = random_towers(blocks, rng)
    goal = random_towers(blocks, rng)
    covered = set(init.values())
    lines = [f"% blocks world, {n} blocks, seed {seed} (rae generate blocks {n} --seed {seed})",
             f"type(block, [{', '.join(blocks)}]).", "init(holding, nil)."]
    for b in blocks:
        lines.append(f"init(pos({b}), {init[b]}). init(clear({b}), {'f' if b in covered else 't'}).")
    for b in blocks:
        lines.append(f"goal_pos({b}, {goal[b]}).")
    lines.append("task(move_blocks).")
    return "\n".join(lines) + "\n"


GENERATORS = {"blocks": blocks_problem}
