"""The paper's navigator as a policy: flow perception and the fuzzy Q-learning controller.

Each step (Fig. 2): the camera frame → optical flow → region densities (eq. 3) → rule
strengths φ (Table I) → each rule's ε-greedy action and their φ-weighted vote → the action;
after the environment step, the new frame is perceived and the TD update of eqs. (4)–(6)
uses the reward and the new φ. With Section V's sonar safety routine, a central sonar below
``safety_distance_m`` makes the agent run the escape action a4 instead, and that step is
neither chosen nor learned by the controller; with ``safety_ring_m`` the routine watches the
side and rear sonars too (:mod:`evofql.learners.fql.safety`). With ``controller_actions`` 3
the controller chooses among a1–a3 only, and a4 is the routine's alone.

In ``greedy`` mode (evaluation) every rule takes its best action (ε = 0, ties broken at
random) and nothing is learned. :class:`OnlineGreedyAgent` evaluates a table as the method
uses it in training, without exploration: ε = 0 with eq. (6)'s updates on within each
episode, the trained table restored at each episode's start.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from evofql.control.fuzzy_q import FQLController, FQLSettings, select_action
from evofql.environment.perceiving import AgentPerception
from evofql.environment.rollout import Transition
from evofql.learners.fql.config import TrainConfig
from evofql.learners.fql.safety import safety_action
from evofql.perception.pipeline import PerceptionOutput, PerceptionSettings
from evofql.world import robot
from evofql.world.robot import DriveSettings


class FQLAgent:
    """Perception plus FQL controller behind :class:`evofql.environment.rollout.Policy`.

    Parameters
    ----------
    perception : PerceptionSettings
    fql : FQLSettings
    rng : numpy.random.Generator
        Exploration and tie-break draws; checkpoint its ``bit_generator.state`` beside
        :meth:`state_dict` to resume bit for bit.
    q : ndarray, shape (num_rules, num_actions), optional
        Starting table; default all ``fql.initial_q``.
    safety_distance_m : float or None
        Section V's hybrid extension (None: off, as in the paper).
    safety_ring_m : float or None
        The routine's side and rear sonars' distance (:mod:`evofql.learners.fql.safety`);
        None: the central sonars only.
    greedy : bool
        ε = 0 and no learning (evaluation of a frozen table).
    drive : DriveSettings, optional
        How the actions drive the wheels (the commanded ego-motion).
    camera_fov_deg : float
        The camera's field of view.
    controller_actions : int
        The first this many of Table I's actions are the controller's (its table's
        columns); 3: a4 is the safety routine's alone
        (:attr:`~evofql.learners.fql.config.TrainConfig.controller_actions`).
    """

    def __init__(self, *, perception: PerceptionSettings | None = None,
                 fql: FQLSettings | None = None, rng: np.random.Generator,
                 q: np.ndarray | None = None, safety_distance_m: float | None = None,
                 greedy: bool = False, drive: DriveSettings | None = None,
                 camera_fov_deg: float = robot.CAMERA_FOV_DEG,
                 safety_ring_m: float | None = None,
                 controller_actions: int = robot.NUM_ACTIONS):
        self.perception = AgentPerception(perception, drive=drive,
                                          camera_fov_deg=camera_fov_deg)
        self.controller = FQLController(self.perception.num_rules, controller_actions,
                                        settings=fql or FQLSettings(), rng=rng, q=q)
        self.safety_distance_m = safety_distance_m
        self.safety_ring_m = safety_ring_m
        self.greedy = greedy
        self._details: dict[str, Any] = {}

    @property
    def seen(self) -> PerceptionOutput | None:
        """The perception of the latest observation."""
        return self.perception.seen

    @property
    def q(self) -> np.ndarray:
        """A copy of the live Q-table."""
        return self.controller.q

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self.controller.end_attempt()
        self.perception.start(observation, info)

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        phi = self.perception.strengths
        reflex = safety_action(observation["sonar"], self.safety_distance_m,
                               self.safety_ring_m)
        self._details = {"top_rule": int(np.argmax(phi)) + 1, "safety": int(reflex is not None)}
        if reflex is not None:
            return reflex
        if self.greedy:
            action, _ = select_action(self.controller.q, phi, exploration=0.0,
                                      rng=self.controller.rng)
            return int(action)
        return self.controller.act(phi)

    def observe(self, transition: Transition) -> None:
        self.perception.update(transition)
        if self.controller.awaiting_reward:
            self.controller.learn(transition.reward, self.perception.strengths,
                                  terminal=transition.terminated)

    def step_details(self) -> dict[str, Any]:
        return {**self._details, "densities": self.seen.densities}


def agent_settings(config: TrainConfig) -> dict[str, Any]:
    """The keyword arguments of :class:`FQLAgent` that a run's ``config`` sets: its
    perception, controller, safety routine, drive, camera and actions."""
    return dict(perception=config.perception, fql=config.fql,
                safety_distance_m=config.safety_distance_m, safety_ring_m=config.safety_ring_m,
                drive=config.drive, camera_fov_deg=config.camera_fov_deg,
                controller_actions=config.controller_actions)


class OnlineGreedyAgent(FQLAgent):
    """A trained table driven as training drives it, less the exploration.

    ε = 0 (every rule takes its best action), but the TD updates of eqs. (4)–(6) go on
    within each episode, as in a training attempt: the method's controller changes its table
    as it drives (a wall's rewards lower the value of the action that leads into it). At the
    start of every episode the table is restored to the trained one, so that the episodes
    stay independent and the evaluation measures the trained table, not further training.

    Parameters
    ----------
    q : ndarray, shape (num_rules, num_actions)
        The trained table.
    fql : FQLSettings
        The run's (its learning rate and discount); the exploration is set to 0.
    **kwargs
        The rest of :class:`FQLAgent`'s (perception, rng, safety distance, drive, camera).
    """

    def __init__(self, *, q: np.ndarray, fql: FQLSettings, **kwargs: Any):
        super().__init__(q=q, fql=dataclasses.replace(fql, exploration=0.0), greedy=False,
                         **kwargs)
        self._trained = np.array(q, dtype=float, copy=True)

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        super().reset(observation, info)
        self.controller.set_q(self._trained)  # set_q keeps a copy
