"""Headless OpenGL for MuJoCo's renderer: EGL by default, OSMesa as the fallback.

MuJoCo reads ``MUJOCO_GL`` when it is first imported, so :func:`choose_gl` must run before
``import mujoco``. A user's own ``MUJOCO_GL`` is always respected. Mesa's software renderer
(llvmpipe) rasterises in the calling thread (``LP_NUM_THREADS=0``) unless the user says
otherwise, so that parallel training runs do not fight over the cores and a frame costs no
hand-over to a rasteriser thread: with one such thread (``LP_NUM_THREADS=1``) a 256² frame
took several times its CPU time of wall time on the shared 2-core machine under load, in
the calling thread about its CPU time, for the same pixels (``evofql bench step`` measures
the render, docs/speed.md).
"""

from __future__ import annotations

import ctypes.util
import os

INSTALL_HINT = (
    "install the Debian packages libegl1 libgl1-mesa-dri libopengl0 (for MUJOCO_GL=egl) "
    "or libosmesa6 (for MUJOCO_GL=osmesa)"
)


def choose_gl() -> str:
    """Set ``MUJOCO_GL`` to ``egl`` if libEGL is present, else ``osmesa`` if libOSMesa is;
    return the choice."""
    os.environ.setdefault("LP_NUM_THREADS", "0")
    if "MUJOCO_GL" not in os.environ:
        have_egl = ctypes.util.find_library("EGL") is not None
        have_osmesa = ctypes.util.find_library("OSMesa") is not None
        os.environ["MUJOCO_GL"] = "osmesa" if have_osmesa and not have_egl else "egl"
    if os.environ["MUJOCO_GL"] == "osmesa":
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    return os.environ["MUJOCO_GL"]


class RenderingUnavailable(RuntimeError):
    """No OpenGL context could be made for headless rendering."""

    def __init__(self, backend: str, cause: BaseException):
        super().__init__(
            f"cannot create a headless OpenGL context with MUJOCO_GL={backend} ({cause}); "
            f"{INSTALL_HINT}; if mujoco was imported before evofql, set MUJOCO_GL in the "
            "environment instead"
        )
