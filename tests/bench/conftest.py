"""Fixtures of the bench tests: a real cell, real Redis servers, worker processes.

Redis: ``conn`` and ``bus_config`` are the shared fixtures of tests/redis_fixtures.py
(the embedded server of the session and, when ``LANGROBOT_TEST_REDIS_URL`` is set,
that server too; a prefix of its own per test, deleted at the end).
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable, Iterator

import pytest
from bench_support import subprocess_env

from langrobot.eval.bench.runner import CellRunner


@pytest.fixture(scope="module")
def runner() -> Iterator[CellRunner]:
    """One real MuJoCo cell for the module, reset to each job's scene."""
    with CellRunner() as r:
        yield r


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
