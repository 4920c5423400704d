"""The splits of layout seeds: disjoint ranges for training, for choosing, and for the test.

A layout is named by its family and seed, and every seed lies in at most one split. Training
draws its layouts from ``train`` only, choosing (a checkpoint, a setting) looks at
``validation`` only, and the benchmark's fixed test suite is the one reader of ``test``.
"""

from __future__ import annotations

import difflib

SPLITS: dict[str, range] = {
    "train": range(0, 1_000_000),
    "validation": range(1_000_000, 1_100_000),
    "test": range(2_000_000, 2_100_000),
}
"""Seeds of each split; disjoint."""


def split_of(seed: int) -> str | None:
    """The split ``seed`` lies in, None for a seed in none."""
    return next((name for name, seeds in SPLITS.items() if seed in seeds), None)


def checked_split(split: str) -> range:
    """The seeds of ``split``; a one-line ``ValueError`` naming the nearest split for any
    other name."""
    if split not in SPLITS:
        near = difflib.get_close_matches(str(split), SPLITS, n=1, cutoff=0.5)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        raise ValueError(f"unknown split {split!r}{hint} (splits: {', '.join(SPLITS)})")
    return SPLITS[split]


def describe_splits() -> str:
    """The splits' ranges as text, e.g. ``train 0-999999``."""
    return ", ".join(f"{name} {seeds.start}-{seeds.stop - 1}" for name, seeds in SPLITS.items())
