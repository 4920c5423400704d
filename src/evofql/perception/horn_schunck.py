"""Horn–Schunck optical flow (Section II.B, eq. (1)), compiled with numba.

Classic Horn & Schunck (1981): the brightness derivatives E_x, E_y, E_t are the averages of
the four first differences in a 2 × 2 × 2 cube of the two frames, the flow is relaxed by
Jacobi iterations

    ū = neighbour average of u (weights 1/6 on the 4 edge neighbours, 1/12 on the 4 corners),
    u ← ū − E_x (E_x ū + E_y v̄ + E_t) / (α² + E_x² + E_y²),    and the same for v with E_y.

Conventions
-----------
* Axis order: ``flow[0]`` is u (along columns, x, positive to the right), ``flow[1]`` is v
  (along rows, y, positive downwards), in pixels per frame: ``curr(x + u, y + v) ≈ prev(x, y)``.
* Derivative cube: the cube of pixel (i, j) spans rows i − 1, i and columns j − 1, j of both
  frames (the choice of ``pyoptflow``, so both agree away from the border).
* Boundary handling (``boundary=``): ``"replicate"`` (default) extends both the frames and
  the flow by their edge values (a Neumann condition: no spurious gradient at the image edge,
  no flow pulled to zero there); ``"zero"`` extends them by zeros, which is what
  ``scipy.signal.convolve2d(..., "same")`` and hence ``pyoptflow.HornSchunck`` do.
* Intensity scale: frames are used at the scale they come in; uint8 frames (and the gray
  conversion of :func:`to_gray`) are on 0–255. α has the units of an intensity gradient
  (grey levels per pixel), so α = 1 on 0–255 is α = 1/255 on 0–1 frames. Small α trusts the
  data; large α smooths more and fills in untextured regions, at the cost of slower
  convergence.
* Nothing gives NaN: α must be > 0, so every denominator α² + E_x² + E_y² is > 0. A constant
  pair has E = 0 everywhere and gives exactly zero flow (from a zero start).

Coarse-to-fine (``levels`` > 1): single-scale HS linearises the brightness constancy
E(x + u) ≈ E(x) + ∇E·u, which fails for motions of several pixels (it underestimates them).
The pyramid halves the frames ``levels − 1`` times by 2 × 2 block means, solves on the
coarsest, and at each finer level warps ``curr`` back by the upsampled flow (bilinear) and
runs the same Jacobi iterations on the linearisation about that flow.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit

Boundary = Literal["replicate", "zero"]


def to_gray(frame: np.ndarray) -> np.ndarray:
    """Grayscale float32 image of a frame, at the frame's own intensity scale.

    Parameters
    ----------
    frame : ndarray, shape (H, W) or (H, W, 3)
        A gray image or an RGB image of any real dtype (uint8 gives 0–255).

    Returns
    -------
    ndarray, float32, shape (H, W)
        ``0.299 R + 0.587 G + 0.114 B`` (BT.601), or the gray image itself.
    """
    frame = np.asarray(frame)
    if frame.ndim == 2:
        return np.ascontiguousarray(frame, dtype=np.float32)
    if frame.ndim == 3 and frame.shape[2] == 3:
        return _rgb_to_gray(np.ascontiguousarray(frame))
    raise ValueError(f"expected a frame of shape (H, W) or (H, W, 3), got {frame.shape}")


@njit(cache=True)
def _rgb_to_gray(frame):
    h, w = frame.shape[0], frame.shape[1]
    out = np.empty((h, w), dtype=np.float32)
    for i in range(h):
        for j in range(w):
            out[i, j] = (
                np.float32(0.299) * frame[i, j, 0]
                + np.float32(0.587) * frame[i, j, 1]
                + np.float32(0.114) * frame[i, j, 2]
            )
    return out


def gray_downsampled(frame: np.ndarray, factor: int) -> np.ndarray:
    """``downsample(to_gray(frame), factor)`` in one pass over the frame, bit for bit.

    The gray value of every pixel is rounded to float32 and summed into its block in the
    same order as the two steps do, without the full-resolution gray image in between.

    Parameters
    ----------
    frame : ndarray, shape (H, W) or (H, W, 3)
        As for :func:`to_gray`.
    factor : int ≥ 1

    Returns
    -------
    ndarray, float32, shape (H // factor, W // factor)
    """
    frame = np.asarray(frame)
    if frame.ndim != 3 or factor == 1:
        return downsample(to_gray(frame), factor)
    if frame.shape[2] != 3:
        raise ValueError(f"expected a frame of shape (H, W) or (H, W, 3), got {frame.shape}")
    if factor < 1:
        raise ValueError(f"downsample factor must be >= 1, got {factor}")
    return _rgb_block_mean(np.ascontiguousarray(frame), factor)


@njit(cache=True)
def _rgb_block_mean(frame, factor):
    h, w = frame.shape[0] // factor, frame.shape[1] // factor
    out = np.empty((h, w), dtype=np.float32)
    scale = np.float32(1.0 / (factor * factor))
    gray = np.empty((factor, w * factor), dtype=np.float32)  # one band of gray rows
    for i in range(h):
        for a in range(factor):
            row = frame[i * factor + a]
            for b in range(w * factor):
                gray[a, b] = (np.float32(0.299) * row[b, 0] + np.float32(0.587) * row[b, 1]
                              + np.float32(0.114) * row[b, 2])
        if factor == 2:  # the pipeline's factor, unrolled: the same sums, twice as fast
            for j in range(w):
                total = np.float32(0.0) + gray[0, 2 * j]
                out[i, j] = (total + gray[0, 2 * j + 1] + gray[1, 2 * j] + gray[1, 2 * j + 1]
                             ) * scale
            continue
        for j in range(w):
            total = np.float32(0.0)
            for a in range(factor):
                for b in range(j * factor, (j + 1) * factor):
                    total += gray[a, b]
            out[i, j] = total * scale
    return out


def downsample(image: np.ndarray, factor: int) -> np.ndarray:
    """Block mean of ``factor`` × ``factor`` pixels (the remainder rows/columns are dropped).

    Parameters
    ----------
    image : ndarray, shape (H, W)
    factor : int ≥ 1

    Returns
    -------
    ndarray, float32, shape (H // factor, W // factor)
    """
    if factor == 1:
        return np.ascontiguousarray(image, dtype=np.float32)
    return _block_mean(np.ascontiguousarray(image, dtype=np.float32), factor)


@njit(cache=True)
def _block_mean(image, factor):
    h, w = image.shape[0] // factor, image.shape[1] // factor
    out = np.empty((h, w), dtype=np.float32)
    scale = np.float32(1.0 / (factor * factor))
    for i in range(h):
        if factor == 2:  # the pyramid's factor, unrolled: the same sums in the same order
            top, bottom = image[2 * i], image[2 * i + 1]
            for j in range(w):
                total = np.float32(0.0) + top[2 * j]
                out[i, j] = (total + top[2 * j + 1] + bottom[2 * j] + bottom[2 * j + 1]) * scale
            continue
        for j in range(w):
            total = np.float32(0.0)
            for a in range(i * factor, (i + 1) * factor):
                for b in range(j * factor, (j + 1) * factor):
                    total += image[a, b]
            out[i, j] = total * scale
    return out


def horn_schunck(
    prev: np.ndarray,
    curr: np.ndarray,
    *,
    alpha: float = 1.0,
    num_iter: int = 100,
    tol: float | None = None,
    initial_flow: np.ndarray | None = None,
    levels: int = 1,
    boundary: Boundary = "replicate",
) -> np.ndarray:
    """Horn–Schunck optical flow from ``prev`` to ``curr`` (eq. (1)).

    Parameters
    ----------
    prev, curr : ndarray, shape (H, W) or (H, W, 3)
        Consecutive frames, gray or RGB (converted by :func:`to_gray`), any real dtype, used
        at their own intensity scale (see the module docstring).
    alpha : float
        Smoothness weight α of eq. (1), > 0, in grey levels per pixel.
    num_iter : int
        Jacobi iterations (per pyramid level).
    tol : float, optional
        Stop a level early once no flow component changes by more than ``tol`` px in an
        iteration. None: always run ``num_iter``.
    initial_flow : ndarray, shape (2, H, W), optional
        Start of the iterations (warm start, e.g. the previous step's flow) and the point the
        brightness constancy is linearised about (``curr`` is warped back by it). None: zero.
    levels : int
        Pyramid levels; 1 is classic single-scale HS.
    boundary : {"replicate", "zero"}
        How frames and flow are extended past the border (module docstring).

    Returns
    -------
    flow : ndarray, float32, shape (2, H, W)
        ``flow[0]`` = u (x, along columns), ``flow[1]`` = v (y, along rows), px per frame.

    References
    ----------
    B. K. P. Horn and B. G. Schunck, "Determining optical flow", Artificial Intelligence 17
    (1981) 185–203.
    """
    prev_gray, curr_gray = to_gray(prev), to_gray(curr)
    _check_inputs(prev_gray, curr_gray, alpha, num_iter, levels, boundary)
    shape = prev_gray.shape
    if initial_flow is None:
        flow = np.zeros((2, *shape), dtype=np.float32)
    else:
        flow = np.ascontiguousarray(initial_flow, dtype=np.float32)
        if flow.shape != (2, *shape):
            raise ValueError(f"initial_flow must have shape {(2, *shape)}, got {flow.shape}")
    prev_pyramid = _pyramid(prev_gray, levels)
    curr_pyramid = _pyramid(curr_gray, levels)
    flow = _shrink_flow(flow, prev_pyramid[-1].shape, levels - 1)
    tolerance = -1.0 if tol is None else float(tol)
    zero = boundary == "zero"
    for level in range(levels - 1, -1, -1):
        if level < levels - 1:
            flow = _grow_flow(flow, prev_pyramid[level].shape)
        flow = _solve_level(
            prev_pyramid[level], curr_pyramid[level], flow, alpha, num_iter, tolerance, zero
        )
    return flow


def _check_inputs(prev, curr, alpha, num_iter, levels, boundary) -> None:
    if prev.shape != curr.shape:
        raise ValueError(f"frames differ in shape: {prev.shape} and {curr.shape}")
    if not alpha > 0:
        raise ValueError(f"alpha must be > 0, got {alpha}")
    if num_iter < 0 or levels < 1:
        raise ValueError(f"need num_iter >= 0 and levels >= 1, got {num_iter}, {levels}")
    if boundary not in ("replicate", "zero"):
        raise ValueError(f"boundary must be 'replicate' or 'zero', got {boundary!r}")
    if min(prev.shape) >> (levels - 1) < 2:
        raise ValueError(f"{levels} pyramid levels are too many for frames of {prev.shape}")
    if not (np.isfinite(prev).all() and np.isfinite(curr).all()):
        raise ValueError("frames contain NaN or infinite values")


def _pyramid(image: np.ndarray, levels: int) -> list[np.ndarray]:
    """``[image, image/2, image/4, …]`` by 2 × 2 block means, ``levels`` images."""
    pyramid = [image]
    for _ in range(levels - 1):
        pyramid.append(downsample(pyramid[-1], 2))
    return pyramid


def _shrink_flow(flow: np.ndarray, shape: tuple[int, int], halvings: int) -> np.ndarray:
    """The full-resolution flow at the coarsest level: block means, vectors / 2**halvings."""
    if halvings == 0:
        return flow
    return _shrunk(flow, shape[0], shape[1], 2**halvings)


@njit(cache=True)
def _shrunk(flow, h, w, factor):
    out = np.empty((2, h, w), dtype=np.float32)
    for c in range(2):
        out[c] = _block_mean(flow[c], factor)[:h, :w] / np.float32(factor)
    return out


@njit(cache=True)
def _grow_flow(flow, shape):
    """Flow of a coarser level at the next finer level: nearest-neighbour ×2, vectors × 2."""
    h, w = flow.shape[1] - 1, flow.shape[2] - 1
    out = np.empty((2, shape[0], shape[1]), dtype=np.float32)
    for c in range(2):
        for i in range(shape[0]):
            for j in range(shape[1]):
                out[c, i, j] = 2 * flow[c, min(i // 2, h), min(j // 2, w)]
    return out


@njit(cache=True)
def _solve_level(prev, curr, flow, alpha, num_iter, tol, zero):
    """Jacobi iterations on one level, linearised about (and started from) ``flow``."""
    moving = np.any(flow)
    warped = _warp(curr, flow[0], flow[1]) if moving else curr
    ex, ey, et = _derivatives(prev, warped, zero)
    if moving:
        _shift_time_derivative(et, ex, ey, flow)
    return _jacobi(ex, ey, et, np.float32(alpha * alpha), flow, num_iter, tol, zero)


@njit(cache=True)
def _shift_time_derivative(et, ex, ey, flow):
    """E_t ← E_t − E_x u₀ − E_y v₀: the constraint linearised about the flow (u₀, v₀)."""
    h, w = et.shape
    for i in range(h):
        for j in range(w):
            et[i, j] -= ex[i, j] * flow[0, i, j] + ey[i, j] * flow[1, i, j]


@njit(cache=True)
def _derivatives(prev, curr, zero):
    """E_x, E_y, E_t (each (H, W)) from the 2 × 2 × 2 cube ending at each pixel."""
    h, w = prev.shape
    p = _pad_before(prev, zero)
    c = _pad_before(curr, zero)
    ex = np.empty((h, w), dtype=np.float32)
    ey = np.empty((h, w), dtype=np.float32)
    et = np.empty((h, w), dtype=np.float32)
    q = np.float32(0.25)
    for i in range(h):
        for j in range(w):
            a0, b0, c0, d0 = p[i, j], p[i, j + 1], p[i + 1, j], p[i + 1, j + 1]
            a1, b1, c1, d1 = c[i, j], c[i, j + 1], c[i + 1, j], c[i + 1, j + 1]
            ex[i, j] = q * ((b0 - a0) + (d0 - c0) + (b1 - a1) + (d1 - c1))
            ey[i, j] = q * ((c0 - a0) + (d0 - b0) + (c1 - a1) + (d1 - b1))
            et[i, j] = q * ((a1 - a0) + (b1 - b0) + (c1 - c0) + (d1 - d0))
    return ex, ey, et


@njit(cache=True)
def _pad_before(image, zero):
    """``image`` with one extra row on top and column on the left (zeros or edge values)."""
    h, w = image.shape
    out = np.zeros((h + 1, w + 1), dtype=np.float32)
    out[1:, 1:] = image
    if not zero:
        out[0, 1:] = image[0, :]
        out[:, 0] = out[:, 1]
    return out


@njit(cache=True, error_model="numpy")
def _jacobi(ex, ey, et, alpha2, flow, num_iter, tol, zero):
    """Jacobi relaxation of HS from ``flow`` (2, H, W); the buffers carry a ghost border.

    The denominators α² + E_x² + E_y² are > 0 (α > 0), so numpy's error model (no check for
    a zero divisor) gives the same quotients and lets their loop vectorise.
    """
    h, w = ex.shape
    inv = np.empty((h, w), dtype=np.float32)
    u = np.zeros((h + 2, w + 2), dtype=np.float32)
    v = np.zeros((h + 2, w + 2), dtype=np.float32)
    for i in range(h):
        for j in range(w):
            inv[i, j] = np.float32(1.0) / (alpha2 + ex[i, j] * ex[i, j] + ey[i, j] * ey[i, j])
            u[i + 1, j + 1] = flow[0, i, j]
            v[i + 1, j + 1] = flow[1, i, j]
    if not zero:
        _fill_ghosts(u)
        _fill_ghosts(v)
    u_next = u.copy()
    v_next = v.copy()
    for _ in range(num_iter):
        _sweep(u, v, u_next, v_next, ex, ey, et, inv)
        if not zero:
            _fill_ghosts(u_next)
            _fill_ghosts(v_next)
        converged = tol >= 0.0 and _max_change(u, v, u_next, v_next) <= tol
        u, u_next = u_next, u
        v, v_next = v_next, v
        if converged:
            break
    out = np.empty((2, h, w), dtype=np.float32)
    out[0] = u[1:-1, 1:-1]
    out[1] = v[1:-1, 1:-1]
    return out


@njit(cache=True)
def _sweep(u, v, u_next, v_next, ex, ey, et, inv):
    """One Jacobi iteration: ``u_next``, ``v_next`` from ``u``, ``v`` (all with ghosts)."""
    h, w = ex.shape
    edge = np.float32(1.0 / 6.0)
    corner = np.float32(1.0 / 12.0)
    for i in range(1, h + 1):
        um, uc, up = u[i - 1], u[i], u[i + 1]
        vm, vc, vp = v[i - 1], v[i], v[i + 1]
        exr, eyr, etr, invr = ex[i - 1], ey[i - 1], et[i - 1], inv[i - 1]
        un, vn = u_next[i], v_next[i]
        for j in range(1, w + 1):
            ub = edge * (um[j] + up[j] + uc[j - 1] + uc[j + 1]) + corner * (
                um[j - 1] + um[j + 1] + up[j - 1] + up[j + 1]
            )
            vb = edge * (vm[j] + vp[j] + vc[j - 1] + vc[j + 1]) + corner * (
                vm[j - 1] + vm[j + 1] + vp[j - 1] + vp[j + 1]
            )
            gx, gy = exr[j - 1], eyr[j - 1]
            t = (gx * ub + gy * vb + etr[j - 1]) * invr[j - 1]
            un[j] = ub - gx * t
            vn[j] = vb - gy * t


@njit(cache=True)
def _max_change(u, v, u_next, v_next):
    """Largest change of a flow component between two iterates."""
    return max(np.abs(u_next - u).max(), np.abs(v_next - v).max())


@njit(cache=True)
def _fill_ghosts(a):
    """Copy the edge values of the interior into the one-pixel ghost border."""
    h, w = a.shape[0] - 2, a.shape[1] - 2
    for j in range(1, w + 1):
        a[0, j] = a[1, j]
        a[h + 1, j] = a[h, j]
    for i in range(h + 2):
        a[i, 0] = a[i, 1]
        a[i, w + 1] = a[i, w]


@njit(cache=True)
def _warp(image, u, v):
    """``image`` sampled at (x + u, y + v), bilinear, coordinates clamped to the frame."""
    h, w = image.shape
    out = np.empty((h, w), dtype=np.float32)
    x_last, y_last = w - 1.0, h - 1.0
    x0_last = w - 2 if w > 1 else 0
    y0_last = h - 2 if h > 1 else 0
    for i in range(h):
        u_row, v_row, out_row = u[i], v[i], out[i]
        for j in range(w):
            # The clamps as branches rather than min/max: the same values, a sixth faster.
            x = j + u_row[j]
            x = x_last if x > x_last else (0.0 if x < 0.0 else x)
            y = i + v_row[j]
            y = y_last if y > y_last else (0.0 if y < 0.0 else y)
            x0 = min(int(x), x0_last)
            y0 = min(int(y), y0_last)
            fx = x - x0
            fy = y - y0
            x1 = min(x0 + 1, w - 1)
            y1 = min(y0 + 1, h - 1)
            above, below = image[y0], image[y1]
            top = (1 - fx) * above[x0] + fx * above[x1]
            bottom = (1 - fx) * below[x0] + fx * below[x1]
            out_row[j] = (1 - fy) * top + fy * bottom
    return out
