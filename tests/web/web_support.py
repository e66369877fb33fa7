"""Helpers of the dashboard tests (a module of its own: conftest.py is not importable reliably)."""

from __future__ import annotations

from pathlib import Path

from langrobot.bus.connection import BusConfig, Connection
from redis_fixtures import delete_prefix

__all__ = ["delete_prefix", "open_conn"]


def open_conn(redis_dir: Path, prefix: str, role: str = "test") -> Connection:
    return Connection(
        BusConfig(url=None, prefix=prefix, redis_dir=str(redis_dir)), role=role
    ).open()
