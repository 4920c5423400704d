"""``evofql view-flow SCENARIO --out DIR``: the optical flow the robot sees after an action,
drawn over its camera frame with the region densities (Fig. 1b), and the memberships (Fig. 3).
"""

from __future__ import annotations

from pathlib import Path

from evofql.scenario import load_scenario
from evofql.sim.factory import add_backend_arguments, backend_from_args


def register(subparsers) -> None:
    """Add ``view-flow`` to the CLI."""
    parser = subparsers.add_parser(
        "view-flow", help="write the flow field over a camera frame, and the memberships"
    )
    parser.add_argument("scenario", help="built-in name (curve, s-curve, maze) or a YAML file")
    parser.add_argument("--out", type=Path, required=True, help="directory for the PNGs")
    parser.add_argument(
        "--action", type=int, default=1, choices=range(4),
        help="action index, 0 = a1 … 3 = a4 (default a2, left)",
    )
    parser.add_argument("--steps", type=int, default=3, help="control periods of the action")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    """Run the action for ``--steps`` periods from the start, perceiving every frame (the
    rollout loop with a scripted policy), and draw the last."""
    from evofql.agents import drive_and_perceive
    from evofql.env import NavigationEnv
    from evofql.perception.pipeline import PerceptionSettings
    from evofql.plots.perception import plot_flow_overlay, plot_memberships

    if args.steps < 1:
        raise ValueError(f"--steps must be >= 1, got {args.steps}")
    scenario = load_scenario(args.scenario)
    args.out.mkdir(parents=True, exist_ok=True)
    env = NavigationEnv(scenario, backend=backend_from_args(args, scenario))
    try:
        frame, seen = drive_and_perceive(env, [args.action] * args.steps)
    finally:
        env.close()
    s = PerceptionSettings()
    flow_path = plot_flow_overlay(
        frame, seen.flow, seen.densities, args.out / f"{scenario.name}-flow.png"
    )
    membership_path = plot_memberships(
        args.out / "memberships.png",
        thin_full=s.thin_full,
        thin_zero=s.thin_zero,
        shape=s.membership_shape,
    )
    densities = ", ".join(f"{d:.2f}" for d in seen.densities)
    print(f"densities (left to right): {densities}")
    print(f"wrote {flow_path} and {membership_path}")
    return 0
