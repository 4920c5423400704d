"""A stand-in CoppeliaSim that speaks the ZMQ remote API protocol 2, for tests.

A daemon thread binds a ZMQ REP socket on 127.0.0.1 and answers CBOR requests
``{"func", "args", "uuid", ...}`` the way CoppeliaSim's ``ZMQ remote API server`` add-on
does: ``{"ret": [...]}`` or ``{"err": msg}``, the ``zmqRemoteApi.require`` /
``zmqRemoteApi.info`` handshake, and ``sim.step`` as a ``_*wait*_`` reply that the client
acknowledges with ``_*executed*_`` before the step completes. Behind it is a tiny
scripted world: objects by path, a simulation state, time advancing by ``dt`` per step,
configurable proximity readings and camera image. Every call is recorded in ``calls``.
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
    """Path → handles (several for one alias, e.g. ``/Wall``)."""
    program_version: int = 40601
    dt: float = 0.05
    time: float = 0.0
    state: int = SIMULATION_STOPPED
    stop_delay_polls: int = 1
    """How many ``getSimulationState`` calls still say running after a stop."""
    proximity: dict[int, tuple[int, float]] = field(default_factory=dict)
    """Sensor handle → (detected, distance); absent means nothing detected."""
    image: bytes = bytes(256 * 256 * 3)
    """RGB, bottom row first, as CoppeliaSim sends it."""
    image_resolution: tuple[int, int] = (256, 256)
    matrices: dict[int, list[float]] = field(default_factory=dict)
    collision: bool = False
    _handles: itertools.count = field(default_factory=lambda: itertools.count(100))
    _stopping: int = 0

    def new_handle(self) -> int:
        return next(self._handles)

    def add(self, path: str) -> int:
        handle = self.new_handle()
        self.objects.setdefault(path, []).append(handle)
        return handle


def stock_world(*, with_walls: bool = False) -> World:
    """A scene with the stock P3-DX (and, for open-scene mode, walls and a target)."""
    world = World()
    for path in ROBOT_PATHS:
        world.add(path)
    if with_walls:
        world.add("/Wall")
        world.add("/Wall")
        world.add("/Target")
    return world


class FakeCoppeliaSim:
    """The server thread. ``protocol=1`` answers like a CoppeliaSim 4.3–4.5 server;
    ``mute=True`` makes it swallow requests without replying (a hung server)."""

    def __init__(self, world: World | None = None, *, protocol: int = 2):
        self.world = world or stock_world()
        self.protocol = protocol
        self.mute = False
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
        self._socket.close(linger=0)
        self._context.term()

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
            if self.protocol == 1:
                reply = {"success": False,
                         "error": "The client ZeroMQ remote API version does not match"}
            elif func == "_*executed*_" and pending_step:
                pending_step = False
                self.world.time += self.world.dt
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
            world.state, world.time = SIMULATION_RUNNING, 0.0
            return []
        if name == "getSimulationTime":
            return [world.time]
        if name == "getSimulationTimeStep":
            return [world.dt]
        if name == "readProximitySensor":
            detected, distance = world.proximity.get(args[0], (0, 0.0))
            return [detected, distance, [0, 0, distance], -1, [0, 0, 1]]
        if name == "getVisionSensorImg":
            return [world.image, list(world.image_resolution)]
        if name == "getObjectMatrix":
            return [world.matrices.get(args[0], [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0])]
        if name == "getObjectPosition":
            return [[0.0, 0.0, 0.1]]
        if name == "checkCollision":
            return [int(world.collision), [-1, -1]]
        if name == "getScript":
            return [-1]
        if name == "getStringParam":
            return ["/opt/coppeliasim"]
        if name == "loadModel":
            for path in ROBOT_PATHS:
                world.add(path)
            return [world.objects["/PioneerP3DX"][0]]
        if name == "createTexture":
            return [world.new_handle(), world.new_handle(), [64, 64]]
        if name in _CREATORS:
            return [world.new_handle()]
        if name in _SETTERS:
            return []
        raise LookupError(f"No such function: {func}")


_CREATORS = {"createVisionSensor", "createPrimitiveShape", "createCollection"}
_SETTERS = {
    "setStepping", "setObjectPosition", "setObjectOrientation", "setObjectMatrix",
    "setJointTargetVelocity", "setObjectAlias", "setObjectParent", "setObjectInt32Param",
    "setObjectSpecialProperty", "setShapeColor", "setShapeTexture", "writeTexture",
    "removeObjects", "addItemToCollection", "destroyCollection", "handleVisionSensor",
}
_FUNCTIONS = (
    {"step", "getInt32Param", "getObject", "getSimulationState", "stopSimulation",
     "startSimulation", "getSimulationTime", "getSimulationTimeStep", "readProximitySensor",
     "getVisionSensorImg", "getObjectMatrix", "getObjectPosition", "checkCollision",
     "getScript", "getStringParam", "loadModel", "createTexture"}
    | _CREATORS | _SETTERS
)


def gradient_image(height: int = 256, width: int = 256) -> np.ndarray:
    """An RGB image whose red channel is the row index: row order is visible in it."""
    image = np.zeros((height, width, 3), dtype=np.uint8)
    image[..., 0] = np.arange(height, dtype=np.uint8)[:, None]
    image[..., 1] = np.arange(width, dtype=np.uint8)[None, :]
    return image
