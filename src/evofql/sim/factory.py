"""Choosing a backend by name, how to reach CoppeliaSim, and the command-line flags that do
it."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Literal

from evofql.sim.backend import Backend
from evofql.sim.mujoco_backend import MujocoBackend
from evofql.world.robot import CAMERA_FOV_DEG
from evofql.world.scenario import Scenario

BACKENDS = ("mujoco", "coppeliasim")


@dataclass(frozen=True)
class CoppeliaSimSettings:
    """How to reach CoppeliaSim's ZMQ remote API (backend "coppeliasim" only)."""

    host: str = "localhost"
    """The host CoppeliaSim runs on."""
    port: int = 23000
    """Its ZMQ remote API port."""
    timeout_s: float = 5.0
    """Give up on a CoppeliaSim that does not answer within this time (s)."""
    scene: Literal["build", "open"] = "build"
    """"build": the scenario in an empty scene; "open": the walls, target and robot of the
    scene already open."""

    def __post_init__(self) -> None:
        if self.scene not in ("build", "open"):
            raise ValueError(f"coppeliasim scene must be build or open, got {self.scene!r}")
        if not self.timeout_s > 0:
            raise ValueError(f"coppeliasim timeout_s must be > 0, got {self.timeout_s}")

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> CoppeliaSimSettings:
        """The settings of the flags of :func:`add_backend_arguments`."""
        return cls(host=args.host, port=args.port, timeout_s=args.coppeliasim_timeout,
                   scene=args.coppeliasim_scene)


def add_backend_arguments(parser: argparse.ArgumentParser, *, connection: bool = True) -> None:
    """Add ``--backend`` to a command that runs a robot, and with ``connection`` the flags of
    :class:`CoppeliaSimSettings` (``--host``, ``--port``, ``--coppeliasim-timeout``,
    ``--coppeliasim-scene``; ``evofql train`` has them as settings of its own)."""
    group = parser.add_argument_group("simulator")
    group.add_argument("--backend", choices=BACKENDS, default="mujoco",
                       help="simulator to run the robot in (default: the embedded MuJoCo)")
    if not connection:
        return
    defaults = CoppeliaSimSettings()
    group.add_argument("--host", default=defaults.host,
                       help=f"CoppeliaSim ZMQ remote API host (default: {defaults.host})")
    group.add_argument("--port", type=int, default=defaults.port,
                       help=f"CoppeliaSim ZMQ remote API port (default: {defaults.port})")
    group.add_argument("--coppeliasim-timeout", type=float, default=defaults.timeout_s,
                       metavar="SECONDS",
                       help="give up on a CoppeliaSim that does not answer within this time "
                            f"(default: {defaults.timeout_s:g})")
    group.add_argument("--coppeliasim-scene", choices=("build", "open"), default=defaults.scene,
                       help="build the scenario in an empty scene (default), or use the walls, "
                            "target and robot of the scene already open")


def backend_from_args(args: argparse.Namespace, scenario: Scenario, *,
                      camera_fov_deg: float = CAMERA_FOV_DEG) -> Backend:
    """The backend that the flags of :func:`add_backend_arguments` ask for."""
    return make_backend(args.backend, scenario,
                        coppeliasim=CoppeliaSimSettings.from_args(args),
                        camera_fov_deg=camera_fov_deg)


def make_backend(name: str, scenario: Scenario, *,
                 coppeliasim: CoppeliaSimSettings | None = None,
                 camera_fov_deg: float = CAMERA_FOV_DEG) -> Backend:
    """Build backend ``name`` (``mujoco`` or ``coppeliasim``) with the robot at the start of
    ``scenario``; ``coppeliasim`` (default: :class:`CoppeliaSimSettings`'s) says how to
    reach CoppeliaSim."""
    if name == "mujoco":
        return MujocoBackend(scenario, camera_fov_deg=camera_fov_deg)
    if name == "coppeliasim":
        from evofql.sim.coppeliasim import CoppeliaSimBackend

        reach = coppeliasim or CoppeliaSimSettings()
        return CoppeliaSimBackend(scenario, host=reach.host, port=reach.port,
                                  timeout_s=reach.timeout_s,
                                  use_open_scene=reach.scene == "open",
                                  camera_fov_deg=camera_fov_deg)
    raise ValueError(f"unknown backend {name!r} (valid: {', '.join(BACKENDS)})")
