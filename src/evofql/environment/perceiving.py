"""The perception as a policy sees it: each new frame with the motion that led to it.

:class:`AgentPerception` feeds :class:`~evofql.perception.pipeline.FlowPerception` the
action of the last control period and the yaw change the env reports over it (the
"encoders" of ``ego_motion="measured"``), so that the ego-motion-compensated flow
(``flow_method="ego"``) knows the robot's own turn. Every policy that looks at the flow
(the FQL agent, the scripted drives, the flow-based baselines) perceives through it.

With ``bearing_sets`` (:class:`~evofql.perception.pipeline.PerceptionSettings`), the
controller's state also holds where the target is: its bearing from the robot's odometry
(the env's ``target_bearing``, the knowledge R1's progress term uses) in fuzzy sets, and
:attr:`AgentPerception.strengths` are the flow rules' strengths times the bearing's
memberships, rule by set (the order of ``PerceptionSettings.rule_labels``). With
``stall_window_s``, each of those is split again by the seek / follow mode of a
:class:`~evofql.perception.stall.StallMemory` over the env's ``target_distance``. With
``sonar_sets``, each flow rule is first split by the near / far patterns of the front
sonars' groups (:mod:`evofql.perception.sonar_sets`), from the observation's ``"sonar"``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evofql.environment.rollout import Transition
from evofql.perception.fuzzy import bearing_memberships
from evofql.perception.pipeline import FlowPerception, PerceptionOutput, PerceptionSettings
from evofql.perception.sonar_sets import pattern_strengths
from evofql.perception.stall import StallMemory
from evofql.world import robot
from evofql.world.robot import DriveSettings, wrapped_angle


class AgentPerception:
    """Perceives the observations of a rollout; :attr:`seen` is the latest perception.

    Parameters
    ----------
    settings : PerceptionSettings, optional
    drive : DriveSettings, optional
        How the actions drive the wheels (for the commanded yaw change).
    camera_fov_deg : float
        The camera's field of view (for the rotational flow).
    """

    def __init__(self, settings: PerceptionSettings | None = None, *,
                 drive: DriveSettings | None = None,
                 camera_fov_deg: float = robot.CAMERA_FOV_DEG):
        self.flow = FlowPerception(settings, drive=drive, camera_fov_deg=camera_fov_deg)
        window_s = self.flow.settings.stall_window_s
        period_s = (drive or DriveSettings()).control_period_s
        self.stall = (StallMemory(max(1, round(window_s / period_s)),
                                  self.flow.settings.stall_margin_m) if window_s else None)
        """The seek / follow mode, with ``stall_window_s``; else None."""
        self.seen: PerceptionOutput | None = None
        self.strengths: np.ndarray | None = None
        """The controller's rule strengths φ of the latest observation (they sum to 1): the
        flow's (``seen.strengths``), split by the bearing sets when there are any."""
        self._yaw = 0.0

    @property
    def settings(self) -> PerceptionSettings:
        return self.flow.settings

    @property
    def num_rules(self) -> int:
        """The controller's rules (:attr:`PerceptionSettings.num_rules`)."""
        return self.settings.num_rules

    def start(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> PerceptionOutput:
        """Perceive the first frame of an attempt."""
        self.flow.reset()
        self._yaw = info["yaw"]
        self.seen = self.flow(observation["image"])
        mode = self.stall.start(info["target_distance"]) if self.stall else None
        self.strengths = self._strengths(observation, info, mode)
        return self.seen

    def update(self, transition: Transition) -> PerceptionOutput:
        """Perceive the frame a step reached, knowing the action and the yaw change."""
        yaw = transition.info["yaw"]
        self.seen = self.flow(transition.observation["image"], action=transition.action,
                              measured_yaw_change_rad=wrapped_angle(yaw - self._yaw))
        self._yaw = yaw
        info = transition.info
        mode = self.stall.update(info["target_distance"]) if self.stall else None
        self.strengths = self._strengths(transition.observation, info, mode)
        return self.seen

    def _strengths(self, observation: dict[str, np.ndarray], info: dict[str, Any],
                   mode: np.ndarray | None) -> np.ndarray:
        settings = self.settings
        strengths = self.seen.strengths
        if settings.sonar_sets:
            patterns = pattern_strengths(observation["sonar"], settings.sonar_near_m,
                                         settings.sonar_far_m)
            strengths = np.outer(strengths, patterns).ravel()
        if settings.bearing_sets:
            bearing = bearing_memberships(info["target_bearing"], settings.bearing_sets,
                                          np.radians(settings.bearing_span_deg))
            strengths = np.outer(strengths, bearing).ravel()
        if mode is not None:
            strengths = np.outer(strengths, mode).ravel()
        return strengths
