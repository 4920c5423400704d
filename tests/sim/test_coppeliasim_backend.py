"""The CoppeliaSim backend against a fake server that speaks the real protocol.

The official ``coppeliasim-zmqremoteapi-client`` talks to :mod:`fake_coppeliasim`
unchanged, so these tests exercise the real client: the call sequences of a reset and a
step, image flipping, sonar mapping, and the errors (missing object, protocol mismatch, no
server, a server that stops answering) that must come quickly and name what is wrong.
"""

from __future__ import annotations

import socket
import time

import numpy as np
import pytest

pytest.importorskip("coppeliasim_zmqremoteapi_client")

from fake_coppeliasim import FakeCoppeliaSim, World, gradient_image, stock_world

from evofql.sim.coppeliasim import (
    CoppeliaSimBackend,
    CoppeliaSimError,
    CoppeliaSimTimeoutError,
    MissingObjectError,
    ProtocolMismatchError,
)
from evofql.world.robot import NO_DETECTION, Pose, WheelCommand
from evofql.world.scenario import load_scenario

TIMEOUT_S = 2.0  # generous: a loaded CI machine must not look like a stalled server


@pytest.fixture
def scenario():
    return load_scenario("curve")


@pytest.fixture
def server():
    with FakeCoppeliaSim(stock_world(with_walls=True)) as fake:
        yield fake


def connect(server, scenario, **settings):
    return CoppeliaSimBackend(scenario, host="127.0.0.1", port=server.port,
                              timeout_s=TIMEOUT_S, **settings)


def handle(server, path):
    return server.world.objects[path][0]


def test_reset_stops_waits_sets_stepping_places_then_starts(server, scenario):
    backend = connect(server, scenario, use_open_scene=True)
    server.calls.clear()
    backend.reset()
    names = [n for n in server.names() if n != "sim.getObjectPosition"]
    assert names[0] == "sim.stopSimulation"
    waits = names[1:names.index("sim.setStepping")]
    assert waits == ["sim.getSimulationState"] * 2  # running once, then stopped
    assert names[names.index("sim.setStepping"):] == [
        "sim.setStepping", "sim.setObjectPosition", "sim.setObjectOrientation",
        "sim.setObjectPosition", "sim.startSimulation",
    ]
    calls = dict(zip(server.names(), (args for _, args in server.calls), strict=False))
    assert calls["sim.setStepping"] == [True]
    placed = [args for name, args in server.calls if name == "sim.setObjectPosition"]
    robot, target = handle(server, "/PioneerP3DX"), handle(server, "/Target")
    assert placed[0][:2] == [robot, [scenario.start.x, scenario.start.y, 0.1]]
    assert placed[1][:2] == [target, [scenario.target.x, scenario.target.y, 0.1]]
    assert calls["sim.setObjectOrientation"][:2] == [robot, [0, 0, scenario.start.yaw]]
    assert backend.sim_time() == 0.0
    backend.close()


def test_drive_sets_both_motors_and_steps_for_the_duration(server, scenario):
    backend = connect(server, scenario, use_open_scene=True)
    server.calls.clear()
    backend.drive(WheelCommand(1.5, -0.5, 0.1))
    left = handle(server, "/PioneerP3DX/leftMotor")
    right = handle(server, "/PioneerP3DX/rightMotor")
    assert server.calls == [
        ("sim.setJointTargetVelocity", [left, 1.5]),
        ("sim.setJointTargetVelocity", [right, -0.5]),
        ("sim.step", []),
        ("sim.step", []),
        ("sim.getJointTargetVelocity", [left]),
        ("sim.getJointTargetVelocity", [right]),
    ]
    assert backend.sim_time() == pytest.approx(0.1)
    backend.close()


