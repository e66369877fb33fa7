"""Fixtures of the world-model tests."""

from __future__ import annotations

import pytest

from langrobot.world.layout import DEFAULT_LAYOUT
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState


@pytest.fixture
def default_state() -> WorldState:
    """The thesis's scene: center red, red, green, blue; right green, blue."""
    return WorldState.from_scene(DEFAULT_SCENE, DEFAULT_LAYOUT)
