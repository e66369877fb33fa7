"""Bench jobs through Redis: one stream, one consumer group, any number of workers.

Key layout (``P`` is the connection's prefix, docs/bench.md):

| key | type | content |
|---|---|---|
| ``P bench:jobs`` | stream, group ``bench-workers`` | ``{run, key, job}``: one entry per run of a task (:class:`.BenchJob` JSON) |
| ``P bench:run:<run>`` | hash | ``status`` (``running``, ``done``, ``cancelled``), ``suite``, ``total``, ``created_at`` |
| ``P bench:results:<run>`` | stream | ``{key, worker, seconds, record}``: one entry per finished job, written once |
| ``P bench:done:<run>`` | hash | job key -> the worker whose record was kept |
| ``P bench:worker:<name>`` | string, 5 s TTL, heartbeat | ``{name, host, pid, since, job}`` of a live worker |
| ``P bench:coordinator:<run>`` | string, 30 s TTL, heartbeat | the bench's pid while it waits for results; gone: the run was abandoned |

A worker takes one entry at a time through the group. Before it reads a new one
it looks at the group's pending entries: an entry whose consumer is no longer
alive (its heartbeat key expired, or its process is gone from this host) is
claimed (``XCLAIM`` with a minimum idle time, so two claimers never both get
it) and run by the claimer. Storing the record, marking the key done,
acknowledging and deleting the entry are one Lua script: a job is either
finished and gone from the stream, or still pending. A record is kept only once
per key (``HSETNX``), so even a worker wrongly presumed dead cannot make a job
count twice.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import socket
import threading
import time
from dataclasses import dataclass

import redis

from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.messages import dumps, loads, pid_alive
from langrobot.eval.bench.jobs import BenchError, BenchJob
from langrobot.eval.bench.runner import CellRunner, error_record
from langrobot.runtime import JSON

log = logging.getLogger(__name__)


GROUP = "bench-workers"
"""The consumer group of the jobs stream."""
ALIVE_TTL_MS = 5_000
"""A worker's heartbeat key lives this long after its last beat."""
HEARTBEAT_S = 1.0
"""How often a worker renews its heartbeat key (from a thread, also mid-job)."""
MAX_DELIVERIES = 3
"""A job whose workers died this many times is recorded as an error, not run again."""
CLAIM_MIN_IDLE_MS = 500
"""An orphaned entry is claimed only when idle this long (so one claimer wins)."""
COORDINATOR_TTL_MS = 30_000
"""A run whose coordinator has not beaten for this long is over: workers drop its jobs."""
RUN_TTL_S = 24 * 3600
"""A finished run's keys (results, done, meta) expire after a day."""


class RunStatus:
    """Values of ``P bench:run:<run>`` field ``status``."""

    RUNNING = "running"
    DONE = "done"
    CANCELLED = "cancelled"


@dataclass(frozen=True)
class BenchKeys:
    """Names of the bench's keys under one prefix."""

    prefix: str

    @property
    def jobs(self) -> str:
        return f"{self.prefix}bench:jobs"

    def run(self, run: str) -> str:
        return f"{self.prefix}bench:run:{run}"

    def results(self, run: str) -> str:
        return f"{self.prefix}bench:results:{run}"

    def done(self, run: str) -> str:
        return f"{self.prefix}bench:done:{run}"

    def worker(self, name: str) -> str:
        return f"{self.prefix}bench:worker:{name}"

    def coordinator(self, run: str) -> str:
        return f"{self.prefix}bench:coordinator:{run}"


@dataclass(frozen=True)
class Result:
    """One finished job as the coordinator reads it."""

    key: str
    worker: str
    seconds: float
    """Wall time of plan + execute on the worker."""
    record: JSON


_FINISH = """
local stored = redis.call('HSETNX', KEYS[1], ARGV[1], ARGV[2])
if stored == 1 then
  redis.call('XADD', KEYS[2], '*', 'key', ARGV[1], 'worker', ARGV[2],
             'seconds', ARGV[5], 'record', ARGV[6])
end
redis.call('XACK', KEYS[3], ARGV[4], ARGV[3])
redis.call('XDEL', KEYS[3], ARGV[3])
return stored
"""
"""KEYS: done hash, results stream, jobs stream; ARGV: key, worker, entry id, group,
seconds, record JSON. Keep the record once, acknowledge and delete the entry."""


def ensure_group(conn: Connection) -> None:
    """Create the jobs stream and its consumer group (idempotent)."""
    try:
        conn.client.xgroup_create(BenchKeys(conn.prefix).jobs, GROUP, id="0", mkstream=True)
    except redis.ResponseError as exc:
        if "BUSYGROUP" not in str(exc):
            raise


# --- the coordinator's side -------------------------------------------------------------


def coordinator_beat(conn: Connection, run: str) -> None:
    """The coordinator is alive: renew ``P bench:coordinator:<run>``."""
    conn.client.set(BenchKeys(conn.prefix).coordinator(run), os.getpid(), px=COORDINATOR_TTL_MS)


