"""An attempt of a run as a video: :class:`~evofql.evaluation.replay.AttemptReplay` drawn by
:class:`~evofql.visualisation.attempt_frame.FrameView` into a
:class:`~evofql.visualisation.video.VideoWriter`."""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from pathlib import Path

from evofql.environment.rollout import AttemptResult
from evofql.evaluation.replay import AttemptReplay
from evofql.sim.backend import Backend
from evofql.visualisation.attempt_frame import FrameState, FrameView
from evofql.visualisation.frames import AttemptFrames
from evofql.visualisation.video import VideoWriter


@dataclass(frozen=True)
class AttemptVideo:
    """What :func:`write_attempt_video` wrote."""

    path: Path
    result: AttemptResult
    """The replayed attempt (equal, step for step, to the recorded one)."""
    num_frames: int
    fps: float
    size_bytes: int
    drawing_s_per_frame: float
    """Wall-clock seconds spent drawing one frame (the simulation not included)."""


def write_attempt_video(run_path: Path, attempt: int, out: Path, *, fps: float | None = None,
                        every: int = 1, width_px: int | None = None,
                        backend: Backend | None = None) -> AttemptVideo:
    """Replay ``attempt`` of the run in ``run_path`` and write it to ``out`` (.mp4, .webm or .gif).

    Parameters
    ----------
    run_path : Path
        A training run directory.
    attempt : int
        1-based attempt number.
    out : Path
        The video; written only if the replay matches the recording throughout.
    fps : float, optional
        Frames per second; default: one a control period (real time for ``every`` = 1).
    every : int
        Draw every ``every``-th frame (and always the last): a shorter, smaller video, played
        ``every`` times faster at the default fps.
    backend : Backend, optional
        The simulator to rerun the attempt in (:meth:`evofql.evaluation.replay.AttemptReplay.run`).

    Raises
    ------
    evofql.evaluation.replay.ReplayMismatch
        If the replay leaves the recorded trajectory.
    """
    if every < 1:
        raise ValueError(f"--every must be >= 1, got {every}")
    replay = AttemptReplay(run_path, attempt)
    config = replay.config
    if fps is None:
        fps = 1.0 / config.drive.control_period_s
    view = FrameView(replay.scenario, config.perception, config.collision_distance_m)
    caption = f"{replay.scenario.name}, {config.reward}, seed {config.seed}"
    frame_numbers = itertools.count()
    drawing_s = 0.0
    try:
        with VideoWriter(out, fps=fps, width_px=width_px) as video:
            def add(state: FrameState) -> None:
                nonlocal drawing_s
                started = time.perf_counter()
                frame = view.draw(state)
                drawing_s += time.perf_counter() - started
                video.add(frame)

            frames = AttemptFrames(replay.agent, add, caption=caption,
                                   due=lambda: next(frame_numbers) % every == 0)
            result = replay.run([frames], backend=backend)
    finally:
        view.close()
    return AttemptVideo(path=Path(out), result=result, num_frames=video.num_frames, fps=fps,
                        size_bytes=Path(out).stat().st_size,
                        drawing_s_per_frame=drawing_s / video.num_frames)
