"""Fixtures of the bus tests: real Redis servers, unique prefixes, planner and executor.

Every test gets its planner and executor from the ``make_planner`` /
``make_executor`` fixtures, and its service subprocesses load the module named by
:data:`PIPELINE`: the real rules planner and the real MuJoCo executor.

Redis: the fixtures ``bus_config``, ``make_conn``, ``conn``, ``embedded_dir`` and
``own_embedded_dir`` come from tests/redis_fixtures.py (shared with the other folders).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator

import pytest
from bus_support import Procs, service_env

PIPELINE = "langrobot.pipeline"
"""Module with ``default_planner(scene)`` / ``default_executor(scene, viewer=False)``,
loaded here and by the service subprocesses (``--pipeline``)."""


def _pipeline():
    return importlib.import_module(PIPELINE)


@pytest.fixture
def make_planner() -> Callable[[], object]:
    """``make_planner()`` -> the planner of the bus tests (see :data:`PIPELINE`)."""
    return lambda: _pipeline().default_planner(None)


@pytest.fixture
def make_executor() -> Iterator[Callable[..., object]]:
    """``make_executor()`` -> a real executor (one simulated cell) for the bus tests;
    the cells are closed (their GL contexts released) at the end of the test."""
    made: list[object] = []

    def make():
        executor = _pipeline().default_executor(None, viewer=False)
        made.append(executor)
        return executor

    yield make
    for executor in made:
        close = getattr(getattr(executor, "cell", None), "close", None)
        if close is not None:
            close()


@pytest.fixture
def make_env() -> Callable[..., dict[str, str]]:
    """``make_env(prefix, url=None, redis_dir=None)``: environment for subprocesses."""
    return lambda prefix, url=None, redis_dir=None: service_env(prefix, PIPELINE, url, redis_dir)


@pytest.fixture
def bus_env(bus_config) -> dict[str, str]:
    """Environment for subprocesses: the test's Redis and prefix, the test pipeline."""
    return service_env(bus_config.prefix, PIPELINE, bus_config.url, bus_config.redis_dir)


@pytest.fixture
def procs() -> Iterator[Procs]:
    ps = Procs()
    yield ps
    ps.cleanup()