def submit_run(conn: Connection, run: str, jobs: list[BenchJob], meta: JSON) -> None:
    """Register the run and queue its jobs (one transaction)."""
    ensure_group(conn)
    k = BenchKeys(conn.prefix)
    pipe = conn.client.pipeline(transaction=True)
    pipe.set(k.coordinator(run), os.getpid(), px=COORDINATOR_TTL_MS)
    pipe.hset(
        k.run(run),
        mapping={
            "status": RunStatus.RUNNING,
            "total": len(jobs),
            "created_at": f"{time.time():.3f}",
            "meta": dumps(meta),
        },
    )
    for job in jobs:
        pipe.xadd(k.jobs, {"run": run, "key": job.key, "job": dumps(job.to_json())})
    pipe.execute()


def read_results(
    conn: Connection, run: str, after: str = "0-0", block_ms: int = 500
) -> tuple[str, list[Result]]:
    """Results stored after stream id ``after`` (waiting up to ``block_ms``):
    ``(last id, results)``."""
    reply = conn.client.xread(
        {BenchKeys(conn.prefix).results(run): after}, count=100, block=block_ms
    )
    out: list[Result] = []
    for _stream, items in reply or []:
        for entry_id, fields in items:
            after = entry_id
            out.append(
                Result(
                    key=fields["key"],
                    worker=fields.get("worker", "?"),
                    seconds=float(fields.get("seconds", 0) or 0),
                    record=loads(fields["record"]),
                )
            )
    return after, out


def end_run(conn: Connection, run: str, status: str = RunStatus.DONE) -> None:
    """Mark the run done (or cancelled: workers drop its remaining jobs); its keys expire."""
    k = BenchKeys(conn.prefix)
    pipe = conn.client.pipeline(transaction=True)
    pipe.hset(k.run(run), "status", status)
    pipe.delete(k.coordinator(run))
    for key in (k.run(run), k.results(run), k.done(run)):
        pipe.expire(key, RUN_TTL_S)
    pipe.execute()


def live_workers(conn: Connection) -> list[JSON]:
    """The heartbeat of every live worker under the prefix."""
    k = BenchKeys(conn.prefix)
    out = []
    for key in conn.client.scan_iter(match=k.worker("*"), count=200):
        data = loads(conn.client.get(key))
        if data:
            out.append(data)
    return out


# --- the worker ------------------------------------------------------------------------


def worker_name() -> str:
    """A name unique across machines and processes: ``<host>-<pid>``."""
    return f"{socket.gethostname()}-{os.getpid()}"


