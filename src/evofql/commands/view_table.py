"""``evofql view-table RUN --out FILE.png``: a trained controller as a picture, each fuzzy
rule's greedy action (:mod:`evofql.visualisation.qtable_map`)."""

from __future__ import annotations

from pathlib import Path


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "view-table", help="draw a trained Q-table: each fuzzy rule's greedy action, by its "
        "flow, sonar, bearing and mode sets")
    parser.add_argument("table", type=Path,
                        help="a run's directory (its final qtable.json) or a qtable.json")
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.training.files import read_qtable
    from evofql.training.run_dir import RunDir
    from evofql.visualisation.qtable_map import plot_qtable

    path = args.table / RunDir.QTABLE if args.table.is_dir() else args.table
    if not path.is_file():
        raise ValueError(f"{args.table}: no Q-table there (a run's directory holds "
                         f"{RunDir.QTABLE} once it has finished)")
    rules, actions, q = read_qtable(path)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    plot_qtable(rules, actions, q, args.out, str(args.table))
    print(f"wrote {args.out}")
    return 0
