"""The ``json_commands`` bridge: plans published on a Redis channel become jobs."""

from __future__ import annotations

import contextlib
import logging
import threading
import time

from langrobot.bus import messages as m
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.keys import JSON_COMMANDS
from langrobot.bus.service import ensure_groups
from langrobot.plans.limits import DEFAULT_LIMITS, InputLimitError, decode_utf8
from langrobot.runtime import JSON

log = logging.getLogger(__name__)


class JsonCommandsBridge:
    """The thesis's ``json_commands`` channel: each message (a plan JSON, as the
    thesis's planner publishes it) becomes a job with a fresh id, which the executor
    validates and executes like any other plan.

    While a planner service serves the prefix, the job joins the instructions queue,
    so it runs in submission order after the instructions queued before it (the
    planner forwards it unplanned at its turn). With no planner, nothing is waiting to
    be planned, and the job goes straight to the plans stream, so that an executor
    fed only by ``json_commands`` (the thesis's set-up) runs it."""

    def __init__(self, conn: Connection, channel: str = JSON_COMMANDS) -> None:
        self.conn = conn
        self.channel = channel
        self.ready = threading.Event()
        """Set while subscribed (messages published now will be received)."""

    def handle(self, raw: str | bytes) -> str:
        """Queue one published message; returns its job id.

        A message that is too large or not UTF-8 is not stored: its entry carries only
        the reason, and the executor answers it with a ``rejected`` record."""
        k, c = self.conn.keys, self.conn.client
        job_id = m.new_id()
        size = len(raw) if isinstance(raw, bytes) else len(raw.encode("utf-8", "surrogateescape"))
        data: JSON
        if size > DEFAULT_LIMITS.max_bytes:
            data = {
                "error": f"the plan is {size:,} bytes; at most "
                f"{DEFAULT_LIMITS.max_bytes:,} bytes are allowed"
            }
        else:
            try:
                data = {"raw": decode_utf8(raw, "the plan")}
            except InputLimitError as exc:
                data = {"error": str(exc)}
        entry = {"id": job_id, "source": m.Source.JSON_COMMANDS.value, "data": m.dumps(data)}
        behind_instructions = self._planner_serves()
        if behind_instructions:
            ensure_groups(self.conn)
        pipe = c.pipeline(transaction=True)
        pipe.hset(
            k.job(job_id),
            mapping={
                "status": m.JobStatus.QUEUED.value,
                "source": m.Source.JSON_COMMANDS.value,
                "submitted_at": f"{time.time():.6f}",
            },
        )
        if behind_instructions:
            pipe.xadd(k.instructions, {**entry, "kind": m.Source.PLAN.value})
        else:
            pipe.xadd(k.plans, entry)
        pipe.execute()
        where = "the instructions queue" if behind_instructions else "the plans stream"
        log.info("json_commands: queued plan %s in %s", job_id, where)
        return job_id

    def _planner_serves(self) -> bool:
        """Whether a planner service is alive on this prefix (its heartbeat key)."""
        keys = self.conn.client.scan_iter(self.conn.keys.planner_alive("*"), count=100)
        return next(iter(keys), None) is not None

    def serve(self, stop_event: threading.Event) -> None:
        """Listen until ``stop_event``; survives any payload and Redis restarts."""
        delay = 0.05
        while not stop_event.is_set():
            pubsub = self.conn.binary_client.pubsub(ignore_subscribe_messages=True)
            try:
                pubsub.subscribe(self.channel)
                while not stop_event.is_set():
                    msg = pubsub.get_message(timeout=0.2)
                    if msg is None:
                        if pubsub.subscribed:
                            self.ready.set()
                        continue
                    if msg.get("type") == "message":
                        data = msg["data"]
                        try:
                            self.handle(data if isinstance(data, bytes) else str(data))
                        except CONNECTION_ERRORS:
                            raise
                        except Exception:  # never let one message end the listener
                            log.exception("json_commands: a message could not be queued")
                    delay = 0.05
            except CONNECTION_ERRORS as exc:
                self.ready.clear()
                log.warning("json_commands: Redis unreachable (%s); retrying", exc)
                if stop_event.wait(delay):
                    break
                delay = min(delay * 2, 2.0)
            except Exception:  # pragma: no cover - keep listening whatever happened
                self.ready.clear()
                log.exception("json_commands: listener error; subscribing again")
                if stop_event.wait(delay):
                    break
                delay = min(delay * 2, 2.0)
            finally:
                self.ready.clear()
                with contextlib.suppress(Exception):
                    pubsub.close()
