"""Finding and building the scene's objects in CoppeliaSim: robot, camera, walls, target.

Two modes share one lookup. In *build* mode (the default) the backend turns the scenario
file into CoppeliaSim objects through the API, in CoppeliaSim's default new scene (which
has a floor): every wall a static, respondable cuboid aliased ``Wall`` with the scenario's
texture, the target a thin green disc aliased ``Target``, and the stock P3-DX loaded from
``models/robots/mobile/pioneer p3dx.ttm`` unless the scene already holds one. In *open*
mode the open scene must already hold them under those names. In both, the robot's
camera (Section II.A: 256 × 256, 60°) is its child aliased ``camera``, added here if
missing, and the stock model's demo script is disabled.

Walls and the target are the objects with those aliases *at the scene root*: a path
``/Wall`` with an ``index`` matches that alias at any depth of the hierarchy, so objects
with a parent are left out.

Names assumed (CoppeliaSim ≥ 4.3): ``/PioneerP3DX`` with ``leftMotor``, ``rightMotor``
and ``ultrasonicSensor[0]`` … ``[15]``; the same model saved by older versions names them
``/Pioneer_p3dx``, ``Pioneer_p3dx_leftMotor``, ``Pioneer_p3dx_ultrasonicSensor1`` … ``16``.
The stock model's sonar *i* is :data:`evofql.world.robot.SONAR_LAYOUT` entry *i* (both follow
ARIA: 0 is the left +90° sonar, 0–7 the front ring left to right, 8–15 the rear ring
right to left), so the mapping is the identity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from evofql.sim.coppeliasim.connection import MissingObjectError
from evofql.world import robot
from evofql.world.scenario import Scenario, Wall

PIONEER_MODEL_FILE = "models/robots/mobile/pioneer p3dx.ttm"
"""The stock model, relative to CoppeliaSim's resources folder."""
WALL_ALIAS = "Wall"
TARGET_ALIAS = "Target"
CAMERA_ALIAS = "camera"
TARGET_THICKNESS_M = 0.002
TARGET_RGB = (0.1, 0.8, 0.1)
FLAT_RGB = (0.7, 0.7, 0.72)
TEXTURE_PIXELS = 64
TEXTURE_TILE_M = {"noise": 2.0, "checker": 0.4}
"""Side of one texture tile on the wall, as in the MuJoCo scene."""
TEXTURE_COLORS = ((0.85, 0.8, 0.65), (0.15, 0.15, 0.2))
CAMERA_NEAR_FAR_M = (0.01, 20.0)
TEXTURE_REPEAT_UV = 4 | 8
"""``sim.setShapeTexture`` options bits 2 and 3: repeat along u and v (else it clamps)."""
COLLECTION_OVERRIDES_FLAGS = 1
"""``sim.createCollection`` option bit 0: the collection's objects count as collidable,
measurable and detectable whatever their own flags (else only collidable shapes are
tested for contact)."""
SCRIPT_OBJECTS_VERSION = 40700
"""CoppeliaSim 4.7.0: scripts are scene objects (``/PioneerP3DX/Script``) whose
parameters ``sim.setObjectInt32Param`` sets; before it, script handles are no object
handles and need ``sim.setScriptInt32Param``."""
SCRIPT_ALIAS = "Script"


@dataclass(frozen=True)
class RobotPaths:
    """Object paths of one naming scheme of the stock P3-DX."""

    base: str
    left_motor: str
    right_motor: str
    sonars: tuple[str, ...]
    """In :data:`evofql.world.robot.SONAR_LAYOUT` order."""


CURRENT_NAMES = RobotPaths(
    "/PioneerP3DX", "/PioneerP3DX/leftMotor", "/PioneerP3DX/rightMotor",
    tuple(f"/PioneerP3DX/ultrasonicSensor[{i}]" for i in range(robot.NUM_SONARS)),
)
LEGACY_NAMES = RobotPaths(
    "/Pioneer_p3dx", "/Pioneer_p3dx/Pioneer_p3dx_leftMotor",
    "/Pioneer_p3dx/Pioneer_p3dx_rightMotor",
    tuple(f"/Pioneer_p3dx/Pioneer_p3dx_ultrasonicSensor{i + 1}" for i in range(robot.NUM_SONARS)),
)


@dataclass(frozen=True)
class RobotHandles:
    base: int
    left_motor: int
    right_motor: int
    sonars: tuple[int, ...]
    camera: int
    camera_explicit: bool
    """Whether the camera is explicitly handled (it renders only on request), as the one
    the backend adds is; read from the scene, so a camera left by an earlier backend counts."""
    collection: int
    """The robot's whole tree, for collision checks (overriding the shapes' flags)."""


@dataclass(frozen=True)
class WorldHandles:
    walls: tuple[int, ...]
    wall_collection: int
    target: int


def find(sim: Any, path: str, index: int = 0) -> int:
    """Handle of the object at ``path`` (the ``index``-th of that name), or -1."""
    return int(sim.getObject(path, {"noError": True, "index": index}))


