"""The one control loop: a policy drives the robot in the environment, attempt after attempt.

One control step of Fig. 2 is ``action = policy.act(observation, info)``, then the
environment step (one control period of the action, the new frame and sonars, the reward of
Table II), then ``policy.observe(transition)`` (the FQL agent perceives the new frame and
learns from the reward, eqs. (4)–(6)). An attempt (episode) runs from the start pose until a
collision, the target or the time limit. Everything that watches or steers a run from outside
(trajectory recording, the evolutionary correction, checkpointing, a progress bar, early
stopping, timing) is a :class:`Callback`, in the manner of Stable-Baselines3's callbacks.
``evofql train``, ``evaluate``, ``bench step``, ``view-flow`` and the report's figures all
run through :func:`rollout`.

Attempts are numbered from 1 everywhere (files, callbacks, the evolution's events).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import gymnasium as gym
import numpy as np

from evofql.world import robot

OUTCOMES = ("success", "collision", "timeout")
"""How an attempt ends: the scenario's success rule, a collision, or the time limit."""


@dataclass(frozen=True)
class Transition:
    """What one environment step gave the policy."""

    action: int
    """The action taken (0 = a1 … 3 = a4)."""
    reward: float
    observation: dict[str, np.ndarray]
    """The observation reached: ``"image"`` and ``"sonar"``
    (:class:`~evofql.environment.navigation_env.NavigationEnv`)."""
    info: dict[str, Any]
    """The env's info after the step (pose, target distance, collision, success, time)."""
    terminated: bool
    truncated: bool


class Policy(Protocol):
    """Anything that can drive the robot: the FQL agent, a scripted baseline, a PPO model.

    The rollout calls :meth:`reset` at the start of each attempt, then alternately
    :meth:`act` and :meth:`observe` for every step.
    """

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        """Start an attempt from its first observation."""

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        """The action (0 = a1 … 3 = a4) to take in the current observation."""

    def observe(self, transition: Transition) -> None:
        """Take in the step's outcome; a learning policy learns from its reward here."""

    def step_details(self) -> dict[str, Any]:
        """Extra columns for the trajectory of the step just observed ({} if none)."""


@dataclass(frozen=True)
class Step:
    """One control step, as the callbacks see it."""

    attempt: int
    """1-based attempt number."""
    index: int
    """1-based step number within the attempt."""
    transition: Transition
    details: dict[str, Any]
    """The policy's :meth:`Policy.step_details`."""

    def record(self) -> dict[str, Any]:
        """The step as a row of a trajectory file (:data:`evofql.training.run_dir.STEP_FIELDS`)."""
        t = self.transition
        info = t.info
        central = t.observation["sonar"][list(robot.CENTRAL_SONARS)]
        densities = self.details.get("densities")
        return {
            "step": self.index, "sim_time_s": round(info["sim_time"], 6),
            "x": info["x"], "y": info["y"], "yaw": info["yaw"], "action": t.action + 1,
            "reward": t.reward, "d_min_central_m": float(central.min()),
            "target_distance_m": info["target_distance"],
            "densities": "" if densities is None else " ".join(f"{d:.4f}" for d in densities),
            "top_rule": self.details.get("top_rule", ""),
            "safety": int(self.details.get("safety", 0)),
        }


@dataclass(frozen=True)
class AttemptResult:
    """How one attempt went."""

    attempt: int
    """1-based attempt number."""
    outcome: str
    """One of :data:`OUTCOMES`."""
    num_steps: int
    sim_time_s: float
    path_length_m: float
    """Length of the path driven (sum of the steps' straight-line displacements)."""
    min_target_distance_m: float
    """Closest approach to the target: the score of the evolutionary correction."""
    final_target_distance_m: float
    reward_sum: float
    initial_target_distance_m: float

    @property
    def success(self) -> bool:
        return self.outcome == "success"


