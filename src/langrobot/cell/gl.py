"""Which OpenGL backend MuJoCo renders the overhead camera with (``MUJOCO_GL``).

MuJoCo reads ``MUJOCO_GL`` once, when it is imported, so :func:`configure` runs
before ``langrobot.cell.sim`` imports it. Unless the user set ``MUJOCO_GL``:

- Linux without a display (no ``DISPLAY`` / ``WAYLAND_DISPLAY``): EGL, else OSMesa;
- Linux with a display: GLFW (the desktop's OpenGL), else EGL, else OSMesa;
- macOS: CGL (the platform's own); Windows: WGL (the platform's own).

A backend whose library is missing is skipped (OSMesa is the software fallback).
A ``MUJOCO_GL`` that is not a backend of this platform, or a context that cannot be
opened, is a :class:`~langrobot.errors.CellError` naming ``MUJOCO_GL`` and the choices.
Pure Python: nothing here imports MuJoCo.
"""

from __future__ import annotations

import ctypes.util
import os
import platform
from collections.abc import Callable, Mapping, MutableMapping

from langrobot.errors import CellError, choices

BACKENDS: dict[str, tuple[str, ...]] = {
    "Linux": ("egl", "glfw", "glx", "osmesa"),
    "Darwin": ("cgl", "glfw"),
    "Windows": ("wgl", "glfw"),
}
"""The ``MUJOCO_GL`` values MuJoCo accepts on each platform (``platform.system()``)."""

LIBRARIES: dict[str, str] = {"egl": "EGL", "osmesa": "OSMesa", "glfw": "GL", "glx": "GL"}
"""The shared library each Linux backend needs (as ``ctypes.util.find_library`` names it)."""

HINTS: dict[str, str] = {
    "egl": "EGL: headless, needs libEGL (Debian: libegl1)",
    "osmesa": "OSMesa: software, headless, needs libOSMesa (Debian: libosmesa6)",
    "glfw": "GLFW: needs a display",
    "glx": "GLX: needs an X display",
    "cgl": "CGL: macOS's own",
    "wgl": "WGL: Windows' own",
}


def platform_backends(system: str | None = None) -> tuple[str, ...]:
    """The backends of ``system`` (default: this machine's)."""
    return BACKENDS.get(system or platform.system(), ("glfw",))


def choose_backend(
    system: str | None = None,
    environ: Mapping[str, str] | None = None,
    find_library: Callable[[str], str | None] = ctypes.util.find_library,
) -> str:
    """The ``MUJOCO_GL`` to use: the user's (checked), else this platform's default."""
    system = system or platform.system()
    env = os.environ if environ is None else environ
    allowed = platform_backends(system)
    asked = env.get("MUJOCO_GL", "").strip().lower()
    if asked:
        if asked not in allowed:
            raise CellError(
                f"MUJOCO_GL={asked!r} is not an OpenGL backend MuJoCo offers on {system}; "
                f"set MUJOCO_GL to {choices(allowed)} ({describe(allowed)})"
            )
        return asked
    if system != "Linux":
        return allowed[0]
    display = env.get("DISPLAY") or env.get("WAYLAND_DISPLAY")
    order = ("glfw", "egl", "osmesa") if display else ("egl", "osmesa")
    for backend in order:
        if find_library(LIBRARIES[backend]):
            return backend
    return order[0]  # nothing found: opening the context fails with no_context_error


def configure(environ: MutableMapping[str, str] | None = None) -> str:
    """Set ``MUJOCO_GL`` (if unset) to :func:`choose_backend`'s answer and return it."""
    env = os.environ if environ is None else environ
    backend = choose_backend(environ=env)
    env["MUJOCO_GL"] = backend
    return backend


def describe(backends: tuple[str, ...]) -> str:
    return "; ".join(HINTS.get(b, b) for b in backends)


def no_context_error(backend: str, exc: BaseException) -> CellError:
    """The error for an OpenGL context that cannot be opened with ``backend``."""
    allowed = platform_backends()
    return CellError(
        f"cannot open an OpenGL context for the camera with MUJOCO_GL={backend!r} "
        f"({type(exc).__name__}: {exc}); set MUJOCO_GL to {choices(allowed)} "
        f"({describe(allowed)})"
    )
