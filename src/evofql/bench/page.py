"""``evofql bench page``: ``docs/speed.md`` generated from the benchmarks' JSON files
(:mod:`evofql.report.speed_markdown`)."""

from __future__ import annotations

from pathlib import Path

from evofql.report.speed_markdown import speed_markdown
from evofql.training.files import write_atomic


def run(args) -> int:
    text = speed_markdown(args.results)
    if args.markdown is None:
        print(text, end="")
    else:
        write_atomic(args.markdown, text)
        print(f"wrote {args.markdown}")
    return 0


def register(subparsers) -> None:
    """Add ``page`` to ``evofql bench``."""
    parser = subparsers.add_parser(
        "page", help="docs/speed.md from the benchmarks' JSON files (results/speed)")
    parser.add_argument("results", type=Path, help="the folder of the JSON files "
                        "(results/speed)")
    parser.add_argument("--markdown", type=Path, default=None, metavar="PATH",
                        help="write the page here (default: print it)")
    parser.set_defaults(run=run)
