"""The Gymnasium environment: a P3-DX that must reach a target without hitting a wall.

Registered as ``evofql/Curve-v0``, ``evofql/SCurve-v0`` and ``evofql/Maze-v0`` (the paper's
three scenarios, Section IV, Fig. 7) when :mod:`evofql` is imported; any scenario file works
through ``NavigationEnv(scenario="my.yaml")`` or ``gymnasium.make("evofql/Curve-v0",
scenario="my.yaml")``. ``evofql/Layouts-v0`` draws a new generated layout of every family
(:mod:`evofql.world.layouts`) at each reset, from the train split; ``gymnasium.make(
"evofql/Layouts-v0", layouts=("maze",), split="validation")`` picks others.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from evofql.environment.rewards import COLLISION_DISTANCE_M, RewardFunction, SensorStep, make_reward
from evofql.sim.backend import Backend, apply_action
from evofql.sim.factory import CoppeliaSimSettings, make_backend
from evofql.world import robot
from evofql.world.layouts import FAMILIES, SPLITS, draw_layout, generate_layout
from evofql.world.robot import DriveSettings, Pose, wrapped_angle
from evofql.world.scenario import Scenario, load_scenario

ENV_IDS = {"evofql/Curve-v0": "curve", "evofql/SCurve-v0": "s-curve", "evofql/Maze-v0": "maze"}
LAYOUTS_ENV_ID = "evofql/Layouts-v0"
"""The env that draws a generated layout of every family at each reset (train split)."""


class NavigationEnv(gym.Env):
    """Vision-based navigation of a Pioneer P3-DX (the paper's task, Sections III–IV).

    **Actions**: ``Discrete(4)``, Table I's a1 forward, a2 left arc, a3 right arc, a4 back
    then turn right in place (one macro action); each lasts one control period
    (``drive.control_period_s``, 0.1 s by default; wheel speeds in
    :class:`evofql.world.robot.DriveSettings`).

    **Observation**: a dict with ``"image"``, uint8 of shape (256, 256, 3), the RGB frame of
    the forward camera (60° field of view), row 0 at the top; and ``"sonar"``, float32 of
    shape (16,), the sonar ranges in metres in [0, 1], or 999 where a sonar detects
    nothing.

    **Reward**: any :class:`evofql.environment.rewards.RewardFunction` of one step; by default R1 of
    Table II as written (``"r1"``); ``"r0"`` or a callable may be given.

    **Start**: the scenario's start pose, at rest; with the scenario's ``start.jitter``, a
    pose drawn from :attr:`np_random` around it
    (:meth:`~evofql.world.scenario.Scenario.start_pose`),
    so ``reset(seed=...)`` decides the start. Without jitter the start is deterministic.

    **Layouts**: with ``layouts`` (generated layout families, :mod:`evofql.world.layouts`),
    every reset first draws the episode's layout from :attr:`np_random`
    (:func:`~evofql.world.layouts.draw_layout`: a family of ``layouts``, a seed of the
    ``split``), then its start, so ``reset(seed=...)`` decides both. ``reset(options=
    {"scenario": S})`` (a :class:`~evofql.world.scenario.Scenario`, a shipped name or a file)
    puts this and the following episodes in S instead, until the next draw. The layout of the
    episode in progress is :attr:`scenario`.

    **Episode end**: *terminated* on a collision (a central sonar, indices 2–5, reads
    ≤ ``collision_distance_m``, or the body touches a wall) or on success (the scenario's
    rule: inside the target disc, or within a fraction of the initial distance); *truncated*
    when the scenario's time limit of simulated time is reached.

    **Info**: ``x``, ``y``, ``yaw`` (m, m, rad), ``target_distance`` (m),
    ``target_bearing`` (rad: the target's direction from the robot's heading, > 0 to the
    left, in [−π, π)), ``collision``, ``success``, ``sim_time`` (s). The pose is the robot's
    odometry, noise-free: the simulator's pose, which a PointNav agent's "GPS+compass" gives
    too; with the target's distance and bearing it is what the goal-seeking baselines
    (:mod:`evofql.baselines.bug2`) and R1's progress term know of the target.

    Parameters
    ----------
    scenario : str, Path or Scenario
        A built-in scenario name (``curve``, ``s-curve``, ``maze``), a scenario file, or a
        loaded :class:`~evofql.world.scenario.Scenario`.
    reward : str or RewardFunction
        ``"r1"``, ``"r0"``, or a callable taking a :class:`~evofql.environment.rewards.SensorStep`.
    backend : str or Backend
        ``"mujoco"`` (default), ``"coppeliasim"``, or a ready backend object.
    drive : DriveSettings
        How the four actions drive the wheels.
    collision_distance_m : float
        d_l of Table II.
    render_mode : None or "rgb_array"
        ``"rgb_array"`` makes :meth:`render` return the camera frame.
    host, port : str, int
        Address of CoppeliaSim's ZMQ remote API, for ``backend="coppeliasim"``.
    coppeliasim_timeout_s : float
        Give up, with an error naming ``host:port``, on a CoppeliaSim that does not answer
        within this time (``backend="coppeliasim"``).
    use_open_scene : bool
        ``backend="coppeliasim"``: use the walls, target and robot of the scene already open
        instead of building ``scenario`` in an empty scene.
    camera_fov_deg : float
        The camera's field of view (60° in the paper; Section V proposes a wider one).
    layouts : sequence of str, optional
        Layout families to draw every episode's layout from; ``scenario`` is then only the
        world the backend is built in before the first reset (default: the split's first
        layout of the first family).
    split : str
        The split of the layouts' seeds (``train``, ``validation`` or ``test``,
        :data:`~evofql.world.layouts.SPLITS`).
    time_limit_s : float, optional
        Replaces the time limit of every layout drawn (and of ``scenario``); None: their own.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: str | Scenario | None = None,
        *,
        reward: str | RewardFunction = "r1",
        backend: str | Backend = "mujoco",
        drive: DriveSettings | None = None,
        collision_distance_m: float = COLLISION_DISTANCE_M,
        render_mode: str | None = None,
        host: str = "localhost",
        port: int = 23000,
        coppeliasim_timeout_s: float = 5.0,
        use_open_scene: bool = False,
        camera_fov_deg: float = robot.CAMERA_FOV_DEG,
        layouts: Sequence[str] = (),
        split: str = "train",
        time_limit_s: float | None = None,
    ):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.layouts = tuple(layouts)
        self.split = split
        self.time_limit_s = time_limit_s
        if self.layouts:
            check_layouts(self.layouts, split)
            if scenario is None:
                scenario = generate_layout(self.layouts[0], SPLITS[split].start)
        self.scenario = self._with_limit(_scenario(scenario if scenario is not None
                                                   else "curve"))
        self.reward_fn = make_reward(reward) if isinstance(reward, str) else reward
        self.backend = (
            make_backend(backend, self.scenario, coppeliasim=CoppeliaSimSettings(
                host=host, port=port, timeout_s=coppeliasim_timeout_s,
                scene="open" if use_open_scene else "build"), camera_fov_deg=camera_fov_deg)
            if isinstance(backend, str) else backend
        )
        self.drive = drive or DriveSettings()
        self.collision_distance_m = collision_distance_m
        self.render_mode = render_mode
        height, width = robot.CAMERA_RESOLUTION
        self.action_space = spaces.Discrete(robot.NUM_ACTIONS)
        self.observation_space = spaces.Dict({
            "image": spaces.Box(0, 255, (height, width, 3), np.uint8),
            "sonar": spaces.Box(0.0, robot.NO_DETECTION, (robot.NUM_SONARS,), np.float32),
        })
        self._frame: np.ndarray | None = None
        self._sonar = np.full(robot.NUM_SONARS, robot.NO_DETECTION)
        self._initial_distance = 0.0
        self._target_distance = 0.0
        self._closest_distance = 0.0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if options and "scenario" in options:
            self.scenario = self._with_limit(_scenario(options["scenario"]))
        elif self.layouts:
            self.scenario = self._with_limit(draw_layout(self.layouts, self.split,
                                                         self.np_random))
        jitter = self.scenario.jitter
        start = (self.scenario.start_pose(self.np_random)
                 if jitter.xy_m > 0 or jitter.yaw_deg > 0 else None)
        self.backend.reset(self.scenario, start=start)
        self._initial_distance = self._distance()
        self._target_distance = self._initial_distance
        self._closest_distance = self._initial_distance
        return self._observe(), self._info(collision=False, success=False)

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be in {self.action_space}, got {action!r}")
        sonar_prev, distance_prev = self._sonar, self._target_distance
        closest_prev = self._closest_distance
        apply_action(self.backend, int(action), self.drive)
        observation = self._observe()
        self._target_distance = self._distance()
        self._closest_distance = min(closest_prev, self._target_distance)
        central = self._sonar[list(robot.CENTRAL_SONARS)]
        collision = bool(central.min() <= self.collision_distance_m or self.backend.body_contact())
        success = not collision and self.scenario.is_success(
            self._target_distance, self._initial_distance
        )
        reward = float(self.reward_fn(SensorStep(
            sonar_prev=sonar_prev, sonar=self._sonar, target_distance_prev=distance_prev,
            target_distance=self._target_distance, collision=collision, success=success,
            collision_distance_m=self.collision_distance_m, closest_distance_prev=closest_prev,
        )))
        truncated = not (collision or success) and (
            self.backend.sim_time() >= self.scenario.time_limit_s - 1e-9
        )
        return observation, reward, collision or success, truncated, self._info(collision, success)

    def render(self):
        if self.render_mode == "rgb_array":
            return self._frame
        return None

    def close(self):
        self.backend.close()

    def _with_limit(self, scenario: Scenario) -> Scenario:
        if self.time_limit_s is None:
            return scenario
        return dataclasses.replace(scenario, time_limit_s=self.time_limit_s)

    def _distance(self) -> float:
        return self.backend.pose().distance_to(self.scenario.target.position)

    def _observe(self) -> dict[str, np.ndarray]:
        self._frame = self.backend.camera_frame()
        self._sonar = self.backend.sonar_ranges()
        return {"image": self._frame, "sonar": self._sonar.astype(np.float32)}

    def _info(self, collision: bool, success: bool) -> dict[str, Any]:
        pose = self.backend.pose()
        return {
            "x": pose.x, "y": pose.y, "yaw": pose.yaw,
            "target_distance": self._target_distance,
            "target_bearing": _bearing(pose, self.scenario.target.position),
            "collision": collision, "success": success,
            "sim_time": self.backend.sim_time(),
        }


