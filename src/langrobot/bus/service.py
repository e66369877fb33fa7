"""What the bus services share: stream limits, consumer groups, and the loop with backoff.

Each service is a class with ``run_once()`` (do at most one unit of work, blocking at
most ``block_ms`` for it: tests drive this deterministically) and ``serve(stop_event)``
(loop until the event is set, reconnecting with backoff when Redis goes away).
The services are :mod:`langrobot.bus.planner_service`,
:mod:`langrobot.bus.executor_service` and :mod:`langrobot.bus.json_bridge`; they are
written against :mod:`langrobot.runtime` only: the planner and executor objects are
passed in.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from typing import Any

import redis

from langrobot.bus import messages as m
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.keys import EXECUTOR_GROUP, PLANNER_GROUP

log = logging.getLogger(__name__)

EVENTS_MAXLEN = 20_000
"""The events stream is trimmed (approximately) to this many entries (about 250 runs)."""
RECORDS_KEEP = 500
"""Run records kept: the records stream and ``P record:/job:/plan:<id>`` of the newest
this many jobs; older ones are deleted when a new record is stored."""
JOB_TTL_S = 30 * 24 * 3600
"""A finished job's keys (record, job, plan) also expire after 30 days."""
DEAD_MAXLEN = 1_000
"""The dead-letter stream is trimmed (approximately) to this many entries."""
MAX_DELIVERIES = 3
"""A message whose handling was started this many times without finishing (the
consumer crashed on it each time) is moved to the dead-letter stream at the next
delivery instead of being handled again."""
REPLY_TTL_S = 3600
STOP_TTL_S = 3600


def ensure_groups(conn: Connection) -> None:
    """Create the streams and their consumer groups (idempotent)."""
    k = conn.keys
    for stream, group in ((k.instructions, PLANNER_GROUP), (k.plans, EXECUTOR_GROUP)):
        try:
            conn.client.xgroup_create(stream, group, id="0", mkstream=True)
        except redis.ResponseError as exc:
            if "BUSYGROUP" not in str(exc):
                raise


def executor_idle(conn: Connection) -> bool:
    """True when every plan in the plans stream has been delivered and acknowledged
    (so its run record is stored and the scene map is up to date)."""
    k = conn.keys
    try:
        groups = conn.client.xinfo_groups(k.plans)
        info = conn.client.xinfo_stream(k.plans)
    except redis.ResponseError:  # no stream yet
        return True
    for g in groups:
        if g["name"] == EXECUTOR_GROUP:
            return int(g["pending"]) == 0 and g["last-delivered-id"] == info["last-generated-id"]
    return info["length"] == 0


def trim_records(conn: Connection, keep: int = RECORDS_KEEP) -> int:
    """Keep the newest ``keep`` run records: older entries of the records stream are
    removed with their jobs' ``P record:``, ``P job:``, ``P plan:``, ``P question:`` and
    ``P answer:`` keys. Returns how
    many jobs were removed."""
    k, c = conn.keys, conn.client
    excess = int(c.xlen(k.records)) - keep
    if excess <= 0:
        return 0
    old = c.xrange(k.records, count=excess)
    pipe = c.pipeline(transaction=True)
    for entry_id, fields in old:
        job = fields.get("id")
        if job:
            pipe.delete(k.record(job), k.job(job), k.plan(job), k.question(job), k.answer(job))
            pipe.zrem(k.asking, job)
        pipe.xdel(k.records, entry_id)
    pipe.execute()
    return len(old)


def _entries(
    reply: Any, conn: Connection | None = None, group: str | None = None
) -> list[tuple[str, dict[str, str]]]:
    """XREADGROUP reply -> ``[(entry_id, fields)]``. Pending entries whose message was
    trimmed away come back empty: they are acknowledged (there is nothing to do)."""
    out: list[tuple[str, dict[str, str]]] = []
    for stream, items in reply or []:
        for item in items:
            if item and item[1]:
                out.append((item[0], item[1]))
            elif item and conn is not None and group is not None:
                conn.client.xack(stream, group, item[0])
    return out


