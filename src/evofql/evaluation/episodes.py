"""Greedy evaluation: a frozen policy driven from varied starts, with the navigation metrics.

A trained run's final Q-table is evaluated by :class:`~evofql.learners.fql.agent.FQLAgent` in greedy
mode (ε = 0, no learning), from starts jittered by the scenario's ``start.jitter`` (or, when
the scenario has none, by :data:`DEFAULT_JITTER`), each episode seeded from the evaluation
seed (:func:`evofql.environment.rollout.attempt_seed`), so an evaluation is reproducible. Any other
:class:`evofql.environment.rollout.Policy` is evaluated the same way by :func:`evaluate_policy`.
Many trained runs at once, resumably: :mod:`evofql.experiments.evaluations`.

Metrics over the episodes: success rate, collision rate, SPL (Anderson et al. 2018; ℓᵢ is
the any-angle shortest path around the walls from episode i's own start,
:func:`evofql.world.metrics.shortest_path_length`) and the simulated time to the target of the
successful episodes (median and mean).
"""

from __future__ import annotations

import dataclasses
import json
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql.environment.rollout import AttemptResult, Callback, Policy, rollout
from evofql.training import files
from evofql.training.provenance import provenance
from evofql.world.metrics import shortest_path_length, success_weighted_by_path_length
from evofql.world.robot import Pose
from evofql.world.scenario import Scenario, StartJitter

DEFAULT_JITTER = StartJitter(xy_m=0.1, yaw_deg=10.0)
"""The start-pose jitter of an evaluation whose scenario sets none: starts within 0.1 m and
±10° of the nominal one, so that episodes differ and a table that only memorised one path
is not rewarded."""
EPISODE_FIELDS = (
    "episode", "outcome", "num_steps", "sim_time_s", "path_length_m", "shortest_path_m",
    "min_target_distance_m", "final_target_distance_m", "start_x", "start_y", "start_yaw",
)
"""Columns of ``episodes.csv``."""
EPISODES_FILE, SUMMARY_FILE = "episodes.csv", "evaluation.json"
"""The files of an evaluation, in its directory (by default a run's ``evaluation/``)."""


def evaluation_scenario(scenario: Scenario, jitter: StartJitter | None = None) -> Scenario:
    """``scenario`` with the evaluation's jitter: ``jitter`` if given, else the scenario's
    own, else :data:`DEFAULT_JITTER`."""
    if jitter is None:
        own = scenario.jitter
        jitter = own if (own.xy_m > 0 or own.yaw_deg > 0) else DEFAULT_JITTER
    return dataclasses.replace(scenario, jitter=jitter)


@dataclass(frozen=True)
class EvaluationSummary:
    """What an evaluation found (``evaluation.json``)."""

    num_episodes: int
    success_rate: float
    collision_rate: float
    timeout_rate: float
    spl: float
    median_time_to_target_s: float | None
    """Over the successful episodes; None if none succeeded."""
    mean_time_to_target_s: float | None
    seed: int
    jitter_xy_m: float
    jitter_yaw_deg: float


class _StartRecorder(Callback):
    def __init__(self) -> None:
        self.starts: list[Pose] = []

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.starts.append(Pose(info["x"], info["y"], info["yaw"]))


def evaluate_policy(env, policy: Policy, *, num_episodes: int, seed: int = 0
                    ) -> tuple[list[dict[str, Any]], EvaluationSummary]:
    """Run ``num_episodes`` episodes of ``policy`` in ``env`` (whose scenario holds the
    jitter); return one row per episode (:data:`EPISODE_FIELDS`) and the summary."""
    if num_episodes < 1:
        raise ValueError(f"the number of episodes must be >= 1, got {num_episodes}")
    starts = _StartRecorder()
    results = rollout(env, policy, num_attempts=num_episodes, seed=seed, callbacks=[starts])
    scenario = env.unwrapped.scenario
    rows = [_episode_row(r, start, scenario)
            for r, start in zip(results, starts.starts, strict=True)]
    return rows, _summarise(results, rows, seed, scenario.jitter)


