"""``evofql bench perception``: each flow method scored against the true image motion.

For every scenario asked for, the scripted drive of :mod:`evofql.perception.scripted_drive` (a
fixed mix of a1–a4) is driven once in MuJoCo; at each step every method perceives the
same frame and is scored against the ground truth from the depth buffer and the camera
poses (:mod:`evofql.perception.accuracy`: relative EPE on textured pixels, sign agreement of
the regions' mean u, correlation of region ‖flow‖, left/right order, and how well total and
translational densities rank the nearest wall). ms/frame is the median wall time of the
method's whole perception of a frame (gray, flow, densities, strengths) on one core
(``cv2.setNumThreads(1)``; the numba kernels are serial), and its ratio to the pyramid
measured in the same run. Translational densities subtract the rotational flow of the
row's own yaw source: the pipeline rows' ``ego_motion`` (measured for all but "ego,
commanded"), the measured yaw change for the OpenCV rows. Two reference rows: "measured
rotation only" reports the predicted rotational flow and nothing else (what the "ego" warm
start alone would give); "truth" is the ground truth itself, zero off the valid textured
pixels, for the nearness columns.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from evofql.perception.accuracy import AccuracySummary, StepScores, score_step, summarize
from evofql.perception.egomotion import RotationalFlow
from evofql.perception.horn_schunck import to_gray
from evofql.perception.pipeline import FlowPerception, PerceptionSettings
from evofql.perception.scripted_drive import DriveStep, drive_with_truth
from evofql.training.files import write_atomic
from evofql.world import robot

SCENARIOS = ("curve", "s-curve", "maze")
TARGETS = {"sign_agreement": 0.97, "magnitude_correlation": 0.9, "relative_epe": 0.2,
           "ms": 1.5}
"""The targets for the ego-motion-compensated flow (relative EPE and ms: at most)."""
PEER = "pyramid"
"""The row every ms/frame is compared with."""


@dataclass
class Result:
    """One method on one scenario."""

    name: str
    summary: AccuracySummary
    ms: float


class PipelineRow:
    """A :class:`FlowPerception` with ``settings``, fed the drive's actions and yaw changes."""

    def __init__(self, settings: PerceptionSettings, fov_deg: float):
        self.perception = FlowPerception(settings, camera_fov_deg=fov_deg)

    def __call__(self, step: DriveStep) -> tuple[np.ndarray, np.ndarray | None]:
        if step.action is None:
            self.perception.reset()
        out = self.perception(step.frame, action=step.action,
                              measured_yaw_change_rad=step.measured_yaw_change_rad)
        return out.flow, out.rotational_flow


class OpenCVRow:
    """An OpenCV flow on the full gray frame (timed: gray and flow), with the rotational
    flow of the measured yaw change for the translational densities (as the pipeline's
    default ``ego_motion``)."""

    def __init__(self, flow: Callable[[np.ndarray, np.ndarray], np.ndarray], fov_deg: float):
        self.flow = flow
        self.rotation = RotationalFlow(robot.CAMERA_RESOLUTION, fov_deg=fov_deg)
        self.prev: np.ndarray | None = None

    def __call__(self, step: DriveStep) -> tuple[np.ndarray, np.ndarray | None]:
        curr = np.clip(np.rint(to_gray(step.frame)), 0, 255).astype(np.uint8)
        prev, self.prev = self.prev, curr
        if step.action is None:
            return np.zeros((2, *curr.shape), dtype=np.float32), None
        flow = np.moveaxis(self.flow(prev, curr), 2, 0)
        return flow, self.rotation(step.measured_yaw_change_rad)


class RotationOnlyRow:
    """No flow estimation at all: the rotational flow of the measured yaw change, on the
    pipeline's grid (what the "ego" warm start alone would report)."""

    def __init__(self, fov_deg: float, factor: int):
        height, width = robot.CAMERA_RESOLUTION
        self.rotation = RotationalFlow((height // factor, width // factor), fov_deg=fov_deg,
                                       factor=factor)

    def __call__(self, step: DriveStep) -> tuple[np.ndarray, np.ndarray | None]:
        if step.measured_yaw_change_rad is None:
            return np.zeros((2, *self.rotation.shape), dtype=np.float32), None
        rotation = self.rotation(step.measured_yaw_change_rad)
        return rotation, rotation


class TruthRow:
    """The ground truth itself (zero off the valid textured pixels), with the rotational
    flow of the measured yaw change."""

    def __init__(self, fov_deg: float):
        self.rotation = RotationalFlow(robot.CAMERA_RESOLUTION, fov_deg=fov_deg)

    def __call__(self, step: DriveStep) -> tuple[np.ndarray, np.ndarray | None]:
        if step.truth is None:
            return np.zeros((2, *robot.CAMERA_RESOLUTION), dtype=np.float32), None
        flow = np.where(step.truth.valid, step.truth.flow, 0.0)
        return flow, np.where(step.truth.valid, self.rotation(step.measured_yaw_change_rad), 0.0)


def methods(fov_deg: float) -> dict[str, Callable[[DriveStep], tuple]]:
    """The rows of the bench, each a fresh stateful method: step → (flow, rotational flow)."""
    import cv2

    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)

    def farneback(p, c):
        return cv2.calcOpticalFlowFarneback(p, c, None, 0.5, 3, 15, 3, 5, 1.2, 0)

    def pipeline(**settings):
        return PipelineRow(PerceptionSettings(**settings), fov_deg)

    return {
        "classic HS 256² (paper)": pipeline(flow_method="classic"),
        PEER: pipeline(flow_method="pyramid"),
        "ego, commanded": pipeline(flow_method="ego", ego_motion="commanded"),
        "ego, measured": pipeline(flow_method="ego", ego_motion="measured"),
        "measured rotation only": RotationOnlyRow(fov_deg, PerceptionSettings().downsample),
        "cv2 DIS medium": OpenCVRow(lambda p, c: dis.calc(p, c, None), fov_deg),
        "cv2 Farneback": OpenCVRow(farneback, fov_deg),
        "truth": TruthRow(fov_deg),
    }