class Service:
    """Backoff and reconnection shared by the services."""

    backoff_initial = 0.05
    backoff_max = 2.0

    def __init__(self, conn: Connection, name: str, block_ms: int) -> None:
        self.conn = conn
        self.name = name
        self.block_ms = block_ms
        self._stop_event: threading.Event | None = None
        """Set when the service is asked to stop: see :meth:`stop_when`."""
        self._recover = True
        """Re-read this consumer's pending entries before new ones (at start, after a reconnect)."""

    def run_once(self, block_ms: int | None = None) -> int:  # pragma: no cover - abstract
        raise NotImplementedError

    def stop_when(self, stop_event: threading.Event) -> None:
        """Stop when ``stop_event`` is set: :meth:`serve` ends, a retried Redis write
        gives up, and (for the executor) the running tree halts at its next tick.
        :meth:`serve` calls this itself; a caller that drives :meth:`run_once` on its
        own calls it to have its event obeyed."""
        self._stop_event = stop_event

    @property
    def stopping(self) -> bool:
        """Whether the event given to :meth:`stop_when` (or :meth:`serve`) is set."""
        return self._stop_event is not None and self._stop_event.is_set()

    def serve(self, stop_event: threading.Event) -> None:
        """Work until ``stop_event`` is set; survive Redis restarts."""
        self.stop_when(stop_event)
        delay = self.backoff_initial
        while not stop_event.is_set():
            try:
                self.run_once()
                delay = self.backoff_initial
            except CONNECTION_ERRORS as exc:
                log.warning("%s: Redis unreachable (%s); retrying in %.2f s", self.name, exc, delay)
                if stop_event.wait(delay):
                    break
                delay = min(delay * 2, self.backoff_max)
                self.reconnect()
            except redis.ResponseError as exc:
                if "NOGROUP" not in str(exc):
                    raise
                # Redis came back without our streams (no persistence): create them again
                log.warning("%s: consumer group gone (%s); recreating it", self.name, exc)
                self._recover = True
                if stop_event.wait(delay):
                    break
                delay = min(delay * 2, self.backoff_max)
        self.close()

    def reconnect(self) -> None:
        """Open a new connection to Redis (after it went away); failures are logged."""
        try:
            self.conn.reconnect()
        except CONNECTION_ERRORS as exc:
            log.debug("%s: reconnect failed: %s", self.name, exc)
            return
        log.info("%s: reconnected to %s", self.name, self.conn.display_url)
        self._recover = True

    def close(self) -> None:
        pass

    def _attempt(self, stream: str, entry_id: str) -> int:
        """Count one more start of handling ``entry_id`` (cleared when it is acknowledged)."""
        return int(self.conn.client.hincrby(self.conn.keys.attempts, f"{stream}|{entry_id}", 1))

    def _done(self, pipe: Any, stream: str, group: str, entry_id: str) -> None:
        """Acknowledge, delete and forget an entry (in the caller's transaction): a
        handled entry has nothing left to say, so the queues hold only pending work."""
        pipe.xack(stream, group, entry_id)
        pipe.xdel(stream, entry_id)
        pipe.hdel(self.conn.keys.attempts, f"{stream}|{entry_id}")

    def _dead_letter(
        self, pipe: Any, stream: str, entry_id: str, fields: dict[str, str], reason: str
    ) -> None:
        """Copy an entry to the dead-letter stream ``P dead`` (in the caller's transaction)."""
        text = m.dumps(fields)
        if len(text) > 64_000:
            text = text[:64_000] + "...(truncated)"
        pipe.xadd(
            self.conn.keys.dead,
            {
                "stream": stream,
                "entry": entry_id,
                "id": str(fields.get("id", "")),
                "consumer": self.name,
                "reason": reason,
                "fields": text,
                "at": f"{time.time():.6f}",
            },
            maxlen=DEAD_MAXLEN,
            approximate=True,
        )
        log.error(
            "%s: moved %s %s to the dead-letter stream: %s", self.name, stream, entry_id, reason
        )

    def _retry(self, what: str, fn: Callable[[], Any]) -> Any:
        """Run ``fn`` until it succeeds (Redis may be restarting); give up only when the
        service is asked to stop."""
        delay = self.backoff_initial
        while True:
            try:
                return fn()
            except CONNECTION_ERRORS as exc:
                if self.stopping:
                    raise
                log.warning("%s: cannot %s (%s); retrying in %.2f s", self.name, what, exc, delay)
                time.sleep(delay)
                delay = min(delay * 2, self.backoff_max)
                self.reconnect()

    def _read(
        self, stream: str, group: str, block_ms: int, claim_from_others: bool
    ) -> list[tuple[str, dict[str, str]]]:
        c = self.conn.client
        if self._recover:
            if claim_from_others:
                self._claim_all(stream, group)
            reply = c.xreadgroup(group, self.name, {stream: "0"}, count=1)
            got = _entries(reply, self.conn, group)
            if got:
                return got
            if any(items for _s, items in reply or []):
                return []  # a trimmed entry was acknowledged; look again next time
            self._recover = False
        block = block_ms if block_ms > 0 else None  # BLOCK 0 would wait forever
        return _entries(c.xreadgroup(group, self.name, {stream: ">"}, count=1, block=block))

    def _claim_all(self, stream: str, group: str, min_idle_ms: int = 0) -> int:
        """XAUTOCLAIM every pending entry of other consumers idle >= ``min_idle_ms``."""
        c = self.conn.client
        start, claimed = "0-0", 0
        while True:
            reply = c.xautoclaim(stream, group, self.name, min_idle_ms, start_id=start, count=100)
            start, items = reply[0], reply[1]
            claimed += sum(1 for i in items if i)
            if start in ("0-0", b"0-0"):
                return claimed
