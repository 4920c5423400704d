"""Flow balance: the centring response of bees and of "divergent stereo" robots, no learning.

A honeybee flying down a tunnel holds the image speeds seen by its two eyes equal, and so
flies down the middle (Srinivasan et al. 1991, "Range perception through apparent image
speed in freely flying honeybees"); Santos-Victor et al. (1995, "Divergent stereo in
autonomous navigation: from bees to robots") built the robot that does the same with two
side-looking cameras. The flow of translation grows with speed / depth, so the side with
more translational flow is the nearer wall: turn away from it. The same flow says how far a
wall straight ahead is: moving a distance Δs towards a surface at depth Z, the translational
flow of the image centre expands, u = x Δs / Z, v = y Δs / Z (x, y in pixels from the
principal point), whose divergence is ∂u/∂x + ∂v/∂y = 2 Δs / Z, i.e. 2 / τ with τ the time
to contact in frames (Nelson & Aloimonos 1989, "Obstacle avoidance using flow field
divergence"; the expansion cue of landing bees, Srinivasan et al. 2000).
:func:`centre_divergence` measures it by a least-squares fit of u ≈ b x and v ≈ d y over the
centre strip (the first-order flow of Santos-Victor & Sandini 1997, "Visual behaviors for
docking"), and :func:`depth_ahead_m` turns it into Z = 2 |Δs| / |b + d| with the camera's
forward displacement Δs of the last period from odometry (the pose difference, like the
measured yaw change of the ego-motion compensation). The magnitudes are used (a reversing
camera's flow contracts).

The flow is the one the FQL agent sees (:class:`~evofql.environment.perceiving.AgentPerception`,
default ego-motion-compensated "ego" flow); its translational part is ``seen.flow −
seen.rotational_flow`` (the flow itself on the first frame, where the rotation is unknown).

The decision of each step (:func:`flow_balance_action`), with the thresholds of
:class:`FlowBalanceSettings`, derived from the robot's geometry, the drive and the collision
distance, none fitted to a scenario:

1. Z below ``escape_m`` (a wall nearer than an arc turn can clear): escape, a4 (back then
   turn right) until the robot has turned right by ``escape_turn_rad`` (90°: the wall from
   ahead to the side), by odometry;
2. else the imbalance (L − R) / (L + R) of the left and right strips' mean translational flow
   beyond ± ``deadband``, or Z below ``turn_m`` (a wall ahead): turn away from the side with
   more flow (a3 right when the left has more, a2 left when the right has more; a wall ahead
   with balanced sides: a2);
3. else a1 forward.

The flow is read only after an a1 step that carried the camera forward by at least half a1's
step and turned it by less than ``max_yaw_change_rad``: a translation along the optical
axis, as the formulas assume. After a turn or an escape, and in the period or two after them
while the simulated robot still yaws (its wheels lag and overshoot, see
:mod:`evofql.perception.pipeline`), the flow is mostly the robot's own rotation, compensated
only up to the flow's error, which swamps the small translation (Z = 2 Δs / |b + d| then
reads that error as a wall centimetres away); after the first a1 out of a4 the camera barely
moves. Then the policy drives a1 to look again. This is the saccade-and-translate strategy
of flying insects (Schilstra & van Hateren 1999, "Blowfly flight and optic flow"; Egelhaaf
et al. 2012): they turn in short saccades and gauge distances from the translational flow in
between.

Checked on a dead end of our own (``tests/scenarios/dead-end.yaml``, driving a1 at the end
wall): the estimated Z is 1.2–1.7 × the true camera-to-wall distance below 0.8 m (too far:
HS's smoothness term damps the expansion) and scatters by a factor of 2 beyond 1.2 m, where
the wall fills little of the strip. Head-on at that wall (no jitter) the robot escapes,
turns round and drives back, to hit the corridor's closed start end after 23.9 s; from
jittered starts (``evofql evaluate --policy flow-balance --scenario
tests/scenarios/dead-end.yaml --episodes 5``) all 5 collide, after 5–16 s; in the one traced
(episode 4) it approached the corner at an angle, reading the wall 0.5–0.8 m away while the
sonars put it at 0.2–0.4 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from evofql.environment.perceiving import AgentPerception
from evofql.environment.rewards import COLLISION_DISTANCE_M
from evofql.environment.rollout import Transition
from evofql.perception.groundtruth import focal_length_px
from evofql.perception.horn_schunck import downsample, to_gray
from evofql.perception.pipeline import PerceptionOutput, PerceptionSettings
from evofql.perception.regions import region_means, strip_bounds
from evofql.world import robot
from evofql.world.robot import DriveSettings, wrapped_angle

FORWARD, LEFT, RIGHT, ESCAPE = 0, 1, 2, 3
"""a1 … a4 as action indices."""


def arc_turn_radius_m(drive: DriveSettings) -> float:
    """Radius of the arc that a2 / a3 drive: v / ω = (L / 2) (ω_o + ω_i) / (ω_o − ω_i)."""
    outer, inner = drive.turn_outer_rad_s, drive.turn_inner_rad_s
    return robot.AXLE_LENGTH_M / 2 * (outer + inner) / (outer - inner)


def swept_radius_m(drive: DriveSettings) -> float:
    """How far ahead of the axle's start the body's outer front corner reaches in a 90° arc
    of a2 / a3: its distance from the arc's centre, √(x_f² + (R + w / 2)²)."""
    front = robot.BODY_CENTER_X_M + robot.BODY_SIZE_M[0] / 2
    return math.hypot(front, arc_turn_radius_m(drive) + robot.BODY_SIZE_M[1] / 2)


