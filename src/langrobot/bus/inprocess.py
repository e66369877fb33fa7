"""Planner and executor loops in this process, through the real streams.

``langrobot run`` uses this, so a single command exercises the same architecture as
separate ``langrobot planner`` / ``langrobot executor`` processes::

    with connect() as conn:
        record = run_instruction(conn, planner, executor, "pick green cube ...")

The planner loop runs in a daemon thread. The executor loop runs, by default, in
the thread that waits for the record (a MuJoCo cell's GL context and viewer
belong to the thread that created them, so the cell is driven from there), or
with ``executor_thread=True`` in a thread of its own.
"""

from __future__ import annotations

import contextlib
import signal
import threading
import time
from typing import Any

import redis

from langrobot.bus import client
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.planner_service import PlannerService
from langrobot.runtime import JSON, ExecutionHooks, InstructionPlanner, Pace, PlanExecutor


class InProcessBus:
    """Runs a :class:`PlannerService` in a thread and an :class:`ExecutorService`
    either in the caller's thread, while it is in :meth:`wait` (the default: plans
    run only while someone waits), or with ``executor_thread=True`` in a thread of
    its own, until :meth:`close`."""

    def __init__(
        self,
        conn: Connection,
        planner: InstructionPlanner,
        executor: PlanExecutor,
        *,
        hooks: ExecutionHooks | None = None,
        json_commands: bool = False,
        plan_ahead: bool = False,
        block_ms: int = 200,
        executor_thread: bool = False,
        pace: Pace | None = None,
    ) -> None:
        self.conn = conn
        self.stop_event = threading.Event()
        """Set by :meth:`close` (or a SIGINT in :func:`run_instruction`): the running
        tree halts at its next tick and the loops end."""
        self.planner = PlannerService(conn, planner, block_ms=block_ms, plan_ahead=plan_ahead)
        self.executor = ExecutorService(
            conn,
            executor,
            block_ms=block_ms,
            json_channel=conn.keys.json_channel if json_commands else None,
            lock_wait_s=0,
            hooks=hooks,
            pace=pace,
        )
        self.executor_thread = executor_thread
        self.executor.start()  # take the cell's lock now: fail fast if another executor runs
        self.executor.stop_when(self.stop_event)
        self._threads = [
            threading.Thread(target=self.planner.serve, args=(self.stop_event,), daemon=True)
        ]
        if executor_thread:
            self._threads.append(
                threading.Thread(target=self.executor.serve, args=(self.stop_event,), daemon=True)
            )
        else:
            self.executor.start_bridge(self.stop_event)
        for t in self._threads:
            t.start()

    def submit(self, instruction: str) -> str:
        return client.submit(self.conn, instruction, client="inprocess")

    def wait(self, job_id: str, timeout: float | None = None) -> JSON:
        """The run record of ``job_id`` (raises :class:`~langrobot.bus.client.BusTimeout`)."""
        if self.executor_thread:
            return client.wait_record(self.conn, job_id, timeout)
        deadline = None if timeout is None else time.monotonic() + timeout
        delay = 0.05
        while True:
            try:
                record = client.get_record(self.conn, job_id)
                if record is not None:
                    return record
                if self.stop_event.is_set() and client.current(self.conn) is None:
                    # stopped before this job's plan started: it stays queued
                    return client.wait_record(self.conn, job_id, 0.001)
                if deadline is not None and time.monotonic() >= deadline:
                    return client.wait_record(self.conn, job_id, 0.001)  # raises BusTimeout
                self.executor.run_once(block_ms=100)
                delay = 0.05
            except CONNECTION_ERRORS:
                time.sleep(delay)
                delay = min(delay * 2, 2.0)
                self.executor.reconnect()

    def run(self, instruction: str, timeout: float | None = None) -> JSON:
        return self.wait(self.submit(instruction), timeout)

    def close(self, timeout: float = 10.0) -> None:
        """Stop the loops at once: a loop blocked in a Redis read is woken
        (``CLIENT UNBLOCK``) rather than waited for."""
        self.stop_event.set()
        deadline = time.monotonic() + timeout
        for t in self._threads:
            while t.is_alive() and time.monotonic() < deadline:
                self._unblock()  # again, in case the loop blocked after the last call
                t.join(0.01)
        if not self.executor_thread:
            self.executor.close()

    def _unblock(self) -> None:
        """Wake this connection's clients blocked in XREADGROUP/XREAD/BLPOP."""
        c = self.conn.client
        with contextlib.suppress(*CONNECTION_ERRORS, redis.RedisError):
            for info in c.client_list():
                if info.get("name") == self.conn.client_name and "b" in (info.get("flags") or ""):
                    c.client_unblock(int(info["id"]))

    def __enter__(self) -> InProcessBus:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_instruction(
    conn: Connection,
    planner: InstructionPlanner,
    executor: PlanExecutor,
    instruction: str,
    *,
    timeout: float | None = None,
    hooks: ExecutionHooks | None = None,
    pace: Pace | None = None,
) -> JSON:
    """Submit ``instruction`` through the instructions stream, plan it in a thread,
    execute it in this thread, and return its run record.

    Instructions already queued under the prefix run first (the queue is durable).
    ``hooks`` are called in addition to the bus's own (e.g. to print progress); ``pace``
    is the pace the run starts at (default: as fast as possible).
    Called from the main thread, the first Ctrl-C halts the tree at its next tick
    (record ``failed``, reason ``stopped``); a second one raises KeyboardInterrupt.
    Raises :class:`~langrobot.errors.BusError` when another executor owns the cell.
    """
    bus = InProcessBus(conn, planner, executor, hooks=hooks, pace=pace)
    with bus, _sigint_stops(bus.stop_event):
        return bus.run(instruction, timeout)


@contextlib.contextmanager
def _sigint_stops(stop: threading.Event):
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(_signum: int, _frame: Any) -> None:
        if stop.is_set():
            raise KeyboardInterrupt
        stop.set()

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
