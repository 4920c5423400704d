"""The CoppeliaSim backend: the paper's simulator, driven through its ZMQ remote API.

Needs the optional extra ``pip install evofql[coppeliasim]`` (the official
``coppeliasim-zmqremoteapi-client``) and a running CoppeliaSim ≥ 4.6; see
``docs/coppeliasim.md``.
"""

from evofql.sim.coppeliasim.backend import CoppeliaSimBackend
from evofql.sim.coppeliasim.connection import (
    CallbackRefusedError,
    Connection,
    CoppeliaSimError,
    CoppeliaSimTimeoutError,
    MissingObjectError,
    ProtocolMismatchError,
)

__all__ = [
    "CallbackRefusedError",
    "Connection",
    "CoppeliaSimBackend",
    "CoppeliaSimError",
    "CoppeliaSimTimeoutError",
    "MissingObjectError",
    "ProtocolMismatchError",
]
