"""Horn–Schunck against synthetic ground truth, a plain NumPy reference and pyoptflow."""

import numpy as np
import pytest

from evofql.bench.flow import endpoint_error, synthetic_pair, texture
from evofql.perception import horn_schunck, to_gray
from evofql.perception.horn_schunck import downsample, gray_downsampled

INNER = slice(24, -24)


def numpy_reference(prev, curr, alpha, num_iter):
    """Classic HS written plainly: replicate boundaries, backward 2×2×2 cube, Jacobi."""
    p = np.pad(prev.astype(np.float64), ((1, 0), (1, 0)), mode="edge")
    c = np.pad(curr.astype(np.float64), ((1, 0), (1, 0)), mode="edge")

    def corners(a):
        return a[:-1, :-1], a[:-1, 1:], a[1:, :-1], a[1:, 1:]

    (a0, b0, c0, d0), (a1, b1, c1, d1) = corners(p), corners(c)
    ex = 0.25 * (b0 - a0 + d0 - c0 + b1 - a1 + d1 - c1)
    ey = 0.25 * (c0 - a0 + d0 - b0 + c1 - a1 + d1 - b1)
    et = 0.25 * (a1 - a0 + b1 - b0 + c1 - c0 + d1 - d0)
    kernel = np.array([[1, 2, 1], [2, 0, 2], [1, 2, 1]]) / 12
    u = np.zeros_like(ex)
    v = np.zeros_like(ex)
    for _ in range(num_iter):
        averages = []
        for f in (u, v):
            g = np.pad(f, 1, mode="edge")
            averages.append(
                sum(
                    kernel[i, j] * g[i : i + f.shape[0], j : j + f.shape[1]]
                    for i in range(3)
                    for j in range(3)
                )
            )
        ub, vb = averages
        t = (ex * ub + ey * vb + et) / (alpha**2 + ex**2 + ey**2)
        u, v = ub - ex * t, vb - ey * t
    return np.stack((u, v))


@pytest.mark.parametrize("shift", [0.5, 1.0])
def test_mean_flow_of_a_small_shift_is_within_two_percent(shift):
    prev, curr, _ = synthetic_pair("shift", shift, size=128, wavelengths=(10.0, 40.0))
    flow = horn_schunck(prev, curr, alpha=1.0, num_iter=200)
    assert flow[0][INNER, INNER].mean() == pytest.approx(shift, rel=0.02)
    assert abs(flow[1][INNER, INNER].mean()) < 0.02 * shift


def test_vertical_shift_is_v_along_rows():
    rows, cols = np.mgrid[0:128, 0:128].astype(float)
    flow = horn_schunck(texture(cols, rows), texture(cols, rows - 0.5), num_iter=200)
    assert flow[1][INNER, INNER].mean() == pytest.approx(0.5, rel=0.02)
    assert abs(flow[0][INNER, INNER].mean()) < 0.01


def test_pyramid_recovers_a_rotation_and_a_zoom():
    for kind, amount in [("rotation", 3.0), ("zoom", 1.04)]:
        prev, curr, truth = synthetic_pair(kind, amount, size=256)
        magnitude = np.hypot(*truth).mean()
        single = endpoint_error(horn_schunck(prev, curr), truth)
        pyramid = endpoint_error(horn_schunck(prev, curr, alpha=20, num_iter=30, levels=3), truth)
        assert pyramid < 0.1 * magnitude
        assert pyramid < 0.3 * single


def test_pyramid_recovers_a_large_shift_that_single_scale_underestimates():
    prev, curr, _ = synthetic_pair("shift", 6.0, size=256)
    single = horn_schunck(prev, curr)[0][INNER, INNER].mean()
    pyramid = horn_schunck(prev, curr, alpha=20, num_iter=30, levels=3)[0][INNER, INNER].mean()
    assert single < 0.5 * 6.0
    assert pyramid == pytest.approx(6.0, rel=0.05)


def test_zero_motion_gives_exactly_zero_flow():
    prev, _, _ = synthetic_pair("shift", 0.0, size=64)
    assert not np.any(horn_schunck(prev, prev.copy(), levels=2))


@pytest.mark.parametrize("value", [0, 255])
def test_constant_frames_give_zero_finite_flow(value):
    frame = np.full((32, 48, 3), value, dtype=np.uint8)
    other = np.full((32, 48, 3), 255 - value, dtype=np.uint8)
    assert not np.any(horn_schunck(frame, frame))
    flow = horn_schunck(frame, other, levels=2, boundary="zero")
    assert np.isfinite(flow).all()
    assert not np.any(horn_schunck(frame, other))  # replicate: no gradient anywhere


