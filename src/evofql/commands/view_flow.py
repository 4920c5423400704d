"""``evofql view-flow``: the optical flow of one step, estimated and true, side by side (like
Fig. 1b), with the region densities of each and the step's scores; and the memberships
(Fig. 3).

The step is one of a scripted drive (``view-flow SCENARIO --actions a1,a2,a2`` or
``--action 1 --steps 3``; by default its last) or of a recorded attempt of a training run
(``view-flow --run RUN_DIR --attempt N --step K``: the attempt is replayed to step K and
checked against its trajectory, as ``evofql replay`` does), perceived with the run's flow
method and density kind or with ``--flow`` and ``--densities``. The truth
(:mod:`evofql.evaluation.flow_snapshot`) needs MuJoCo; with CoppeliaSim the estimate is drawn alone.
"""

from __future__ import annotations

from pathlib import Path
from typing import get_args

from evofql.perception.pipeline import DensityFlow, FlowMethod
from evofql.sim.factory import add_backend_arguments, backend_from_args
from evofql.world import robot


def parse_actions(text: str) -> list[int]:
    """``"a1,a2,a2"`` → [0, 1, 1] (Table I's a1 … a4)."""
    names = [name.strip().lower() for name in text.split(",")]
    valid = [f"a{k + 1}" for k in range(robot.NUM_ACTIONS)]
    wrong = [name for name in names if name not in valid]
    if wrong:
        raise ValueError(f"--actions: {wrong[0]!r} is not an action (valid: "
                         f"{', '.join(valid)}, comma-separated)")
    return [valid.index(name) for name in names]


def register(subparsers) -> None:
    """Add ``view-flow`` to the CLI."""
    parser = subparsers.add_parser(
        "view-flow", help="the estimated and the true flow of a step side by side, and the "
                          "memberships")
    parser.add_argument("scenario", nargs="?",
                        help="for a scripted drive: built-in name (curve, s-curve, maze) or a "
                             "YAML file")
    parser.add_argument("--out", type=Path, required=True, help="directory for the PNGs")
    scripted = parser.add_argument_group("scripted drive")
    scripted.add_argument("--actions", default=None, metavar="A,A,...",
                          help="the actions to play, e.g. a1,a2,a2 (instead of --action and "
                               "--steps)")
    scripted.add_argument("--action", type=int, default=1, choices=range(4),
                          help="action index, 0 = a1 … 3 = a4 (default a2, left)")
    scripted.add_argument("--steps", type=int, default=3, help="control periods of the action")
    scripted.add_argument("--fov", type=float, default=None, metavar="DEGREES",
                          help="the camera's field of view (default 60)")
    recorded = parser.add_argument_group("a step of a training run")
    recorded.add_argument("--run", dest="run_dir", type=Path, default=None, metavar="RUN_DIR",
                          help="a training run directory")
    recorded.add_argument("--attempt", type=int, default=None,
                          help="1-based attempt (default: the last one recorded)")
    parser.add_argument("--step", type=int, default=None,
                        help="1-based step to show (default: the drive's last action; "
                             "required with --run)")
    parser.add_argument("--flow", choices=get_args(FlowMethod), default=None,
                        help="flow method (default: the run's, or the pipeline's default)")
    parser.add_argument("--densities", choices=get_args(DensityFlow), default=None,
                        help="what eq. (3) is taken over (default: the run's, or total)")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    """Take the snapshot of the step asked for, draw it and the memberships."""
    from evofql.visualisation.flow_comparison import plot_flow_comparison, scores_line
    from evofql.visualisation.perception import plot_memberships
    if (args.run_dir is None) == (args.scenario is None):
        raise ValueError("view-flow needs a SCENARIO (a scripted drive) or --run RUN_DIR, "
                         "not both")
    snapshot, name = _run_snapshot(args) if args.run_dir else _scripted_snapshot(args)
    args.out.mkdir(parents=True, exist_ok=True)
    flow_path = plot_flow_comparison(snapshot, args.out / f"{name}-flow.png")
    s = snapshot.settings
    membership_path = plot_memberships(args.out / "memberships.png", thin_full=s.thin_full,
                                       thin_zero=s.thin_zero, shape=s.membership_shape)
    print(f"step {snapshot.step} (a{snapshot.action + 1}), {s.densities} densities, left to "
          f"right: estimate {_numbers(snapshot.seen.densities)}", end="")
    if snapshot.truth_densities is not None:
        print(f"; truth {_numbers(snapshot.truth_densities)}", end="")
    print(f"\n{scores_line(snapshot)}")
    print(f"wrote {flow_path} and {membership_path}")
    return 0


def _numbers(values) -> str:
    return " ".join(f"{v:.4f}" for v in values)


def _scripted_snapshot(args):
    from evofql.environment.navigation_env import NavigationEnv
    from evofql.evaluation.flow_snapshot import perception_settings, scripted_snapshot
    from evofql.perception.pipeline import PerceptionSettings
    from evofql.world.scenario import load_scenario
    if args.attempt is not None:
        raise ValueError("--attempt is for a step of a training run (--run RUN_DIR)")
    if args.actions is not None:
        actions = parse_actions(args.actions)
    elif args.steps < 1:
        raise ValueError(f"--steps must be >= 1, got {args.steps}")
    else:
        actions = [args.action] * args.steps
    step = len(actions) if args.step is None else args.step
    if not 1 <= step <= len(actions):
        raise ValueError(f"--step {step} is not a step of the drive (it has steps "
                         f"1-{len(actions)})")
    scenario = load_scenario(args.scenario)
    settings = perception_settings(PerceptionSettings(), flow_method=args.flow,
                                   densities=args.densities)
    fov = robot.CAMERA_FOV_DEG if args.fov is None else args.fov
    backend = backend_from_args(args, scenario, camera_fov_deg=fov)
    env = NavigationEnv(scenario, backend=backend)
    try:
        snapshot = scripted_snapshot(env, actions, step, settings, backend_name=args.backend,
                                     camera_fov_deg=fov)
    finally:
        env.close()
    return snapshot, scenario.name


def _run_snapshot(args):
    from evofql.evaluation.flow_snapshot import run_step_snapshot
    from evofql.training.run_dir import RunDir

    if args.step is None:
        raise ValueError("view-flow --run needs --step K, the step of the attempt to show")
    if args.backend != "mujoco" or args.fov is not None or args.actions is not None:
        raise ValueError("--backend, --fov and --actions are for a scripted drive; a step of a "
                         "run is replayed with the run's own (config.json)")
    attempt = args.attempt
    if attempt is None:
        rows = RunDir(args.run_dir).read_attempts()
        if not rows:
            raise ValueError(f"{args.run_dir}: no attempt recorded yet")
        attempt = int(rows[-1]["attempt"])
    snapshot = run_step_snapshot(args.run_dir, attempt, args.step, flow_method=args.flow,
                                 densities=args.densities)
    return snapshot, f"attempt-{attempt:04d}-step-{args.step:04d}"
