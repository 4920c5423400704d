"""``evofql view SCENARIO --out DIR``: look at what a scenario file builds, and whether it
leaves room for learning (:mod:`evofql.world.scenario_checks`)."""

from __future__ import annotations

import sys
from pathlib import Path

from evofql.sim.factory import add_backend_arguments, backend_from_args
from evofql.world.scenario import load_scenario
from evofql.world.scenario_checks import check_reach


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "view", help="write a top-down map and the first camera frame of a scenario as PNGs; "
        "print its shortest path and greedy-descent share, and warn if it breaks the rule")
    parser.add_argument("scenario", help="built-in name (curve, s-curve, maze) or a YAML file")
    parser.add_argument("--out", type=Path, required=True, help="directory for the PNGs")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    import matplotlib.pyplot as plt

    from evofql.visualisation.scenario_map import plot_scenario
    scenario = load_scenario(args.scenario)
    report = check_reach(scenario)
    for line in report.lines():
        print(line)
    for problem in report.problems():
        print(f"warning: {problem}", file=sys.stderr)
    args.out.mkdir(parents=True, exist_ok=True)
    backend = backend_from_args(args, scenario)
    try:
        backend.reset()
        map_path = plot_scenario(scenario, args.out / f"{scenario.name}-map.png",
                                 pose=backend.pose(), sonar_ranges=backend.sonar_ranges(),
                                 descent=report.descent)
        frame_path = args.out / f"{scenario.name}-camera.png"
        plt.imsave(frame_path, backend.camera_frame())
    finally:
        backend.close()
    print(f"wrote {map_path} and {frame_path}")
    return 0
