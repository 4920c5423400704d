"""``evofql bench WHAT``: the project's benchmarks, one module each in :mod:`evofql.bench`."""

from __future__ import annotations

import importlib

BENCH_MODULES = ("actors", "env", "flow", "layouts", "learners", "page", "perception", "soak",
                 "step", "sweep", "training")
"""Modules of :mod:`evofql.bench`; each has ``register(subparsers)`` like a command."""


def register(subparsers) -> None:
    parser = subparsers.add_parser("bench", help="measure speed (ratios against peers)")
    inner = parser.add_subparsers(dest="bench", required=True, metavar="WHAT")
    for name in BENCH_MODULES:
        importlib.import_module(f"evofql.bench.{name}").register(inner)
