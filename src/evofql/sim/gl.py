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

import ctypes
import ctypes.util
import functools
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


GL_LIBRARIES = {"egl": ("OpenGL", "GL"), "osmesa": ("OSMesa",), "glfw": ("GL",)}
"""The libraries that export ``glGetString`` for each ``MUJOCO_GL``, tried in order."""
_GL_VERSION, _GL_RENDERER = 0x1F02, 0x1F01


@functools.cache
def renderer_version() -> str | None:
    """The OpenGL that draws the camera frames, as ``GL_VERSION; GL_RENDERER`` (e.g.
    ``4.5 (Compatibility Profile) Mesa 22.3.6; llvmpipe (LLVM 15.0.6, 256 bits)``), read from
    a 1 × 1 context of MuJoCo's once per process; None where no context can be made.

    Mesa's llvmpipe rasterises every frame, and the flow, the fuzzy states and so the whole
    run follow its pixels: two runs are bit-for-bit equal only under the same renderer.
    """
    backend = choose_gl()
    try:
        import mujoco

        context = mujoco.GLContext(1, 1)
    except Exception:  # no GL here: nothing to record (the camera will say why)
        return None
    try:
        context.make_current()
        for name in GL_LIBRARIES.get(backend, ()):
            found = ctypes.util.find_library(name)
            if found is None:
                continue
            get_string = ctypes.CDLL(found).glGetString
            get_string.restype = ctypes.c_char_p
            version, renderer = get_string(_GL_VERSION), get_string(_GL_RENDERER)
            if version and renderer:
                return f"{version.decode()}; {renderer.decode()}"
        return None
    finally:
        context.free()


class RenderingUnavailable(RuntimeError):
    """No OpenGL context could be made for headless rendering."""

    def __init__(self, backend: str, cause: BaseException):
        super().__init__(
            f"cannot create a headless OpenGL context with MUJOCO_GL={backend} ({cause}); "
            f"{INSTALL_HINT}; if mujoco was imported before evofql, set MUJOCO_GL in the "
            "environment instead"
        )
