"""The perception of the controller (Section III.A, Fig. 2): camera frame → gray → optical
flow (eq. (1)) → region densities (eq. (3)) → memberships (Fig. 3) → normalised firing
strengths φ of the Table I rules.

Gray conversion: BT.601 weights (0.299, 0.587, 0.114) on the uint8 RGB frame, intensities
kept on 0–255 (α of eq. (1) is in grey levels per pixel on that scale).

Flow methods (``PerceptionSettings.flow_method``): "classic", single-scale HS on the full
256² frame, α = 1, 100 iterations (what the paper ran); "pyramid", HS coarse-to-fine on the
frame downsampled by 2 (the parameters below); "ego" (default), the same pyramid started
from the image motion of the robot's own turn (:mod:`evofql.perception.egomotion`), so HS
only finds the residual. Densities (``densities``): "total", eq. (3) over the flow, or
"translational", over the flow minus that rotational flow (dense = near: translational
flow grows with speed / depth).

Measured against the true image motion from MuJoCo's depth buffer and the camera poses by
``evofql bench perception`` (a scripted drive of a1–a4 on curve, s-curve and the maze; the
table, generated from its JSON, is in ``docs/speed.md``): classic single-scale HS sees the
image motion of a turn as a fraction of it (relative EPE about 1, and the sign of a
region's mean u wrong in a fifth of the region-steps at worst); the pyramid cuts the error
several-fold but still errs in the sign now and then; the warm start from the robot's own
turn meets the bench's accuracy targets (sign ≥ 97 %, r ≥ 0.9, rel EPE ≤ 0.2) at the
pyramid's cost (whether also ≤ 1.5 ms a frame depends on the machine and its load). The
measured turn (the default, ``ego_motion="measured"``: the yaw change the environment
reports, as the wheel encoders see it) beats the commanded one (the kinematics
of the action) on the maze, where a4's commanded turn is wrong by up to 3× (see
``PerceptionSettings.ego_motion``): the reason "measured" is the default. r is dominated by
the robot's rotation (the rotation alone scores about as high), so it cannot tell apart
methods that know the turn; sign and rel EPE can. Nearness: with "ego", translational
densities rank nearness better than total ones (the total flow of a turn is mostly the
depth-independent rotation). Which kind the presets use is for the navigator to measure.

Pyramid parameters and why: measured on 256 × 256 synthetic textured frames
(``evofql.bench.flow.synthetic_pair``: exact moved copies of a sum of plane waves), one core
of this project's shared 2-core machine, ms per frame for the whole perception (gray + flow
+ densities + strengths). relEPE = mean endpoint error / mean true flow, 16 px from the
border; dens = largest error of the eq. (3) densities over the six motions; seq = relEPE
after 6 frames of a steady 6 px/frame pan (what warm start is for).

    down lev iter  α  warm | relEPE: 1px  3px  6px 10px rot3° zoom4% | dens  | seq  |  ms
    1    1   100   1   no  |        0.00 0.41 1.29 1.02  0.72  0.50  | 0.048 | 1.28 | 10.9
    2    1    20  10   no  |        0.13 0.11 0.73 0.71  0.38  0.24  | 0.081 | 0.72 |  1.0
    2    1    20  10   yes |        0.13 0.11 0.73 0.71  0.38  0.24  | 0.081 | 0.02 |  1.2
    2    2    20  10   no  |        0.13 0.04 0.07 0.37  0.10  0.10  | 0.059 | 0.07 |  1.5
    2    3     5  10   no  |        0.18 0.10 0.07 0.07  0.10  0.13  | 0.041 | 0.07 |  1.1
    2    3    10  10   no  |        0.16 0.08 0.03 0.04  0.08  0.10  | 0.064 | 0.03 |  1.3
    2    3    10  20   no  |        0.10 0.06 0.04 0.03  0.06  0.08  | 0.035 | 0.03 |  1.3
    2    3    10   5   no  |        0.24 0.12 0.05 0.07  0.12  0.14  | 0.078 | 0.05 |  1.3
    2    3    10  10   yes |        0.16 0.08 0.03 0.04  0.08  0.10  | 0.064 | 0.04 |  1.4
    4    2    20  10   no  |        0.20 0.14 0.06 0.07  0.13  0.16  | 0.062 | 0.06 |  0.7

Classic single-scale HS (first row) underestimates every motion of 3 px and more, by up to
100 %; warm start fixes a steady pan but not a change of motion, and keeps stale flow where
the frame has no texture; the 3-level pyramid fixes both. Default ("pyramid" and "ego"):
downsample 2, 3 levels, 10 iterations, α = 20, no warm start from the previous flow:
relEPE ≤ 0.10 on every motion.

Its cost, per frame and per control step, is what ``evofql bench flow`` and ``evofql bench
step`` measure (generated into docs/speed.md), after kernel work that left every number the
pipeline returns unchanged (fused gray + block mean, the factor-2 block mean unrolled, one
compiled call per pyramid level, the warp's clamps as branches, the rotational flows of the
four commanded turns kept, the strip means in one pass). The 1/4 flow grid
(``downsample=4``) is cheaper still and still meets the bench's targets, with about twice
the error (ego, commanded; curve, s-curve, maze: rel EPE 0.10 0.07 0.14 against 0.05 0.05
0.08, sign 100 %, r ≥ 0.997); it is not the default.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from evofql.perception.egomotion import RotationalFlow, commanded_yaw_change
from evofql.perception.fuzzy import (
    BEARING_LABELS,
    THIN_FULL,
    THIN_ZERO,
    MembershipShape,
    TNorm,
    firing_strengths,
    rule_labels,
)
from evofql.perception.horn_schunck import downsample, gray_downsampled, horn_schunck
from evofql.perception.regions import region_densities
from evofql.perception.sonar_sets import FAR_M, NEAR_M, SONAR_GROUPS
from evofql.world import robot
from evofql.world.robot import DriveSettings

FlowMethod = Literal["ego", "pyramid", "classic"]
EgoMotionSource = Literal["commanded", "measured"]
DensityFlow = Literal["total", "translational"]
CLASSIC_ALPHA = 1.0
"""α of the classic single-scale HS (the paper's variant): ``horn_schunck``'s default."""
CLASSIC_NUM_ITER = 100
"""Jacobi iterations of the classic single-scale HS: ``horn_schunck``'s default."""


@dataclass(frozen=True)
class PerceptionSettings:
    """Settings of :class:`FlowPerception`; the defaults fit a 2.5 ms budget on one core."""

    flow_method: FlowMethod = "ego"
    """How the flow is found: "ego", the HS pyramid below started from the rotational image
    motion the robot's own turn predicts (:mod:`evofql.perception.egomotion`), so HS finds
    only the residual; "pyramid", the same HS pyramid started from zero (or from the last
    flow, ``warm_start``); "classic", single-scale HS on the full frame with α = 1 and 100
    iterations, as the paper ran it (``alpha``, ``num_iter``, ``tol``, ``pyramid_levels``
    and ``downsample`` apply to "ego" and "pyramid" only)."""
    ego_motion: EgoMotionSource = "measured"
    """Where the robot's yaw change comes from: "measured" (default), the measured yaw
    change passed to each call (the env's pose difference, which agrees with the wheel
    encoders' odometry to 0.004 rad a step now that the body does not skid); "commanded",
    the kinematics of the action applied (``DriveSettings``). Both meet the accuracy
    targets on the bench's drive of a1–a4 (module docstring), but the commanded turn of a4
    (back 0.05 s, then spin right 0.05 s) is −0.059 rad where the wheel servos' lag leaves
    −0.020 to −0.066 rad, so "commanded" misjudges every escape step."""
    densities: DensityFlow = "total"
    """What eq. (3) is taken over: "total", the flow; "translational", the flow minus its
    predicted rotational part, which grows with speed / depth, so that dense means near."""
    alpha: float = 20.0
    """α of eq. (1): HS smoothness weight, grey levels per pixel on the 0–255 scale."""
    num_iter: int = 10
    """Jacobi iterations of HS per pyramid level."""
    tol: float | None = None
    """Stop HS early when no flow component changes by more than this (px); None: never."""
    warm_start: bool = False
    """Start HS from the previous step's flow instead of zero ("pyramid" and "classic")."""
    pyramid_levels: int = 3
    """Coarse-to-fine levels of HS (1 = single scale)."""
    downsample: int = 2
    """Block-mean factor applied to the gray frame before the flow (1 = full resolution)."""
    num_regions: int = 3
    """n, the number of vertical image regions R_i of eq. (3) (3 in the paper, 5 proposed)."""
    thin_full: float = THIN_FULL
    """Density at and below which a region is fully "thin" (Fig. 3)."""
    thin_zero: float = THIN_ZERO
    """Density at and above which a region is fully "dense" (Fig. 3; dense = 1 − thin)."""
    membership_shape: MembershipShape = "linear"
    """Ramp of the thin membership between the breakpoints: "linear" or "smooth"."""
    t_norm: TNorm = "product"
    """t-norm combining a rule's memberships into its firing strength α_i: "product", "min"."""
    bearing_sets: int = 0
    """Fuzzy sets over the target's bearing from the robot's odometry that each Table I rule
    is split by (3: left / ahead / right, 24 rules; 5); 0, the paper's state: none. The
    rule strengths are the flow rules' times the bearing's memberships
    (:func:`evofql.perception.fuzzy.bearing_memberships`)."""
    bearing_span_deg: float = 90.0
    """The bearing (degrees, either side) at which the outermost bearing set is fully true."""
    stall_window_s: float = 0.0
    """Simulated seconds without a new closest distance to the target (by
    ``stall_margin_m``, from the robot's odometry) after which the state's mode is "follow"
    instead of "seek" (:mod:`evofql.perception.stall`), each rule split by the two modes
    (48 rules with 3 bearing sets); 0, the paper's state: no mode."""
    stall_margin_m: float = 0.05
    """How much closer than its closest distance so far the robot must come for the mode
    to count progress (m)."""
    sonar_sets: int = 0
    """Groups of the front sonars whose near / far sets each rule is split by (3: left,
    ahead, right, :mod:`evofql.perception.sonar_sets`, rules × 8); 0, the paper's state:
    none."""
    sonar_near_m: float = NEAR_M
    """The distance at and below which a sonar group is fully near (m)."""
    sonar_far_m: float = FAR_M
    """The distance at and beyond which a sonar group is fully far (m)."""

    def __post_init__(self) -> None:
        for name, kind in (("flow_method", FlowMethod), ("ego_motion", EgoMotionSource),
                           ("densities", DensityFlow)):
            if getattr(self, name) not in get_args(kind):
                raise ValueError(f"perception setting {name} must be one of "
                                 f"{', '.join(get_args(kind))}, got {getattr(self, name)!r}")
        if self.flow_method == "ego" and self.warm_start:
            raise ValueError("perception settings flow_method='ego' and warm_start=True both "
                             "choose where HS starts; use one")
        if self.downsample < 1:
            raise ValueError(f"perception setting downsample must be >= 1, got {self.downsample}")
        if self.bearing_sets and self.bearing_sets not in BEARING_LABELS:
            raise ValueError(f"perception setting bearing_sets must be 0 or one of "
                             f"{', '.join(map(str, BEARING_LABELS))}, got {self.bearing_sets}")
        if not 0 < self.bearing_span_deg <= 180:
            raise ValueError("perception setting bearing_span_deg must be in (0, 180], got "
                             f"{self.bearing_span_deg}")
        if self.stall_window_s < 0 or self.stall_margin_m < 0:
            raise ValueError("perception settings stall_window_s and stall_margin_m must be "
                             f">= 0, got {self.stall_window_s} and {self.stall_margin_m}")
        if self.sonar_sets not in (0, len(SONAR_GROUPS)):
            raise ValueError(f"perception setting sonar_sets must be 0 or "
                             f"{len(SONAR_GROUPS)}, got {self.sonar_sets}")
        if not 0 <= self.sonar_near_m < self.sonar_far_m:
            raise ValueError("perception settings sonar_near_m and sonar_far_m need 0 <= "
                             f"near < far, got {self.sonar_near_m} and {self.sonar_far_m}")

    @property
    def num_flow_rules(self) -> int:
        """2**n, the rules of Table I over the flow regions (8)."""
        return 2**self.num_regions

    @property
    def num_rules(self) -> int:
        """The controller's rules: Table I's 2**n, times the 8 sonar patterns with sonar
        sets, times the bearing sets if any, times the two modes with a stall window (8; 24;
        48; 384)."""
        return (self.num_flow_rules * (2**self.sonar_sets) * max(1, self.bearing_sets)
                * (2 if self.stall_window_s else 1))

    @property
    def rule_labels(self) -> list[str]:
        """The rules' names in the Q-table's order (:func:`.fuzzy.rule_labels`)."""
        return rule_labels(self.num_regions, self.bearing_sets, stall=bool(self.stall_window_s),
                           sonar=bool(self.sonar_sets))

    @property
    def flow_grid_factor(self) -> int:
        """How much coarser than the frame the flow grid is (1 for "classic")."""
        return 1 if self.flow_method == "classic" else self.downsample


def num_rules(settings: PerceptionSettings) -> int:
    """The number of the controller's fuzzy rules for ``settings`` (Table I: 8; times the
    bearing sets, if any)."""
    return settings.num_rules


@dataclass(frozen=True)
class PerceptionOutput:
    """What the controller sees at one step."""

    flow: np.ndarray
    """Optical flow, float32, shape (2, H / downsample, W / downsample): (u, v) in full-frame
    pixels per frame, on the (possibly downsampled) grid."""
    densities: np.ndarray
    """Region densities R_i of eq. (3), float64, shape (n,), left to right, of the flow the
    ``densities`` setting names."""
    strengths: np.ndarray
    """Normalised firing strengths φ_i of the 2**n rules in Table I order; they sum to 1."""
    rotational_flow: np.ndarray | None = None
    """The image motion predicted from the robot's own yaw change, on the grid of ``flow``;
    None when the yaw change is not known (first frame, or no action / measurement given)."""


def estimate_flow(
    prev_gray: np.ndarray,
    curr_gray: np.ndarray,
    settings: PerceptionSettings,
    initial_flow: np.ndarray | None = None,
) -> np.ndarray:
    """The flow of the pipeline between two full-resolution gray frames.

    Parameters
    ----------
    prev_gray, curr_gray : ndarray, shape (H, W)
        Gray frames on 0–255.
    settings : PerceptionSettings
    initial_flow : ndarray, shape (2, H / f, W / f), optional
        Start of HS (the previous flow, or for "ego" the rotational flow), in full-frame
        pixels on the flow grid (f = ``settings.flow_grid_factor``).

    Returns
    -------
    ndarray, float32, shape (2, H / f, W / f)
        (u, v) in full-frame pixels per frame.
    """
    factor = settings.flow_grid_factor
    prev, curr = downsample(prev_gray, factor), downsample(curr_gray, factor)
    return _flow_on_grid(prev, curr, settings, initial_flow)


def _flow_on_grid(prev, curr, settings, initial_flow):
    """HS of ``settings.flow_method`` on frames already on the flow grid; in and out in
    full-frame pixels."""
    if settings.flow_method == "classic":
        return horn_schunck(prev, curr, alpha=CLASSIC_ALPHA, num_iter=CLASSIC_NUM_ITER,
                            initial_flow=initial_flow)
    factor = settings.downsample
    start = None if initial_flow is None else initial_flow / np.float32(factor)
    flow = horn_schunck(
        prev,
        curr,
        alpha=settings.alpha,
        num_iter=settings.num_iter,
        tol=settings.tol,
        initial_flow=start,
        levels=settings.pyramid_levels,
    )
    return flow * np.float32(factor)


class FlowPerception:
    """Stateful perception: each call takes the new camera frame, compares it with the last.

    Parameters
    ----------
    settings : PerceptionSettings, optional
    drive : DriveSettings, optional
        The wheel commands of the actions, for the commanded yaw change (default: the
        project's defaults).
    camera_fov_deg : float
        Vertical field of view of the frames, for the rotational flow.
    """

    def __init__(
        self,
        settings: PerceptionSettings | None = None,
        *,
        drive: DriveSettings | None = None,
        camera_fov_deg: float = robot.CAMERA_FOV_DEG,
    ):
        self.settings = settings or PerceptionSettings()
        self.drive = drive or DriveSettings()
        self.camera_fov_deg = camera_fov_deg
        self._rotation: RotationalFlow | None = None
        self.reset()

    @property
    def num_rules(self) -> int:
        """2**n, the length of ``strengths`` (the flow's rules, Table I)."""
        return self.settings.num_flow_rules

    def reset(self) -> None:
        """Forget the previous frame and flow (call at the start of every attempt)."""
        self._prev: np.ndarray | None = None
        self._flow: np.ndarray | None = None

    def yaw_change(self, action: int | None, measured_yaw_change_rad: float | None) -> float | None:
        """The yaw change of the last control period that the ``ego_motion`` setting picks:
        the one ``action`` commands, or the measured one; None when that one is not given."""
        if self.settings.ego_motion == "measured":
            return measured_yaw_change_rad
        return None if action is None else commanded_yaw_change(action, self.drive)

    def __call__(
        self,
        frame: np.ndarray,
        *,
        action: int | None = None,
        measured_yaw_change_rad: float | None = None,
    ) -> PerceptionOutput:
        """Perceive one camera frame.

        Parameters
        ----------
        frame : ndarray, uint8, shape (H, W, 3)
            RGB camera frame (gray (H, W) frames work too).
        action : int, optional
            The action (0 = a1 … 3 = a4) applied between the previous frame and this one;
            None on the first frame after :meth:`reset` or when unknown.
        measured_yaw_change_rad : float, optional
            The robot's measured yaw change over that control period (counter-clockwise),
            used when ``ego_motion`` is "measured".

        Returns
        -------
        PerceptionOutput
            On the first frame after :meth:`reset`: zero flow, zero densities and the
            strengths of all-zero densities (the all-"thin" rule fires alone). Without a
            known yaw change, "ego" is "pyramid" and translational densities are total ones.
        """
        s = self.settings
        curr = gray_downsampled(frame, s.flow_grid_factor)
        rotation = None
        if self._prev is None:
            flow = np.zeros((2, *curr.shape), dtype=np.float32)
        else:
            yaw = self.yaw_change(action, measured_yaw_change_rad)
            rotation = None if yaw is None else self._rotational_flow(curr.shape, yaw)
            if s.flow_method == "ego":
                start = rotation if yaw else None
            else:
                start = self._flow if s.warm_start else None
            flow = _flow_on_grid(self._prev, curr, s, start)
        self._prev, self._flow = curr, flow
        seen = flow if s.densities == "total" or rotation is None else flow - rotation
        densities = region_densities(seen, s.num_regions)
        strengths = firing_strengths(
            densities,
            t_norm=s.t_norm,
            thin_full=s.thin_full,
            thin_zero=s.thin_zero,
            shape=s.membership_shape,
        )
        return PerceptionOutput(flow=flow, densities=densities, strengths=strengths,
                                rotational_flow=rotation)

    def _rotational_flow(self, shape: tuple[int, int], yaw_change_rad: float) -> np.ndarray:
        if self._rotation is None or self._rotation.shape != tuple(shape):
            self._rotation = RotationalFlow(shape, fov_deg=self.camera_fov_deg,
                                            factor=self.settings.flow_grid_factor)
        return self._rotation(yaw_change_rad)
