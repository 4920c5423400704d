"""``evofql results results --markdown docs/results.md``: the results document, generated
from the experiments exported into ``results/`` (``evofql export``).

Beside the document it writes the figures the document shows (``figures/``: per reproduction
Table III as Kaplan–Meier curves). With ``--check``, writes nothing and fails (exit status 1)
when the document differs from what the data generates: the committed ``docs/results.md``
must be regenerated.
"""

from __future__ import annotations

import sys
from pathlib import Path


def register(subparsers) -> None:
    parser = subparsers.add_parser("results", help="generate docs/results.md from results/")
    parser.add_argument("results", type=Path, help="the directory of exported experiments")
    parser.add_argument("--markdown", type=Path, required=True, metavar="FILE",
                        help="the document to write (docs/results.md)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if FILE differs from what is generated")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.report.results_doc import results_markdown, write_figures
    document = results_markdown(args.results)
    if args.check:
        current = args.markdown.read_text(encoding="utf-8") if args.markdown.exists() else None
        if current != document:
            print(f"{args.markdown} differs from what {args.results} generates: rerun "
                  f"evofql results {args.results} --markdown {args.markdown}", file=sys.stderr)
            return 1
        print(f"{args.markdown} is what {args.results} generates")
        return 0
    args.markdown.parent.mkdir(parents=True, exist_ok=True)
    args.markdown.write_text(document, encoding="utf-8")
    figures = write_figures(args.results, args.markdown)
    print(f"wrote {args.markdown} ({len(document.splitlines())} lines) and "
          f"{len(figures)} figure{'s' * (len(figures) != 1)} beside it")
    return 0
