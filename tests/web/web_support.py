"""Helpers of the dashboard tests (a module of its own: conftest.py is not importable reliably)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import httpx

from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer
from redis_fixtures import delete_prefix

__all__ = ["Served", "delete_prefix", "free_port", "open_conn", "serving", "wait_until_serving"]


def open_conn(redis_dir: Path, prefix: str, role: str = "test") -> Connection:
    return Connection(
        BusConfig(url=None, prefix=prefix, redis_dir=str(redis_dir)), role=role
    ).open()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass(frozen=True)
class Served:
    """A running ``langrobot serve``: its base URL and the environment that reaches its
    Redis and prefix (for other ``langrobot`` commands on the same cell)."""

    url: str
    env: dict[str, str]


def wait_until_serving(
    url: str, proc: subprocess.Popen, log: Path | None = None, limit_s: float = 60
) -> None:
    """Return once ``url``'s ``/api/info`` answers; fail, with the server's ``log``,
    when the process ends first or nothing answers within ``limit_s``."""
    deadline = time.monotonic() + limit_s
    while True:
        try:
            if httpx.get(f"{url}/api/info", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            said = log.read_text() if log is not None else "(no log)"
            raise AssertionError(f"langrobot serve did not start:\n{said}")
        time.sleep(0.2)  # a subprocess coming up, not the code under test


@contextmanager
def serving(tmp: Path, tag: str, *args: str) -> Iterator[Served]:
    """``langrobot serve ARGS`` in a subprocess with its own embedded Redis (under
    ``tmp``) and key prefix; stopped with SIGINT, and its Redis shut down, at the end."""
    redis_dir = tmp / "redis"
    port = free_port()
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.update(
        LANGROBOT_REDIS_DIR=str(redis_dir),
        LANGROBOT_REDIS_PREFIX=f"{tag}:{uuid.uuid4().hex[:8]}:",
        MUJOCO_GL=env.get("MUJOCO_GL", "egl"),
    )
    log_path = tmp / "serve.log"
    log = log_path.open("w")
    command = [sys.executable, "-m", "langrobot", "serve", "--port", str(port), *args]
    proc = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        wait_until_serving(url, proc, log_path)
        yield Served(url, env)
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()
        server = EmbeddedServer(str(redis_dir))
        if server.is_running():
            server.shutdown()
