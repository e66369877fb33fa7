"""Running the dashboard: uvicorn, the token, and an executor in this process when the cell has none.

When no planner serves the prefix, ``langrobot serve`` runs one in a thread (it
plans what ``langrobot submit`` queues and forwards the dashboard's previewed
plans in queue order). When no executor serves the prefix (``P executor:lock`` is
free), it runs one in a thread of its own: the same :class:`ExecutorService` as
``langrobot executor``, on a MuJoCo cell built in that thread, publishing camera
frames while someone watches. So ``langrobot serve`` alone runs an instruction
end to end on the embedded defaults. When a ``langrobot executor`` already runs,
the dashboard only reads and writes Redis and the cell stays that executor's.
"""

from __future__ import annotations

import ipaddress
import logging
import secrets
import socket
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from langrobot.bus import messages as m
from langrobot.bus.connection import Connection
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.frames import DEFAULT_MAX_HZ, FrameFeed, FrameSource, WatchedExecutor
from langrobot.bus.planner_service import PlannerService
from langrobot.errors import BusError
from langrobot.runtime import InstructionPlanner, Pace, PlanExecutor
from langrobot.web.recording import RecordingExecutor, RecordingFormat

log = logging.getLogger(__name__)


def is_loopback(host: str) -> bool:
    """Whether ``host`` (an address or ``localhost``) is reachable only from this machine."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def resolve_token(host: str, token: str | None) -> str | None:
    """The token to require: the one given, a fresh one on a non-loopback address, else none."""
    if token:
        return token
    if not is_loopback(host):
        return secrets.token_urlsafe(24)
    return None


def executor_running(conn: Connection) -> dict | None:
    """The lock value of the executor serving the prefix, or None (also when the lock
    was left by a process of this host that is gone: a new executor takes it over)."""
    value = m.loads(conn.client.get(conn.keys.executor_lock))
    if not isinstance(value, dict):
        return None
    pid = value.get("pid")
    if value.get("host") == socket.gethostname() and isinstance(pid, int) and not m.pid_alive(pid):
        return None
    return value


def check_listen(host: str, port: int) -> str | None:
    """Why ``host:port`` cannot be listened on (in use, no such address), or None."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host.strip("[]"), port))
        except OSError as exc:
            return f"cannot listen on {host}:{port}: {exc.strerror or exc}"
    return None


class InProcessPlanner:
    """A planner service in a daemon thread of this process: it plans instructions
    queued by ``langrobot submit`` and forwards the dashboard's previewed plans to the
    executor in queue order. Started when no ``langrobot planner`` serves the prefix."""

    def __init__(
        self,
        conn: Connection,
        make_planner: Callable[[], InstructionPlanner],
        *,
        name: str = "dashboard-planner",
    ) -> None:
        self.service = PlannerService(conn, make_planner(), name=name, block_ms=200)
        self.stop_event = threading.Event()
        self._thread = threading.Thread(
            target=self.service.serve, args=(self.stop_event,), name=name, daemon=True
        )

    def start(self) -> None:
        self.service.setup()
        self._thread.start()

    def stop(self, timeout: float = 10.0) -> None:
        self.stop_event.set()
        if self._thread.is_alive():
            self._thread.join(timeout)


@dataclass
class CellParts:
    """What the in-process executor runs: built, used and closed in its own thread."""

    executor: PlanExecutor
    views: FrameSource | None = None
    """Renders the cell for camera frames (and recordings without ``record_views``)."""
    close: Callable[[], None] | None = None
    """Releases the cell (its OpenGL contexts belong to the executor's thread)."""
    record_views: FrameSource | None = None
    """Renders the recordings (their size and camera), if not ``views``."""


class InProcessExecutor:
    """The cell's executor service in a daemon thread of this process.

    Args:
        conn: the bus.
        make_executor: builds the executor (and its cell) in the service's thread;
            returns a :class:`CellParts`.
        frame_hz: bound on camera frames per second while someone watches.
        record_dir: record every run there (one file per run), or None.
        record_format: ``mp4`` or ``gif``.
        pace: the pace the cell starts at (default: as fast as possible).
    """

    def __init__(
        self,
        conn: Connection,
        make_executor: Callable[[], CellParts],
        *,
        frame_hz: float = DEFAULT_MAX_HZ,
        record_dir: Path | None = None,
        record_format: RecordingFormat = "mp4",
        name: str = "dashboard-executor",
        pace: Pace | None = None,
    ) -> None:
        self.conn = conn
        self.make_executor = make_executor
        self.frame_hz = frame_hz
        self.record_dir = record_dir
        self.record_format = record_format
        self.name = name
        self.pace = pace
        self.stop_event = threading.Event()
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def start(self, timeout: float = 60.0) -> None:
        """Start the thread; returns once the service holds the cell's lock."""
        self._thread.start()
        if not self._ready.wait(timeout):
            raise BusError(f"the in-process executor did not start within {timeout:g} s")
        if self._error is not None:
            raise self._error

    def _run(self) -> None:
        try:
            parts = self.make_executor()
            executor, views = parts.executor, parts.views
            feed = None
            if views is not None:
                feed = FrameFeed(self.conn, views, max_hz=self.frame_hz)
                executor = WatchedExecutor(executor, feed)
                if self.record_dir is not None:
                    executor = RecordingExecutor(
                        executor,
                        parts.record_views or views,
                        directory=self.record_dir,
                        format=self.record_format,
                    )
            service = ExecutorService(
                self.conn,
                executor,
                name=self.name,
                json_channel=self.conn.keys.json_channel,
                lock_wait_s=0,
                block_ms=200,
                pace=self.pace,
            )
            service.start()
            if feed is not None:
                feed.publish()
        except BaseException as exc:  # reported to start()'s caller
            self._error = exc
            self._ready.set()
            return
        self._ready.set()
        try:
            service.serve(self.stop_event)
        finally:
            if views is not None:
                views.close()
            if parts.close is not None:
                parts.close()

    def stop(self, timeout: float = 15.0) -> None:
        """Halt a running plan at its next tick, store its record, release the cell."""
        self.stop_event.set()
        if self._thread.is_alive():
            self._thread.join(timeout)
