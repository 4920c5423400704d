"""Choosing a backend by name, and the command-line flags that do it."""

from __future__ import annotations

import argparse

from evofql.scenario import Scenario
from evofql.sim.backend import Backend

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


def make_backend(name: str, scenario: Scenario, *, host: str = "localhost",
                 port: int = 23000) -> Backend:
    """Build backend ``name`` (``mujoco`` or ``coppeliasim``) with the robot at the start of
    ``scenario``."""
    if name == "mujoco":
        from evofql.sim.mujoco_backend import MujocoBackend

        return MujocoBackend(scenario)
    if name == "coppeliasim":
        from evofql.sim.coppeliasim import CoppeliaSimBackend

        return CoppeliaSimBackend(scenario, host=host, port=port)
    raise ValueError(f"unknown backend {name!r} (valid: {', '.join(BACKENDS)})")