@dataclass(frozen=True)
class FlowBalanceSettings:
    """Thresholds of :func:`flow_balance_action`; :meth:`from_drive` derives them."""

    turn_m: float
    """Depth ahead of the camera (m) below which a wall ahead makes the robot turn."""
    escape_m: float
    """Depth ahead of the camera (m) below which it escapes with a4."""
    min_forward_m: float
    """Least forward displacement of the camera over the last period for the flow to be
    read: half of a1's nominal step."""
    max_yaw_change_rad: float
    """Largest yaw change over the last period for the flow to be read: one whose image
    motion f |Δθ| is at most the expansion a wall at ``turn_m`` gives at the edge of the centre
    strip after a1's step (the ego compensation leaves a part of the rotation, which must not
    swamp that signal)."""
    escape_turn_rad: float = math.pi / 2
    """How far an escape turns the robot right: a quarter turn puts the wall ahead beside it."""
    deadband: float = 0.2
    """Largest imbalance |L − R| / (L + R) that still drives straight. 0.2 is the bound that
    ``evofql bench perception`` sets on the ego flow's relative endpoint error (met on every
    scenario, see :mod:`evofql.perception.pipeline`): a smaller imbalance may be the flow's
    error."""

    @classmethod
    def from_drive(cls, drive: DriveSettings | None = None, *,
                   collision_distance_m: float = COLLISION_DISTANCE_M,
                   camera_fov_deg: float = robot.CAMERA_FOV_DEG,
                   num_regions: int = 3) -> FlowBalanceSettings:
        """Thresholds for ``drive``. An arc of a2 / a3 turned through 90° sweeps the body's
        outer front corner S = :func:`swept_radius_m` ahead of the axle, S − x_c ahead of the
        camera (x_c: its position on the robot): a wall nearer than that cannot be cleared
        by an arc (escape), and one within d_l (the collision distance) more is the last
        moment to start the arc (turn). The defaults (R = 0.28 m, S = 0.50 m, x_c = 0.19 m,
        d_l = 0.14 m) give turn below 0.45 m, escape below 0.31 m. The flow is read after a
        forward displacement of at least half a1's step Δs₁ (0.0098 m) with a yaw change of
        at most (W / 2n) Δs₁ / (turn_m · f) (0.0084 rad: W = 256 px, n = 3, f = 222 px)."""
        drive = drive or DriveSettings()
        clear = swept_radius_m(drive) - robot.CAMERA_POSITION_M[0]
        turn_m = clear + collision_distance_m
        step = drive.forward_rad_s * robot.WHEEL_RADIUS_M * drive.control_period_s
        height, width = robot.CAMERA_RESOLUTION
        expansion_px = width / (2 * num_regions) * step / turn_m
        return cls(turn_m=turn_m, escape_m=clear, min_forward_m=step / 2,
                   max_yaw_change_rad=expansion_px / focal_length_px(camera_fov_deg, height))


