"""The true image motion between two camera frames, from the depth buffer and camera poses.

What the flow of eq. (1) should measure (Section II.B, Fig. 1b): where each surface point seen
at step t appears at step t + 1. Every pixel of the depth buffer at t is lifted to its 3-D
point through the pinhole camera the frames are rendered with, moved into the camera of
t + 1, and projected again; the difference of the two pixel positions is the exact motion.

Camera model (MuJoCo's, and the one :mod:`evofql.sim.mjcf` builds): a square image of H × W
pixels with vertical field of view ``fov``, focal length f = (H / 2) / tan(fov / 2) px;
camera axes x right, y up, looking along −z; pixel (row i, column j) has its centre at
x / (−z) = (j + ½ − W / 2) / f and y / (−z) = (H / 2 − i − ½) / f. Depth is the distance
along the optical axis (−z), in metres, as MuJoCo's depth rendering returns it.

Flow convention as in :mod:`evofql.perception.horn_schunck`: ``flow[0]`` = u (columns, to
the right), ``flow[1]`` = v (rows, downwards), px per frame, at the pixels of frame t.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from evofql.perception.regions import strip_bounds

OCCLUSION_TOLERANCE = 0.03
"""Relative depth difference above which a point is taken as hidden at t + 1."""


@dataclass(frozen=True)
class CameraPose:
    """Where the camera is: its optical centre and its axes in the world."""

    position: np.ndarray
    """Optical centre, metres, shape (3,)."""
    rotation: np.ndarray
    """Shape (3, 3): columns are the camera's x (right), y (up) and z (backwards) axes."""


@dataclass(frozen=True)
class GroundTruth:
    """The true motion of every pixel of frame t, and which pixels it is meaningful for."""

    flow: np.ndarray
    """True (u, v), float64, shape (2, H, W), px per frame, at every pixel (where nothing
    is seen, that of a point on the far plane; 0 for points that pass behind the camera)."""
    valid: np.ndarray
    """bool, shape (H, W): a textured surface is seen at t and is still visible at t + 1
    (in front of the camera, inside the frame, not hidden behind something nearer)."""
    depth: np.ndarray
    """Depth at t along the optical axis, metres, float32, shape (H, W)."""


def focal_length_px(fov_deg: float, height: int) -> float:
    """Focal length f in pixels of a camera with vertical field of view ``fov_deg``."""
    if not 0 < fov_deg < 180:
        raise ValueError(f"the camera field of view must be in (0, 180) degrees, got {fov_deg}")
    return (height / 2) / math.tan(math.radians(fov_deg) / 2)