def check_layouts(layouts: Sequence[str], split: str) -> None:
    """A ``ValueError`` (one line) unless ``layouts`` are families of
    :data:`~evofql.world.layouts.FAMILIES`, at least one, and ``split`` a split."""
    if not layouts:
        raise ValueError(f"layouts: name at least one family ({', '.join(FAMILIES)})")
    unknown = [family for family in layouts if family not in FAMILIES]
    if unknown:
        raise ValueError(f"layouts: unknown family {unknown[0]!r}; choose from "
                         f"{', '.join(FAMILIES)}")
    if split not in SPLITS:
        raise ValueError(f"split: must be one of {', '.join(SPLITS)}, got {split!r}")


def _scenario(scenario: str | Path | Scenario) -> Scenario:
    return scenario if isinstance(scenario, Scenario) else load_scenario(scenario)


def _bearing(pose: Pose, point: tuple[float, float]) -> float:
    """The direction of ``point`` from ``pose``'s heading, rad in [−π, π), > 0 to the left."""
    return wrapped_angle(math.atan2(point[1] - pose.y, point[0] - pose.x) - pose.yaw)


def register_envs() -> None:
    """Register the three scenarios and :data:`LAYOUTS_ENV_ID` with Gymnasium (idempotent)."""
    entry_point = "evofql.environment.navigation_env:NavigationEnv"
    for env_id, scenario in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point=entry_point, kwargs={"scenario": scenario})
    if LAYOUTS_ENV_ID not in gym.registry:
        gym.register(LAYOUTS_ENV_ID, entry_point=entry_point,
                     kwargs={"layouts": FAMILIES, "split": "train"})
