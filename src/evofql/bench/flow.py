"""``evofql bench flow``: our Horn–Schunck against pyoptflow and OpenCV, in one run.

Every method runs on the same frames, single-threaded (``cv2.setNumThreads(1)``; our numba
kernels are serial), with ``--repeats`` timings of which the median is reported, as ms per
frame and as a ratio to our ``horn_schunck`` at its defaults. Accuracy is the mean endpoint
error (px) against the known motion of synthetic textured pairs (:func:`synthetic_pair`),
away from a border of 16 px. pyoptflow is given the same intensity scale (0–255), α and
iteration count as ours.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from evofql.perception.horn_schunck import horn_schunck, to_gray
from evofql.perception.pipeline import PerceptionSettings, estimate_flow
from evofql.training.files import write_atomic

MOTIONS = {
    "shift 0.5 px": ("shift", 0.5),
    "shift 3 px": ("shift", 3.0),
    "rotation 2°": ("rotation", 2.0),
    "zoom 2 %": ("zoom", 1.02),
}
"""The synthetic motions the bench scores: kind and amount (px, degrees, scale)."""
BORDER_PX = 16
"""Pixels next to the frame edge left out of the endpoint error."""


def texture(
    x: np.ndarray,
    y: np.ndarray,
    *,
    seed: int = 0,
    num_waves: int = 24,
    wavelengths: tuple[float, float] = (6.0, 40.0),
) -> np.ndarray:
    """A smooth random texture on 0–255, defined at any real coordinates (so moved frames are
    exact, with no interpolation error): a sum of plane waves of 6–40 px wavelength.

    Parameters
    ----------
    x, y : ndarray
        Coordinates in pixels (columns, rows), broadcastable.
    seed : int
        Seed of the waves.
    num_waves : int
        Number of plane waves.
    wavelengths : (float, float)
        Range of the (uniformly drawn) wavelengths in px.

    Returns
    -------
    ndarray, float64, broadcast shape of ``x`` and ``y``
    """
    rng = np.random.default_rng(seed)
    value = np.zeros(np.broadcast(x, y).shape)
    for _ in range(num_waves):
        angle = rng.uniform(0, np.pi)
        k = 2 * np.pi / rng.uniform(*wavelengths)
        phase = rng.uniform(0, 2 * np.pi)
        value += np.sin(k * (np.cos(angle) * x + np.sin(angle) * y) + phase)
    return 127.5 + 127.5 * value / np.abs(value).max()


def synthetic_pair(
    kind: str,
    amount: float,
    *,
    size: int = 256,
    seed: int = 0,
    wavelengths: tuple[float, float] = (6.0, 40.0),
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two uint8 RGB frames related by a known motion, and the true flow.

    Parameters
    ----------
    kind : {"shift", "rotation", "zoom"}
        Horizontal shift by ``amount`` px, rotation by ``amount`` degrees about the centre,
        or zoom by the factor ``amount`` about the centre.
    amount : float
    size : int
        Frames are ``size`` × ``size``.
    seed : int
        Texture seed.
    wavelengths : (float, float)
        Wavelength range of the texture's plane waves in px (:func:`texture`).

    Returns
    -------
    prev, curr : ndarray, uint8, shape (size, size, 3)
    flow : ndarray, float64, shape (2, size, size)
        True (u, v) at every pixel of ``prev``: ``curr(x + u, y + v) = prev(x, y)``.
    """
    rows, cols = np.mgrid[0:size, 0:size].astype(np.float64)
    centre = (size - 1) / 2
    matrix = _motion_matrix(kind, amount)
    inverse = np.linalg.inv(matrix)
    offset = np.array([cols - centre, rows - centre])
    source = np.tensordot(inverse, offset, axes=1) + centre
    shift = np.array([amount, 0.0]) if kind == "shift" else np.zeros(2)
    prev = texture(cols, rows, seed=seed, wavelengths=wavelengths)
    curr = texture(source[0] - shift[0], source[1] - shift[1], seed=seed, wavelengths=wavelengths)
    flow = np.tensordot(matrix, offset, axes=1) - offset + shift[:, None, None]
    return _rgb(prev), _rgb(curr), flow


def _motion_matrix(kind: str, amount: float) -> np.ndarray:
    if kind == "shift":
        return np.eye(2)
    if kind == "rotation":
        c, s = np.cos(np.radians(amount)), np.sin(np.radians(amount))
        return np.array([[c, -s], [s, c]])
    if kind == "zoom":
        return amount * np.eye(2)
    raise ValueError(f"unknown motion {kind!r}")


def _rgb(gray: np.ndarray) -> np.ndarray:
    return np.repeat(np.clip(np.rint(gray), 0, 255).astype(np.uint8)[..., None], 3, axis=2)


