"""Talking to CoppeliaSim through its official ZMQ remote API client, without ever hanging.

The client (``coppeliasim-zmqremoteapi-client``, protocol 2, CoppeliaSim ≥ 4.6) sends CBOR
requests ``{"func", "args"}`` on a ZMQ REQ socket and waits for the reply with a blocking
``recv``: with no server at the address it would wait forever. :class:`Connection` gives
that socket receive and send timeouts and no linger, turns a timeout into
:class:`CoppeliaSimTimeoutError` naming the address, and then discards the client, since a
REQ socket whose reply never came cannot send again. It also recognises a server of the
older protocol 1 (CoppeliaSim 4.3–4.5, replies ``{"success", "ret" | "error"}``) and a
CoppeliaSim older than 4.6, and says so with both versions.

The client connects to ``tcp://host:port`` only (one REQ socket, nothing bound). Left to
itself it would also run any function of the ``__main__`` module that a reply names (the
protocol's callbacks, ``{"func": name, "args": [...]}``), with the server's arguments; the
backend registers no callbacks, so such a reply is refused here instead.
"""

from __future__ import annotations

from importlib import metadata
from typing import Any

try:
    import zmq
    from coppeliasim_zmqremoteapi_client import RemoteAPIClient
except ImportError as error:
    raise ImportError(
        "the CoppeliaSim backend needs the official ZMQ remote API client: "
        "pip install evofql[coppeliasim]"
    ) from error

MIN_PROGRAM_VERSION = 40600
"""CoppeliaSim 4.6.0 (``sim.intparam_program_version`` = major·10000 + minor·100 + patch),
the first release whose ZMQ remote API server speaks protocol 2."""
CLIENT_PACKAGE = "coppeliasim-zmqremoteapi-client"


class CoppeliaSimError(RuntimeError):
    """CoppeliaSim could not do what the backend asked; the message says what and where."""


class CoppeliaSimTimeoutError(CoppeliaSimError):
    """No reply from the address within the timeout (no server, or it stopped answering)."""


class ProtocolMismatchError(CoppeliaSimError):
    """The server speaks another version of the ZMQ remote API protocol than the client."""


class MissingObjectError(CoppeliaSimError):
    """An object the backend needs is not in the scene; the message names its path."""


class CallbackRefusedError(CoppeliaSimError):
    """The server asked the client to run one of its functions (a callback); refused."""


STEP_REPLIES = ("_*wait*_", "_*repeat*_")
"""The only ``func`` replies the backend expects: the server's flow control of a call."""


class _CheckedClient(RemoteAPIClient):
    """The official client, but a protocol-1 reply raises :class:`ProtocolMismatchError`
    and a callback request :class:`CallbackRefusedError`."""

    def _recv(self) -> Any:
        reply = super()._recv()
        if isinstance(reply, dict) and "func" in reply and reply["func"] not in STEP_REPLIES:
            raise CallbackRefusedError(
                f"the server asked this client to run {str(reply['func'])[:80]!r}; the "
                "backend registers no callbacks, so it was refused and the connection closed"
            )
        if isinstance(reply, dict) and "success" in reply:
            raise ProtocolMismatchError(
                f"the server speaks ZMQ remote API protocol 1 (CoppeliaSim 4.3–4.5), this "
                f"client ({CLIENT_PACKAGE} {_client_version()}) protocol {self.VERSION} "
                f"(CoppeliaSim ≥ 4.6); server said: {reply.get('error', 'nothing')}"
            )
        return reply


def _client_version() -> str:
    try:
        return metadata.version(CLIENT_PACKAGE)
    except metadata.PackageNotFoundError:
        return "unknown version"


def format_program_version(version: int) -> str:
    """``40601`` → ``"4.6.1"``."""
    return f"{version // 10000}.{version // 100 % 100}.{version % 100}"


class _Guarded:
    """A remote module (``sim``) whose every call goes through :meth:`Connection.call`."""

    def __init__(self, connection: Connection, name: str, proxy: Any):
        self._connection, self._name, self._proxy = connection, name, proxy

    def __getattr__(self, attribute: str) -> Any:
        value = getattr(self._proxy, attribute)
        if not callable(value):
            return value
        qualified = f"{self._name}.{attribute}"
        return lambda *args: self._connection.call(qualified, value, *args)


class Connection:
    """One client connected to CoppeliaSim's ZMQ remote API server at ``host:port``.

    Parameters
    ----------
    host, port
        Where the server listens (CoppeliaSim's default is port 23000).
    timeout_s
        Longest wait for any one reply, in seconds. CoppeliaSim answers a stepped
        ``sim.step`` within one simulation step, so a few seconds is generous.

    Attributes
    ----------
    sim
        The ``sim`` module of the remote API; every call raises :class:`CoppeliaSimError`
        subclasses instead of the client's bare exceptions or an endless wait.
    program_version
        CoppeliaSim's ``sim.intparam_program_version`` (e.g. 40601 for 4.6.1).
    """

    def __init__(self, host: str = "localhost", port: int = 23000, *, timeout_s: float = 5.0):
        self.address = f"{host}:{port}"
        self.timeout_s = timeout_s
        self._client = _CheckedClient(host, port)
        socket = self._client.socket
        socket.setsockopt(zmq.LINGER, 0)
        socket.setsockopt(zmq.RCVTIMEO, max(1, round(timeout_s * 1000)))
        socket.setsockopt(zmq.SNDTIMEO, max(1, round(timeout_s * 1000)))
        self.sim = _Guarded(self, "sim", self.call("zmqRemoteApi.require", self._client.require,
                                                   "sim"))
        self.program_version = int(self.sim.getInt32Param(self.sim.intparam_program_version))
        if self.program_version < MIN_PROGRAM_VERSION:
            version = format_program_version(self.program_version)
            self.close()
            raise ProtocolMismatchError(
                f"CoppeliaSim {version} at {self.address} is older than "
                f"{format_program_version(MIN_PROGRAM_VERSION)}, the first whose ZMQ remote API "
                f"speaks protocol 2 as this client ({CLIENT_PACKAGE} {_client_version()}) does"
            )

    def call(self, name: str, function: Any, *args: Any) -> Any:
        """Run ``function(*args)`` of the client, the remote function ``name``, guarded."""
        if self._client is None:
            raise CoppeliaSimError(
                f"the connection to CoppeliaSim at {self.address} is closed "
                "(after a timeout or close()); make a new backend"
            )
        try:
            return function(*args)
        except zmq.Again:
            self.close()
            raise CoppeliaSimTimeoutError(
                f"no reply from CoppeliaSim at {self.address} to {name} within "
                f"{self.timeout_s:g} s: check that CoppeliaSim (≥ 4.6) is running, that its ZMQ "
                "remote API add-on is enabled, and the --host/--port"
            ) from None
        except (ProtocolMismatchError, CallbackRefusedError) as error:
            self.close()  # the REQ socket now waits for a send the server does not expect
            raise type(error)(f"CoppeliaSim at {self.address}: {error}") from None
        except CoppeliaSimError:
            raise
        except Exception as error:  # the client raises bare Exception for a server error
            message = str(error).replace("_=NL=_", " ").replace("_=TB=_", " ")
            raise CoppeliaSimError(
                f"CoppeliaSim at {self.address}: {name} failed: {message}"
            ) from error

    def close(self) -> None:
        """Drop the client and its socket at once (nothing lingers, nothing waits)."""
        if self._client is None:
            return
        self._client.socket.close(linger=0)
        self._client.context.term()
        self._client = None
