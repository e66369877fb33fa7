"""Helpers of the dashboard tests (a module of its own: conftest.py is not importable reliably)."""

from __future__ import annotations

from pathlib import Path

from langrobot.bus.connection import BusConfig, Connection


def open_conn(redis_dir: Path, prefix: str, role: str = "test") -> Connection:
    return Connection(
        BusConfig(url=None, prefix=prefix, redis_dir=str(redis_dir)), role=role
    ).open()


def delete_prefix(conn: Connection) -> None:
    keys = list(conn.client.scan_iter(f"{conn.prefix}*", count=1000))
    for i in range(0, len(keys), 500):
        conn.client.delete(*keys[i : i + 500])
