"""Fixtures of the bench tests: a real cell, real Redis servers, worker processes.

Redis: every Redis test runs against an embedded server of the session (in a temp
dir) and, when ``LANGROBOT_TEST_REDIS_URL`` is set, against that server too, each
under a prefix of its own whose keys are deleted at the end.
"""

from __future__ import annotations

import os
import subprocess
import sys
import uuid
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from bench_support import subprocess_env

from langrobot.bus.connection import BusConfig, Connection
from langrobot.eval.bench.runner import CellRunner

EXTERNAL_URL = os.environ.get("LANGROBOT_TEST_REDIS_URL")


@pytest.fixture(scope="module")
def runner() -> Iterator[CellRunner]:
    """One real MuJoCo cell for the module, reset to each job's scene."""
    with CellRunner() as r:
        yield r


@pytest.fixture(scope="session")
def embedded_dir(tmp_path_factory) -> Iterator[Path]:
    d = tmp_path_factory.mktemp("bench-redis")
    keeper = Connection(BusConfig(url=None, redis_dir=str(d)), role="test-session").open()
    yield d
    keeper.close()
    if keeper.embedded.is_running():
        keeper.embedded.shutdown()


@pytest.fixture(params=["embedded", "external"])
def bus_config(request, embedded_dir) -> BusConfig:
    prefix = f"lrbench:{uuid.uuid4().hex[:10]}:"
    if request.param == "external":
        if not EXTERNAL_URL:
            pytest.skip("LANGROBOT_TEST_REDIS_URL is not set")
        return BusConfig(url=EXTERNAL_URL, prefix=prefix)
    return BusConfig(url=None, prefix=prefix, redis_dir=str(embedded_dir))


@pytest.fixture
def conn(bus_config) -> Iterator[Connection]:
    c = Connection(bus_config, role="test").open()
    yield c
    try:
        keys = list(c.client.scan_iter(f"{bus_config.prefix}*", count=1000))
        for i in range(0, len(keys), 500):
            c.client.delete(*keys[i : i + 500])
    finally:
        c.close()


@pytest.fixture
def start_worker(conn) -> Iterator[Callable[[str], subprocess.Popen]]:
    """``start_worker(name)``: a ``langrobot worker`` process on the test's Redis and
    prefix; every one is stopped at the end."""
    procs: list[subprocess.Popen] = []

    def start(name: str) -> subprocess.Popen:
        cmd = [
            sys.executable, "-m", "langrobot", "-v", "worker", "--name", name,
            "--redis-url", conn.url, "--prefix", conn.prefix,
        ]  # fmt: skip
        p = subprocess.Popen(
            cmd, env=subprocess_env(), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True,
        )  # fmt: skip
        procs.append(p)
        return p

    yield start
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        if p.stdout:
            p.stdout.close()
