"""Where a result came from: the package, its commit, and the libraries that compute it.

Recorded in every run's ``config.json`` and every reproduction's ``plan.json`` and shown by
``evofql report``. Runs are bit-for-bit reproducible only between equal versions of these:
MuJoCo's physics and rendering, NumPy's random streams and numba's compiled kernels may
change results from one version to the next.

The commit is read once per process, at the first call: a long-lived worker process keeps
running the code it imported while the checkout moves on (someone commits during a long
experiment), so the commit at a later call would name code that process does not run.
"""

from __future__ import annotations

import functools
import importlib.metadata
import platform
import subprocess
from pathlib import Path
from typing import Any

LIBRARIES = ("mujoco", "numpy", "numba", "gymnasium")
"""Libraries whose versions can change a run's numbers (``constraints.txt`` pins them)."""
RENDERER = "renderer"
"""The provenance key of the OpenGL that renders the frames
(:func:`evofql.sim.gl.renderer_version`): a system library (Mesa's llvmpipe), which no
Python constraint pins."""


def package_version() -> str:
    """evofql's version (:data:`evofql.__version__`, the one place it is written)."""
    from evofql import __version__

    return __version__


@functools.cache
def git_commit() -> str | None:
    """:func:`checkout_commit` of the package evofql is imported from, read once per
    process (see the module)."""
    return checkout_commit(Path(__file__).resolve().parent)


def checkout_commit(package: Path) -> str | None:
    """The commit of the git checkout that holds the directory ``package`` (None if none
    does); ``-dirty`` is appended when tracked files under ``package`` differ from it. Only
    the code counts: a checkout whose results, docs or tests differ (an export into the
    repository's own ``results/``, say) still runs the commit's code."""
    try:
        commit = subprocess.run(["git", "-C", str(package), "rev-parse", "HEAD"],
                                capture_output=True, text=True, timeout=10, check=True)
        status = subprocess.run(["git", "-C", str(package), "status", "--porcelain",
                                 "--untracked-files=no", "--", "."],
                                capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return commit.stdout.strip() + ("-dirty" if status.stdout.strip() else "")


def provenance() -> dict[str, Any]:
    """The package version, git commit, library versions and renderer, as a JSON-safe
    dict."""
    from evofql.sim.gl import renderer_version

    versions: dict[str, Any] = {}
    for name in LIBRARIES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return {"evofql": package_version(), "git_commit": git_commit(),
            "python": platform.python_version(), **versions, RENDERER: renderer_version()}


def other_versions(recorded: dict[str, Any] | None) -> list[str]:
    """Python, the libraries of :data:`LIBRARIES` and the renderer whose versions in
    ``recorded`` (a provenance; None or a missing key: unknown, not compared) differ from
    this process's, each as ``mujoco 4.0.1 (here 4.2.0)``."""
    if not recorded:
        return []
    current = provenance()
    return [f"{name} {recorded[name]} (here {current[name]})"
            for name in ("python", *LIBRARIES, RENDERER)
            if recorded.get(name) is not None and recorded[name] != current[name]]