def endpoint_error(flow: np.ndarray, truth: np.ndarray, *, border: int = BORDER_PX) -> float:
    """Mean ‖flow − truth‖ in px over the pixels at least ``border`` from the edge.

    ``flow`` may be coarser than ``truth`` by an integer factor (the pipeline downsamples);
    ``truth`` is then block-averaged to it.
    """
    factor = truth.shape[1] // flow.shape[1]
    if factor > 1:
        h, w = flow.shape[1:]
        truth = truth[:, : h * factor, : w * factor].reshape(2, h, factor, w, factor).mean((2, 4))
    b = max(1, border // factor)
    diff = flow[:, b:-b, b:-b] - truth[:, b:-b, b:-b]
    return float(np.hypot(diff[0], diff[1]).mean())


def methods(
    settings: PerceptionSettings,
) -> dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]]:
    """The flow methods compared, each (prev_gray, curr_gray) → flow (2, h, w) in px/frame."""
    import cv2
    from pyoptflow import HornSchunck

    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)

    def cv_flow(flow):
        return np.moveaxis(flow, 2, 0)

    return {
        "ours: horn_schunck defaults": lambda p, c: horn_schunck(p, c),
        "ours: pipeline default": lambda p, c: estimate_flow(p, c, settings),
        "pyoptflow.HornSchunck": lambda p, c: np.stack(HornSchunck(p, c, alpha=1.0, Niter=100)),
        "cv2 Farneback": lambda p, c: cv_flow(
            cv2.calcOpticalFlowFarneback(
                p.astype(np.uint8), c.astype(np.uint8), None, 0.5, 3, 15, 3, 5, 1.2, 0
            )
        ),
        "cv2 DIS medium": lambda p, c: cv_flow(
            dis.calc(p.astype(np.uint8), c.astype(np.uint8), None)
        ),
    }


def median_ms(method, prev, curr, repeats: int) -> float:
    """Median wall time in ms of ``method(prev, curr)`` over ``repeats`` calls, after a warm-up."""
    method(prev, curr)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        method(prev, curr)
        times.append(time.perf_counter() - start)
    return 1e3 * float(np.median(times))


def run_bench(*, repeats: int, size: int) -> list[dict]:
    """Time and score every method; one row per method.

    Returns
    -------
    list of dict
        ``name``, ``ms``, ``ratio`` (its time / our defaults' time; pyoptflow's is the
        speed-up we claim) and ``epe`` (dict motion → mean endpoint error, px).
    """
    import cv2


    cv2.setNumThreads(1)
    settings = PerceptionSettings()
    pairs = {
        name: synthetic_pair(kind, amount, size=size) for name, (kind, amount) in MOTIONS.items()
    }
    gray = {name: (to_gray(p), to_gray(c), truth) for name, (p, c, truth) in pairs.items()}
    timing_prev, timing_curr, _ = gray["shift 3 px"]
    rows = []
    for name, method in methods(settings).items():
        ms = median_ms(method, timing_prev, timing_curr, repeats)
        epe = {m: endpoint_error(method(p, c), t) for m, (p, c, t) in gray.items()}
        rows.append({"name": name, "ms": ms, "epe": epe})
    for row in rows:
        row["ratio"] = row["ms"] / rows[0]["ms"]
    return rows


def agreement_with_pyoptflow(*, size: int) -> float:
    """Largest |ours − pyoptflow| in px over the whole frame, both with zero boundaries,
    α = 1, 100 iterations, on the 0.5 px shift pair."""
    from pyoptflow import HornSchunck


    prev, curr, _ = synthetic_pair("shift", 0.5, size=size)
    p, c = to_gray(prev), to_gray(curr)
    ours = horn_schunck(p, c, boundary="zero")
    theirs = np.stack(HornSchunck(p, c, alpha=1.0, Niter=100))
    return float(np.abs(ours - theirs).max())


def run(args) -> int:
    """Entry point of ``evofql bench flow``."""
    from rich.console import Console
    from rich.table import Table

    rows = run_bench(repeats=args.repeats, size=args.size)
    table = Table(title=f"optical flow, {args.size}×{args.size}, median of {args.repeats}")
    table.add_column("method")
    table.add_column("ms/frame", justify="right")
    table.add_column("× ours", justify="right")
    for motion in MOTIONS:
        table.add_column(f"EPE {motion}", justify="right")
    for row in rows:
        epe = [f"{row['epe'][m]:.3f}" for m in MOTIONS]
        table.add_row(row["name"], f"{row['ms']:.2f}", f"{row['ratio']:.1f}", *epe)
    console = Console(width=120)
    console.print(table)
    difference = agreement_with_pyoptflow(size=args.size)
    console.print(f"max |ours − pyoptflow| with zero boundaries: {difference:.2e} px")
    if args.json is not None:
        document = {"size": args.size, "repeats": args.repeats, "methods": rows,
                    "max_difference_from_pyoptflow_px": difference}
        write_atomic(args.json, json.dumps(document, indent=1) + "\n")
    return 0


def register(subparsers) -> None:
    """Add ``flow`` to ``evofql bench``."""
    parser = subparsers.add_parser("flow", help="Horn–Schunck vs pyoptflow and OpenCV")
    parser.add_argument("--repeats", type=int, default=20, help="timed calls per method")
    parser.add_argument("--size", type=int, default=256, help="frame side in pixels")
    parser.add_argument("--json", type=Path, default=None, metavar="PATH",
                        help="also write the table as JSON to PATH (e.g. results/speed/"
                             "flow.json, which docs/speed.md is generated from)")
    parser.set_defaults(run=run)
