"""One frame of an attempt as the robot lived it: what it saw, how it read it, what it did.

A frame shows, for one control step (Fig. 2): the camera image with the Horn–Schunck flow as
arrows (eq. 1); the region densities R_i (eq. 3) as bars with their thin/dense memberships
(Fig. 3); the dominant rule (largest φ, Table I) and the action chosen; the central sonar
readings beside d_l (Table II); and the top-down map with the path so far. The figure is
built once, its still parts drawn once as a background, and per frame only the changing
artists are drawn over a copy of it (blitting on matplotlib's Agg canvas).
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Polygon

from evofql.perception.fuzzy import memberships
from evofql.perception.pipeline import PerceptionOutput, PerceptionSettings
from evofql.perception.regions import strip_bounds
from evofql.visualisation.scenario_map import draw_scenario
from evofql.world import robot
from evofql.world.robot import Pose
from evofql.world.scenario import Scenario

FRAME_SIZE_PX = (960, 540)
"""(width, height) of a frame; even, as H.264's 4:2:0 video needs."""
ARROW_SPACING_PX = 16
"""Spacing of the flow arrows on the camera image, in image pixels."""
ARROW_GAIN = 3.0
"""Flow arrows are drawn this many times their length in pixels per frame."""
_ROBOT_OUTLINE = np.array([[0.25, 0.0], [-0.2, 0.17], [-0.2, -0.17]])
"""A triangle pointing along the robot's heading (m, robot frame)."""


@dataclass(frozen=True)
class FrameState:
    """What one frame shows."""

    attempt: int
    step: int
    """Steps taken so far (0 before the first action)."""
    sim_time_s: float
    image: np.ndarray
    """Camera frame, uint8 (H, W, 3), that the action was chosen from."""
    seen: PerceptionOutput
    """The perception of ``image``."""
    strengths: np.ndarray
    """The controller's rule strengths φ in ``image`` (they sum to 1): Table I's, split by
    the sonar patterns, bearing sets and seek / follow mode where the perception has them
    (:attr:`~evofql.environment.perceiving.AgentPerception.strengths`)."""
    sonar: np.ndarray
    """The 16 sonar readings (m; :data:`evofql.world.robot.NO_DETECTION` if none)."""
    pose: Pose
    path_xy: np.ndarray
    """(k, 2) positions so far, the start first."""
    target_distance_m: float
    action: int | None
    """The action chosen (0 = a1 … 3 = a4); None on the last frame (the attempt is over)."""
    safety: bool
    """The sonar safety routine chose the action (Section V)."""
    caption: str
    """A line about the attempt (e.g. its outcome)."""