def test_drive_refuses_a_duration_that_is_no_whole_number_of_steps(server, scenario):
    backend = connect(server, scenario, use_open_scene=True)  # the fake's step is 0.05 s
    server.calls.clear()
    with pytest.raises(ValueError, match=r"0\.07 s is not a whole number"):
        backend.drive(WheelCommand(1.0, 1.0, 0.07))
    assert "sim.step" not in server.names()  # refused before anything moved
    backend.drive(WheelCommand(1.0, 1.0, 0.15))
    assert server.names().count("sim.step") == 3
    backend.close()


def test_reset_to_a_given_start_pose_for_one_attempt(server, scenario):
    backend = connect(server, scenario, use_open_scene=True)
    robot = handle(server, "/PioneerP3DX")
    server.calls.clear()
    backend.reset(start=Pose(0.3, -0.2, 1.25))
    placed = [args for name, args in server.calls
              if name in ("sim.setObjectPosition", "sim.setObjectOrientation")
              and args[0] == robot]
    assert placed == [[robot, [0.3, -0.2, 0.1], -1], [robot, [0, 0, 1.25], -1]]
    assert server.names()[-1] == "sim.startSimulation"
    assert backend.sim_time() == 0.0
    assert backend.scenario.start == scenario.start  # the scenario itself is unchanged
    server.calls.clear()
    backend.reset()  # the next attempt starts from the scenario's pose again
    placed = [args[1] for name, args in server.calls
              if name == "sim.setObjectPosition" and args[0] == robot]
    assert placed == [[scenario.start.x, scenario.start.y, 0.1]]
    backend.close()


def test_camera_frame_is_flipped_to_row_zero_at_top(server, scenario):
    expected = gradient_image()
    server.world.image = expected[::-1].tobytes()  # CoppeliaSim sends the bottom row first
    backend = connect(server, scenario, use_open_scene=True)
    frame = backend.camera_frame()
    assert frame.dtype == np.uint8
    assert frame.shape == (256, 256, 3)
    np.testing.assert_array_equal(frame, expected)
    backend.close()


def test_added_camera_is_rendered_on_request(server, scenario):
    backend = connect(server, scenario, use_open_scene=True)
    assert "sim.createVisionSensor" in server.names()
    server.calls.clear()
    backend.camera_frame()
    assert server.names() == ["sim.handleVisionSensor", "sim.getVisionSensorImg"]
    backend.close()


def test_sonars_map_detections_and_999_from_the_first_observation(server, scenario):
    sonar = [handle(server, f"/PioneerP3DX/ultrasonicSensor[{i}]") for i in range(16)]
    server.world.proximity = {sonar[0]: (1, 0.25), sonar[3]: (1, 1.5), sonar[15]: (1, 1.0),
                              sonar[7]: (0, 0.4)}
    backend = connect(server, scenario, use_open_scene=True)
    assert not server.world.sensed  # just reset: no step has run a sensing pass yet
    ranges = backend.sonar_ranges()
    assert ranges.dtype == np.float64
    assert ranges.shape == (16,)
    assert ranges[0] == 0.25
    assert ranges[15] == 1.0
    assert ranges[3] == NO_DETECTION  # beyond the 1 m range
    assert ranges[7] == NO_DETECTION  # not detecting
    assert np.count_nonzero(ranges == NO_DETECTION) == 14
    sensed = {args[1] for name, args in server.calls if name == "sim.checkProximitySensor"}
    wall_handles = server.world.objects["/Wall"]
    walls = {args[0] for name, args in server.calls
             if name == "sim.addItemToCollection" and args[2] in wall_handles}
    assert sensed == walls and len(walls) == 1  # the sonars sense the walls' collection only
    backend.close()


def test_pose_and_contact(server, scenario):
    robot = handle(server, "/PioneerP3DX")
    c, s = np.cos(0.5), np.sin(0.5)
    server.world.matrices[robot] = [c, -s, 0, 1.5, s, c, 0, -2.0, 0, 0, 1, 0.1]
    backend = connect(server, scenario, use_open_scene=True)
    pose = backend.pose()
    assert (pose.x, pose.y) == (1.5, -2.0)
    assert pose.yaw == pytest.approx(0.5)
    assert not backend.body_contact()
    server.world.collision = True
    assert backend.body_contact()
    backend.close()


