"""One step's optical flow, estimated and true, side by side: what ``evofql view-flow`` draws.

A :class:`FlowSnapshot` is the flow the perception (Section III.A, eq. (1)) found between
the frames of steps K − 1 and K of a rollout, the region densities of eq. (3) it gave, and,
in MuJoCo, the exact image motion between those frames
(:mod:`evofql.perception.groundtruth`: depth buffer and segmentation at K − 1, camera poses
at K − 1 and K) with the same densities taken over it and the per-step scores of
:mod:`evofql.perception.accuracy`. Both are at the pixels of the frame of step K − 1.

The snapshot is taken by a :class:`~evofql.environment.rollout.Callback`, so any rollout can give
one: a scripted drive (:func:`scripted_snapshot`) or a recorded attempt of a training run, replayed
and checked step by step against its trajectory (:func:`run_step_snapshot`).

Densities of the truth: eq. (3) over the true flow of the valid textured pixels (zero
elsewhere: the untextured floor shows no flow), or, for ``densities="translational"``, over
that flow minus the rotational flow of the robot's true yaw change (the pose difference),
exactly as the "truth" row of ``evofql bench perception``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evofql.baselines.scripted import ScriptedAgent
from evofql.environment.perceiving import AgentPerception
from evofql.environment.rollout import Callback, Step, rollout
from evofql.environment.settings import EnvSettings, make_env
from evofql.evaluation.replay import AttemptReplay
from evofql.perception.accuracy import MIN_MEAN_U_PX, StepScores, score_step
from evofql.perception.egomotion import RotationalFlow
from evofql.perception.groundtruth import CameraPose, GroundTruth, ground_truth
from evofql.perception.pipeline import PerceptionOutput, PerceptionSettings
from evofql.perception.regions import region_densities
from evofql.training.run_dir import RunDir
from evofql.world import robot
from evofql.world.robot import DriveSettings, wrapped_angle

TRUTH_BACKEND = "mujoco"
"""The one backend that renders depth and segmentation, so the one with a ground truth."""


@dataclass(frozen=True)
class FlowSnapshot:
    """The flow of one step, estimated and (in MuJoCo) true."""

    step: int
    """1-based step K of the attempt: the flow leads from the frame of K − 1 to that of K."""
    action: int
    """The action (0 = a1 … 3 = a4) taken between the two frames."""
    frame: np.ndarray
    """The camera frame of step K − 1 (the pixels both flows are at), uint8, (H, W, 3)."""
    settings: PerceptionSettings
    """The perception that found ``seen``."""
    seen: PerceptionOutput
    """What the perception found at step K (flow, densities of ``settings.densities``)."""
    truth: GroundTruth | None
    """The true motion; None where the backend cannot render it."""
    truth_densities: np.ndarray | None
    """eq. (3) over the truth, of the kind ``settings.densities`` names (module docstring)."""
    scores: StepScores | None
    """The estimate scored against the truth (:func:`~evofql.perception.accuracy.score_step`)."""
    no_truth_reason: str = ""
    """Why there is no truth, when there is none."""

    @property
    def sign_agreement(self) -> tuple[int, int]:
        """(agreeing, counted): regions whose mean u has the truth's sign, out of those whose
        true mean |u| is at least :data:`~evofql.perception.accuracy.MIN_MEAN_U_PX`."""
        if self.scores is None:
            return 0, 0
        mean_u, true_u = self.scores.mean_u, self.scores.true_mean_u
        counted = np.isfinite(mean_u) & np.isfinite(true_u) & (np.abs(true_u) >= MIN_MEAN_U_PX)
        return int((np.sign(mean_u) == np.sign(true_u))[counted].sum()), int(counted.sum())


def true_densities(truth: GroundTruth, yaw_change_rad: float, settings: PerceptionSettings,
                   *, fov_deg: float) -> np.ndarray:
    """The region densities of the truth (module docstring), of ``settings.densities``.

    Parameters
    ----------
    truth : GroundTruth
    yaw_change_rad : float
        The robot's true yaw change over the step (counter-clockwise).
    settings : PerceptionSettings
        ``densities`` and ``num_regions`` apply.
    fov_deg : float
        The camera's field of view.

    Returns
    -------
    ndarray, float64, shape (n,)
    """
    flow = np.where(truth.valid, truth.flow, 0.0)
    if settings.densities == "translational":
        rotation = RotationalFlow(truth.valid.shape, fov_deg=fov_deg)(yaw_change_rad)
        flow = flow - np.where(truth.valid, rotation, 0.0)
    return region_densities(flow, settings.num_regions)


class FlowSnapshotTaker(Callback):
    """Perceives a rollout with ``settings`` and takes the snapshot of step ``step``; stops
    the rollout there.

    Parameters
    ----------
    step : int
        1-based step K to take.
    settings : PerceptionSettings
        The perception to look with (not necessarily the policy's own).
    backend : object, optional
        The env's MuJoCo backend, for the truth; None: no truth (``no_truth_reason``).
    no_truth_reason : str
        Why ``backend`` is None.
    drive : DriveSettings, optional
    camera_fov_deg : float

    Attributes
    ----------
    snapshot : FlowSnapshot or None
        Set once step K was reached.
    num_steps : int
        Steps seen so far.
    """

    def __init__(self, step: int, settings: PerceptionSettings, *, backend: Any = None,
                 no_truth_reason: str = "", drive: DriveSettings | None = None,
                 camera_fov_deg: float = robot.CAMERA_FOV_DEG):
        if step < 1:
            raise ValueError(f"--step must be >= 1, got {step}")
        self.step, self.settings = step, settings
        self.backend, self.no_truth_reason = backend, no_truth_reason
        self.camera_fov_deg = camera_fov_deg
        self.perception = AgentPerception(settings, drive=drive, camera_fov_deg=camera_fov_deg)
        self.snapshot: FlowSnapshot | None = None
        self.num_steps = 0
        self._frame: np.ndarray | None = None
        self._yaw = 0.0
        self._before: tuple[np.ndarray, np.ndarray, CameraPose] | None = None

    def on_attempt_start(self, attempt, observation, info) -> None:
        self.perception.start(observation, info)
        self._remember(0, observation, info)

    def on_step(self, step: Step) -> bool:
        transition = step.transition
        seen = self.perception.update(transition)
        self.num_steps = step.index
        if step.index < self.step:
            self._remember(step.index, transition.observation, transition.info)
            return True
        yaw_change = wrapped_angle(transition.info["yaw"] - self._yaw)
        truth = densities = scores = None
        if self.backend is not None:
            depth, segmentation, pose = self._before
            truth = ground_truth(depth, segmentation, pose, CameraPose(*self.backend.camera_pose()),
                                 textured_ids=self.backend.textured_geom_ids(),
                                 fov_deg=self.camera_fov_deg,
                                 depth_after=self.backend.camera_depth())
            densities = true_densities(truth, yaw_change, self.settings,
                                       fov_deg=self.camera_fov_deg)
            scores = score_step(seen.flow, seen.rotational_flow, truth, self.settings.num_regions)
        self.snapshot = FlowSnapshot(
            step=step.index, action=transition.action, frame=self._frame,
            settings=self.settings, seen=seen, truth=truth, truth_densities=densities,
            scores=scores, no_truth_reason="" if truth is not None else self.no_truth_reason)
        return False

    def _remember(self, index: int, observation, info) -> None:
        """Keep what step ``index`` leaves for step ``index + 1``: the frame, the yaw and, if
        the next is the step to take, the depth, segmentation and camera pose."""
        self._frame, self._yaw = observation["image"], info["yaw"]
        if index + 1 == self.step and self.backend is not None:
            self._before = (self.backend.camera_depth(), self.backend.camera_segmentation(),
                            CameraPose(*self.backend.camera_pose()))


def perception_settings(base: PerceptionSettings, *, flow_method: str | None = None,
                        densities: str | None = None) -> PerceptionSettings:
    """``base`` with the flow method and density kind replaced where given."""
    changes = {k: v for k, v in (("flow_method", flow_method), ("densities", densities))
               if v is not None}
    return dataclasses.replace(base, **changes)


def _no_truth_reason(backend_name: str) -> str:
    return (f"no ground truth with --backend {backend_name}: it needs MuJoCo's depth and "
            "segmentation rendering; the estimate alone is drawn")


def scripted_snapshot(env, actions: Sequence[int], step: int, settings: PerceptionSettings,
                      *, backend_name: str = TRUTH_BACKEND,
                      camera_fov_deg: float = robot.CAMERA_FOV_DEG) -> FlowSnapshot:
    """The snapshot of step ``step`` of a drive that plays ``actions`` from the start.

    Parameters
    ----------
    env : NavigationEnv
        Its backend is read for the truth when ``backend_name`` is "mujoco".
    actions : sequence of int
        0 = a1 … 3 = a4; the last is repeated if ``step`` is beyond them.
    step : int
        1-based step K.
    settings : PerceptionSettings
    backend_name : str
        Which backend ``env`` runs.
    camera_fov_deg : float
        The field of view ``env``'s camera was built with.

    Raises
    ------
    ValueError
        If the drive ends (a collision, the target, the time limit) before step K.
    """
    truth = backend_name == TRUTH_BACKEND
    taker = FlowSnapshotTaker(step, settings, backend=env.backend if truth else None,
                              no_truth_reason="" if truth else _no_truth_reason(backend_name),
                              drive=env.drive, camera_fov_deg=camera_fov_deg)
    rollout(env, ScriptedAgent(actions), num_attempts=1, callbacks=[taker])
    if taker.snapshot is None:
        raise ValueError(f"the drive in {env.scenario.name} ended after {taker.num_steps} "
                         f"steps, before --step {step}")
    return taker.snapshot


def run_step_snapshot(run_path: Path, attempt: int, step: int, *,
                      flow_method: str | None = None,
                      densities: str | None = None) -> FlowSnapshot:
    """The snapshot of step ``step`` of a recorded attempt of a training run.

    The attempt is replayed (:class:`~evofql.evaluation.replay.AttemptReplay`: the agent's recorded
    start state, each step checked against ``trajectories/attempt-NNNN.csv``) up to step K;
    the policy perceives as the run did, and the snapshot is taken with the run's perception
    settings, or with ``flow_method`` / ``densities`` in their place.

    Raises
    ------
    ValueError
        No such attempt, or no step K in it.
    ReplayMismatch
        The replay differs from the recording before step K.
    """

    run_dir = RunDir(run_path)
    trajectory = run_dir.trajectory_file(attempt)
    if attempt >= 1 and trajectory.exists():
        num_steps = len(run_dir.read_trajectory(attempt))
        if not 1 <= step <= num_steps:
            raise ValueError(f"{trajectory}: no step {step}; attempt {attempt} has steps "
                             f"1-{num_steps}")
    replay = AttemptReplay(run_path, attempt)
    config = replay.config
    settings = perception_settings(config.perception, flow_method=flow_method,
                                   densities=densities)
    env = make_env(EnvSettings.of(config))
    truth = config.backend == TRUTH_BACKEND
    taker = FlowSnapshotTaker(step, settings, backend=env.backend if truth else None,
                              no_truth_reason="" if truth else _no_truth_reason(config.backend),
                              drive=config.drive, camera_fov_deg=config.camera_fov_deg)
    try:
        replay.run_in(env, [taker])
    finally:
        env.close()
    assert taker.snapshot is not None, "the trajectory check stops a replay that ends early"
    return taker.snapshot

