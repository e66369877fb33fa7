"""Planner and executor loops in threads of this process, through the real streams.

``langrobot run`` uses this, so a single command exercises the same architecture as
separate ``langrobot planner`` / ``langrobot executor`` processes::

    with connect() as conn:
        record = run_instruction(conn, planner, executor, "pick green cube ...")
"""

from __future__ import annotations

import threading

from langrobot.bus import client
from langrobot.bus.connection import Connection
from langrobot.bus.services import ExecutorService, PlannerService
from langrobot.runtime import JSON, ExecutionHooks, InstructionPlanner, PlanExecutor


class InProcessBus:
    """Runs a :class:`PlannerService` and an :class:`ExecutorService` in daemon
    threads until :meth:`close` (or the ``with`` block ends)."""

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
    ) -> None:
        self.conn = conn
        self.stop_event = threading.Event()
        self.planner = PlannerService(conn, planner, block_ms=block_ms, plan_ahead=plan_ahead)
        self.executor = ExecutorService(
            conn,
            executor,
            block_ms=block_ms,
            json_channel="json_commands" if json_commands else None,
            lock_wait_s=0,
            hooks=hooks,
        )
        self.executor.start()  # take the cell's lock now: fail fast if another executor runs
        self._threads = [
            threading.Thread(target=self.executor.serve, args=(self.stop_event,), daemon=True),
            threading.Thread(target=self.planner.serve, args=(self.stop_event,), daemon=True),
        ]
        for t in self._threads:
            t.start()

    def submit(self, instruction: str) -> str:
        return client.submit(self.conn, instruction, client="inprocess")

    def wait(self, job_id: str, timeout: float | None = None) -> JSON:
        return client.wait_record(self.conn, job_id, timeout)

    def run(self, instruction: str, timeout: float | None = None) -> JSON:
        return self.wait(self.submit(instruction), timeout)

    def close(self, timeout: float = 10.0) -> None:
        self.stop_event.set()
        for t in self._threads:
            t.join(timeout)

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
) -> JSON:
    """Submit ``instruction`` through the instructions stream, plan and execute it in
    threads of this process, and return its run record.

    Instructions already queued under the prefix run first (the queue is durable).
    ``hooks`` are called in addition to the bus's own (e.g. to print progress).
    Raises :class:`~langrobot.errors.BusError` when another executor owns the cell.
    """
    with InProcessBus(conn, planner, executor, hooks=hooks) as bus:
        return bus.run(instruction, timeout)
