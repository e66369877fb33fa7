"""The rendering backend suits the platform; when none works the error names MUJOCO_GL."""

from __future__ import annotations

import ctypes.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from langrobot.cell.gl import choose_backend, configure
from langrobot.cli.common import ExitCode
from langrobot.errors import CellError

FIG18 = Path(__file__).resolve().parents[2] / "examples" / "plans" / "fig18_green_to_red.json"


def every_library(name: str) -> str:
    return f"lib{name}.so"


def only(*names: str):
    return lambda name: f"lib{name}.so" if name in names else None


@pytest.mark.parametrize(
    ("system", "env", "libs", "expected"),
    [
        ("Linux", {}, every_library, "egl"),  # headless Linux: EGL
        ("Linux", {}, only("OSMesa", "GL"), "osmesa"),  # no libEGL: the software fallback
        ("Linux", {"DISPLAY": ":0"}, every_library, "glfw"),  # a desktop: its own OpenGL
        ("Linux", {"WAYLAND_DISPLAY": "wayland-0"}, only("EGL"), "egl"),
        ("Darwin", {}, every_library, "cgl"),
        ("Windows", {}, every_library, "wgl"),
        ("Linux", {"MUJOCO_GL": "OSMesa"}, every_library, "osmesa"),  # the user's choice wins
        ("Darwin", {"MUJOCO_GL": "glfw"}, every_library, "glfw"),
    ],
)
def test_the_backend_suits_the_platform(system, env, libs, expected):
    assert choose_backend(system, env, libs) == expected


def test_a_backend_the_platform_lacks_is_refused_with_the_choices():
    with pytest.raises(CellError) as err:
        choose_backend("Darwin", {"MUJOCO_GL": "egl"}, every_library)
    assert "MUJOCO_GL='egl'" in str(err.value) and "'cgl' or 'glfw'" in str(err.value)


def test_configure_sets_the_choice_once():
    env = {"DISPLAY": ""}
    backend = configure(env)
    assert env["MUJOCO_GL"] == backend
    assert configure(env) == backend


def _execute_with(mujoco_gl: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MUJOCO_GL": mujoco_gl}
    return subprocess.run(
        [sys.executable, "-m", "langrobot", "execute", str(FIG18), "--json"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_an_unknown_backend_is_a_cell_error_naming_mujoco_gl():
    out = _execute_with("vulkan")
    assert out.returncode == ExitCode.CELL, out.stderr
    assert "MUJOCO_GL='vulkan' is not an OpenGL backend" in out.stderr
    assert "'egl', 'glfw', 'glx' or 'osmesa'" in out.stderr or sys.platform != "linux"
    assert out.stdout == ""


@pytest.mark.skipif(
    sys.platform != "linux" or ctypes.util.find_library("OSMesa") is not None,
    reason="needs a Linux machine without OSMesa",
)
def test_a_backend_that_cannot_open_a_context_is_a_cell_error_naming_mujoco_gl():
    out = _execute_with("osmesa")
    assert out.returncode == ExitCode.CELL, out.stderr
    assert "cannot open an OpenGL context for the camera with MUJOCO_GL='osmesa'" in out.stderr
    assert "set MUJOCO_GL to 'egl', 'glfw', 'glx' or 'osmesa'" in out.stderr