def test_dtypes_uint8_rgb_in_float_out():
    prev, curr, _ = synthetic_pair("shift", 0.5, size=64)
    from_rgb = horn_schunck(prev, curr)
    from_float = horn_schunck(to_gray(prev).astype(np.float64), to_gray(curr).astype(np.float64))
    assert from_rgb.dtype == np.float32 and from_rgb.shape == (2, 64, 64)
    np.testing.assert_allclose(from_rgb, from_float, atol=1e-5)
    assert to_gray(prev).dtype == np.float32
    assert to_gray(np.array([[[255, 0, 0]]], dtype=np.uint8))[0, 0] == pytest.approx(0.299 * 255)


def test_agrees_with_numpy_reference_everywhere():
    prev, curr, _ = synthetic_pair("rotation", 2.0, size=48)
    ours = horn_schunck(prev, curr, alpha=3.0, num_iter=40)
    reference = numpy_reference(to_gray(prev), to_gray(curr), 3.0, 40)
    assert np.abs(ours - reference).max() < 1e-3


def test_agrees_with_pyoptflow_with_zero_boundaries():
    hornschunck = pytest.importorskip("pyoptflow").HornSchunck
    prev, curr, _ = synthetic_pair("shift", 0.5, size=64)
    p, c = to_gray(prev), to_gray(curr)
    theirs = np.stack(hornschunck(p, c, alpha=1.0, Niter=100))
    assert np.abs(horn_schunck(p, c, boundary="zero") - theirs).max() <= 1e-3
    interior = slice(24, -24)
    replicate = horn_schunck(p, c)
    assert np.abs(replicate - theirs)[:, interior, interior].max() <= 1e-3


def test_tol_stops_early_and_warm_start_from_the_truth_helps():
    prev, curr, truth = synthetic_pair("shift", 0.5, size=64)
    full = horn_schunck(prev, curr, num_iter=300)
    early = horn_schunck(prev, curr, num_iter=300, tol=1e-3)
    assert 0 < np.abs(full - early).max() < 0.1
    warm = horn_schunck(prev, curr, num_iter=300, initial_flow=truth)
    inner = slice(16, -16)
    assert abs(warm[0][inner, inner].mean() - 0.5) < abs(full[0][inner, inner].mean() - 0.5)


def test_rejects_bad_input():
    frame = np.zeros((16, 16))
    with pytest.raises(ValueError, match="alpha"):
        horn_schunck(frame, frame, alpha=0.0)
    with pytest.raises(ValueError, match="shape"):
        horn_schunck(frame, np.zeros((16, 8)))
    with pytest.raises(ValueError, match="NaN"):
        horn_schunck(frame, np.full((16, 16), np.nan))


@pytest.mark.parametrize("factor", [1, 2, 3, 4])
def test_block_mean_is_the_mean_of_each_block(factor):
    rng = np.random.default_rng(factor)
    image = rng.uniform(0, 255, (37, 50)).astype(np.float32)
    h, w = 37 // factor, 50 // factor
    blocks = image[: h * factor, : w * factor].reshape(h, factor, w, factor)
    expected = blocks.astype(np.float64).mean(axis=(1, 3))
    np.testing.assert_allclose(downsample(image, factor), expected, rtol=1e-6)


@pytest.mark.parametrize("factor", [1, 2, 3, 4])
def test_gray_downsampled_is_the_two_steps_bit_for_bit(factor):
    rng = np.random.default_rng(factor)
    frame = rng.integers(0, 256, (38, 51, 3), dtype=np.uint8)
    fused = gray_downsampled(frame, factor)
    assert fused.dtype == np.float32
    np.testing.assert_array_equal(fused, downsample(to_gray(frame), factor))
    gray = frame[..., 0]
    np.testing.assert_array_equal(gray_downsampled(gray, factor), downsample(to_gray(gray), factor))


def test_gray_downsampled_rejects_bad_frames():
    with pytest.raises(ValueError, match="shape"):
        gray_downsampled(np.zeros((8, 8, 4), np.uint8), 2)
    with pytest.raises(ValueError, match="factor"):
        gray_downsampled(np.zeros((8, 8, 3), np.uint8), 0)
