"""Redis fixtures shared by every test folder (a pytest plugin: tests/conftest.py loads it).

Every Redis test runs against an embedded server of the session (in a temp dir,
never the user's) and, when ``LANGROBOT_TEST_REDIS_URL`` is set, against that
server too. Each test works under a key prefix of its own and deletes only the
keys under it.
"""

from __future__ import annotations

import json
import os
import uuid
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer
from record_schema import schema_errors

EXTERNAL_URL = os.environ.get("LANGROBOT_TEST_REDIS_URL")
"""The external Redis the tests also run against (unset: embedded only)."""


def delete_prefix(conn: Connection) -> None:
    """Delete every key under the connection's prefix (and nothing else)."""
    keys = list(conn.client.scan_iter(f"{conn.prefix}*", count=1000))
    for i in range(0, len(keys), 500):
        conn.client.delete(*keys[i : i + 500])


def invalid_records(conn: Connection) -> list[str]:
    """The records in the prefix's records stream that do not meet the published schema."""
    invalid = []
    for _, fields in conn.client.xrange(conn.keys.records):
        errors = schema_errors(json.loads(fields["record"]))
        if errors:
            invalid.append(f"record of job {fields.get('id')}: {errors[:5]}")
    return invalid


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
    """Open more connections to the test's Redis and prefix; at the end, checks that every
    record stored under the prefix meets the published schema, deletes the prefix's keys
    and closes the connections."""
    opened: list[Connection] = []

    def make(role: str = "test") -> Connection:
        c = Connection(bus_config, role=role).open()
        opened.append(c)
        return c

    yield make
    invalid: list[str] = []
    if opened:
        c = opened[0]
        try:
            c.reconnect()
            invalid = invalid_records(c)
        except Exception:
            pass
        try:
            c.reconnect()
            delete_prefix(c)
        except Exception:
            pass
    for c in opened:
        c.close()
    assert not invalid, "\n".join(invalid)


@pytest.fixture
def conn(make_conn) -> Connection:
    """A connection to the test's Redis and prefix (see :func:`make_conn`)."""
    return make_conn()
