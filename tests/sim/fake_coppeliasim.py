"""A stand-in CoppeliaSim that speaks the ZMQ remote API protocol 2, for tests.

A daemon thread binds a ZMQ REP socket on 127.0.0.1 and answers CBOR requests
``{"func", "args", "uuid", ...}`` the way CoppeliaSim's ``ZMQ remote API server`` add-on
does: ``{"ret": [...]}`` or ``{"err": msg}``, the ``zmqRemoteApi.require`` /
``zmqRemoteApi.info`` handshake, and ``sim.step`` as a ``_*wait*_`` reply that the client
acknowledges with ``_*executed*_`` before the step completes. Behind it is a tiny
scripted world: objects by path, a simulation state, time advancing by ``dt`` per step,
configurable proximity readings and camera image. Every call is recorded in ``calls``.

It also behaves as CoppeliaSim does where the backend once got it wrong (issue 16):

- **Scripts by version.** Before 4.7 (``program_version`` < 40700) the model's child
  script has a script handle (from 1010000) that is no object handle:
  ``sim.setObjectInt32Param`` on it fails with "object does not exist", and
  ``sim.setScriptInt32Param`` disables it. From 4.7 it is a script object
  ``/PioneerP3DX/Script`` that ``sim.getScript`` does not return (it is no direct child
  of the base) and ``sim.setObjectInt32Param`` disables. While enabled, it sets both
  wheel joints to :data:`DEMO_SPEED` on every step, as the Braitenberg demo does.
- **Sensing passes.** ``sim.readProximitySensor`` reads -1 until a step has run since
  the start; ``sim.checkProximitySensor`` senses on demand against a collection.
- **Textures** die with their last user: removing the plane that ``sim.createTexture``
  made, while nothing else uses the texture, deletes it, and ``sim.setShapeTexture`` with
  the dead id strips the shape's texture and still succeeds.
- **Explicit handling** is a flag of each vision sensor, kept in the scene (a camera
  added by one backend is there for the next).
- **Collections** see the robot's shapes in a collision check only if they override the
  shapes' flags (option 1): the stock model's shapes are not all collidable.
- ``sim.getObject`` with an ``index`` matches an alias at any depth; objects have parents.
- **Faults**: ``stall_after_steps`` (stops answering at that ``sim.step``) and
  ``die_after_steps`` (closes its socket there, as a killed process); ``callback``
  answers the next request with a callback request, as a rogue server could.
"""

from __future__ import annotations

import itertools
import threading
from dataclasses import dataclass, field
from typing import Any

import cbor2
import numpy as np
import zmq

SIMULATION_STOPPED = 0
SIMULATION_RUNNING = 17  # sim.simulation_advancing_running
SCRIPT_HANDLE_46 = 1010000
"""Where CoppeliaSim 4.6 starts numbering scripts; no object has such a handle."""
DEMO_SPEED = 2.0
"""The wheel speed (rad/s) that the enabled demo script sets on every step."""

CONSTANTS = {
    "handle_world": -1, "handle_single": 0, "handle_tree": 2,
    "simulation_stopped": SIMULATION_STOPPED, "simulation_advancing_running": SIMULATION_RUNNING,
    "intparam_program_version": 0, "stringparam_resourcesdir": 1,
    "scripttype_childscript": 1, "scriptintparam_enabled": 4,
    "primitiveshape_cuboid": 3, "primitiveshape_cylinder": 5,
    "shapeintparam_static": 3003, "shapeintparam_respondable": 3004,
    "objectspecialproperty_collidable": 1, "objectspecialproperty_measurable": 2,
    "objectspecialproperty_detectable": 496, "objectspecialproperty_renderable": 512,
    "colorcomponent_ambient_diffuse": 0, "texturemap_cube": 3,
}

ROBOT_PATHS = (
    ["/PioneerP3DX", "/PioneerP3DX/leftMotor", "/PioneerP3DX/rightMotor"]
    + [f"/PioneerP3DX/ultrasonicSensor[{i}]" for i in range(16)]
)