def test_build_mode_creates_walls_target_and_loads_robot(scenario):
    with FakeCoppeliaSim(World()) as server:  # an empty scene
        backend = connect(server, scenario)
        names = server.names()
        assert names.count("sim.loadModel") == 1
        assert names.count("sim.createPrimitiveShape") == len(scenario.walls) + 1
        assert "sim.setShapeTexture" in names
        assert names.index("sim.loadModel") < names.index("sim.startSimulation")
        backend.close()


def test_missing_object_names_its_path(scenario):
    world = stock_world(with_walls=True)
    del world.objects["/PioneerP3DX/ultrasonicSensor[5]"]
    with FakeCoppeliaSim(world) as server, pytest.raises(MissingObjectError) as error:
        connect(server, scenario, use_open_scene=True)
    assert "/PioneerP3DX/ultrasonicSensor[5]" in str(error.value)


def test_open_scene_without_target_names_it(scenario):
    with FakeCoppeliaSim(stock_world()) as server:
        server.world.objects["/Wall"] = [server.world.new_handle()]
        with pytest.raises(MissingObjectError, match="/Target"):
            connect(server, scenario, use_open_scene=True)


def test_protocol_1_server_names_both_protocols(scenario):
    with FakeCoppeliaSim(protocol=1) as server, pytest.raises(ProtocolMismatchError) as error:
        connect(server, scenario)
    assert "protocol 1" in str(error.value)
    assert "protocol 2" in str(error.value)


def test_old_coppeliasim_names_both_versions(scenario):
    world = stock_world(with_walls=True)
    world.program_version = 40501
    with FakeCoppeliaSim(world) as server, pytest.raises(ProtocolMismatchError) as error:
        connect(server, scenario)
    assert "4.5.1" in str(error.value)
    assert "4.6.0" in str(error.value)


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_no_server_fails_clearly_within_the_timeout(scenario):
    port = free_port()
    start = time.monotonic()
    with pytest.raises(CoppeliaSimTimeoutError) as error:
        CoppeliaSimBackend(scenario, host="127.0.0.1", port=port, timeout_s=TIMEOUT_S)
    assert time.monotonic() - start < 3 * TIMEOUT_S
    assert f"127.0.0.1:{port}" in str(error.value)
    assert "ZMQ remote API" in str(error.value)


def test_server_that_stops_answering_times_out_then_refuses(server, scenario):
    backend = connect(server, scenario, use_open_scene=True)
    server.mute = True
    start = time.monotonic()
    with pytest.raises(CoppeliaSimTimeoutError):
        backend.drive(WheelCommand(1.0, 1.0, 0.1))
    assert time.monotonic() - start < 3 * TIMEOUT_S
    server.mute = False
    with pytest.raises(CoppeliaSimError, match="closed"):
        backend.sonar_ranges()
    backend.close()  # nothing left to release, and it returns at once


def test_reset_with_a_new_scenario_rebuilds_the_world(scenario):
    with FakeCoppeliaSim(stock_world()) as server:
        backend = connect(server, scenario)
        server.calls.clear()
        maze = load_scenario("maze")
        backend.reset(maze)
        names = server.names()
        assert names.count("sim.createPrimitiveShape") == len(maze.walls) + 1
        assert names.index("sim.createPrimitiveShape") < names.index("sim.startSimulation")
        assert backend.scenario is maze
        backend.close()


def test_the_gym_env_passes_its_timeout_to_coppeliasim(scenario):
    from evofql.environment.navigation_env import NavigationEnv
    port = free_port()
    start = time.monotonic()
    with pytest.raises(CoppeliaSimTimeoutError) as error:
        NavigationEnv(scenario, backend="coppeliasim", host="127.0.0.1", port=port,
                      coppeliasim_timeout_s=TIMEOUT_S)
    assert time.monotonic() - start < 3 * TIMEOUT_S
    assert f"within {TIMEOUT_S:g} s" in str(error.value)
