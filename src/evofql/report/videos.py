"""The report's videos: the best run of each table cell, replayed.

Which runs the report shows: per preset and cell of Tables III–IV (scenario × model) and of
Table V (transfer × R1 variant, the transferred runs), the *best* finished run of the cell:
the most successes within the budget, then the earliest first success, then the lowest seed.
R0 runs are shared by both presets (:func:`~evofql.experiments.jobs.run_key`), so an R0 cell
is shown once. Of each best run, two attempts are replayed
(:func:`~evofql.visualisation.attempt_video.write_attempt_video`): its first success, and its last
attempt within the budget (one video when they are the same attempt).

A replay costs its attempt's simulation plus the drawing of its frames, far more than the
simulation, so at most :data:`MAX_VIDEOS` are made (``evofql report --max-videos``; the
cells in table order, the rest named as left out), each with at most :data:`MAX_FRAMES`
frames (every k-th step drawn), 480 pixels wide, VP9 WebM (some 2.5 KB a frame: 250–400 KB a
video), in parallel on the reproduction's process pool
(:func:`~evofql.experiments.executor.make_executor`, one video at a time per process).
"""

from __future__ import annotations

import base64
import concurrent.futures as cf
import html
import importlib.util
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from evofql.analysis.cells import ModelRow, ScenarioColumn, TransferColumn
from evofql.analysis.statistics import first_success
from evofql.experiments.executor import make_executor
from evofql.experiments.jobs import (
    MODELS,
    Job,
    PlanSettings,
    is_finished,
    run_key,
    transfer_group,
)
from evofql.experiments.scenario_files import scenario_group
from evofql.training.run_dir import RunDir
from evofql.visualisation.attempt_video import write_attempt_video

MAX_VIDEOS = 24
"""Videos made by default (``--max-videos``): at most some 9 MB of page."""
MAX_FRAMES = 150
"""Frames per video at most: every ⌈steps / 150⌉-th step is drawn (4 for 560 steps)."""
WIDTH_PX = 480
"""Width of the videos (their height in proportion: 270)."""


@dataclass(frozen=True)
class ShownRun:
    """The best run of one table cell."""

    cell: str
    """The cell, as the tables label it: ``R1 evo, Scenario 1 (curve), preset 'tuned'``."""
    job: Job
    rows: tuple[dict[str, str], ...]
    """Its ``attempts.csv`` rows within the budget."""

    @property
    def first_success(self) -> int | None:
        return first_success(self.rows, self.job.num_attempts)

    @property
    def num_successes(self) -> int:
        return sum(row["outcome"] == "success" for row in self.rows)

    @property
    def last_attempt(self) -> int:
        return int(self.rows[-1]["attempt"])

    def row(self, attempt: int) -> dict[str, str]:
        """The ``attempts.csv`` row of ``attempt``."""
        return next(row for row in self.rows if int(row["attempt"]) == attempt)


@dataclass(frozen=True)
class VideoRequest:
    """One video to make: an attempt of a shown run, and where it goes."""

    run: ShownRun
    attempt: int
    why: str
    """``first success``, ``last attempt`` or ``first success and last attempt``."""
    out: Path
    every: int
    """Draw every ``every``-th step (:data:`MAX_FRAMES`)."""

    @property
    def row(self) -> dict[str, str]:
        return self.run.row(self.attempt)


@dataclass(frozen=True)
class VideoResult:
    """A video made, or the one-line reason it could not be."""

    request: VideoRequest
    num_frames: int = 0
    size_bytes: int = 0
    error: str | None = None


def best_run(cell: str, runs: Sequence[Job]) -> ShownRun | None:
    """The cell's best finished run of ``runs`` (most successes within the budget, then the
    earliest first success, then the first in ``runs``); None if none has an attempt."""
    candidates = []
    for order, job in enumerate(runs):
        if not is_finished(job):
            continue
        rows = tuple(RunDir(job.run_dir).read_attempts()[:job.num_attempts])
        if rows:
            shown = ShownRun(cell, job, rows)
            first = shown.first_success
            candidates.append(((-shown.num_successes, math.inf if first is None else first,
                                order), shown))
    return min(candidates, key=lambda c: c[0])[1] if candidates else None


def shown_runs(settings: PlanSettings, jobs: dict[str, Job]) -> list[ShownRun]:
    """The best run of every cell of the tables of ``settings``, in table order, each run
    once (an R0 cell of the second preset is the first's)."""
    cells: list[tuple[str, list[str]]] = []
    seeds = settings.seeds
    for preset in settings.presets:
        if {3, 4} & set(settings.tables):
            for scenario in settings.scenarios:
                for reward, evolution in MODELS:
                    label = (f"{ModelRow(reward, evolution).label}, "
                             f"{ScenarioColumn(scenario).label}, "
                             + ("both presets" if reward == "r0" else f"preset '{preset}'"))
                    cells.append((label, [run_key(preset, scenario_group(scenario), reward,
                                                  evolution, s) for s in seeds]))
        for source, target in settings.transfers():
            column = TransferColumn(source, target)
            for evolution in (False, True):
                label = f"{ModelRow('r1', evolution).label}, {column.label}, preset '{preset}'"
                cells.append((label, [run_key(preset, transfer_group(source, target), "r1",
                                              evolution, s) for s in seeds]))
    shown, seen = [], set()
    for label, keys in cells:
        if tuple(keys) in seen:
            continue
        seen.add(tuple(keys))
        best = best_run(label, [jobs[k] for k in keys if k in jobs])
        if best is not None:
            shown.append(best)
    return shown