def require(sim: Any, path: str, what: str) -> int:
    """Handle of the object at ``path``; :class:`MissingObjectError` naming it if absent."""
    handle = find(sim, path)
    if handle == -1:
        raise MissingObjectError(f"CoppeliaSim scene has no object {path} ({what})")
    return handle


def find_all(sim: Any, path: str) -> list[int]:
    """Handles of every object that ``path`` matches (at any depth), in CoppeliaSim's order."""
    handles: list[int] = []
    while (handle := find(sim, path, len(handles))) != -1:
        handles.append(handle)
    return handles


def find_roots(sim: Any, alias: str) -> list[int]:
    """Handles of the objects aliased ``alias`` that sit at the scene root (no parent)."""
    return [h for h in find_all(sim, f"/{alias}") if int(sim.getObjectParent(h)) == -1]


def robot_paths(sim: Any) -> RobotPaths | None:
    """The naming scheme of the P3-DX in the scene, or None if there is none."""
    for names in (CURRENT_NAMES, LEGACY_NAMES):
        if find(sim, names.base) != -1:
            return names
    return None


def load_robot(sim: Any) -> None:
    """Load the stock P3-DX model from CoppeliaSim's resources folder."""
    resources = sim.getStringParam(sim.stringparam_resourcesdir)
    sim.loadModel(f"{resources}/{PIONEER_MODEL_FILE}")


def robot_handles(sim: Any, names: RobotPaths, *, program_version: int,
                  camera_fov_deg: float = robot.CAMERA_FOV_DEG) -> RobotHandles:
    """Look up the robot's parts, disable its demo script, add the camera if missing."""
    base = require(sim, names.base, "the P3-DX")
    disable_demo_script(sim, base, names.base, program_version)
    camera = find(sim, f"{names.base}/{CAMERA_ALIAS}")
    if camera == -1:
        camera = add_camera(sim, base, fov_deg=camera_fov_deg)
    collection = sim.createCollection(COLLECTION_OVERRIDES_FLAGS)
    sim.addItemToCollection(collection, sim.handle_tree, base, 0)
    return RobotHandles(
        base=base,
        left_motor=require(sim, names.left_motor, "the P3-DX's left wheel joint"),
        right_motor=require(sim, names.right_motor, "the P3-DX's right wheel joint"),
        sonars=tuple(require(sim, path, f"P3-DX sonar {i}") for i, path in
                     enumerate(names.sonars)),
        camera=camera,
        camera_explicit=bool(int(sim.getExplicitHandling(camera)) & 1),
        collection=collection,
    )


def disable_demo_script(sim: Any, base: int, base_path: str, program_version: int) -> None:
    """Disable the model's simulation script, a Braitenberg demo that drives the motors.

    ``sim.getScript`` finds a 4.6 child script, and a 4.7+ script object only when it is a
    direct child of the base; otherwise the script object is looked up by path. A script
    that is found neither way is not there to disable; the backend still notices anything
    that drives the motors besides itself (:meth:`CoppeliaSimBackend.drive`).
    """
    script = int(sim.getScript(sim.scripttype_childscript, base))
    if script == -1 and program_version >= SCRIPT_OBJECTS_VERSION:
        script = find(sim, f"{base_path}/{SCRIPT_ALIAS}")
    if script == -1:
        return
    if program_version < SCRIPT_OBJECTS_VERSION:
        sim.setScriptInt32Param(script, sim.scriptintparam_enabled, 0)
    else:
        sim.setObjectInt32Param(script, sim.scriptintparam_enabled, 0)


def add_camera(sim: Any, base: int, *, fov_deg: float = robot.CAMERA_FOV_DEG) -> int:
    """A perspective vision sensor on the robot's front, looking along the robot's x.

    A vision sensor looks along its own z with its y up, so in the robot frame its axes are
    x → robot y, y → robot z, z → robot x.
    """
    height, width = robot.CAMERA_RESOLUTION
    near, far = CAMERA_NEAR_FAR_M
    options = 1 | 2  # explicitly handled, perspective
    camera = sim.createVisionSensor(
        options, [width, height, 0, 0],
        [near, far, math.radians(fov_deg), 0.01, 0, 0, 0, 0, 0, 0, 0],
    )
    sim.setObjectAlias(camera, CAMERA_ALIAS)
    sim.setObjectParent(camera, base, True)
    x, y, z = robot.CAMERA_POSITION_M
    sim.setObjectMatrix(camera, [0, 0, 1, x, 1, 0, 0, y, 0, 1, 0, z], base)
    return camera


