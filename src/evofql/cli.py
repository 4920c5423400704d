"""The ``evofql`` command line: one subcommand per module in :mod:`evofql.commands`."""

from __future__ import annotations

import argparse
import importlib
import sys

from evofql import __version__

COMMAND_MODULES = ("view", "view_flow", "view_table", "train", "evaluate", "replay", "bench",
                   "reproduce", "ablate", "report", "export", "results", "benchmark",
                   "generate")
"""Modules of :mod:`evofql.commands`; each has ``register(subparsers)`` that adds its
subcommand with ``set_defaults(run=callable)``; the callable takes the parsed arguments and
returns the exit status."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="evofql",
        description="Vision-based robot navigation with evolutionary fuzzy Q-learning.",
    )
    parser.add_argument("--version", action="version", version=f"evofql {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(f"evofql.commands.{name}").register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except ImportError as error:
        # An optional dependency: the benchmarks' peers or the CoppeliaSim client.
        hint = "" if "pip install" in str(error) else (
            "; it comes with an optional extra: pip install 'evofql[bench]' (pyoptflow, "
            "OpenCV) or 'evofql[coppeliasim]'")
        print(f"evofql: error: {error}{hint}", file=sys.stderr)
        return 2
    except (ValueError, OSError, RuntimeError) as error:
        # Bad input (a scenario, a checkpoint, a server that does not answer) is reported
        # in one line, not as a traceback.
        print(f"evofql: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