@dataclass
class World:
    """What the fake CoppeliaSim knows; tests edit it before or between calls."""

    objects: dict[str, list[int]] = field(default_factory=dict)
    """Path → handles (several for one alias, e.g. ``/Wall``, at any depth)."""
    parents: dict[int, int] = field(default_factory=dict)
    """Handle → parent handle; absent: at the scene root."""
    program_version: int = 40601
    dt: float = 0.05
    time: float = 0.0
    state: int = SIMULATION_STOPPED
    stop_delay_polls: int = 1
    """How many ``getSimulationState`` calls still say running after a stop."""
    proximity: dict[int, tuple[int, float]] = field(default_factory=dict)
    """Sensor handle → (detected, distance) of the walls; absent means nothing detected."""
    sensed: bool = False
    """Whether a step has run its sensing pass since the simulation started."""
    image: bytes = bytes(256 * 256 * 3)
    """RGB, bottom row first, as CoppeliaSim sends it."""
    image_resolution: tuple[int, int] = (256, 256)
    matrices: dict[int, list[float]] = field(default_factory=dict)
    collision: bool = False
    """Whether the robot's body touches a wall (seen through a flag-overriding collection)."""
    collections: dict[int, int] = field(default_factory=dict)
    """Collection handle → its ``sim.createCollection`` options."""
    scripts: dict[int, bool] = field(default_factory=dict)
    """Script handle → enabled."""
    script_found_by_get_script: bool = True
    """Whether ``sim.getScript(childscript, base)`` returns the model's script."""
    joint_velocities: dict[int, float] = field(default_factory=dict)
    explicit_handling: dict[int, int] = field(default_factory=dict)
    """Vision sensor handle → its explicit-handling flags."""
    textures: dict[int, set[int]] = field(default_factory=dict)
    """Live texture id → the objects that use it."""
    shape_textures: dict[int, tuple[int, int]] = field(default_factory=dict)
    """Shape → (texture id, ``sim.setShapeTexture`` options) that it carries."""
    _handles: itertools.count = field(default_factory=lambda: itertools.count(100))
    _stopping: int = 0

    def new_handle(self) -> int:
        return next(self._handles)

    def add(self, path: str, parent: int = -1) -> int:
        handle = self.new_handle()
        self.objects.setdefault(path, []).append(handle)
        if parent != -1:
            self.parents[handle] = parent
        return handle

    def exists(self, handle: int) -> bool:
        return any(handle in handles for handles in self.objects.values())

    def path_of(self, handle: int) -> str:
        return next(path for path, handles in self.objects.items() if handle in handles)

    def move(self, handle: int, path: str) -> None:
        """File object ``handle`` under ``path`` (after a new alias or parent)."""
        for handles in self.objects.values():
            if handle in handles:
                handles.remove(handle)
        self.objects.setdefault(path, []).append(handle)

    def remove(self, handle: int) -> None:
        for handles in self.objects.values():
            if handle in handles:
                handles.remove(handle)
        self.shape_textures.pop(handle, None)
        for texture, users in list(self.textures.items()):
            users.discard(handle)
            if not users:
                del self.textures[texture]  # the texture dies with its last user


def stock_world(*, with_walls: bool = False, program_version: int = 40601) -> World:
    """A scene with the stock P3-DX and its demo script, enabled (and, for open-scene
    mode, walls and a target), as CoppeliaSim ``program_version`` holds it."""
    world = World(program_version=program_version)
    base = world.add(ROBOT_PATHS[0])
    for path in ROBOT_PATHS[1:]:
        world.add(path, parent=base)
    add_demo_script(world, base)
    if with_walls:
        world.add("/Wall")
        world.add("/Wall")
        world.add("/Target")
    return world


def add_demo_script(world: World, base: int) -> int:
    """The model's demo script, as a 4.6 script handle or a 4.7+ script object."""
    if world.program_version < 40700:
        script = SCRIPT_HANDLE_46 + len(world.scripts)
    else:
        script = world.add("/PioneerP3DX/Script", parent=base)
        world.script_found_by_get_script = False
    world.scripts[script] = True
    return script


