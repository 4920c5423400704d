"""The CoppeliaSim scene set-up against the fake server's model of CoppeliaSim 4.6–4.10.

Each test stands for one mismatch of issue 16 that the backend once had: the demo script
of 4.6 (script handles) and of 4.7+ (script objects), textures that die with their last
user and that clamp unless told to repeat, the explicit-handling flag of a camera left in
the scene, ``/Wall`` matching at any depth, and collections that must override the
shapes' flags for contacts.
"""

from __future__ import annotations

import pytest

pytest.importorskip("coppeliasim_zmqremoteapi_client")

from fake_coppeliasim import DEMO_SPEED, FakeCoppeliaSim, World, stock_world

from evofql.sim.coppeliasim import CoppeliaSimBackend, CoppeliaSimError
from evofql.sim.coppeliasim.scene import TEXTURE_REPEAT_UV
from evofql.world.robot import WheelCommand
from evofql.world.scenario import load_scenario

TIMEOUT_S = 2.0  # generous: a loaded CI machine must not look like a stalled server


@pytest.fixture
def scenario():
    return load_scenario("curve")  # noise-textured walls


def connect(server, scenario, **settings):
    return CoppeliaSimBackend(scenario, host="127.0.0.1", port=server.port,
                              timeout_s=TIMEOUT_S, **settings)


def motor_velocities(server):
    world = server.world
    return [world.joint_velocities.get(world.objects[path][0])
            for path in ("/PioneerP3DX/leftMotor", "/PioneerP3DX/rightMotor")]


@pytest.mark.parametrize("version", [40601, 40700, 41000])
def test_the_demo_script_is_disabled_on_every_version(scenario, version):
    world = stock_world(with_walls=True, program_version=version)
    with FakeCoppeliaSim(world) as server:
        backend = connect(server, scenario, use_open_scene=True)
        assert world.scripts and not any(world.scripts.values())
        backend.drive(WheelCommand(1.5, -0.5, 0.1))
        assert motor_velocities(server) == [1.5, -0.5]
        backend.close()


def test_a_46_script_handle_is_no_object_handle(scenario):
    with FakeCoppeliaSim(stock_world(with_walls=True, program_version=40601)) as server:
        backend = connect(server, scenario, use_open_scene=True)
        names = server.names()
        assert "sim.setScriptInt32Param" in names
        assert not any(name == "sim.setObjectInt32Param" for name in names)
        backend.close()


def test_a_47_script_object_is_found_by_path(scenario):
    world = stock_world(with_walls=True, program_version=40700)
    assert not world.script_found_by_get_script  # not a direct child of the base
    with FakeCoppeliaSim(world) as server:
        backend = connect(server, scenario, use_open_scene=True)
        script = world.objects["/PioneerP3DX/Script"][0]
        assert ("sim.setObjectInt32Param", [script, 4, 0]) in server.calls
        backend.close()


def test_a_loaded_model_has_its_script_disabled_too(scenario):
    with FakeCoppeliaSim(World(program_version=40601)) as server:  # an empty scene
        backend = connect(server, scenario)
        assert server.world.scripts and not any(server.world.scripts.values())
        backend.close()


def test_a_script_that_still_drives_the_motors_is_reported(scenario):
    world = stock_world(with_walls=True, program_version=40800)
    world.move(world.objects["/PioneerP3DX/Script"][0], "/PioneerP3DX/Braitenberg")
    with FakeCoppeliaSim(world) as server:
        backend = connect(server, scenario, use_open_scene=True)
        with pytest.raises(CoppeliaSimError, match="demo script") as error:
            backend.drive(WheelCommand(1.5, -0.5, 0.1))
        assert f"holds {DEMO_SPEED:g} rad/s" in str(error.value)
        backend.close()


def test_every_textured_wall_keeps_a_repeating_texture(scenario):
    with FakeCoppeliaSim(World()) as server:
        backend = connect(server, scenario)
        world = server.world
        walls = world.objects["/Wall"]
        assert len(walls) == len(scenario.walls)
        textured = [world.shape_textures.get(wall) for wall in walls]
        assert all(t is not None and t[0] in world.textures for t in textured)
        assert {options for _, options in textured} == {TEXTURE_REPEAT_UV}
        assert not world.objects.get("/Plane")  # the helper planes are gone
        backend.close()


def test_a_camera_left_by_an_earlier_backend_is_still_rendered_on_request(scenario):
    with FakeCoppeliaSim(stock_world(with_walls=True)) as server:
        connect(server, scenario, use_open_scene=True).close()
        assert len(server.world.objects["/PioneerP3DX/camera"]) == 1
        server.calls.clear()
        backend = connect(server, scenario, use_open_scene=True)
        assert "sim.createVisionSensor" not in server.names()  # the old camera is reused
        server.calls.clear()
        backend.camera_frame()
        assert server.names() == ["sim.handleVisionSensor", "sim.getVisionSensorImg"]
        backend.close()


def test_a_camera_handled_by_the_simulation_is_only_read(scenario):
    world = stock_world(with_walls=True)
    camera = world.add("/PioneerP3DX/camera", parent=world.objects["/PioneerP3DX"][0])
    world.explicit_handling[camera] = 0
    with FakeCoppeliaSim(world) as server:
        backend = connect(server, scenario, use_open_scene=True)
        server.calls.clear()
        backend.camera_frame()
        assert server.names() == ["sim.getVisionSensorImg"]
        backend.close()


def test_only_walls_and_targets_at_the_scene_root_count(scenario):
    world = stock_world()
    shelf = world.add("/Shelf")
    inner_wall = world.add("/Shelf/Wall", parent=shelf)
    world.objects["/Wall"] = [inner_wall]  # "/Wall" with an index matches at any depth
    inner_target = world.add("/Target", parent=shelf)
    with FakeCoppeliaSim(world) as server:
        backend = connect(server, scenario)
        removed = [handle for name, args in server.calls if name == "sim.removeObjects"
                   for handle in args[0]]
        assert inner_wall not in removed
        assert inner_target not in removed
        assert inner_wall in world.objects["/Wall"]
        backend.close()
    world = stock_world()
    shelf = world.add("/Shelf")
    world.objects["/Wall"] = [world.add("/Shelf/Wall", parent=shelf)]
    world.add("/Target")
    with FakeCoppeliaSim(world) as server, pytest.raises(CoppeliaSimError, match="root"):
        connect(server, scenario, use_open_scene=True)


def test_contacts_do_not_depend_on_the_shapes_flags(scenario):
    with FakeCoppeliaSim(stock_world(with_walls=True)) as server:
        backend = connect(server, scenario, use_open_scene=True)
        server.world.collision = True
        assert backend.body_contact()
        checked = next(args for name, args in server.calls if name == "sim.checkCollision")
        assert all(server.world.collections[c] & 1 for c in checked[:2])
        backend.close()
