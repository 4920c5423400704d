"""Ground truth of the image motion: analytic camera motions, and MuJoCo's own camera."""

import math

import numpy as np
import pytest

from evofql.perception.egomotion import RotationalFlow
from evofql.perception.groundtruth import (
    CameraPose,
    focal_length_px,
    ground_truth,
    image_motion,
    normalized_coordinates,
    region_nearest_depth,
)

# The robot's camera at the origin looking along world +x (MuJoCo: x right, y up, look −z).
LOOKING_ALONG_X = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def yawed(rotation, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ rotation


@pytest.mark.parametrize("fov", [60.0, 90.0])
def test_pure_yaw_in_front_of_a_wall_moves_every_pixel_by_the_rotation_alone(fov):
    yaw = math.radians(2.5)
    before = CameraPose(np.zeros(3), LOOKING_ALONG_X)
    after = CameraPose(np.zeros(3), yawed(LOOKING_ALONG_X, yaw))
    near, _ = image_motion(np.full((256, 256), 1.0), before, after, fov_deg=fov)
    far, _ = image_motion(np.full((256, 256), 5.0), before, after, fov_deg=fov)
    np.testing.assert_allclose(near, far, atol=1e-9)  # independent of depth
    f = focal_length_px(fov, 256)
    x, y = normalized_coordinates((256, 256), fov)
    azimuth = np.arctan(x)
    expected_u = f * (np.tan(azimuth + yaw) - x)
    expected_v = -f * np.outer(y, np.cos(azimuth) / np.cos(azimuth + yaw) - 1)
    np.testing.assert_allclose(near[0], np.broadcast_to(expected_u, (256, 256)), atol=1e-9)
    np.testing.assert_allclose(near[1], expected_v, atol=1e-9)
    assert near[0, 128, 128] == pytest.approx(f * math.tan(yaw), rel=1e-3)  # turning left
    np.testing.assert_allclose(RotationalFlow((256, 256), fov_deg=fov)(yaw), near, atol=1e-3)


def test_pure_forward_motion_towards_a_wall_expands_from_the_centre():
    distance, advance = 2.0, 0.2
    before = CameraPose(np.zeros(3), LOOKING_ALONG_X)
    after = CameraPose(np.array([advance, 0.0, 0.0]), LOOKING_ALONG_X)
    flow, depth_after = image_motion(np.full((256, 256), distance), before, after, fov_deg=60)
    np.testing.assert_allclose(depth_after, distance - advance)
    offset = np.arange(256) + 0.5 - 128  # pixel centre minus image centre, px
    scale = advance / (distance - advance)
    np.testing.assert_allclose(flow[0], np.broadcast_to(offset * scale, (256, 256)), atol=1e-9)
    np.testing.assert_allclose(flow[1], np.broadcast_to((offset * scale)[:, None], (256, 256)),
                               atol=1e-9)


def test_points_that_leave_the_view_or_are_hidden_are_not_valid():
    before = CameraPose(np.zeros(3), LOOKING_ALONG_X)
    after = CameraPose(np.zeros(3), yawed(LOOKING_ALONG_X, math.radians(10)))
    depth = np.full((64, 64), 2.0)
    segmentation = np.full((64, 64), 7)
    segmentation[:, :8] = 3  # an untextured geom on the left
    truth = ground_truth(depth, segmentation, before, after, textured_ids={7}, fov_deg=60)
    assert not truth.valid[:, :8].any()
    assert not truth.valid[:, -5:].any()  # turned out of the frame on the right
    assert truth.valid[8:-8, 8:40].all()  # (the top and bottom rows stretch out of view)
    hidden = ground_truth(depth, segmentation, before, after, textured_ids={7}, fov_deg=60,
                          depth_after=np.full((64, 64), 1.0))
    assert not hidden.valid.any()


def test_nearest_depth_per_region():
    depth = np.array([[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]])
    mask = np.array([[False, True, True, True, False, False]])
    np.testing.assert_array_equal(region_nearest_depth(depth, mask, 3), [2.0, 3.0, np.inf])


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="field of view"):
        focal_length_px(180.0, 256)
    pose = CameraPose(np.zeros(3), LOOKING_ALONG_X)
    with pytest.raises(ValueError, match="differ in shape"):
        ground_truth(np.ones((4, 4)), np.ones((4, 5)), pose, pose, textured_ids={1}, fov_deg=60)


@pytest.fixture(scope="module")
def curve_backend():
    from evofql.sim.mujoco_backend import MujocoBackend
    from evofql.world.scenario import load_scenario

    backends = {}

    def make(fov):
        if fov not in backends:
            backends[fov] = MujocoBackend(load_scenario("curve"), camera_fov_deg=fov)
        backends[fov].reset()
        return backends[fov]

    yield make
    for backend in backends.values():
        backend.close()


@pytest.mark.parametrize("fov", [60.0, 90.0])
def test_the_depth_buffer_lifts_to_the_walls_where_mujoco_built_them(curve_backend, fov):
    backend = curve_backend(fov)
    depth, segmentation = backend.camera_depth(), backend.camera_segmentation()
    assert depth.shape == segmentation.shape == (256, 256)
    position, rotation = backend.camera_pose()
    x, y = normalized_coordinates(depth.shape, fov)
    camera = np.stack((depth * x[None, :], depth * y[:, None], -depth))
    world = position[:, None, None] + np.tensordot(rotation, camera, axes=1)
    # The corridor's straight walls at the start: inner faces at y = ±0.75 m.
    for column, wall_y in ((3, 0.75), (252, -0.75)):
        on_wall = segmentation == segmentation[128, column]
        assert on_wall.sum() > 1000
        np.testing.assert_allclose(world[1][on_wall], wall_y, atol=2e-3)
    assert segmentation[128, 3] in backend.textured_geom_ids()
    floor = segmentation == segmentation[250, 128]
    np.testing.assert_allclose(world[2][floor], 0.0, atol=2e-3)


@pytest.mark.parametrize(("fov", "action"), [(60.0, 1), (60.0, 0), (90.0, 2)])
def test_the_true_motion_carries_one_rendered_frame_onto_the_next(curve_backend, fov, action):
    from evofql.perception.horn_schunck import _warp, to_gray
    from evofql.sim.backend import apply_action
    from evofql.world.robot import DriveSettings

    backend = curve_backend(fov)
    apply_action(backend, 0, DriveSettings())
    before = (to_gray(backend.camera_frame()), backend.camera_depth(),
              backend.camera_segmentation(), CameraPose(*backend.camera_pose()))
    apply_action(backend, action, DriveSettings())
    after_frame, after_depth = to_gray(backend.camera_frame()), backend.camera_depth()
    truth = ground_truth(before[1], before[2], before[3], CameraPose(*backend.camera_pose()),
                         textured_ids=backend.textured_geom_ids(), fov_deg=fov,
                         depth_after=after_depth)
    assert truth.valid.mean() > 0.1
    moved = _warp(after_frame, *truth.flow.astype(np.float32))
    residual = np.abs(moved - before[0])[truth.valid].mean()
    unmoved = np.abs(after_frame - before[0])[truth.valid].mean()
    assert residual < 4.0 and residual < unmoved / 3