class FakeCoppeliaSim:
    """The server thread. ``protocol=1`` answers like a CoppeliaSim 4.3–4.5 server;
    ``mute=True`` makes it swallow requests without replying (a hung server)."""

    def __init__(self, world: World | None = None, *, protocol: int = 2):
        self.world = world or stock_world()
        self.protocol = protocol
        self.mute = False
        self.stall_after_steps: int | None = None
        """Stop answering at this ``sim.step`` request (1 = the first one served)."""
        self.die_after_steps: int | None = None
        """Close the socket at this ``sim.step`` request, as a killed CoppeliaSim."""
        self.callback: str | None = None
        """Answer the next request by asking the client to run this function instead."""
        self.steps = 0
        self.calls: list[tuple[str, list[Any]]] = []
        self._context = zmq.Context()
        self._socket = self._context.socket(zmq.REP)
        self._socket.setsockopt(zmq.LINGER, 0)
        self.port = self._socket.bind_to_random_port("tcp://127.0.0.1")
        self._running = True
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def __enter__(self) -> FakeCoppeliaSim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self._running = False
        self._thread.join(timeout=2)
        if not self._socket.closed:
            self._socket.close(linger=0)
        self._context.term()

    @property
    def dead(self) -> bool:
        return self._socket.closed

    def names(self) -> list[str]:
        """The recorded function names, in order."""
        return [name for name, _ in self.calls]

    def _serve(self) -> None:
        pending_step = False
        while self._running:
            if not self._socket.poll(20):
                continue
            request = cbor2.loads(self._socket.recv())
            if self.mute:
                continue
            func, args = request.get("func"), request.get("args", [])
            if func == "sim.step":
                self.steps += 1
                if self.steps == self.die_after_steps:
                    self._socket.close(linger=0)
                    return
                if self.steps == self.stall_after_steps:
                    self.mute = True
                    continue
            if self.callback is not None:
                reply = {"func": self.callback, "args": ["from the server"]}
                self.callback = None
            elif self.protocol == 1:
                reply = {"success": False,
                         "error": "The client ZeroMQ remote API version does not match"}
            elif func == "_*executed*_" and pending_step:
                pending_step = False
                self._advance()
                reply = {"ret": []}
            elif func == "sim.step":
                self.calls.append((func, args))
                pending_step = True
                reply = {"func": "_*wait*_", "args": []}
            else:
                self.calls.append((func, args))
                try:
                    reply = {"ret": self._answer(func, args)}
                except LookupError as error:
                    reply = {"err": str(error)}
            self._socket.send(cbor2.dumps(reply))

    def _advance(self) -> None:
        """One simulation step: scripts act, time passes, the sensors sense."""
        world = self.world
        if any(world.scripts.values()):
            for path in ROBOT_PATHS[1:3]:
                world.joint_velocities[world.objects[path][0]] = DEMO_SPEED
        world.time += world.dt
        world.sensed = True

    def _answer(self, func: str, args: list[Any]) -> list[Any]:
        world = self.world
        name = func.removeprefix("sim.")
        if func == "zmqRemoteApi.require":
            return []
        if func == "zmqRemoteApi.info":
            functions = {n: {"func": {}} for n in _FUNCTIONS}
            return [{**functions, **{k: {"const": v} for k, v in CONSTANTS.items()}}]
        if name == "getInt32Param":
            return [world.program_version]
        if name == "getObject":
            options = args[1] if len(args) > 1 else {}
            handles = world.objects.get(args[0], [])
            index = options.get("index", 0)
            if index < len(handles):
                return [handles[index]]
            if options.get("noError"):
                return [-1]
            raise LookupError(f"object does not exist. (in function 'sim.getObject' {args[0]})")
        if name == "getObjectParent":
            return [world.parents.get(args[0], -1)]
        if name == "getSimulationState":
            if world._stopping:
                world._stopping -= 1
                return [SIMULATION_RUNNING]
            return [world.state]
        if name == "stopSimulation":
            if world.state != SIMULATION_STOPPED:
                world._stopping = world.stop_delay_polls
            world.state = SIMULATION_STOPPED
            return []
        if name == "startSimulation":
            world.state, world.time, world.sensed = SIMULATION_RUNNING, 0.0, False
            return []
        if name == "getSimulationTime":
            return [world.time]
        if name == "getSimulationTimeStep":
            return [world.dt]
        if name == "readProximitySensor":
            if not world.sensed:
                return [-1, 0.0, [0, 0, 0], -1, [0, 0, 0]]
            return self._proximity(args[0])
        if name == "checkProximitySensor":
            if args[1] not in world.collections:
                raise LookupError(f"invalid entity handle {args[1]}")
            return self._proximity(args[0])
        if name == "getVisionSensorImg":
            return [world.image, list(world.image_resolution)]
        if name == "createVisionSensor":
            handle = world.new_handle()
            world.explicit_handling[handle] = args[0] & 1
            return [handle]
        if name == "getExplicitHandling":
            return [world.explicit_handling.get(args[0], 0)]
        if name == "setObjectAlias":
            handle, alias = args
            parent = world.parents.get(handle, -1)
            prefix = "" if parent == -1 else world.path_of(parent)
            world.move(handle, f"{prefix}/{alias}")
            return []
        if name == "setObjectParent":
            handle, parent = args[0], args[1]
            alias = world.path_of(handle).rsplit("/", 1)[1]
            world.parents[handle] = parent
            world.move(handle, f"{world.path_of(parent)}/{alias}")
            return []
        if name == "getObjectMatrix":
            return [world.matrices.get(args[0], [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0])]
        if name == "getObjectPosition":
            return [[0.0, 0.0, 0.1]]
        if name == "createCollection":
            handle = world.new_handle()
            world.collections[handle] = args[0]
            return [handle]
        if name == "checkCollision":
            overrides = all(world.collections.get(c, 0) & 1 for c in args[:2])
            return [int(world.collision and overrides), [-1, -1]]
        if name == "getScript":
            found = list(world.scripts) if world.script_found_by_get_script else []
            return [found[-1] if found else -1]
        if name == "setObjectInt32Param":
            handle, parameter, value = args
            if not world.exists(handle):
                raise LookupError("object does not exist. (in function 'sim.setObjectInt32Param')")
            if handle in world.scripts and parameter == CONSTANTS["scriptintparam_enabled"]:
                world.scripts[handle] = bool(value)
            return [1]
        if name == "setScriptInt32Param":
            handle, parameter, value = args
            if handle not in world.scripts:
                raise LookupError("script does not exist. (in function 'sim.setScriptInt32Param')")
            if parameter == CONSTANTS["scriptintparam_enabled"]:
                world.scripts[handle] = bool(value)
            return [1]
        if name == "setJointTargetVelocity":
            world.joint_velocities[args[0]] = args[1]
            return []
        if name == "getJointTargetVelocity":
            return [world.joint_velocities.get(args[0], 0.0)]
        if name == "getStringParam":
            return ["/opt/coppeliasim"]
        if name == "loadModel":
            base = world.add(ROBOT_PATHS[0])
            for path in ROBOT_PATHS[1:]:
                world.add(path, parent=base)
            add_demo_script(world, base)
            return [base]
        if name == "createPrimitiveShape":
            return [world.add("/Shape")]
        if name == "createTexture":
            plane, texture = world.add("/Plane"), world.new_handle()
            world.textures[texture] = {plane}
            return [plane, texture, [64, 64]]
        if name == "setShapeTexture":
            shape, texture, _mapping, options = args[:4]
            world.shape_textures.pop(shape, None)  # the shape's old texture goes first
            if texture in world.textures:
                world.textures[texture].add(shape)
                world.shape_textures[shape] = (texture, options)
            return [1]
        if name == "removeObjects":
            for handle in args[0]:
                world.remove(handle)
            return []
        if name in _SETTERS:
            return []
        raise LookupError(f"No such function: {func}")

    def _proximity(self, sensor: int) -> list[Any]:
        detected, distance = self.world.proximity.get(sensor, (0, 0.0))
        return [detected, distance, [0, 0, distance], -1, [0, 0, 1]]


