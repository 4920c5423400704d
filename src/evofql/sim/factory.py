"""Choosing a backend by name, and the command-line flags that do it."""

from __future__ import annotations

import argparse

from evofql.sim.backend import Backend
from evofql.sim.mujoco_backend import MujocoBackend
from evofql.world.robot import CAMERA_FOV_DEG
from evofql.world.scenario import Scenario

BACKENDS = ("mujoco", "coppeliasim")


def add_backend_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--backend``, ``--host`` and ``--port`` to a command that runs a robot."""
    group = parser.add_argument_group("simulator")
    group.add_argument("--backend", choices=BACKENDS, default="mujoco",
                       help="simulator to run the robot in (default: the embedded MuJoCo)")
    group.add_argument("--host", default="localhost",
                       help="CoppeliaSim ZMQ remote API host (default: localhost)")
    group.add_argument("--port", type=int, default=23000,
                       help="CoppeliaSim ZMQ remote API port (default: 23000)")
    group.add_argument("--coppeliasim-timeout", type=float, default=5.0, metavar="SECONDS",
                       help="give up on a CoppeliaSim that does not answer within this time")
    group.add_argument("--coppeliasim-scene", choices=("build", "open"), default="build",
                       help="build the scenario in an empty scene (default), or use the walls, "
                            "target and robot of the scene already open")


def backend_from_args(args: argparse.Namespace, scenario: Scenario, *,
                      camera_fov_deg: float = CAMERA_FOV_DEG) -> Backend:
    """The backend that the flags of :func:`add_backend_arguments` ask for."""
    return make_backend(args.backend, scenario, host=args.host, port=args.port,
                        timeout_s=args.coppeliasim_timeout,
                        use_open_scene=args.coppeliasim_scene == "open",
                        camera_fov_deg=camera_fov_deg)


def make_backend(name: str, scenario: Scenario, *, host: str = "localhost",
                 port: int = 23000, timeout_s: float = 5.0, use_open_scene: bool = False,
                 camera_fov_deg: float = CAMERA_FOV_DEG) -> Backend:
    """Build backend ``name`` (``mujoco`` or ``coppeliasim``) with the robot at the start of
    ``scenario``; ``host``, ``port``, ``timeout_s`` and ``use_open_scene`` concern
    CoppeliaSim only."""
    if name == "mujoco":

        return MujocoBackend(scenario, camera_fov_deg=camera_fov_deg)
    if name == "coppeliasim":
        from evofql.sim.coppeliasim import CoppeliaSimBackend

        return CoppeliaSimBackend(scenario, host=host, port=port, timeout_s=timeout_s,
                                  use_open_scene=use_open_scene,
                                  camera_fov_deg=camera_fov_deg)
    raise ValueError(f"unknown backend {name!r} (valid: {', '.join(BACKENDS)})")