class BenchWorker:
    """Takes bench jobs from the stream and runs them on its own cell.

    ``run_once()`` handles at most one job (tests drive it); ``serve(stop)`` loops
    until ``stop`` is set, surviving Redis restarts. A heartbeat thread keeps the
    worker's key alive while a job runs.
    """

    def __init__(
        self,
        conn: Connection,
        runner: CellRunner,
        *,
        name: str | None = None,
        block_ms: int = 1000,
    ) -> None:
        self.conn = conn
        self.runner = runner
        self.name = name or worker_name()
        self.block_ms = block_ms
        self.keys = BenchKeys(conn.prefix)
        self.host = socket.gethostname()
        self.since = time.time()
        self.current: str | None = None
        self.handled = 0
        self._finish = conn.client.register_script(_FINISH)
        self._beat_stop = threading.Event()
        self._beat_thread: threading.Thread | None = None

    # --- heartbeat

    def beat(self) -> None:
        """Renew this worker's heartbeat key."""
        info = {
            "name": self.name,
            "host": self.host,
            "pid": os.getpid(),
            "since": self.since,
            "job": self.current,
        }
        self.conn.client.set(self.keys.worker(self.name), dumps(info), px=ALIVE_TTL_MS)

    def start(self) -> None:
        """Create the group, beat once and start the heartbeat thread (idempotent)."""
        if self._beat_thread is not None:
            return
        ensure_group(self.conn)
        self.beat()
        self._beat_stop.clear()
        self._beat_thread = threading.Thread(
            target=self._beat_loop, name=f"{self.name}-heartbeat", daemon=True
        )
        self._beat_thread.start()

    def _beat_loop(self) -> None:
        while not self._beat_stop.wait(HEARTBEAT_S):
            try:
                self.beat()
            except CONNECTION_ERRORS as exc:
                log.warning("%s: heartbeat failed: %s", self.name, exc)

    def close(self) -> None:
        """Stop the heartbeat and remove the worker's key (its pending jobs, if any, are
        then claimed at once by the others)."""
        self._beat_stop.set()
        if self._beat_thread is not None:
            self._beat_thread.join(timeout=5)
            self._beat_thread = None
        with contextlib.suppress(CONNECTION_ERRORS):
            self.conn.client.delete(self.keys.worker(self.name))

    # --- taking jobs

    def _alive(self, consumer: str) -> bool:
        data = loads(self.conn.client.get(self.keys.worker(consumer)))
        if not data:
            return False
        return not (data.get("host") == self.host and not pid_alive(int(data.get("pid", 0))))

    def _claim_orphan(self) -> tuple[str, dict[str, str], int] | None:
        """An entry pending at a dead worker (or at this one, after a reconnect)."""
        c = self.conn.client
        for p in c.xpending_range(self.keys.jobs, GROUP, min="-", max="+", count=100):
            consumer, entry_id = p["consumer"], p["message_id"]
            if consumer == self.name:
                got = c.xrange(self.keys.jobs, entry_id, entry_id)
            elif self._alive(consumer):
                continue
            else:
                got = c.xclaim(self.keys.jobs, GROUP, self.name, CLAIM_MIN_IDLE_MS, [entry_id])
                if got:
                    log.warning("%s: claimed %s from dead worker %s", self.name, entry_id, consumer)
            if got and got[0] and got[0][1]:
                return got[0][0], got[0][1], int(p["times_delivered"]) + (consumer != self.name)
            if consumer == self.name or got:  # deleted under us: nothing left to do
                c.xack(self.keys.jobs, GROUP, entry_id)
        return None

    def _read_new(self, block_ms: int) -> tuple[str, dict[str, str], int] | None:
        reply = self.conn.client.xreadgroup(
            GROUP, self.name, {self.keys.jobs: ">"}, count=1, block=block_ms or None
        )
        for _stream, items in reply or []:
            for entry_id, fields in items:
                if fields:
                    return entry_id, fields, 1
        return None

    def run_once(self, block_ms: int | None = None) -> int:
        """Run at most one job (an orphan first, else a new one, waiting up to
        ``block_ms``); returns how many were handled (0 or 1)."""
        self.start()
        entry = self._claim_orphan() or self._read_new(
            self.block_ms if block_ms is None else block_ms
        )
        if entry is None:
            return 0
        self.handle(*entry)
        return 1

    def handle(self, entry_id: str, fields: dict[str, str], deliveries: int = 1) -> None:
        """Run one entry's job and store its record (unless the run is over or the job
        already has one). ``deliveries``: how often the group has handed it out; a job
        whose workers all died :data:`MAX_DELIVERIES` times gets an error record instead
        of another run."""
        c, k = self.conn.client, self.keys
        try:
            job = BenchJob.from_json(json.loads(fields["job"]))
        except (KeyError, ValueError, BenchError) as exc:
            log.error("%s: dropping malformed job entry %s: %s", self.name, entry_id, exc)
            self._drop(entry_id)
            return
        status = c.hget(k.run(job.run), "status")
        if status == RunStatus.RUNNING and not c.exists(k.coordinator(job.run)):
            status = "abandoned (its bench is gone)"
        if status != RunStatus.RUNNING or c.hexists(k.done(job.run), job.key):
            log.info("%s: skipping %s of run %s (%s)", self.name, job.key, job.run, status)
            self._drop(entry_id)
            return
        self.current = job.key
        self.beat()
        t0 = time.perf_counter()
        try:
            if deliveries > MAX_DELIVERIES:
                record = error_record(
                    job,
                    f"not run again: the job was given to {deliveries - 1} workers that all "
                    "died while running it",
                )
            else:
                record = self.runner.run(job)
        except Exception as exc:  # a job must end in a record, never in a dead worker
            log.exception("%s: %s raised", self.name, job.key)
            record = error_record(job, f"the run raised {type(exc).__name__}: {exc}")
        finally:
            self.current = None
        seconds = time.perf_counter() - t0
        stored = self._finish(
            keys=[k.done(job.run), k.results(job.run), k.jobs],
            args=[job.key, self.name, entry_id, GROUP, f"{seconds:.6f}", dumps(record)],
        )
        self.handled += 1
        log.info(
            "%s: %s %s in %.2f s%s",
            self.name,
            job.key,
            record.get("status"),
            seconds,
            "" if stored else " (another worker's record was kept)",
        )

    def _drop(self, entry_id: str) -> None:
        pipe = self.conn.client.pipeline(transaction=True)
        pipe.xack(self.keys.jobs, GROUP, entry_id)
        pipe.xdel(self.keys.jobs, entry_id)
        pipe.execute()

    def serve(self, stop: threading.Event) -> None:
        """Work until ``stop`` is set; wait out Redis outages with backoff."""
        delay = 0.05
        try:
            while not stop.is_set():
                try:
                    self.run_once()
                    delay = 0.05
                except CONNECTION_ERRORS as exc:
                    log.warning(
                        "%s: Redis unreachable (%s); retrying in %.2f s", self.name, exc, delay
                    )
                    if stop.wait(delay):
                        break
                    delay = min(delay * 2, 2.0)
                    with contextlib.suppress(CONNECTION_ERRORS):
                        self.conn.reconnect()
        finally:
            self.close()