_SETTERS = {
    "setStepping", "setObjectPosition", "setObjectOrientation", "setObjectMatrix",
    "setObjectSpecialProperty", "setShapeColor", "writeTexture", "addItemToCollection",
    "destroyCollection", "handleVisionSensor",
}
_FUNCTIONS = (
    {"step", "getInt32Param", "getObject", "getObjectParent", "getSimulationState",
     "stopSimulation", "startSimulation", "getSimulationTime", "getSimulationTimeStep",
     "readProximitySensor", "checkProximitySensor", "getVisionSensorImg",
     "createVisionSensor", "getExplicitHandling", "setObjectAlias", "setObjectParent",
     "getObjectMatrix", "getObjectPosition", "createCollection", "checkCollision",
     "getScript", "setObjectInt32Param", "setScriptInt32Param", "setJointTargetVelocity",
     "getJointTargetVelocity", "getStringParam", "loadModel", "createPrimitiveShape",
     "createTexture", "setShapeTexture", "removeObjects"}
    | _SETTERS
)


def gradient_image(height: int = 256, width: int = 256) -> np.ndarray:
    """An RGB image whose red channel is the row index: row order is visible in it."""
    image = np.zeros((height, width, 3), dtype=np.uint8)
    image[..., 0] = np.arange(height, dtype=np.uint8)[:, None]
    image[..., 1] = np.arange(width, dtype=np.uint8)[None, :]
    return image