class Callback:
    """Hooks into :func:`rollout`; override what you need. Returning ``False`` from
    :meth:`on_step` stops the rollout at once (the attempt in progress gets no result);
    returning ``False`` from :meth:`on_attempt_end` stops it after that attempt."""

    def on_attempt_start(self, attempt: int, observation: dict[str, np.ndarray],
                         info: dict[str, Any]) -> None:
        """An attempt begins (after the env's reset and the policy's)."""

    def on_step(self, step: Step) -> bool | None:
        """A step was taken and observed by the policy."""

    def on_attempt_end(self, result: AttemptResult) -> bool | None:
        """An attempt ended."""


def attempt_seed(seed: int, attempt: int) -> int:
    """The seed of the env's reset for ``attempt`` of a rollout seeded with ``seed``.

    Each attempt's reset is seeded on its own (from the root seed and the attempt number),
    so that a start-pose jitter differs between attempts and a resumed run draws the same
    starts as one that never stopped.
    """
    return int(np.random.SeedSequence([seed, attempt]).generate_state(1)[0])


class _AttemptTracker:
    """Accumulates an attempt's outcome, path length, closest approach and reward sum."""

    def __init__(self, attempt: int, info: dict[str, Any]):
        self.attempt = attempt
        self.position = (info["x"], info["y"])
        self.initial_distance = self.min_distance = info["target_distance"]
        self.path_length = self.reward_sum = 0.0
        self.num_steps = 0

    def add(self, transition: Transition) -> None:
        info = transition.info
        self.num_steps += 1
        self.reward_sum += transition.reward
        self.path_length += math.hypot(info["x"] - self.position[0],
                                       info["y"] - self.position[1])
        self.position = (info["x"], info["y"])
        self.min_distance = min(self.min_distance, info["target_distance"])

    def result(self, last: Transition) -> AttemptResult:
        info = last.info
        outcome = ("success" if info["success"] else
                   "collision" if info["collision"] else "timeout")
        return AttemptResult(
            attempt=self.attempt, outcome=outcome, num_steps=self.num_steps,
            sim_time_s=round(info["sim_time"], 6), path_length_m=self.path_length,
            min_target_distance_m=self.min_distance,
            final_target_distance_m=info["target_distance"], reward_sum=self.reward_sum,
            initial_target_distance_m=self.initial_distance,
        )


def rollout(env: gym.Env, policy: Policy, *, num_attempts: int, first_attempt: int = 1,
            seed: int = 0, callbacks: Sequence[Callback] = ()) -> list[AttemptResult]:
    """Run ``num_attempts`` attempts of ``policy`` in ``env``.

    Parameters
    ----------
    env : gymnasium.Env
        A :class:`~evofql.environment.navigation_env.NavigationEnv` (or a wrapper of one whose info
        has its keys).
    policy : Policy
    num_attempts : int
        Attempts to run (fewer if a callback stops the rollout).
    first_attempt : int
        Number of the first one (a resumed run continues its numbering).
    seed : int
        Root seed of the env's resets (:func:`attempt_seed`).
    callbacks : sequence of Callback
        Called in this order at each hook.

    Returns
    -------
    list of AttemptResult
        One per finished attempt.
    """
    results: list[AttemptResult] = []
    for attempt in range(first_attempt, first_attempt + num_attempts):
        observation, info = env.reset(seed=attempt_seed(seed, attempt))
        policy.reset(observation, info)
        for callback in callbacks:
            callback.on_attempt_start(attempt, observation, info)
        tracker = _AttemptTracker(attempt, info)
        while True:
            action = policy.act(observation, info)
            observation, reward, terminated, truncated, info = env.step(action)
            transition = Transition(int(action), float(reward), observation, info,
                                    bool(terminated), bool(truncated))
            policy.observe(transition)
            tracker.add(transition)
            step = Step(attempt, tracker.num_steps, transition, policy.step_details())
            if [c.on_step(step) for c in callbacks].count(False):
                return results
            if terminated or truncated:
                break
        result = tracker.result(transition)
        results.append(result)
        if [c.on_attempt_end(result) for c in callbacks].count(False):
            break
    return results
