"""Fixtures shared by the test folders: one real MuJoCo cell per module, reset per test.

Folders with their own ``cell`` or ``make_executor`` fixture (cell, perception,
bus) override these. The Redis fixtures come from the plugin tests/redis_fixtures.py.
"""

from __future__ import annotations

import pytest

from langrobot.bt.executor import SimExecutor
from langrobot.cell.sim import MujocoCell
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec
from record_schema import assert_valid_record

pytest_plugins = ["redis_fixtures"]
"""The Redis fixtures every folder shares (tests/redis_fixtures.py)."""


@pytest.fixture(scope="module")
def cell() -> MujocoCell:
    c = MujocoCell(DEFAULT_SCENE)
    yield c
    c.close()


@pytest.fixture
def make_executor(cell):
    """``make_executor(scene=DEFAULT_SCENE, **kw)``: the module's cell reset to ``scene``."""

    def make(scene: SceneSpec = DEFAULT_SCENE, **kw) -> SimExecutor:
        cell.reset(scene)
        executor = SimExecutor(scene, cell=cell, **kw)
        execute = executor.execute

        def execute_and_check(*args, **kwargs):  # every record of every test meets the schema
            return assert_valid_record(execute(*args, **kwargs))

        executor.execute = execute_and_check
        return executor

    return make
