"""``evofql generate FAMILY --seed N [--count K] --out DIR``: write generated layouts
(:mod:`evofql.world.layouts`) as scenario files, ``DIR/<family>-<seed>.yaml`` for the seeds
N … N + K − 1, each with its figures in a comment header."""

from __future__ import annotations

from pathlib import Path

from evofql.world.layouts import FAMILIES, layout_name
from evofql.world.layouts.generation import make_layout


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "generate", help="write generated layouts as scenario files, one per seed, and print "
        "each one's shortest path and greedy-descent share")
    parser.add_argument("family", help=f"layout family ({', '.join(FAMILIES)}) or all")
    parser.add_argument("--seed", type=int, required=True,
                        help="first seed (in a split: train, validation or test)")
    parser.add_argument("--count", type=int, default=1, help="number of seeds (default 1)")
    parser.add_argument("--out", type=Path, required=True, help="directory for the files")
    parser.set_defaults(run=run)


def run(args) -> int:
    if args.count < 1:
        raise ValueError(f"--count must be at least 1, got {args.count}")
    families = FAMILIES if args.family == "all" else (args.family,)
    seeds = range(args.seed, args.seed + args.count)
    # Every name is checked before anything is made or written.
    names = [(family, seed, layout_name(family, seed)) for family in families for seed in seeds]
    args.out.mkdir(parents=True, exist_ok=True)
    for family, seed, name in names:
        scenario, text = make_layout(family, seed)
        path = args.out / f"{name}.yaml"
        path.write_text(text, encoding="utf-8")
        record = scenario.layout
        print(f"wrote {path}: shortest path {record.shortest_path_m:.2f} m, "
              f"{record.time_share:.0%} of the time limit, greedy share "
              f"{record.greedy_share:.0%}")
    return 0
