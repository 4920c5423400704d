"""The robot's own rotation in the image, and the flow methods and densities that use it."""

import math

import numpy as np
import pytest

from evofql.bench.flow import synthetic_pair, texture
from evofql.perception import FlowPerception, PerceptionSettings, horn_schunck, to_gray
from evofql.perception.egomotion import RotationalFlow, commanded_yaw_change
from evofql.perception.regions import region_densities
from evofql.world import robot
from evofql.world.robot import DriveSettings


def test_commanded_yaw_change_follows_the_differential_drive():
    drive = DriveSettings()
    turn = robot.WHEEL_RADIUS_M * 1.5 / robot.AXLE_LENGTH_M * 0.1  # a2: wheels 0.5 and 2 rad/s
    assert commanded_yaw_change(0, drive) == 0.0
    assert commanded_yaw_change(1, drive) == pytest.approx(turn)
    assert commanded_yaw_change(2, drive) == pytest.approx(-turn)
    spin = robot.WHEEL_RADIUS_M * 4.0 / robot.AXLE_LENGTH_M * 0.05  # a4: half a period in place
    assert commanded_yaw_change(3, drive) == pytest.approx(-spin)
    assert math.degrees(turn) == pytest.approx(2.5, abs=0.1)


def test_rotational_flow_on_a_coarse_grid_is_that_of_the_full_frame():
    yaw = math.radians(3.0)
    full = RotationalFlow((256, 256), fov_deg=60.0)(yaw)
    coarse = RotationalFlow((128, 128), fov_deg=60.0, factor=2)(yaw)
    block_means = full.reshape(2, 128, 2, 128, 2).mean(axis=(2, 4))
    np.testing.assert_allclose(coarse, block_means, atol=0.02)
    assert coarse[0].min() > 0  # a left turn moves the whole image to the right
    assert not np.any(RotationalFlow((128, 128), fov_deg=60.0, factor=2)(0.0))


def test_kept_rotational_flows_are_those_computed_afresh_and_read_only():
    kept = RotationalFlow((16, 24), fov_deg=60.0, factor=2)
    yaws = [0.01 * k for k in range(-10, 11)] * 2  # more yaw changes than are kept, twice
    for yaw in yaws:
        flow = kept(yaw)
        np.testing.assert_array_equal(flow, RotationalFlow((16, 24), fov_deg=60.0,
                                                           factor=2)(yaw))
        assert not flow.flags.writeable
    assert kept(0.03) is kept(0.03)
    assert not kept(0.0).any()


def test_classic_is_the_existing_single_scale_horn_schunck():
    prev, curr, _ = synthetic_pair("shift", 1.0, size=256)
    perception = FlowPerception(PerceptionSettings(flow_method="classic"))
    perception(prev)
    seen = perception(curr, action=1, measured_yaw_change_rad=0.05)
    np.testing.assert_array_equal(seen.flow, horn_schunck(to_gray(prev), to_gray(curr)))
    assert seen.flow.shape == (2, 256, 256)


def perceive_pair(settings, prev, curr, **call):
    perception = FlowPerception(settings)
    perception(prev)
    return perception(curr, **call)


@pytest.mark.parametrize("ego_motion", ["commanded", "measured"])
def test_the_ego_warm_start_changes_nothing_when_the_robot_goes_straight(ego_motion):
    prev, curr, _ = synthetic_pair("zoom", 1.03, size=256)
    ego = PerceptionSettings(flow_method="ego", ego_motion=ego_motion)
    pyramid = PerceptionSettings(flow_method="pyramid")
    straight = {"action": 0, "measured_yaw_change_rad": 0.0}
    baseline = perceive_pair(pyramid, prev, curr)
    for call in (straight, {}):
        seen = perceive_pair(ego, prev, curr, **call)
        np.testing.assert_array_equal(seen.flow, baseline.flow)
        np.testing.assert_array_equal(seen.densities, baseline.densities)
    turning = perceive_pair(ego, prev, curr, action=1, measured_yaw_change_rad=0.05)
    assert not np.array_equal(turning.flow, baseline.flow)


def turned_pair(yaw, fov=60.0, size=256):
    """Frames of a far textured scene before and after the camera yaws by ``yaw`` (exact:
    the texture is sampled where each pixel of the second frame looked before)."""
    f = (size / 2) / math.tan(math.radians(fov) / 2)
    rows, cols = np.mgrid[0:size, 0:size].astype(float)
    x, y = (cols + 0.5 - size / 2) / f, (size / 2 - rows - 0.5) / f
    azimuth = np.arctan(x) - yaw
    x_before = np.tan(azimuth)
    y_before = y * np.cos(azimuth + yaw) / np.cos(azimuth)
    prev = texture(cols, rows)
    curr = texture(x_before * f + size / 2 - 0.5, size / 2 - 0.5 - y_before * f)
    return prev, curr


def test_ego_recovers_a_turn_that_plain_hs_underestimates():
    yaw = math.radians(5.0)  # about 20 px of image motion at 60°
    prev, curr = turned_pair(yaw)
    truth = RotationalFlow((128, 128), fov_deg=60.0, factor=2)(yaw)
    call = {"action": 1, "measured_yaw_change_rad": yaw}
    inner = (slice(None), slice(8, -8), slice(8, -8))
    speed = np.hypot(*truth)[inner[1:]].mean()
    errors = {}
    for method in ("ego", "pyramid"):
        seen = perceive_pair(PerceptionSettings(flow_method=method), prev, curr, **call)
        errors[method] = np.hypot(*(seen.flow - truth))[inner[1:]].mean() / speed
    assert errors["ego"] < 0.05 < 0.2 < errors["pyramid"]


def test_translational_densities_take_the_rotation_out():
    prev, curr, _ = synthetic_pair("shift", 4.0, size=256)
    settings = PerceptionSettings(densities="translational", ego_motion="measured")
    seen = perceive_pair(settings, prev, curr, measured_yaw_change_rad=0.02)
    assert seen.rotational_flow is not None and seen.rotational_flow.shape == seen.flow.shape
    np.testing.assert_allclose(seen.densities,
                               region_densities(seen.flow - seen.rotational_flow, 3))
    total = perceive_pair(PerceptionSettings(ego_motion="measured"), prev, curr,
                          measured_yaw_change_rad=0.02)
    np.testing.assert_allclose(total.densities, region_densities(total.flow, 3))
    unknown = perceive_pair(settings, prev, curr)  # no yaw change given: total densities
    assert unknown.rotational_flow is None
    np.testing.assert_allclose(unknown.densities, region_densities(unknown.flow, 3))


def test_measured_uses_the_measurement_and_commanded_the_action():
    perception = FlowPerception(PerceptionSettings(ego_motion="measured"))
    assert perception.yaw_change(1, 0.123) == 0.123
    assert perception.yaw_change(1, None) is None
    commanded = FlowPerception(PerceptionSettings(ego_motion="commanded"))
    assert commanded.yaw_change(2, 0.123) == pytest.approx(commanded_yaw_change(2, DriveSettings()))
    assert commanded.yaw_change(None, 0.123) is None


@pytest.mark.parametrize(("settings", "message"), [
    ({"flow_method": "lucas-kanade"}, "flow_method must be one of"),
    ({"ego_motion": "gps"}, "ego_motion must be one of"),
    ({"densities": "rotational"}, "densities must be one of"),
    ({"flow_method": "ego", "warm_start": True}, "warm_start"),
    ({"downsample": 0}, "downsample"),
])
def test_bad_settings_are_refused(settings, message):
    with pytest.raises(ValueError, match=message):
        PerceptionSettings(**settings)
