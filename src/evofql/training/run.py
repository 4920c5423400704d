"""A training run: attempts (episodes) of the FQL controller, with the evolutionary
correction between them (Sections III.A–III.B, Fig. 2), checkpointed after every attempt.

One control step (Fig. 2): the camera frame → Horn–Schunck flow → region densities
(eq. 3) → normalised rule strengths φ (Table I) → each rule's ε-greedy action and their
φ-weighted vote → the action a1–a4 for one control period → reward (R0 or R1, Table II) →
the TD update of eqs. (4)–(6). At the end of each attempt its Q-table and score (the
smallest distance to the target reached) go into the archive, and the trigger may replace
the live table by a child of the best ones (eq. 7).

Files in the run directory (see :mod:`evofql.training.files` for the formats):

- ``config.json``: every setting, the preset included;
- ``attempts.csv``: one row per attempt (:data:`ATTEMPT_FIELDS`);
- ``evolution.csv``: one row per child bred: after which attempt, from which parents;
- ``trajectories/attempt-NNNN.csv``: every step of every attempt (:data:`STEP_FIELDS`);
- ``qtable.json``: the final Q-table; ``checkpoint.json``: the state for ``--resume``;
- ``summary.json``: :class:`RunSummary` of the finished run (success rate, SPL, …).

Randomness: the root seed's :class:`numpy.random.SeedSequence` is spawned into one stream
for the controller's exploration and one for the mutation of eq. (7); the simulator is
deterministic. A run resumed from its checkpoint therefore ends with the same files, bit
for bit, as one that never stopped.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql import robot
from evofql.control.fql import FQLController
from evofql.env import NavigationEnv
from evofql.evolution import EvolutionaryCorrection
from evofql.metrics import shortest_path_length, success_weighted_by_path_length
from evofql.perception.pipeline import FlowPerception
from evofql.rewards import make_reward
from evofql.scenario import Scenario, load_scenario
from evofql.sim.backend import Backend
from evofql.sim.factory import make_backend
from evofql.training import files
from evofql.training.config import TrainConfig

ATTEMPT_FIELDS = (
    "attempt", "outcome", "steps", "sim_time_s", "path_length_m", "min_target_distance_m",
    "final_target_distance_m", "reward_sum", "evolved", "safety_steps",
)
"""Columns of ``attempts.csv``; ``evolved`` is 1 when the attempt started from a bred child;
``safety_steps`` counts the steps the sonar safety routine took over (0 when it is off)."""
STEP_FIELDS = (
    "step", "sim_time_s", "x", "y", "yaw", "action", "reward", "d_min_central_m",
    "target_distance_m", "densities", "top_rule", "safety",
)
"""Columns of a trajectory file; ``densities`` are eq. (3)'s, left to right, joined by
spaces; ``top_rule`` is the rule with the largest φ (1-based, Table I) when the action was
chosen; ``safety`` is 1 where the sonar safety routine chose the action instead."""
SAFETY_ACTION = 3
"""a4, back then turn right: the escape routine of the sonar safety extension."""
EVOLUTION_FIELDS = ("bred_after_attempt", "parent_attempts", "parent_scores_m")


def training_scenario(config: TrainConfig) -> Scenario:
    """The scenario of ``config``, with its time limit replaced if the config sets one."""
    scenario = load_scenario(config.scenario)
    if config.time_limit_s is not None:
        scenario = dataclasses.replace(scenario, time_limit_s=config.time_limit_s)
    return scenario


@dataclass(frozen=True)
class RunSummary:
    """What a finished run achieved."""

    out_dir: Path
    attempts: int
    successes: int
    first_success: int | None
    """1-based attempt of the first success; None if none."""
    best_distance_m: float
    children_bred: int
    success_rate: float
    """Share of the attempts that succeeded."""
    spl: float
    """Success weighted by path length over the attempts (:mod:`evofql.metrics`)."""
    shortest_path_m: float
    """ℓ of SPL: the shortest path from the start to the goal region."""


def run_dir_files(out_dir: Path) -> dict[str, Path]:
    out_dir = Path(out_dir)
    return {name: out_dir / name for name in (
        "config.json", "attempts.csv", "evolution.csv", "qtable.json", "checkpoint.json",
    )}


class TrainingRun:
    """A run of ``config`` writing into ``out_dir``; :meth:`run` does the attempts.

    Parameters
    ----------
    config : TrainConfig
    out_dir : Path
    resume : bool
        Continue from ``out_dir/checkpoint.json``. Without it, a directory that already
        holds a run is refused, so nothing is overwritten by mistake.
    backend : Backend, optional
        A ready backend (e.g. a CoppeliaSim connection); default: ``config.backend`` built
        here. Every attempt resets it to the config's scenario.
    """

    def __init__(self, config: TrainConfig, out_dir: Path, *, resume: bool = False,
                 backend: Backend | None = None):
        self.config = config
        self.out_dir = Path(out_dir)
        self.paths = run_dir_files(self.out_dir)
        checkpoint = self._open(resume)
        seeds = np.random.SeedSequence(config.seed).spawn(2)
        self._controller_rng = np.random.default_rng(seeds[0])
        self._evolution_rng = np.random.default_rng(seeds[1])
        self.perception = FlowPerception(config.perception)
        num_rules = self.perception.num_rules
        if checkpoint is None:
            q = None
            if config.init_qtable is not None:
                q = files.load_qtable(Path(config.init_qtable), num_rules=num_rules,
                                      num_actions=robot.NUM_ACTIONS)
            self.controller = FQLController(num_rules, robot.NUM_ACTIONS, settings=config.fql,
                                            rng=self._controller_rng, q=q)
            self.evolution = EvolutionaryCorrection(config.evolution, self._evolution_rng)
            self.rows: list[dict[str, Any]] = []
            self.next_attempt = 0
        else:
            self._controller_rng.bit_generator.state = checkpoint["rng"]["controller"]
            self._evolution_rng.bit_generator.state = checkpoint["rng"]["evolution"]
            self.controller = FQLController.from_state(checkpoint["controller"],
                                                       rng=self._controller_rng)
            self.evolution = EvolutionaryCorrection.from_state(checkpoint["evolution"],
                                                               rng=self._evolution_rng)
            self.rows = checkpoint["rows"]
            self.next_attempt = int(checkpoint["next_attempt"])
        self._backend = backend
        self._env: NavigationEnv | None = None

    def _open(self, resume: bool) -> dict[str, Any] | None:
        """Check the run directory; return the checkpoint to resume from, if any."""
        config_path, checkpoint_path = self.paths["config.json"], self.paths["checkpoint.json"]
        if not resume:
            if config_path.exists() or checkpoint_path.exists():
                raise FileExistsError(
                    f"{self.out_dir} already holds a training run; continue it with --resume "
                    "or choose another --out")
            files.write_atomic(config_path, self.config.to_json() + "\n")
            return None
        if not checkpoint_path.exists():
            raise files.CheckpointError(f"{checkpoint_path}: nothing to resume (no checkpoint)")
        checkpoint = files.load_checkpoint(checkpoint_path)
        saved, mine = checkpoint["config"], json.loads(self.config.to_json())
        if saved != mine:
            differ = sorted(k for k in set(saved) | set(mine) if saved.get(k) != mine.get(k))
            raise files.CheckpointError(
                f"{checkpoint_path}: the run was started with other settings "
                f"({', '.join(differ)} differ); resume with the same command")
        return checkpoint

    @property
    def env(self) -> NavigationEnv:
        if self._env is None:
            config = self.config
            scenario = training_scenario(config)
            backend = self._backend or make_backend(config.backend, scenario,
                                                    camera_fov_deg=config.camera_fov_deg)
            reward = make_reward(config.reward, **asdict(config.reward_settings()))
            self._env = NavigationEnv(scenario, reward=reward, backend=backend,
                                      drive=config.drive)
        return self._env

    def run(self, on_attempt: Callable[[dict[str, Any]], None] | None = None) -> RunSummary:
        """Do the remaining attempts; call ``on_attempt(row)`` after each one."""
        try:
            while self.next_attempt < self.config.attempts:
                row, trajectory = self._attempt(self.next_attempt)
                self._finish_attempt(row, trajectory)
                if on_attempt is not None:
                    on_attempt(row)
        finally:
            if self._env is not None:
                self._env.close()
        summary = self.summary()
        document = {k: v for k, v in asdict(summary).items() if k != "out_dir"}
        files.write_atomic(self.out_dir / "summary.json", json.dumps(document, indent=1) + "\n")
        return summary

    def summary(self) -> RunSummary:
        successes = [r["attempt"] for r in self.rows if r["outcome"] == "success"]
        shortest = shortest_path_length(training_scenario(self.config))
        return RunSummary(
            out_dir=self.out_dir, attempts=len(self.rows), successes=len(successes),
            first_success=successes[0] if successes else None,
            best_distance_m=min((r["min_target_distance_m"] for r in self.rows),
                                default=math.inf),
            children_bred=len(self.evolution.events),
            success_rate=len(successes) / len(self.rows) if self.rows else 0.0,
            spl=success_weighted_by_path_length(
                [r["outcome"] == "success" for r in self.rows],
                [r["path_length_m"] for r in self.rows], shortest),
            shortest_path_m=shortest,
        )

    def _attempt(self, attempt: int) -> tuple[dict[str, Any], list[dict[str, Any]]]:
        """One attempt from the start pose to a collision, the target or the time limit."""
        env, perception, controller = self.env, self.perception, self.controller
        observation, info = env.reset(seed=self.config.seed)
        perception.reset()
        phi = perception(observation["image"]).strengths
        position = (info["x"], info["y"])
        min_distance = info["target_distance"]
        path_length = reward_sum = 0.0
        trajectory: list[dict[str, Any]] = []
        outcome = "timeout"
        central = list(robot.CENTRAL_SONARS)
        safety_distance = self.config.safety_distance_m
        while True:
            too_close = (safety_distance is not None
                         and observation["sonar"][central].min() < safety_distance)
            top_rule = int(np.argmax(phi)) + 1
            action = SAFETY_ACTION if too_close else controller.act(phi)
            observation, reward, terminated, truncated, info = env.step(action)
            seen = perception(observation["image"])
            if not too_close:
                controller.learn(reward, seen.strengths, terminal=terminated)
            phi = seen.strengths
            reward_sum += reward
            path_length += math.hypot(info["x"] - position[0], info["y"] - position[1])
            position = (info["x"], info["y"])
            min_distance = min(min_distance, info["target_distance"])
            trajectory.append({
                "step": len(trajectory) + 1, "sim_time_s": round(info["sim_time"], 6),
                "x": info["x"], "y": info["y"], "yaw": info["yaw"], "action": action + 1,
                "reward": reward,
                "d_min_central_m": float(observation["sonar"][central].min()),
                "target_distance_m": info["target_distance"],
                "densities": " ".join(f"{d:.4f}" for d in seen.densities),
                "top_rule": top_rule, "safety": int(too_close),
            })
            if terminated or truncated:
                if info["success"]:
                    outcome = "success"
                elif info["collision"]:
                    outcome = "collision"
                break
        evolved = int(bool(self.evolution.events)
                      and self.evolution.events[-1].attempt == attempt)
        q_end = controller.end_attempt()
        q_next, _ = self.evolution.end_attempt(attempt + 1, q_end, min_distance)
        controller.set_q(q_next)
        row = {
            "attempt": attempt + 1, "outcome": outcome, "steps": len(trajectory),
            "sim_time_s": round(info["sim_time"], 6), "path_length_m": path_length,
            "min_target_distance_m": min_distance,
            "final_target_distance_m": info["target_distance"], "reward_sum": reward_sum,
            "evolved": evolved, "safety_steps": sum(step["safety"] for step in trajectory),
        }
        return row, trajectory

    def _finish_attempt(self, row: dict[str, Any], trajectory: list[dict[str, Any]]) -> None:
        """Write the attempt's files, then the checkpoint that makes them count."""
        self.rows.append(row)
        self.next_attempt += 1
        number = row["attempt"]
        files.write_atomic(self.out_dir / "trajectories" / f"attempt-{number:04d}.csv",
                           files.csv_text(STEP_FIELDS, trajectory))
        files.write_atomic(self.paths["attempts.csv"], files.csv_text(ATTEMPT_FIELDS, self.rows))
        files.write_atomic(self.paths["evolution.csv"], files.csv_text(EVOLUTION_FIELDS, [
            {"bred_after_attempt": e.attempt,
             "parent_attempts": " ".join(map(str, e.parent_attempts)),
             "parent_scores_m": " ".join(f"{s:.4f}" for s in e.parent_scores)}
            for e in self.evolution.events
        ]))
        files.save_qtable(self.paths["qtable.json"], self.controller.q)
        files.save_checkpoint(self.paths["checkpoint.json"], {
            "config": json.loads(self.config.to_json()),
            "next_attempt": self.next_attempt,
            "controller": self.controller.state_dict(),
            "evolution": self.evolution.state_dict(),
            "rng": {"controller": self._controller_rng.bit_generator.state,
                    "evolution": self._evolution_rng.bit_generator.state},
            "rows": self.rows,
        })
