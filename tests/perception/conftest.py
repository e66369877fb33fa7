"""Fixtures of the perception tests: one real MuJoCo cell (EGL rendering) per module."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402

from langrobot.cell.sim import MujocoCell  # noqa: E402
from langrobot.world.scene import DEFAULT_SCENE  # noqa: E402


@pytest.fixture(scope="module")
def cell() -> MujocoCell:
    """A default-scene cell; tests reset it to the scene they need."""
    c = MujocoCell(DEFAULT_SCENE)
    yield c
    c.close()
