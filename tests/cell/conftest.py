"""Shared fixtures of the cell tests: real MuJoCo physics, no mocks."""

from __future__ import annotations

import pytest

from langrobot.cell.sim import MujocoCell
from langrobot.world.scene import DEFAULT_SCENE


@pytest.fixture(scope="module")
def cell() -> MujocoCell:
    """One default-scene cell per test module (tests reset it as they need)."""
    c = MujocoCell(DEFAULT_SCENE)
    yield c
    c.close()
