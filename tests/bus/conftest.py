"""Fixtures of the bus tests: real Redis servers, unique prefixes, planner and executor.

Every test gets its planner and executor from the ``make_planner`` /
``make_executor`` fixtures, and its service subprocesses load the module named by
:data:`PIPELINE`: the real rules planner and the real MuJoCo executor.

Redis: every test runs against the embedded server (one per session, in a temp
dir) and, when ``LANGROBOT_TEST_REDIS_URL`` is set, against that server too. Each
test uses its own key prefix and deletes only keys under it.
"""

from __future__ import annotations

import importlib
import json
import os
import uuid
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from bus_support import Procs, service_env

from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer
from record_schema import schema_errors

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


# ---------------------------------------------------------------------------------
# Redis servers
# ---------------------------------------------------------------------------------

EXTERNAL_URL = os.environ.get("LANGROBOT_TEST_REDIS_URL")


@pytest.fixture(scope="session")
def embedded_dir(tmp_path_factory) -> Iterator[Path]:
    """One embedded server for the session (in a temp dir, not the user's)."""
    d = tmp_path_factory.mktemp("embedded")
    keeper = Connection(BusConfig(url=None, redis_dir=str(d)), role="test-session").open()
    yield d
    keeper.close()
    if keeper.embedded.is_running():  # a connection leaked by a failed test: stop it anyway
        keeper.embedded.shutdown()


@pytest.fixture
def own_embedded_dir(tmp_path) -> Iterator[Path]:
    """A data dir for an embedded server of the test's own; stopped at the end even if
    the test failed before closing its connections."""
    d = tmp_path / "redis"
    yield d
    server = EmbeddedServer(str(d))
    if server.is_running():
        server.shutdown()


@pytest.fixture(params=["embedded", "external"])
def bus_config(request, embedded_dir) -> BusConfig:
    """The BusConfig of a test: one Redis kind, a prefix of its own."""
    prefix = f"lrtest:{uuid.uuid4().hex[:10]}:"
    if request.param == "external":
        if not EXTERNAL_URL:
            pytest.skip("LANGROBOT_TEST_REDIS_URL is not set")
        return BusConfig(url=EXTERNAL_URL, prefix=prefix)
    return BusConfig(url=None, prefix=prefix, redis_dir=str(embedded_dir))


@pytest.fixture
def make_conn(bus_config) -> Iterator[Callable[..., Connection]]:
    """Open more connections to the test's Redis and prefix; closes them and deletes
    the prefix's keys at the end."""
    opened: list[Connection] = []

    def make(role: str = "test") -> Connection:
        c = Connection(bus_config, role=role).open()
        opened.append(c)
        return c

    yield make
    invalid: list[str] = []
    if opened:
        try:  # every record the services stored in this test meets the published schema
            c = opened[0]
            c.reconnect()
            for _, fields in c.client.xrange(c.keys.records):
                errors = schema_errors(json.loads(fields["record"]))
                if errors:
                    invalid.append(f"record of job {fields.get('id')}: {errors[:5]}")
        except Exception:
            pass
        try:
            c = opened[0]
            c.reconnect()
            keys = list(c.client.scan_iter(f"{bus_config.prefix}*", count=1000))
            for i in range(0, len(keys), 500):
                c.client.delete(*keys[i : i + 500])
        except Exception:
            pass
    for c in opened:
        c.close()
    assert not invalid, "\n".join(invalid)


@pytest.fixture
def conn(make_conn) -> Connection:
    return make_conn()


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
