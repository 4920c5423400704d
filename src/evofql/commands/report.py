"""``evofql report DIR``: the HTML page of a reproduction (``evofql reproduce --out DIR``).

Writes ``DIR/report/index.html``, self-contained (every figure and video inlined, no
network), and the PNGs and WebM videos behind it: the tables beside the paper's values and
the claims checked; learning curves with seed bands; successful attempts (Fig. 8); videos of
each cell's best run (its first success and its last attempt, replayed; at most
``--max-videos``, made on ``--workers`` processes; ``--no-videos`` to skip them); failure
modes found in the runs (Fig. 9); R1's reward responses (Figs. 5–6); the memberships
(Fig. 3); a flow field (Fig. 1b); and the provenance: the versions ``plan.json`` records, and
the runs made with other ones.
"""

from __future__ import annotations

import os
from pathlib import Path


def register(subparsers) -> None:
    from evofql.report.videos import MAX_VIDEOS

    parser = subparsers.add_parser("report", help="write the HTML report of a reproduction")
    parser.add_argument("dir", type=Path, help="the --out directory of 'evofql reproduce'")
    parser.add_argument("--max-videos", type=int, default=MAX_VIDEOS, metavar="N",
                        help="videos of the cells' best runs to make at most, in table order "
                             f"(default: {MAX_VIDEOS}, 250-400 KB each)")
    parser.add_argument("--no-videos", action="store_true", help="make no videos")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="processes that make the videos (default: one per core)")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.report.page import write_report
    from evofql.report.videos import caption

    if args.max_videos < 0:
        raise ValueError(f"--max-videos must be >= 0, got {args.max_videos}")
    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    page = write_report(args.dir, max_videos=0 if args.no_videos else args.max_videos,
                        workers=args.workers, on_video=lambda video: print(caption(video)))
    print(f"wrote {page} ({page.stat().st_size / 1024:.0f} KB)")
    return 0
