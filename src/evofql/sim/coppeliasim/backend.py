"""The P3-DX in a running CoppeliaSim, behind the same :class:`~evofql.sim.backend.Backend`
interface as the MuJoCo backend, so the paper's controller, scenarios and experiments
(Section IV, run in CoppeliaSim by the paper) run unchanged in the paper's own simulator.

The simulation is stepped synchronously (``sim.setStepping(True)``, one ``sim.step()`` per
simulation time step), so learning sees every control period however slow it is.
Stopping a simulation turns stepping off, so every attempt sets it again before
``sim.startSimulation``.
"""

from __future__ import annotations

import contextlib
import math
import time

import numpy as np

from evofql.sim.backend import physics_steps
from evofql.sim.coppeliasim import scene
from evofql.sim.coppeliasim.connection import Connection, CoppeliaSimError
from evofql.world import robot
from evofql.world.robot import Pose, WheelCommand
from evofql.world.scenario import Scenario

STOP_POLL_S = 0.01
"""Pause between checks that the simulation has stopped."""
MOTOR_TOLERANCE_RAD_S = 1e-6
"""How far a wheel joint's target velocity may be from the one set before it counts as
changed by something else (the model's demo script)."""


class CoppeliaSimBackend:
    """A stock P3-DX in CoppeliaSim (≥ 4.6) reached through the ZMQ remote API.

    Parameters
    ----------
    scenario
        The scenario to run; the robot is put at its start pose at once.
    host, port
        Where CoppeliaSim's ZMQ remote API server listens (default ``localhost:23000``).
    timeout_s
        Longest wait for any one reply and for the simulation to stop, in seconds; past it
        a :class:`~evofql.sim.coppeliasim.CoppeliaSimTimeoutError` names the address.
    use_open_scene
        False (default): build the scenario's walls and target, and load the stock P3-DX if
        the scene has none, through the API. True: use the walls (``/Wall``), target
        (``/Target``) and robot that the open scene already holds; only the robot's start
        pose and the target's position come from ``scenario``.

    Notes
    -----
    Per attempt, :meth:`reset` stops the simulation and waits until it has stopped
    (CoppeliaSim restores the scene's initial state on stop), rebuilds the world for a new
    scenario, sets stepping, places the robot and the target, and starts the simulation;
    simulated time is then 0. The sonars sense on demand, against the walls only
    (``sim.checkProximitySensor``), so they read from the first observation on, before
    any simulation step has run its sensing pass. Yaw is read from the robot base's x
    axis and set as the rotation about the world z, which assumes the model's base frame
    has x forward and z up, as the stock model has.
    """

    def __init__(self, scenario: Scenario, *, host: str = "localhost", port: int = 23000,
                 timeout_s: float = 5.0, use_open_scene: bool = False,
                 camera_fov_deg: float = robot.CAMERA_FOV_DEG):
        self.scenario = scenario
        self.camera_fov_deg = camera_fov_deg
        self.use_open_scene = use_open_scene
        self._connection = Connection(host, port, timeout_s=timeout_s)
        try:
            self._sim = self._connection.sim
            self._stop()
            self._robot = self._setup_robot()
            self._world = self._setup_world(scenario)
            self._dt = float(self._sim.getSimulationTimeStep())
            self.reset()
        except BaseException:
            self._connection.close()
            raise

    def _setup_robot(self) -> scene.RobotHandles:
        names = scene.robot_paths(self._sim)
        if names is None:
            if self.use_open_scene:
                raise scene.MissingObjectError(
                    f"CoppeliaSim scene has no object {scene.CURRENT_NAMES.base} "
                    f"(nor {scene.LEGACY_NAMES.base}): open a scene with the stock P3-DX"
                )
            scene.load_robot(self._sim)
            names = scene.CURRENT_NAMES
        return scene.robot_handles(self._sim, names,
                                   program_version=self._connection.program_version,
                                   camera_fov_deg=self.camera_fov_deg)

    def _setup_world(self, scenario: Scenario) -> scene.WorldHandles:
        if self.use_open_scene:
            return scene.open_world(self._sim)
        return scene.build_world(self._sim, scenario)

    def _stop(self) -> None:
        """Stop the simulation and wait until CoppeliaSim reports it stopped."""
        sim = self._sim
        sim.stopSimulation()
        deadline = time.monotonic() + self._connection.timeout_s
        while sim.getSimulationState() != sim.simulation_stopped:
            if time.monotonic() > deadline:
                raise CoppeliaSimError(
                    f"CoppeliaSim at {self._connection.address} did not stop its simulation "
                    f"within {self._connection.timeout_s:g} s"
                )
            time.sleep(STOP_POLL_S)

    def reset(self, scenario: Scenario | None = None, *, start: Pose | None = None) -> None:
        """Stop, (re)build for a new ``scenario``, place robot and target, start at t = 0.

        ``start``, when given, replaces the scenario's start pose for this attempt only.
        """
        sim = self._sim
        self._stop()
        if scenario is not None and scenario != self.scenario:
            sim.destroyCollection(self._world.wall_collection)
            self._world = self._setup_world(scenario)
            self.scenario = scenario
        sim.setStepping(True)
        start = self.scenario.start if start is None else start
        target = self.scenario.target
        base_z = sim.getObjectPosition(self._robot.base, sim.handle_world)[2]
        sim.setObjectPosition(self._robot.base, [start.x, start.y, base_z], sim.handle_world)
        sim.setObjectOrientation(self._robot.base, [0, 0, start.yaw], sim.handle_world)
        target_z = sim.getObjectPosition(self._world.target, sim.handle_world)[2]
        sim.setObjectPosition(self._world.target, [target.x, target.y, target_z],
                              sim.handle_world)
        sim.startSimulation()

    def drive(self, command: WheelCommand) -> None:
        """Set both wheel joints' target velocities and step for the command's duration.

        The duration must be a whole number of the scene's simulation time steps
        (:func:`~evofql.sim.backend.physics_steps`). Afterwards both joints must still hold
        the velocities set here; if not, something else in the scene drives them (the stock
        model's demo script, left enabled) and :class:`CoppeliaSimError` says so.
        """
        sim = self._sim
        steps = physics_steps(command.duration_s, self._dt)
        motors = ((self._robot.left_motor, command.left_rad_s),
                  (self._robot.right_motor, command.right_rad_s))
        for joint, velocity in motors:
            sim.setJointTargetVelocity(joint, velocity)
        for _ in range(steps):
            sim.step()
        for joint, velocity in motors:
            held = float(sim.getJointTargetVelocity(joint))
            if abs(held - velocity) > MOTOR_TOLERANCE_RAD_S:
                raise CoppeliaSimError(
                    f"CoppeliaSim at {self._connection.address}: a wheel joint of the P3-DX "
                    f"was set to {velocity:g} rad/s but holds {held:g} rad/s after "
                    f"{steps} steps; another script drives the motors (the model's demo "
                    "script is still enabled?): disable it or remove it from the scene"
                )

    def camera_frame(self) -> np.ndarray:
        """The camera image, uint8 (256, 256, 3) RGB, row 0 at the top.

        CoppeliaSim sends RGB bytes with the bottom row first; they are flipped here.
        """
        sim = self._sim
        if self._robot.camera_explicit:
            sim.handleVisionSensor(self._robot.camera)
        data, (width, height) = sim.getVisionSensorImg(self._robot.camera)
        if (height, width) != robot.CAMERA_RESOLUTION:
            raise CoppeliaSimError(
                f"the robot's camera is {width}×{height} pixels; the controller needs "
                f"{robot.CAMERA_RESOLUTION[1]}×{robot.CAMERA_RESOLUTION[0]}"
            )
        image = np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)
        return np.ascontiguousarray(image[::-1])

    def sonar_ranges(self) -> np.ndarray:
        """The 16 sonar distances (m) to the walls; nothing detected, or farther than 1 m,
        reads 999.

        Each sonar senses now, against the wall collection only (the robot's own body
        and the target are never seen), rather than reporting the last sensing pass of a
        simulation step, which has not run yet right after :meth:`reset`.
        """
        ranges = np.full(robot.NUM_SONARS, robot.NO_DETECTION)
        walls = self._world.wall_collection
        for index, handle in enumerate(self._robot.sonars):
            detected, distance, *_ = self._sim.checkProximitySensor(handle, walls)
            if detected > 0 and distance <= robot.SONAR_RANGE_M:
                ranges[index] = distance
        return ranges

    def pose(self) -> Pose:
        """Position of the robot base and the heading of its x axis, in the world frame."""
        m = self._sim.getObjectMatrix(self._robot.base, self._sim.handle_world)
        return Pose(float(m[3]), float(m[7]), math.atan2(m[4], m[0]))

    def body_contact(self) -> bool:
        """Whether any shape of the robot's tree collides with a wall."""
        result, *_ = self._sim.checkCollision(self._robot.collection, self._world.wall_collection)
        return bool(result)

    def sim_time(self) -> float:
        return float(self._sim.getSimulationTime())

    def close(self) -> None:
        """Stop the simulation (if still connected) and drop the connection."""
        with contextlib.suppress(CoppeliaSimError):
            self._stop()
        self._connection.close()
