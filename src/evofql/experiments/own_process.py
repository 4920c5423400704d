"""Call a function in a fresh Python process of its own, and die with the caller.

A Dask worker runs as many tasks at once as it has threads, in one process: there the
numba kernels (which hold the GIL) would take turns instead of running side by side, and
several MuJoCo GL contexts would share the process. :func:`call_in_own_process` runs each
call in a new interpreter instead (``python -m evofql.experiments.own_process``), whatever
the worker's thread count, so that each thread of a worker drives one single-threaded job
process. A crash in native code then fails that one job and not the worker, and the job's
memory is given back when it ends.

The request (the function's import name and its JSON arguments) goes in on the child's
stdin, which stays open while the child runs: when the caller dies (a Dask worker killed,
the out-of-memory killer), the pipe closes and the child stops at once, so a job that Dask
reruns elsewhere does not race with its own orphan. The answer comes back as one JSON
object on a private copy of the child's stdout; whatever the libraries print goes to
stderr. Only plain JSON crosses the pipe: nothing is unpickled.
"""

from __future__ import annotations

import contextlib
import importlib
import json
import os
import signal
import subprocess
import sys
import threading
from collections.abc import Callable
from typing import Any

from evofql.experiments.worker import SINGLE_THREAD_ENV

ORPHANED_EXIT = 70
"""Exit status of a child whose caller went away."""


class JobProcessError(RuntimeError):
    """The child process raised, or ended without an answer."""


def function_name(function: Callable[..., Any]) -> str:
    """``module:qualname`` of a module-level function, refused otherwise."""
    name = f"{function.__module__}:{function.__qualname__}"
    if "<" in function.__qualname__ or "." in function.__qualname__:
        raise ValueError(f"{name} is not a module-level function; it cannot run in its "
                         "own process")
    return name


def call_in_own_process(function: Callable[..., Any], *args: Any) -> Any:
    """``function(*args)`` in a fresh ``python`` process; its JSON result, or raise.

    The child's libraries are held to one thread each: its environment has
    :data:`~evofql.experiments.worker.SINGLE_THREAD_ENV` before it imports anything.

    Parameters
    ----------
    function : callable
        A module-level function, importable by the child under the same name.
    *args
        JSON-serialisable arguments; the result must be JSON-serialisable too.

    Raises
    ------
    JobProcessError
        The function raised in the child (its type and message), or the child died (the
        signal that ended it).
    """
    request = json.dumps({"function": function_name(function), "args": list(args)})
    child = subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, env=os.environ | SINGLE_THREAD_ENV)
    try:
        try:
            child.stdin.write(request.encode() + b"\n")
            child.stdin.flush()
        except BrokenPipeError:  # the child died at once: its status says how
            pass
        answer = child.stdout.read()
        status = child.wait()
    finally:
        with contextlib.suppress(BrokenPipeError):
            child.stdin.close()
        child.stdout.close()
        if child.poll() is None:  # this thread was interrupted: do not leave the child
            child.kill()
            child.wait()
    if status < 0:
        raise JobProcessError(f"the job's process was killed by "
                              f"{signal.Signals(-status).name}")
    try:
        reply = json.loads(answer)
    except json.JSONDecodeError:
        raise JobProcessError(f"the job's process ended with status {status} and no "
                              "answer (its error is in the worker's log)") from None
    if "raised" in reply:
        raise JobProcessError(reply["raised"])
    return reply["result"]


def _exit_when_orphaned() -> None:
    """Block on stdin until the caller closes it, then end this process at once."""
    while os.read(sys.stdin.fileno(), 4096):  # unbuffered: no lock held at shutdown
        pass
    os._exit(ORPHANED_EXIT)


def main() -> int:
    """The child: read the request, answer it, exit."""
    request = json.loads(sys.stdin.buffer.readline())
    answer_fd = os.dup(sys.stdout.fileno())
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # prints of the libraries: stderr
    threading.Thread(target=_exit_when_orphaned, daemon=True).start()
    module, _, name = request["function"].partition(":")
    try:
        function = getattr(importlib.import_module(module), name)
        reply = {"result": function(*request["args"])}
    except Exception as error:
        reply = {"raised": f"{type(error).__name__}: {error}"}
    with os.fdopen(answer_fd, "w") as answer:
        answer.write(json.dumps(reply))
    return 0


if __name__ == "__main__":
    sys.exit(main())
