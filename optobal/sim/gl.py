"""Headless OpenGL backend selection for MuJoCo's off-screen renderer.

MuJoCo and PyOpenGL fix their platform when first imported, so a failed backend
cannot be swapped for another inside one process. The probe therefore runs in a
short subprocess per candidate (EGL, then OSMesa), once per process tree: the choice
is written to ``MUJOCO_GL`` / ``PYOPENGL_PLATFORM`` so worker processes inherit it.
A backend named in ``MUJOCO_GL`` by the user is used as given.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys

from optobal.errors import RenderBackendError

log = logging.getLogger(__name__)

CANDIDATES = ("egl", "osmesa")
_PROBE = (
    "import os,sys;b=sys.argv[1];os.environ['MUJOCO_GL']=b;os.environ['PYOPENGL_PLATFORM']=b;"
    "import importlib;m=importlib.import_module('mujoco.'+b);c=m.GLContext(8,8);c.make_current();"
    "from OpenGL import GL;print(GL.glGetString(GL.GL_RENDERER).decode())"
)
_INSTALL_HINT = (
    "no headless OpenGL backend works for MuJoCo. Install one: EGL with Mesa "
    "(Debian/Ubuntu: apt-get install libegl1 libgl1-mesa-dri) or OSMesa "
    "(apt-get install libosmesa6), or set MUJOCO_GL to a backend that works here."
)


def _probe(backend: str) -> str | None:
    """Renderer string when `backend` can create a context in a fresh process, else None."""
    try:
        done = subprocess.run(
            [sys.executable, "-c", _PROBE, backend],
            capture_output=True,
            text=True,
            timeout=60,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    if done.returncode != 0:
        return None
    return done.stdout.strip().splitlines()[-1] if done.stdout.strip() else "unknown"


def select_backend() -> str:
    """Choose and export a working headless backend; returns its name ("egl" or "osmesa")."""
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if chosen:
        return chosen
    tried = []
    for backend in CANDIDATES:
        renderer = _probe(backend)
        if renderer is not None:
            os.environ["MUJOCO_GL"] = backend
            os.environ.setdefault("PYOPENGL_PLATFORM", backend)
            log.info("MuJoCo off-screen rendering: %s (%s)", backend, renderer)
            return backend
        tried.append(backend)
    raise RenderBackendError(f"tried {', '.join(tried)}: {_INSTALL_HINT}")


def gl_context(width: int, height: int):
    """A current off-screen GL context of the selected backend."""
    backend = select_backend()
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        elif backend == "osmesa":
            from mujoco.osmesa import GLContext
        elif backend == "glfw":
            from mujoco.glfw import GLContext
        else:
            raise RenderBackendError(
                f"MUJOCO_GL={backend!r} is not supported here; use one of egl, osmesa, glfw"
            )
        ctx = GLContext(width, height)
        ctx.make_current()
    except RenderBackendError:
        raise
    except Exception as err:  # the GL stacks raise many unrelated types
        raise RenderBackendError(f"MUJOCO_GL={backend}: {err}; {_INSTALL_HINT}") from err
    try:
        from OpenGL import GL

        log.info("GL renderer: %s", GL.glGetString(GL.GL_RENDERER).decode())
    except Exception:  # informational only
        pass
    return ctx
