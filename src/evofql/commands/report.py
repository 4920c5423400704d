"""``evofql report DIR``: the HTML page of a reproduction (``evofql reproduce --out DIR``).

Writes ``DIR/report/index.html``, self-contained (every figure inlined, no network), and
the PNGs behind it: the tables beside the paper's values and the claims checked; learning
curves with seed bands; successful attempts (Fig. 8); failure modes found in the runs
(Fig. 9); R1's reward responses (Figs. 5–6); the memberships (Fig. 3); a flow field (Fig. 1b);
and the provenance: the versions ``plan.json`` records, and the runs made with other ones.
"""

from __future__ import annotations

from pathlib import Path


def register(subparsers) -> None:
    parser = subparsers.add_parser("report", help="write the HTML report of a reproduction")
    parser.add_argument("dir", type=Path, help="the --out directory of 'evofql reproduce'")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.report.page import write_report

    page = write_report(args.dir)
    print(f"wrote {page}")
    return 0