def run_scenario(scenario: str, steps: int, fov_deg: float,
                 num_regions: int = 3) -> list[Result]:
    """Drive ``scenario`` for ``steps`` frames and score every method on each step."""
    rows = methods(fov_deg)
    scores: dict[str, list[StepScores]] = {name: [] for name in rows}
    seconds: dict[str, list[float]] = {name: [] for name in rows}
    for step in drive_with_truth(scenario, steps, camera_fov_deg=fov_deg):
        for name, method in rows.items():
            start = time.perf_counter()
            flow, rotation = method(step)
            elapsed = time.perf_counter() - start
            if step.truth is not None:
                seconds[name].append(elapsed)
                scores[name].append(score_step(flow, rotation, step.truth, num_regions))
    return [Result(name, summarize(scores[name]), 1e3 * float(np.median(seconds[name])))
            for name in rows]


def meets_targets(result: Result) -> bool:
    """Whether a row meets :data:`TARGETS`."""
    s = result.summary
    return (s.sign_agreement >= TARGETS["sign_agreement"]
            and s.magnitude_correlation >= TARGETS["magnitude_correlation"]
            and s.relative_epe <= TARGETS["relative_epe"] and result.ms <= TARGETS["ms"])


def run(args) -> int:
    """Entry point of ``evofql bench perception``."""
    import cv2
    from rich.console import Console
    from rich.table import Table

    if args.steps < 3:
        raise ValueError(f"--steps must be at least 3, got {args.steps}")
    cv2.setNumThreads(1)
    console = Console(width=140)
    document = {"steps": args.steps, "fov_deg": args.fov, "peer": PEER, "targets": TARGETS,
                "scenarios": {}}
    for scenario in args.scenarios:
        results = run_scenario(scenario, args.steps, args.fov)
        peer_ms = next(r.ms for r in results if r.name == PEER)
        document["scenarios"][scenario] = [
            {"name": r.name, "ms": r.ms, "ratio": r.ms / peer_ms, "meets": meets_targets(r),
             **{k: None if np.isnan(v) else v for k, v in asdict(r.summary).items()}}
            for r in results]
        table = Table(title=f"perception vs depth-buffer truth: {scenario}, {args.steps} steps "
                            f"of the scripted drive, fov {args.fov:g}°, one core")
        for column in ("method", "rel EPE", "sign u", "|flow| r", "L/R order",
                       "near ρ total", "near ρ transl", "ms/frame", f"× {PEER}", "targets"):
            table.add_column(column, justify="left" if column == "method" else "right")
        for r in results:
            s = r.summary
            truth = r.name == "truth"
            scores = [] if truth else [_fixed(s.relative_epe), _percent(s.sign_agreement),
                                       _fixed(s.magnitude_correlation),
                                       _percent(s.order_agreement)]
            timing = [] if truth else [f"{r.ms:.2f}", f"{r.ms / peer_ms:.2f}",
                                       "meets" if meets_targets(r) else "misses"]
            table.add_row(r.name, *(scores or ["–"] * 4), _fixed(s.nearness_total),
                          _fixed(s.nearness_translational), *(timing or ["–"] * 3))
        console.print(table)
    console.print(f"targets: sign u ≥ {100 * TARGETS['sign_agreement']:.0f} %, "
                  f"|flow| r ≥ {TARGETS['magnitude_correlation']}, rel EPE ≤ "
                  f"{TARGETS['relative_epe']}, ≤ {TARGETS['ms']} ms/frame")
    if args.json is not None:
        write_atomic(args.json, json.dumps(document, indent=1) + "\n")
    return 0


def _fixed(value: float) -> str:
    return "–" if np.isnan(value) else f"{value:.2f}"


def _percent(share: float) -> str:
    return "–" if np.isnan(share) else f"{100 * share:.0f} %"


def register(subparsers) -> None:
    """Add ``perception`` to ``evofql bench``."""
    parser = subparsers.add_parser("perception",
                                   help="flow methods scored against depth-buffer truth")
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS),
                        help="scenario names or files (default: curve s-curve maze)")
    parser.add_argument("--steps", type=int, default=240, help="frames of the drive (default 240)")
    parser.add_argument("--fov", type=float, default=robot.CAMERA_FOV_DEG,
                        help="camera field of view in degrees (default 60)")
    parser.add_argument("--json", type=Path, default=None, metavar="PATH",
                        help="also write the tables as JSON to PATH (e.g. results/speed/"
                             "perception.json, which docs/speed.md is generated from)")
    parser.set_defaults(run=run)