def normalized_coordinates(
    shape: tuple[int, int], fov_deg: float, *, factor: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """The image-plane coordinates x / (−z), y / (−z) of pixel centres (module docstring).

    Parameters
    ----------
    shape : (int, int)
        (rows, columns) of the grid.
    fov_deg : float
        Vertical field of view of the full frame.
    factor : int
        The grid is the full frame downsampled by ``factor`` × ``factor`` block means, so a
        grid pixel is the centre of its block; the full frame is ``factor`` × ``shape``.

    Returns
    -------
    x : ndarray, float64, shape (W,)
        Per column, positive to the right.
    y : ndarray, float64, shape (H,)
        Per row, positive upwards (row 0 is the top).
    """
    rows, cols = shape
    f = focal_length_px(fov_deg, rows * factor)
    x = (factor * (np.arange(cols) + 0.5) - cols * factor / 2) / f
    y = (rows * factor / 2 - factor * (np.arange(rows) + 0.5)) / f
    return x, y


def image_motion(
    depth: np.ndarray,
    before: CameraPose,
    after: CameraPose,
    *,
    fov_deg: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Exact image motion of every pixel of a frame, given its depth and two camera poses.

    Parameters
    ----------
    depth : ndarray, shape (H, W)
        Depth along the optical axis at ``before``, metres (module docstring).
    before, after : CameraPose
        The camera at t and at t + 1.
    fov_deg : float
        Vertical field of view of the frames.

    Returns
    -------
    flow : ndarray, float64, shape (2, H, W)
        (u, v) in px per frame.
    depth_after : ndarray, float64, shape (H, W)
        Depth of the same points in the camera at t + 1 (≤ 0: behind it).
    """
    depth = np.asarray(depth, dtype=np.float64)
    if depth.ndim != 2:
        raise ValueError(f"depth must have shape (H, W), got {depth.shape}")
    rows, cols = depth.shape
    f = focal_length_px(fov_deg, rows)
    x, y = normalized_coordinates(depth.shape, fov_deg)
    # Point in camera t: depth · (x, y, −1); into camera t + 1: Rₐᵀ (R_b p + c_b − c_a).
    turn = after.rotation.T @ before.rotation
    shift = after.rotation.T @ (np.asarray(before.position) - np.asarray(after.position))
    px, py, pz = depth * x[None, :], depth * y[:, None], -depth
    q = [turn[k, 0] * px + turn[k, 1] * py + turn[k, 2] * pz + shift[k] for k in range(3)]
    depth_after = -q[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        col_after = f * q[0] / depth_after + cols / 2 - 0.5
        row_after = rows / 2 - 0.5 - f * q[1] / depth_after
    u = col_after - np.arange(cols)[None, :]
    v = row_after - np.arange(rows)[:, None]
    flow = np.stack((u, v))
    flow[:, ~(depth_after > 0)] = 0.0
    return flow, depth_after


def ground_truth(
    depth: np.ndarray,
    segmentation: np.ndarray,
    before: CameraPose,
    after: CameraPose,
    *,
    textured_ids: frozenset[int] | set[int],
    fov_deg: float,
    depth_after: np.ndarray | None = None,
) -> GroundTruth:
    """The true motion of frame t, masked to textured surfaces still visible at t + 1.

    Parameters
    ----------
    depth, segmentation : ndarray, shape (H, W)
        Depth (metres along the optical axis) and geom id per pixel at t.
    before, after : CameraPose
        The camera at t and t + 1.
    textured_ids : set of int
        Geom ids of the textured surfaces (the walls that carry a texture).
    fov_deg : float
        Vertical field of view of the frames.
    depth_after : ndarray, shape (H, W), optional
        The depth buffer at t + 1; with it, points hidden at t + 1 by something nearer
        (by more than :data:`OCCLUSION_TOLERANCE`) are left out of ``valid``.

    Returns
    -------
    GroundTruth
    """
    depth = np.asarray(depth, dtype=np.float32)
    if np.shape(segmentation) != depth.shape:
        raise ValueError(
            f"segmentation {np.shape(segmentation)} and depth {depth.shape} differ in shape")
    flow, predicted = image_motion(depth, before, after, fov_deg=fov_deg)
    rows, cols = depth.shape
    col = np.arange(cols)[None, :] + flow[0]
    row = np.arange(rows)[:, None] + flow[1]
    inside = (predicted > 0) & (col >= 0) & (col <= cols - 1) & (row >= 0) & (row <= rows - 1)
    valid = np.isin(segmentation, list(textured_ids)) & inside
    if depth_after is not None:
        j = np.clip(np.rint(col), 0, cols - 1).astype(int)
        i = np.clip(np.rint(row), 0, rows - 1).astype(int)
        seen = np.asarray(depth_after, dtype=np.float64)[i, j]
        valid &= seen >= predicted * (1 - OCCLUSION_TOLERANCE)
    return GroundTruth(flow=flow, valid=valid, depth=depth)


def region_nearest_depth(depth: np.ndarray, mask: np.ndarray, num_regions: int = 3) -> np.ndarray:
    """The depth of the nearest masked pixel in each vertical strip (the regions of eq. (3)).

    Parameters
    ----------
    depth : ndarray, shape (H, W)
        Depth, metres.
    mask : ndarray, bool, shape (H, W)
        The pixels that count (e.g. :attr:`GroundTruth.valid`).
    num_regions : int
        Number of strips, left to right.

    Returns
    -------
    ndarray, float64, shape (n,)
        Minimum depth per strip; ``inf`` where the strip has no masked pixel.
    """
    bounds = strip_bounds(depth.shape[1], num_regions)
    masked = np.where(mask, np.asarray(depth, dtype=np.float64), np.inf)
    return np.array([masked[:, a:b].min() for a, b in itertools.pairwise(bounds)])
