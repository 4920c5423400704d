"""``evofql replay RUN_DIR --attempt N --out attempt-N.mp4``: watch one attempt of a run.

The attempt is rerun from the run's settings and the agent's state at its start (nothing
but that is stored), checked step by step against its recorded trajectory (a difference
fails with exit status 2), and drawn frame by frame (:mod:`evofql.plots.replay`): the camera
with the flow, the region densities and memberships, the dominant rule and the action, the
central sonars, and the map with the path so far. One frame per control step, played in
real time by default.
"""

from __future__ import annotations

import time
from pathlib import Path


def register(subparsers) -> None:
    parser = subparsers.add_parser("replay", help="replay an attempt of a run as a video")
    parser.add_argument("run_dir", type=Path, help="a training run directory")
    parser.add_argument("--attempt", type=int, default=None,
                        help="1-based attempt to replay (default: the last one recorded)")
    parser.add_argument("--out", type=Path, default=None,
                        help="the video, .mp4 or .gif (default: RUN_DIR/replays/"
                             "attempt-NNNN.mp4)")
    parser.add_argument("--fps", type=float, default=None,
                        help="frames (control steps) per second (default: real time)")
    parser.set_defaults(run=run)


def run(args) -> int:
    from evofql.frames import AttemptFrames
    from evofql.plots.replay import FrameView
    from evofql.plots.video import VideoWriter
    from evofql.replay import AttemptReplay
    from evofql.training.run_dir import RunDir

    attempt = args.attempt
    if attempt is None:
        rows = RunDir(args.run_dir).read_attempts()
        if not rows:
            raise ValueError(f"{args.run_dir}: no attempt recorded yet")
        attempt = int(rows[-1]["attempt"])
    replay = AttemptReplay(args.run_dir, attempt)
    out = args.out or RunDir(args.run_dir).path / "replays" / f"attempt-{attempt:04d}.mp4"
    config = replay.config
    fps = args.fps if args.fps is not None else 1.0 / config.drive.control_period_s
    view = FrameView(replay.scenario, config.perception, config.collision_distance_m)
    caption = f"{replay.scenario.name}, {config.reward}, seed {config.seed}"
    drawing = [0.0]

    try:
        with VideoWriter(out, fps=fps) as video:
            def add(state):
                started = time.perf_counter()
                frame = view.draw(state)
                drawing[0] += time.perf_counter() - started
                video.add(frame)

            result = replay.run([AttemptFrames(replay.agent, add, caption=caption)])
    finally:
        view.close()
    size_kb = out.stat().st_size / 1024
    print(f"attempt {attempt}: {result.outcome} after {result.num_steps} steps; the replay "
          f"matches trajectories/attempt-{attempt:04d}.csv step for step")
    print(f"wrote {out}: {video.num_frames} frames at {fps:g} fps, {size_kb:.0f} KB "
          f"(drawing {1000 * drawing[0] / video.num_frames:.0f} ms a frame)")
    return 0
