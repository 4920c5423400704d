"""The perception as a policy sees it: each new frame with the motion that led to it.

:class:`AgentPerception` feeds :class:`~evofql.perception.pipeline.FlowPerception` the
action of the last control period and the yaw change the env reports over it (the
"encoders" of ``ego_motion="measured"``), so that the ego-motion-compensated flow
(``flow_method="ego"``) knows the robot's own turn. Every policy that looks at the flow
(the FQL agent, the scripted drives, the flow-based baselines) perceives through it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evofql.environment.rollout import Transition
from evofql.perception.pipeline import FlowPerception, PerceptionOutput, PerceptionSettings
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
        self.seen: PerceptionOutput | None = None
        self._yaw = 0.0

    @property
    def settings(self) -> PerceptionSettings:
        return self.flow.settings

    @property
    def num_rules(self) -> int:
        return self.flow.num_rules

    def start(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> PerceptionOutput:
        """Perceive the first frame of an attempt."""
        self.flow.reset()
        self._yaw = info["yaw"]
        self.seen = self.flow(observation["image"])
        return self.seen

    def update(self, transition: Transition) -> PerceptionOutput:
        """Perceive the frame a step reached, knowing the action and the yaw change."""
        yaw = transition.info["yaw"]
        self.seen = self.flow(transition.observation["image"], action=transition.action,
                              measured_yaw_change_rad=wrapped_angle(yaw - self._yaw))
        self._yaw = yaw
        return self.seen