def video_requests(runs: Sequence[ShownRun], out_dir: Path) -> list[VideoRequest]:
    """Every video of ``runs``: each one's first success, then its last attempt; files named
    ``<run key with dashes>-a<N>.webm`` in ``out_dir``."""
    requests = []
    for run in runs:
        last = run.last_attempt
        first = run.first_success
        attempts = ([(first, "first success")] if first is not None and first != last else [])
        attempts.append((last, "first success and last attempt" if first == last
                         else "last attempt"))
        name = run.job.key.removeprefix("runs/").replace("/", "-")
        for attempt, why in attempts:
            steps = int(run.row(attempt)["num_steps"])
            requests.append(VideoRequest(run, attempt, why, Path(out_dir) / f"{name}-a{attempt}"
                                         ".webm", every=max(1, math.ceil(steps / MAX_FRAMES))))
    return requests


def make_video(run_dir: str, attempt: int, out: str, every: int) -> dict[str, Any]:
    """Replay one attempt into ``out``; runs in a worker process, reports, never raises.

    Returns
    -------
    dict
        ``num_frames`` and ``size_bytes``, or ``error`` (one line: a replay that left the
        recorded trajectory, a missing video writer…).
    """
    try:
        video = write_attempt_video(Path(run_dir), attempt, Path(out), every=every,
                                    width_px=WIDTH_PX)
        return {"num_frames": video.num_frames, "size_bytes": video.size_bytes}
    except Exception as error:  # one failed video is shown as such, the others go on
        return {"error": f"{type(error).__name__}: {error}".splitlines()[0]}


def make_videos(requests: Sequence[VideoRequest], workers: int, *,
                on_done: Callable[[VideoResult], None] | None = None) -> list[VideoResult]:
    """Make every video of ``requests``, ``workers`` at a time on a process pool.

    ``on_done`` is called with each result as it comes; the results are in request order.
    """

    if not requests:
        return []
    results: dict[int, VideoResult] = {}
    with make_executor(min(workers, len(requests))) as (executor, _):
        futures = {executor.submit(make_video, r.run.job.run_dir, r.attempt, str(r.out),
                                   r.every): n for n, r in enumerate(requests)}
        for future in cf.as_completed(futures):
            request = requests[futures[future]]
            try:
                report = future.result()
            except Exception as error:  # e.g. a worker process that died
                report = {"error": f"{type(error).__name__}: {error}"}
            result = VideoResult(request, report.get("num_frames", 0),
                                 report.get("size_bytes", 0), report.get("error"))
            results[futures[future]] = result
            if on_done is not None:
                on_done(result)
    return [results[n] for n in range(len(requests))]


def can_write_videos() -> bool:
    """Whether the video writer's ffmpeg (the ``video`` extra) is installed."""
    return importlib.util.find_spec("imageio_ffmpeg") is not None


def caption(result: VideoResult) -> str:
    """``R1 evo, Scenario 1 (curve), preset 'tuned': runs/…/seed-02, attempt 7 (first
    success): success after 560 steps; one frame per 4 steps, 141 frames, 296 KB``."""
    request = result.request
    row = request.row
    text = (f"{request.run.cell}: {request.run.job.key}, attempt {request.attempt} "
            f"({request.why}): {row['outcome']} after {row['num_steps']} steps")
    if result.error is not None:
        return f"{text}; no video: {result.error}"
    step = "every step" if request.every == 1 else f"one frame per {request.every} steps"
    return f"{text}; {step}, {result.num_frames} frames, {result.size_bytes / 1024:.0f} KB"


def video_html(result: VideoResult) -> str:
    """A ``<figure>`` with the video inlined as a WebM data URI (no script, no network)."""
    if result.error is not None:
        return f"<p><em>{html.escape(caption(result))}</em></p>"
    data = base64.b64encode(result.request.out.read_bytes()).decode("ascii")
    return (f'<figure><video controls muted loop preload="auto" width="{WIDTH_PX}" '
            f'src="data:video/webm;base64,{data}"></video>'
            f"<figcaption>{html.escape(caption(result))}</figcaption></figure>")


def videos_section(settings: PlanSettings, jobs: dict[str, Job], out_dir: Path, *,
                   max_videos: int, workers: int,
                   on_done: Callable[[VideoResult], None] | None = None) -> str:
    """The report's section of videos: made into ``out_dir``, at most ``max_videos``."""
    parts = ["<h2>Watch the best run of each cell</h2>"]
    if max_videos < 1:
        return parts[0] + "<p><em>Videos were not made (--no-videos).</em></p>"
    if not can_write_videos():
        return parts[0] + ("<p><em>Videos need imageio-ffmpeg: pip install "
                           "'evofql[video]'.</em></p>")
    requests = video_requests(shown_runs(settings, jobs), out_dir)
    made = make_videos(requests[:max_videos], workers, on_done=on_done)
    total = sum(r.size_bytes for r in made)
    parts.append(f"<p>Per cell, the run with the most successes (then the earliest first "
                 f"success): its first success and its last attempt, replayed from the run's "
                 f"records and checked step by step against them. {len(made)} videos, "
                 f"{total / 1024:.0f} KB in all.</p>")
    parts += [video_html(r) for r in made]
    left_out = requests[max_videos:]
    if left_out:
        parts.append(f"<p>{len(left_out)} more videos left out (--max-videos {max_videos}): "
                     + html.escape(", ".join(f"{r.run.job.key} attempt {r.attempt}"
                                             for r in left_out)) + ".</p>")
    return "".join(parts)