def texture_pixels(kind: str) -> bytes:
    """RGB bytes of one ``TEXTURE_PIXELS``² tile: ``noise`` (fixed seed) or ``checker``."""
    size = TEXTURE_PIXELS
    if kind == "noise":
        mix = np.random.default_rng(0).random((size, size, 1))
    else:
        cells = np.indices((size, size)).sum(axis=0) // (size // 2)
        mix = (cells % 2).astype(float)[..., None]
    light, dark = np.asarray(TEXTURE_COLORS)
    return np.round(255 * (light * (1 - mix) + dark * mix)).astype(np.uint8).tobytes()


def create_texture(sim: Any, kind: str) -> tuple[int, int]:
    """A texture holding ``kind``'s tile: ``(texture id, helper plane)``.

    CoppeliaSim makes a plane that carries the new texture. A texture is deleted with its
    last user, so the plane may be removed only once the walls use the texture too.
    """
    plane, texture, _ = sim.createTexture(
        "", 0, None, [1.0, 1.0], None, 0, [TEXTURE_PIXELS, TEXTURE_PIXELS]
    )
    sim.writeTexture(texture, 0, texture_pixels(kind))
    return int(texture), int(plane)


def create_wall(sim: Any, wall: Wall, textures: dict[str, int]) -> int:
    """A static, respondable, detectable cuboid standing on the floor."""
    handle = sim.createPrimitiveShape(
        sim.primitiveshape_cuboid, [wall.length, wall.thickness, wall.height], 0
    )
    sim.setObjectAlias(handle, WALL_ALIAS)
    sim.setObjectPosition(handle, [wall.center[0], wall.center[1], wall.height / 2],
                          sim.handle_world)
    sim.setObjectOrientation(handle, [0, 0, wall.yaw], sim.handle_world)
    sim.setObjectInt32Param(handle, sim.shapeintparam_static, 1)
    sim.setObjectInt32Param(handle, sim.shapeintparam_respondable, 1)
    sim.setObjectSpecialProperty(
        handle,
        sim.objectspecialproperty_collidable | sim.objectspecialproperty_measurable
        | sim.objectspecialproperty_detectable | sim.objectspecialproperty_renderable,
    )
    if wall.texture == "flat":
        sim.setShapeColor(handle, None, sim.colorcomponent_ambient_diffuse, list(FLAT_RGB))
    else:
        tile = TEXTURE_TILE_M[wall.texture]
        sim.setShapeTexture(handle, textures[wall.texture], sim.texturemap_cube,
                            TEXTURE_REPEAT_UV, [tile, tile])
    return int(handle)


def create_target(sim: Any, radius: float) -> int:
    """A thin green disc that the robot drives over and the sonars do not see."""
    handle = sim.createPrimitiveShape(
        sim.primitiveshape_cylinder, [2 * radius, 2 * radius, TARGET_THICKNESS_M], 0
    )
    sim.setObjectAlias(handle, TARGET_ALIAS)
    sim.setObjectInt32Param(handle, sim.shapeintparam_static, 1)
    sim.setObjectInt32Param(handle, sim.shapeintparam_respondable, 0)
    sim.setObjectSpecialProperty(handle, sim.objectspecialproperty_renderable)
    sim.setShapeColor(handle, None, sim.colorcomponent_ambient_diffuse, list(TARGET_RGB))
    return int(handle)


def build_world(sim: Any, scenario: Scenario) -> WorldHandles:
    """Replace the root ``Wall`` and ``Target`` objects by the scenario's (simulation stopped)."""
    old = find_roots(sim, WALL_ALIAS) + find_roots(sim, TARGET_ALIAS)
    if old:
        sim.removeObjects(old)
    kinds = sorted({wall.texture for wall in scenario.walls} - {"flat"})
    made = {kind: create_texture(sim, kind) for kind in kinds}
    textures = {kind: texture for kind, (texture, _) in made.items()}
    walls = tuple(create_wall(sim, wall, textures) for wall in scenario.walls)
    if made:
        sim.removeObjects([plane for _, plane in made.values()])
    target = create_target(sim, scenario.target.radius)
    return WorldHandles(walls, wall_collection(sim, walls), target)


def open_world(sim: Any) -> WorldHandles:
    """The walls and target that the open scene already holds."""
    walls = tuple(find_roots(sim, WALL_ALIAS))
    if not walls:
        raise MissingObjectError(
            f"CoppeliaSim scene has no object /{WALL_ALIAS} at its root (the walls, in "
            "open-scene mode)"
        )
    targets = find_roots(sim, TARGET_ALIAS)
    if not targets:
        raise MissingObjectError(
            f"CoppeliaSim scene has no object /{TARGET_ALIAS} at its root (the target disc, "
            "in open-scene mode)"
        )
    target = targets[0]
    return WorldHandles(walls, wall_collection(sim, walls), target)


def wall_collection(sim: Any, walls: tuple[int, ...]) -> int:
    """A collection of ``walls`` (overriding their flags), for contacts and the sonars."""
    collection = sim.createCollection(COLLECTION_OVERRIDES_FLAGS)
    for wall in walls:
        sim.addItemToCollection(collection, sim.handle_single, wall, 0)
    return int(collection)
