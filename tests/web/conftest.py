"""Fixtures of the dashboard tests: a real embedded Redis, the real rules planner and a
real MuJoCo executor in a thread (the dashboard's in-process executor)."""

from __future__ import annotations

import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer


@pytest.fixture(scope="session")
def web_redis_dir(tmp_path_factory) -> Iterator[Path]:
    """One embedded Redis for the web tests (in a temp dir), stopped at the end."""
    d = tmp_path_factory.mktemp("web-redis")
    keeper = Connection(BusConfig(url=None, redis_dir=str(d)), role="test-session").open()
    yield d
    keeper.close()
    server = EmbeddedServer(str(d))
    if server.is_running():
        server.shutdown()


@pytest.fixture
def fresh_prefix() -> str:
    return f"lrweb:{uuid.uuid4().hex[:10]}:"
