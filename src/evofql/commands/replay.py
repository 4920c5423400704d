"""``evofql replay RUN_DIR --attempt N --out attempt-N.mp4``: watch one attempt of a run;
``evofql replay --benchmark DIR --subject NAME --layout NAME --episode K --out FILE``: one
episode of a benchmark (:mod:`evofql.visualisation.benchmark_video`), a trained FQL subject's.

The attempt is rerun from the run's settings and the agent's state at its start (nothing
but that is stored), checked step by step against its recorded trajectory (a difference
fails with exit status 2), and drawn frame by frame (:mod:`evofql.visualisation.attempt_frame`):
the camera
with the flow, the region densities and memberships, the dominant rule and the action, the
central sonars, and the map with the path so far. One frame per control step, played in
real time by default.
"""

from __future__ import annotations

from pathlib import Path

from evofql.sim.factory import add_backend_arguments


def register(subparsers) -> None:
    parser = subparsers.add_parser("replay", help="replay an attempt of a run as a video")
    parser.add_argument("run_dir", type=Path, nargs="?", default=None,
                        help="a training run directory (or --benchmark)")
    parser.add_argument("--attempt", type=int, default=None,
                        help="1-based attempt to replay (default: the last one recorded)")
    parser.add_argument("--out", type=Path, default=None,
                        help="the video, .mp4, .webm or .gif (default: RUN_DIR/replays/"
                             "attempt-NNNN.mp4)")
    parser.add_argument("--fps", type=float, default=None,
                        help="frames per second (default: one a control period, real time "
                             "when every step is drawn)")
    parser.add_argument("--every", type=int, default=1, metavar="K",
                        help="draw every K-th step only (and the last): a shorter video, "
                             "played K times faster (default: 1)")
    parser.add_argument("--width", type=int, default=None, metavar="PIXELS",
                        help="scale the video to this even width (default: 960 for .mp4 "
                             "and .webm, 480 for .gif)")
    group = parser.add_argument_group("an episode of a benchmark instead (evofql benchmark "
                                      "--out DIR; its cells' directories name the subject "
                                      "and the layout)")
    group.add_argument("--benchmark", type=Path, default=None, metavar="DIR",
                       help="the benchmark directory")
    group.add_argument("--subject", default=None, metavar="NAME",
                       help="the subject's directory name under DIR/cells/")
    group.add_argument("--layout", default=None, metavar="NAME",
                       help="the layout's directory name, e.g. corridor-2000003")
    group.add_argument("--episode", type=int, default=1, help="1-based (default: 1)")
    add_backend_arguments(parser)
    parser.set_defaults(run=run)


def _benchmark_episode(args) -> int:
    from evofql.visualisation.benchmark_video import write_benchmark_video

    if args.run_dir is not None or args.subject is None or args.layout is None:
        raise ValueError("--benchmark takes --subject and --layout, and no RUN_DIR")
    if args.backend != "mujoco":
        raise ValueError("a benchmark's episodes are driven in MuJoCo: replay them there")
    out = args.out or (args.benchmark / "replays" /
                       f"{args.subject}-{args.layout}-episode-{args.episode}.mp4")
    outcome, steps, frames = write_benchmark_video(
        args.benchmark, args.subject, args.layout, args.episode, out, fps=args.fps,
        every=args.every, width_px=args.width)
    print(f"{args.layout}, episode {args.episode}: {outcome} after {steps} steps, as its "
          f"cell recorded; wrote {out}: {frames} frames")
    return 0


def run(args) -> int:
    if args.benchmark is not None:
        return _benchmark_episode(args)
    if args.run_dir is None:
        raise ValueError("replay needs RUN_DIR (a training run) or --benchmark DIR")
    from evofql.environment.settings import EnvSettings
    from evofql.evaluation.replay import run_config
    from evofql.sim.factory import backend_from_args
    from evofql.training.run_dir import RunDir
    from evofql.visualisation.attempt_video import write_attempt_video

    run_dir = RunDir(args.run_dir)
    attempt = args.attempt
    if attempt is None:
        rows = run_dir.read_attempts()
        if not rows:
            raise ValueError(f"{run_dir.path}: no attempt recorded yet")
        attempt = int(rows[-1]["attempt"])
    config = run_config(run_dir)
    if args.backend != config.backend:
        raise ValueError(f"{run_dir.path} was trained in {config.backend}: replay it there "
                         f"(--backend {config.backend}); another simulator does not repeat "
                         "its steps")
    backend = backend_from_args(args, EnvSettings.of(config).load_scenario(),
                                camera_fov_deg=config.camera_fov_deg)
    out = args.out or run_dir.path / "replays" / f"attempt-{attempt:04d}.mp4"
    video = write_attempt_video(run_dir.path, attempt, out, fps=args.fps, every=args.every,
                                width_px=args.width, backend=backend)
    result = video.result
    print(f"attempt {attempt}: {result.outcome} after {result.num_steps} steps; the replay "
          f"matches trajectories/attempt-{attempt:04d}.csv step for step")
    print(f"wrote {out}: {video.num_frames} frames at {video.fps:g} fps, "
          f"{video.size_bytes / 1024:.0f} KB (drawing {1000 * video.drawing_s_per_frame:.0f} "
          "ms a frame)")
    return 0
