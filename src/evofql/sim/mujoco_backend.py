"""The embedded simulator: the P3-DX in MuJoCo, headless (the default backend).

Implements :class:`evofql.sim.backend.Backend`. Sonars are MuJoCo rangefinders (one ray
each, along the stock headings; a ray that hits nothing within ``robot.SONAR_RANGE_M``
reads 999, Section III.A); the camera is rendered offscreen (``MUJOCO_GL=egl`` by default,
OSMesa as the fallback: :mod:`evofql.sim.gl`). The wheels are velocity servos, so a
:class:`~evofql.world.robot.WheelCommand` sets their target speeds and the physics does the rest.
"""

from __future__ import annotations

import math

import numpy as np

from evofql.sim.backend import physics_steps
from evofql.sim.gl import RenderingUnavailable, choose_gl
from evofql.sim.mjcf import build_mjcf
from evofql.world import robot
from evofql.world.robot import Pose, WheelCommand
from evofql.world.scenario import Scenario

choose_gl()
import mujoco  # noqa: E402  (MUJOCO_GL must be set before the import)

_NO_SENSORS = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)


class CameraRenderer(mujoco.Renderer):
    """MuJoCo's offscreen renderer, able to move to another model of the same assets.

    Making a :class:`mujoco.Renderer` makes a GL context, a scene and a render context:
    most of the cost is the GL context's, and more than the reset of a whole attempt when
    every attempt is in a new layout. Every model of :func:`~evofql.sim.mjcf.build_mjcf`
    has the same textures and materials and no meshes, skins or flexes, so the GL context
    and the scene can stay: :meth:`rebind` makes only the render context of the new model
    (its textures uploaded again), a small part of it. It sets the renderer's model and render
    context, which :class:`mujoco.Renderer` keeps in private attributes;
    ``tests/sim/test_mujoco_backend.py`` checks that a rebound renderer draws the same
    pixels, depth and segmentation as a new one, so a MuJoCo release that changes them
    fails there, not silently.
    """

    def rebind(self, model: mujoco.MjModel) -> None:
        """Draw ``model`` from now on (a model of :func:`~evofql.sim.mjcf.build_mjcf`)."""
        if self._gl_context:
            self._gl_context.make_current()
        self._mjr_context.free()
        self._model = model
        self._mjr_context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr_context)
        self._mjr_context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR


class MujocoBackend:
    """A P3-DX in ``scenario``, simulated by MuJoCo; see :class:`~evofql.sim.backend.Backend`.

    Parameters
    ----------
    scenario : Scenario
        The world to build; the robot starts at its start pose.
    camera_fov_deg : float
        Field of view of the square camera image (the paper's 60°; Section V proposes a
        wider one against the failure mode of Fig. 9b).
    """

    def __init__(self, scenario: Scenario, *, camera_fov_deg: float = robot.CAMERA_FOV_DEG):
        if not 0 < camera_fov_deg < 180:
            raise ValueError(f"camera_fov_deg must be in (0, 180), got {camera_fov_deg}")
        self.camera_fov_deg = camera_fov_deg
        self._renderer: mujoco.Renderer | None = None
        self._build(scenario)

    def _build(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.model = mujoco.MjModel.from_xml_string(
            build_mjcf(scenario, camera_fov_deg=self.camera_fov_deg))
        self.data = mujoco.MjData(self.model)
        if self._renderer is not None:  # a new world: the camera keeps its GL context
            self._renderer.rebind(self.model)
        model = self.model
        self._camera_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "front")
        robot_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "robot")
        # The robot's geoms are those of its body tree (chassis, caster, wheels).
        self._robot_geoms = frozenset(
            g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] == robot_body
        )
        self._wall_geoms = frozenset(
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"wall{i}")
            for i in range(len(scenario.walls))
        )
        self._sonar_adr = np.array([
            model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, f"sonar{i}")]
            for i in range(robot.NUM_SONARS)
        ])
        self._scene_option = mujoco.MjvOption()
        self._scene_option.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False
        self.reset()

    def reset(self, scenario: Scenario | None = None, *, start: Pose | None = None) -> None:
        if scenario is not None and scenario != self.scenario:
            self._build(scenario)
        mujoco.mj_resetData(self.model, self.data)
        if start is not None:
            # The free joint's position and orientation; the height stays the model's.
            self.data.qpos[0:2] = (start.x, start.y)
            self.data.qpos[3:7] = (math.cos(start.yaw / 2), 0.0, 0.0, math.sin(start.yaw / 2))
        mujoco.mj_forward(self.model, self.data)

    def drive(self, command: WheelCommand) -> None:
        substeps = physics_steps(command.duration_s, self.model.opt.timestep)
        self.data.ctrl[:] = (command.left_rad_s, command.right_rad_s)
        # Nothing reads the sensors between substeps, and they do not act on the dynamics:
        # skip the 16 sonar ray casts of every substep (a quarter of the physics time) and
        # compute them once in the mj_forward below. The state is bit-identical either way.
        options = self.model.opt
        enabled = options.disableflags
        options.disableflags = enabled | _NO_SENSORS
        try:
            mujoco.mj_step(self.model, self.data, nstep=substeps)
        finally:
            options.disableflags = enabled
        # mj_step leaves positions and sensors one substep behind the state; bring them up.
        mujoco.mj_forward(self.model, self.data)

    def camera_frame(self) -> np.ndarray:
        renderer = self._camera_renderer()
        renderer.update_scene(self.data, self._camera_id, self._scene_option)
        return renderer.render()

    def _camera_renderer(self) -> mujoco.Renderer:
        """The offscreen renderer of the camera, made on first use."""
        if self._renderer is None:
            height, width = robot.CAMERA_RESOLUTION
            try:
                self._renderer = CameraRenderer(self.model, height=height, width=width)
            except Exception as error:  # the GL libraries raise many kinds
                raise RenderingUnavailable(choose_gl(), error) from error
            flags = self._renderer.scene.flags
            for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION,
                         mujoco.mjtRndFlag.mjRND_SKYBOX):
                flags[flag] = False
        return self._renderer

    def camera_depth(self) -> np.ndarray:
        """The camera's depth buffer now, as in :meth:`camera_frame` but in metres.

        Returns
        -------
        ndarray, float32, shape (256, 256)
            Distance along the optical axis (not along the ray) to the surface seen at each
            pixel, row 0 at the top; where nothing is hit, MuJoCo's far plane
            (``zfar`` × the model extent).
        """
        renderer = self._camera_renderer()
        renderer.enable_depth_rendering()
        try:
            renderer.update_scene(self.data, self._camera_id, self._scene_option)
            return renderer.render().astype(np.float32)
        finally:
            renderer.disable_depth_rendering()

    def camera_segmentation(self) -> np.ndarray:
        """Which geom the camera sees at each pixel now.

        Returns
        -------
        ndarray, int32, shape (256, 256)
            The MuJoCo geom id per pixel, row 0 at the top; −1 where no geom is seen.
        """
        renderer = self._camera_renderer()
        renderer.enable_segmentation_rendering()
        try:
            renderer.update_scene(self.data, self._camera_id, self._scene_option)
            ids = renderer.render()
        finally:
            renderer.disable_segmentation_rendering()
        is_geom = ids[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
        return np.where(is_geom, ids[..., 0], -1).astype(np.int32)

    def camera_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The camera's pose in the world now.

        Returns
        -------
        position : ndarray, float64, shape (3,)
            The optical centre, metres.
        rotation : ndarray, float64, shape (3, 3)
            Columns are the camera's x (image right), y (image up) and z axes in the world;
            the camera looks along −z (MuJoCo's convention).
        """
        position = self.data.cam_xpos[self._camera_id].copy()
        rotation = self.data.cam_xmat[self._camera_id].reshape(3, 3).copy()
        return position, rotation

    def textured_geom_ids(self) -> frozenset[int]:
        """Geom ids of the walls with a texture (``noise`` or ``checker``, not ``flat``):
        the surfaces whose motion optical flow can see."""
        return frozenset(
            mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, f"wall{i}")
            for i, wall in enumerate(self.scenario.walls)
            if wall.texture != "flat"
        )

    def sonar_ranges(self) -> np.ndarray:
        readings = self.data.sensordata[self._sonar_adr].astype(np.float64)
        missed = (readings < 0) | (readings > robot.SONAR_RANGE_M)
        readings[missed] = robot.NO_DETECTION
        return readings

    def pose(self) -> Pose:
        x, y = self.data.qpos[0], self.data.qpos[1]
        w, qx, qy, qz = self.data.qpos[3:7]
        yaw = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        return Pose(float(x), float(y), yaw)

    def body_contact(self) -> bool:
        contacts = self.data.contact[: self.data.ncon]
        for g1, g2 in zip(contacts.geom1, contacts.geom2, strict=True):
            if (g1 in self._robot_geoms and g2 in self._wall_geoms) or (
                g2 in self._robot_geoms and g1 in self._wall_geoms
            ):
                return True
        return False

    def sim_time(self) -> float:
        return float(self.data.time)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