def centre_divergence(flow: np.ndarray, weights: np.ndarray | None = None, *,
                      num_regions: int = 3, grid_factor: int = 1) -> float:
    """Divergence ∂u/∂x + ∂v/∂y of ``flow`` over the centre strip, per frame.

    The slopes b and d of the weighted least-squares fits u ≈ b x and v ≈ d y over the
    strip's pixels, x and y measured from the principal point (the focus of expansion of a1,
    which drives along the optical axis), so that for the expansion of an approached surface
    the result is 2 / τ (module docstring). The weights should be the squared image
    gradient ‖∇I‖², each pixel's weight in the data term of Horn–Schunck (eq. (1)): where the
    image has no texture (the plain floor) the flow is only the smoothness term's fill-in,
    not a measurement.

    Parameters
    ----------
    flow : ndarray, shape (2, H, W)
        Translational flow (u, v), rows downwards, in full-frame px per frame.
    weights : ndarray, shape (H, W), optional
        Non-negative weight of each pixel; default: all equal.
    num_regions : int
        Odd number of vertical strips; the middle one is the centre.
    grid_factor : int
        The flow grid is the frame downsampled by this (x, y are then in full-frame px).

    Returns
    -------
    float
        b + d; 0 for a flow uniform or symmetric about the centre, or for no weight; > 0 for
        expansion (approach), < 0 for contraction.
    """
    flow = np.asarray(flow, dtype=np.float64)
    if flow.ndim != 3 or flow.shape[0] != 2:
        raise ValueError(f"flow must have shape (2, H, W), got {flow.shape}")
    if num_regions % 2 == 0:
        raise ValueError(f"the centre strip needs an odd number of regions, got {num_regions}")
    weights = (np.ones(flow.shape[1:]) if weights is None
               else np.asarray(weights, dtype=np.float64))
    if weights.shape != flow.shape[1:]:
        raise ValueError(f"weights must have shape {flow.shape[1:]}, got {weights.shape}")
    bounds = strip_bounds(flow.shape[2], num_regions)
    columns = slice(bounds[num_regions // 2], bounds[num_regions // 2 + 1])
    height, width = flow.shape[1:]
    rows, cols = (np.indices((height, width), dtype=np.float64) + 0.5) * grid_factor
    x = cols[:, columns] - width * grid_factor / 2
    y = rows[:, columns] - height * grid_factor / 2
    w = weights[:, columns]
    return (_slope_through_centre(x, flow[0][:, columns], w)
            + _slope_through_centre(y, flow[1][:, columns], w))


def _slope_through_centre(coordinate: np.ndarray, values: np.ndarray,
                          weights: np.ndarray) -> float:
    """Weighted least-squares slope b of ``values`` ≈ b · ``coordinate`` (0 if undefined)."""
    spread = float((weights * coordinate * coordinate).sum())
    return float((weights * coordinate * values).sum() / spread) if spread > 0 else 0.0


def texture_weights(frame: np.ndarray, grid_factor: int) -> np.ndarray:
    """‖∇I‖² of the gray ``frame`` on the flow grid (central differences, grey levels per
    grid pixel): the weights of :func:`centre_divergence`."""
    gray = downsample(to_gray(frame), grid_factor).astype(np.float64)
    dy, dx = np.gradient(gray)
    return dx * dx + dy * dy


def depth_ahead_m(divergence: float, forward_m: float) -> float:
    """Z = 2 |Δs| / |divergence|: the depth of the surface ahead, from the centre's
    divergence and the camera's forward displacement Δs over the same period; infinite
    when either is 0."""
    if divergence == 0 or forward_m == 0:
        return math.inf
    return 2.0 * abs(forward_m) / abs(divergence)


def flow_balance_action(left: float, right: float, depth_ahead: float,
                        settings: FlowBalanceSettings) -> int:
    """The action for mean translational flows ``left``, ``right`` and the depth of the
    surface ahead (m): the rules of the module docstring."""
    if depth_ahead < settings.escape_m:
        return ESCAPE
    total = left + right
    imbalance = (left - right) / total if total > 0 else 0.0
    if imbalance > settings.deadband:
        return RIGHT
    if imbalance < -settings.deadband:
        return LEFT
    if depth_ahead < settings.turn_m:
        return RIGHT if imbalance > 0 else LEFT
    return FORWARD


class FlowBalancePolicy:
    """Steers by the balance of the translational flow (module docstring); no learning.

    Parameters
    ----------
    perception : PerceptionSettings, optional
        Default: the FQL agent's default, ego-motion-compensated flow; ``num_regions`` must
        be odd (left strips, a centre strip, right strips).
    settings : FlowBalanceSettings, optional
        Default: :meth:`FlowBalanceSettings.from_drive` of ``drive``.
    drive : DriveSettings, optional
    camera_fov_deg : float
    """

    def __init__(self, *, perception: PerceptionSettings | None = None,
                 settings: FlowBalanceSettings | None = None,
                 drive: DriveSettings | None = None,
                 camera_fov_deg: float = robot.CAMERA_FOV_DEG):
        self.drive = drive or DriveSettings()
        self.perception = AgentPerception(perception, drive=self.drive,
                                          camera_fov_deg=camera_fov_deg)
        self.num_regions = self.perception.settings.num_regions
        if self.num_regions % 2 == 0:
            raise ValueError("flow balance needs an odd perception setting num_regions, got "
                             f"{self.num_regions}")
        self.settings = settings or FlowBalanceSettings.from_drive(
            self.drive, camera_fov_deg=camera_fov_deg, num_regions=self.num_regions)
        self._details: dict[str, Any] = {}
        self._pose: dict[str, Any] = {}
        self._forward_m = self._yaw_change_rad = 0.0
        self._last_action: int | None = None
        self._escape_left_rad = 0.0

    @property
    def seen(self) -> PerceptionOutput | None:
        """The perception of the latest observation."""
        return self.perception.seen

    def translational_flow(self) -> np.ndarray:
        """The latest flow minus the rotational flow of the robot's own turn."""
        seen = self.seen
        return seen.flow if seen.rotational_flow is None else seen.flow - seen.rotational_flow

    def reset(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> None:
        self.perception.start(observation, info)
        self._pose, self._forward_m, self._yaw_change_rad = info, 0.0, 0.0
        self._last_action: int | None = None
        self._escape_left_rad = 0.0

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        if self._escape_left_rad > 0:
            self._details = {"escaping": 1}
            return ESCAPE
        if self._last_action is not None and not self._translated():
            self._details = {"looking": 1}
            return FORWARD
        flow = self.translational_flow()
        means = region_means(flow, self.num_regions)
        half = self.num_regions // 2
        left, right = float(means[:half].mean()), float(means[-half:].mean())
        factor = self.perception.settings.flow_grid_factor
        divergence = centre_divergence(flow, texture_weights(observation["image"], factor),
                                       num_regions=self.num_regions, grid_factor=factor)
        depth = depth_ahead_m(divergence, self._forward_m)
        self._details = {"left_flow": left, "right_flow": right, "depth_ahead_m": depth}
        action = flow_balance_action(left, right, depth, self.settings)
        if action == ESCAPE:
            self._escape_left_rad = self.settings.escape_turn_rad
        return action

    def _translated(self) -> bool:
        """Whether the last period was the translation the flow is read after."""
        return (self._last_action == FORWARD
                and self._forward_m >= self.settings.min_forward_m
                and abs(self._yaw_change_rad) <= self.settings.max_yaw_change_rad)

    def observe(self, transition: Transition) -> None:
        self._forward_m = _forward_displacement(self._pose, transition.info)
        self._yaw_change_rad = wrapped_angle(transition.info["yaw"] - self._pose["yaw"])
        if self._escape_left_rad > 0:
            self._escape_left_rad += self._yaw_change_rad
        self._last_action = transition.action
        self._pose = transition.info
        self.perception.update(transition)

    def step_details(self) -> dict[str, Any]:
        return {**self._details, "densities": self.seen.densities}


def _forward_displacement(before: dict[str, Any], after: dict[str, Any]) -> float:
    """The camera's displacement along its heading between two poses (odometry), m."""
    x_c = robot.CAMERA_POSITION_M[0]
    dx = (after["x"] + x_c * math.cos(after["yaw"])) - (before["x"] + x_c * math.cos(before["yaw"]))
    dy = (after["y"] + x_c * math.sin(after["yaw"])) - (before["y"] + x_c * math.sin(before["yaw"]))
    return dx * math.cos(before["yaw"]) + dy * math.sin(before["yaw"])