class FrameView:
    """A reusable figure that draws :class:`FrameState` s into RGB arrays.

    Parameters
    ----------
    scenario : Scenario
        Drawn once on the map.
    perception : PerceptionSettings
        For the regions, the membership breakpoints and the rule labels.
    collision_distance_m : float
        d_l, drawn on the sonar bars.
    """

    def __init__(self, scenario: Scenario, perception: PerceptionSettings,
                 collision_distance_m: float):
        self.perception = perception
        self.labels = perception.rule_labels
        parts = ["flow", *(["sonars"] if perception.sonar_sets else []),
                 *(["bearing"] if perception.bearing_sets else []),
                 *(["mode"] if perception.stall_window_s else [])]
        self._label_key = [f"  ({'/'.join(parts)})"] if len(parts) > 1 else []
        """What the parts of a rule's label are, where it has more than Table I's."""
        width, height = FRAME_SIZE_PX
        self.fig = plt.figure(figsize=(width / 100, height / 100), dpi=100)
        grid = self.fig.add_gridspec(2, 3, width_ratios=(1.15, 0.85, 1.2),
                                     height_ratios=(1.6, 1), left=0.04, right=0.98,
                                     bottom=0.08, top=0.88, wspace=0.25, hspace=0.35)
        self._camera = self.fig.add_subplot(grid[0, 0])
        self._text_ax = self.fig.add_subplot(grid[0, 1])
        self._map = self.fig.add_subplot(grid[:, 2])
        self._bars = self.fig.add_subplot(grid[1, 0])
        self._sonar_ax = self.fig.add_subplot(grid[1, 1])
        self.title = self.fig.suptitle("", fontsize=11, y=0.985)
        self._camera_artists = None
        self._background = None
        self._build_bars(perception)
        self._build_sonars(collision_distance_m)
        self._build_map(scenario)
        self._text_ax.set_axis_off()
        self._text = self._text_ax.text(0.0, 1.0, "", va="top", ha="left", family="monospace",
                                        fontsize=9, transform=self._text_ax.transAxes)

    def _build_camera(self, image: np.ndarray, flow: np.ndarray) -> None:
        ax = self._camera
        height, width = image.shape[:2]
        factor = width / flow.shape[2]
        step = max(1, round(ARROW_SPACING_PX / factor))
        self._rows, self._cols = np.mgrid[step // 2:flow.shape[1]:step,
                                          step // 2:flow.shape[2]:step]
        shown = ax.imshow(image)
        arrows = ax.quiver((self._cols + 0.5) * factor - 0.5, (self._rows + 0.5) * factor - 0.5,
                           np.zeros(self._cols.shape), np.zeros(self._cols.shape),
                           color="yellow", angles="xy", scale_units="xy",
                           scale=1 / ARROW_GAIN, width=0.005)
        edges = [ax.axvline(edge - 0.5, color="white", ls="--", lw=0.8)
                 for edge in strip_bounds(width, self.perception.num_regions)[1:-1]]
        ax.set_xlim(-0.5, width - 0.5)
        ax.set_ylim(height - 0.5, -0.5)
        ax.set_axis_off()
        ax.set_title(f"camera and flow (arrows ×{ARROW_GAIN:g})", fontsize=9)
        self._camera_artists = (shown, arrows, *edges)  # the edges drawn over the image

    def _build_bars(self, perception: PerceptionSettings) -> None:
        ax, n = self._bars, perception.num_regions
        positions = np.arange(n)
        self._density_bars = ax.bar(positions, np.zeros(n), color="#1f77b4", width=0.6)
        ax.axhspan(perception.thin_zero, 1.0, color="#d62728", alpha=0.08)
        ax.axhspan(0.0, perception.thin_full, color="#2ca02c", alpha=0.08)
        for level in (perception.thin_full, perception.thin_zero):
            ax.axhline(level, color="grey", lw=0.6, ls=":")
        self._membership_texts = [ax.text(k, 1.02, "", ha="center", va="bottom", fontsize=7)
                                  for k in positions]
        ax.set_xticks(positions, [f"R{k + 1}" for k in positions])
        ax.set_ylim(0, 1.22)
        ax.set_yticks([0, 0.5, 1])
        ax.tick_params(labelsize=8)
        ax.set_title("densities (eq. 3); μ thin/dense", fontsize=9)

    def _build_sonars(self, collision_distance_m: float) -> None:
        ax = self._sonar_ax
        count = len(robot.CENTRAL_SONARS)
        self._sonar_bars = ax.barh(np.arange(count), np.zeros(count), color="#ff7f0e")
        self._sonar_texts = [ax.text(0.02, k, "", va="center", fontsize=7)
                             for k in range(count)]
        ax.axvline(collision_distance_m, color="#d62728", lw=1)
        ax.set_yticks(np.arange(count), [f"s{i}" for i in robot.CENTRAL_SONARS])
        ax.set_xlim(0, robot.SONAR_RANGE_M)
        ax.invert_yaxis()
        ax.tick_params(labelsize=8)
        ax.set_title("central sonars (m); red: d_l", fontsize=9)

    def _build_map(self, scenario: Scenario) -> None:
        ax = self._map
        draw_scenario(ax, scenario)
        ax.tick_params(labelsize=7)
        ax.xaxis.label.set_size(8)
        ax.yaxis.label.set_size(8)
        (self._path,) = ax.plot([], [], color="#9467bd", lw=1.2)
        self._robot = Polygon(_ROBOT_OUTLINE, closed=True, color="black", zorder=5)
        ax.add_patch(self._robot)
        self._rays = [ax.plot([], [], color="#ff7f0e", lw=0.8)[0]
                      for _ in robot.CENTRAL_SONARS]
        ax.set_title("top-down: path so far", fontsize=9)

    def draw(self, state: FrameState) -> np.ndarray:
        """The frame of ``state``, uint8 RGB of shape (height, width, 3) = FRAME_SIZE_PX."""
        seen = state.seen
        if self._camera_artists is None:
            self._build_camera(state.image, seen.flow)
        shown, arrows = self._camera_artists[:2]
        shown.set_data(state.image)
        arrows.set_UVC(seen.flow[0, self._rows, self._cols], seen.flow[1, self._rows, self._cols])

        s = self.perception
        member = memberships(seen.densities, thin_full=s.thin_full, thin_zero=s.thin_zero,
                             shape=s.membership_shape)
        for bar, text, density, (thin, dense) in zip(
                self._density_bars, self._membership_texts, seen.densities, member, strict=True):
            bar.set_height(density)
            text.set_text(f"{thin:.2f}/{dense:.2f}")

        central = state.sonar[list(robot.CENTRAL_SONARS)]
        for bar, text, reading in zip(self._sonar_bars, self._sonar_texts, central, strict=True):
            hit = reading < robot.NO_DETECTION
            bar.set_width(reading if hit else 0.0)
            text.set_x(reading + 0.02 if hit else 0.02)
            text.set_text(f"{reading:.2f}" if hit else "no echo")
        origins, directions = robot.sonar_world_rays(state.pose)
        for line, index in zip(self._rays, robot.CENTRAL_SONARS, strict=True):
            length = min(state.sonar[index], robot.SONAR_RANGE_M)
            end = origins[index] + directions[index] * length
            line.set_data([origins[index][0], end[0]], [origins[index][1], end[1]])

        pose = state.pose
        c, si = np.cos(pose.yaw), np.sin(pose.yaw)
        self._robot.set_xy(_ROBOT_OUTLINE @ np.array([[c, si], [-si, c]])
                           + np.array([pose.x, pose.y]))
        self._path.set_data(state.path_xy[:, 0], state.path_xy[:, 1])

        top = int(np.argmax(state.strengths))
        if state.action is None:
            chosen = "-- (attempt over)"
        else:
            chosen = robot.ACTION_NAMES[state.action] + (" (safety)" if state.safety else "")
        self._text.set_text("\n".join((
            f"step {state.step}",
            f"t = {state.sim_time_s:.1f} s",
            "",
            "dominant rule",
            f"  {top + 1} {self.labels[top]}  φ = {state.strengths[top]:.2f}",
            *self._label_key,
            "action",
            f"  {chosen}",
            "",
            "target distance",
            f"  {state.target_distance_m:.2f} m",
        )))
        self.title.set_text(f"attempt {state.attempt}: {state.caption}")
        return self._render()

    def _changing(self) -> list:
        """The artists that change from frame to frame."""
        return [*self._camera_artists, *self._density_bars, *self._membership_texts,
                *self._sonar_bars, *self._sonar_texts, *self._rays, self._robot, self._path,
                self._text, self.title]

    def _render(self) -> np.ndarray:
        canvas = self.fig.canvas
        if self._background is None:
            for artist in self._changing():
                artist.set_animated(True)
            canvas.draw()
            self._background = canvas.copy_from_bbox(self.fig.bbox)
        canvas.restore_region(self._background)
        for artist in self._changing():
            self.fig.draw_artist(artist)
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def close(self) -> None:
        plt.close(self.fig)
