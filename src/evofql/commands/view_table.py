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
    from evofql.training.files import QTABLE_FORMAT, number_table, read_json
    from evofql.training.run_dir import RunDir
    from evofql.visualisation.qtable_map import plot_qtable

    path = args.table / RunDir.QTABLE if args.table.is_dir() else args.table
    if not path.is_file():
        raise ValueError(f"{args.table}: no Q-table there (a run's directory holds "
                         f"{RunDir.QTABLE} once it has finished)")
    document = read_json(path, "Q-table")
    if document.get("format") != QTABLE_FORMAT:
        raise ValueError(f"{path}: not an evofql Q-table")
    try:
        q = number_table(document.get("q"))
    except ValueError as error:
        raise ValueError(f"{path}: the Q-table's 'q' {error}") from None
    rules, actions = document.get("rules"), document.get("actions")
    if not (isinstance(rules, list) and isinstance(actions, list)
            and q.shape == (len(rules), len(actions))):
        raise ValueError(f"{path}: its 'rules' and 'actions' do not name the rows and "
                         f"columns of its {q.shape[0]} × {q.shape[1]} 'q'")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    title = str(args.table)
    plot_qtable([str(r) for r in rules], [str(a) for a in actions], q, args.out, title)
    print(f"wrote {args.out}")
    return 0