def _episode_row(result: AttemptResult, start: Pose, scenario: Scenario) -> dict[str, Any]:
    shortest = shortest_path_length(dataclasses.replace(scenario, start=start))
    return {
        "episode": result.attempt, "outcome": result.outcome, "num_steps": result.num_steps,
        "sim_time_s": result.sim_time_s, "path_length_m": result.path_length_m,
        "shortest_path_m": shortest, "min_target_distance_m": result.min_target_distance_m,
        "final_target_distance_m": result.final_target_distance_m,
        "start_x": start.x, "start_y": start.y, "start_yaw": start.yaw,
    }


def _summarise(results: list[AttemptResult], rows: list[dict[str, Any]], seed: int,
               jitter: StartJitter) -> EvaluationSummary:
    n = len(results)
    times = [r.sim_time_s for r in results if r.success]
    spl = float(np.mean([success_weighted_by_path_length([r.success], [r.path_length_m],
                                                         row["shortest_path_m"])
                         for r, row in zip(results, rows, strict=True)]))
    return EvaluationSummary(
        num_episodes=n,
        success_rate=sum(r.success for r in results) / n,
        collision_rate=sum(r.outcome == "collision" for r in results) / n,
        timeout_rate=sum(r.outcome == "timeout" for r in results) / n,
        spl=spl,
        median_time_to_target_s=statistics.median(times) if times else None,
        mean_time_to_target_s=statistics.fmean(times) if times else None,
        seed=seed, jitter_xy_m=jitter.xy_m, jitter_yaw_deg=jitter.yaw_deg,
    )


def write_evaluation(out_dir: Path, rows: list[dict[str, Any]], summary: EvaluationSummary,
                     about: dict[str, Any]) -> dict[str, Any]:
    """``episodes.csv``, then ``evaluation.json`` (the summary, ``about``: what was
    evaluated, and the provenance of the code that evaluated it,
    :func:`evofql.training.provenance.provenance`) in ``out_dir``; return the document of
    ``evaluation.json``."""
    out_dir = Path(out_dir)
    files.write_atomic(out_dir / EPISODES_FILE, files.csv_text(EPISODE_FIELDS, rows))
    document = {k: None if isinstance(v, float) and not math.isfinite(v) else v
                for k, v in dataclasses.asdict(summary).items()}
    document = {**document, **about, "provenance": provenance()}
    write_summary(out_dir, document)
    return document


def write_summary(out_dir: Path, document: dict[str, Any]) -> None:
    """``evaluation.json`` in ``out_dir``, holding ``document``."""
    files.write_atomic(Path(out_dir) / SUMMARY_FILE, json.dumps(document, indent=1) + "\n")


ONLINE_TEXT = ", learning within each episode"
"""What names an evaluation whose table learned within each episode (``evofql evaluate
--learning online``) beside its other settings or its row."""


def learning_text(document: dict[str, Any]) -> str:
    """:data:`ONLINE_TEXT` for an evaluation whose table learned within each episode, else
    nothing."""
    return ONLINE_TEXT if document.get("learning", "frozen") == "online" else ""


def settings_text(document: dict[str, Any]) -> str:
    """How an ``evaluation.json`` was made, in words: its episodes, seed, jitter and, when
    they were not the defaults, its success rule and its learning."""
    text = (f"{document['num_episodes']} episodes, seed {document['seed']}, starts within "
            f"{document['jitter_xy_m']:g} m and ±{document['jitter_yaw_deg']:g}°")
    if document.get("success", "scenario") == "disc":
        text += ", success only inside the target disc"
    return text + learning_text(document)


def read_summary(out_dir: Path) -> dict[str, Any] | None:
    """The document of ``evaluation.json`` in ``out_dir``, None if there is none; a damaged
    one is a :class:`~evofql.training.files.RunFileError` naming it."""
    path = Path(out_dir) / SUMMARY_FILE
    return files.read_json(path, "evaluation summary") if path.exists() else None
