"""A live view of a run in progress: a PNG of the current attempt, refreshed every few seconds.

``evofql train --live DIR`` writes ``DIR/live.png`` (the frame of
:mod:`evofql.visualisation.attempt_frame`:
camera and flow, densities, rule and action, sonars, the map with the attempt's path so far)
at most every ``interval_s`` seconds of wall-clock time, and at the end of every attempt.
Each write replaces the file in one step, so a viewer never reads half a PNG.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from PIL import Image

from evofql.environment.rollout import AttemptResult, Callback, Step
from evofql.environment.settings import EnvSettings
from evofql.learners.fql.agent import FQLAgent
from evofql.learners.fql.config import TrainConfig
from evofql.visualisation.attempt_frame import FrameState, FrameView
from evofql.visualisation.frames import AttemptFrames

LIVE_FILE = "live.png"


class LiveView(Callback):
    """Refreshes ``directory / "live.png"`` while the rollout runs.

    Parameters
    ----------
    agent : FQLAgent
        The agent of the run (its perception of the latest frame is drawn).
    config : TrainConfig
        The run's settings (scenario, perception, d_l).
    directory : Path
        Where the PNG goes (created if needed).
    interval_s : float
        Least wall-clock seconds between two refreshes within an attempt (0: every step).
    caption : str
        The run's label on the picture.
    """

    def __init__(self, agent: FQLAgent, config: TrainConfig, directory: Path, *,
                 interval_s: float = 5.0, caption: str = ""):
        if interval_s < 0:
            raise ValueError(f"--live-every must be >= 0 seconds, got {interval_s}")
        self.path = Path(directory) / LIVE_FILE
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.interval_s = interval_s
        self.num_writes = 0
        self._view = FrameView(EnvSettings.of(config).load_scenario(), config.perception,
                               config.collision_distance_m)
        self._frames = AttemptFrames(agent, self._write, caption=caption, due=self._due)
        self._last = -float("inf")

    def _due(self) -> bool:
        return time.monotonic() - self._last >= self.interval_s

    def _write(self, state: FrameState) -> None:
        partial = self.path.with_name(f".{self.path.name}.partial")
        Image.fromarray(self._view.draw(state)).save(partial, format="PNG")
        os.replace(partial, self.path)
        self._last = time.monotonic()
        self.num_writes += 1

    def on_attempt_start(self, attempt, observation, info) -> None:
        self._frames.on_attempt_start(attempt, observation, info)

    def on_step(self, step: Step) -> None:
        self._frames.on_step(step)

    def on_attempt_end(self, result: AttemptResult) -> None:
        self._frames.on_attempt_end(result)

    def close(self) -> None:
        self._view.close()
