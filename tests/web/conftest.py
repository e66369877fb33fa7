"""Fixtures of the dashboard tests: a real embedded Redis, the real rules planner and a
real MuJoCo executor in a thread (the dashboard's in-process executor)."""

from __future__ import annotations

import uuid
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def web_redis_dir(embedded_dir: Path) -> Path:
    """The embedded Redis of the web tests: the session's (tests/redis_fixtures.py)."""
    return embedded_dir


@pytest.fixture
def fresh_prefix() -> str:
    return f"lrweb:{uuid.uuid4().hex[:10]}:"
