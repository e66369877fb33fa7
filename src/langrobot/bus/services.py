"""The bus services: the planner loop, the executor loop and the ``json_commands`` bridge.

Each service is a class with ``run_once()`` (do at most one unit of work, blocking at
most ``block_ms`` for it: tests drive this deterministically) and ``serve(stop_event)``
(loop until the event is set, reconnecting with backoff when Redis goes away).
They are written against :mod:`langrobot.runtime` only: the planner and executor
objects are passed in.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import threading
import time
from collections.abc import Callable
from typing import Any

import redis

from langrobot.bus import messages as m
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.keys import EXECUTOR_GROUP, JSON_COMMANDS, PLANNER_GROUP
from langrobot.errors import BusError, LangrobotError, PlanningError
from langrobot.plans.limits import DEFAULT_LIMITS, InputLimitError, check_instruction, decode_utf8
from langrobot.runtime import (
    HISTORY_LIMIT,
    JSON,
    ExecutionHooks,
    InstructionPlanner,
    PlanExecutor,
    PlanResult,
)

log = logging.getLogger(__name__)

EVENTS_MAXLEN = 20_000
"""The events stream is trimmed (approximately) to this many entries (about 250 runs)."""
MOVES_MAXLEN = 10_000
"""The moves stream is trimmed (approximately) to this many moves."""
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
    removed with their jobs' ``P record:``, ``P job:`` and ``P plan:`` keys. Returns how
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
            pipe.delete(k.record(job), k.job(job), k.plan(job))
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


class CellBusyError(BusError):
    """Another executor owns the cell of this prefix (one executor per cell)."""


class _Service:
    """Backoff and reconnection shared by the services."""

    backoff_initial = 0.05
    backoff_max = 2.0

    def __init__(self, conn: Connection, name: str, block_ms: int) -> None:
        self.conn = conn
        self.name = name
        self.block_ms = block_ms
        self._stop_event: threading.Event | None = None
        self._recover = True
        """Re-read this consumer's pending entries before new ones (at start, after a reconnect)."""

    def run_once(self, block_ms: int | None = None) -> int:  # pragma: no cover - abstract
        raise NotImplementedError

    def serve(self, stop_event: threading.Event) -> None:
        """Work until ``stop_event`` is set; survive Redis restarts."""
        self._stop_event = stop_event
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
                self._reconnect()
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

    def _reconnect(self) -> None:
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
                if self._stop_event is not None and self._stop_event.is_set():
                    raise
                log.warning("%s: cannot %s (%s); retrying in %.2f s", self.name, what, exc, delay)
                time.sleep(delay)
                delay = min(delay * 2, self.backoff_max)
                self._reconnect()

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


class PlannerService(_Service):
    """Consumes instructions, calls the planner, publishes plans (refusals too).

    By default an instruction is planned only when the executor has finished every
    plan before it, so that the planner sees the scene as that instruction will find
    it; ``plan_ahead=True`` plans as soon as instructions arrive.
    """

    def __init__(
        self,
        conn: Connection,
        planner: InstructionPlanner,
        *,
        name: str = "planner",
        block_ms: int = 1000,
        plan_ahead: bool = False,
        claim_idle_ms: int = 60_000,
        select: Callable[[str], InstructionPlanner] | None = None,
    ) -> None:
        super().__init__(conn, name, block_ms)
        self.planner = planner
        self.select = select
        """Gives the planner a job asks for by name (``submit --planner``); it may raise
        a ``LangrobotError`` saying why that planner is not available. None: jobs that
        ask for a planner by name are refused."""
        self.plan_ahead = plan_ahead
        self.claim_idle_ms = claim_idle_ms
        self._setup = False
        self._last_claim = 0.0

    def setup(self) -> None:
        ensure_groups(self.conn)
        self._setup = True
        self._recover = True

    def run_once(self, block_ms: int | None = None) -> int:
        """Plan at most one instruction; returns how many were handled (0 or 1)."""
        block = self.block_ms if block_ms is None else block_ms
        if not self._setup or self._recover:
            self.setup()
        k, c = self.conn.keys, self.conn.client
        c.set(k.planner_alive(self.name), str(os.getpid()), px=max(3 * block, 5000))
        now = time.monotonic()
        if now - self._last_claim > self.claim_idle_ms / 2000:
            self._last_claim = now
            self._claim_all(k.instructions, PLANNER_GROUP, self.claim_idle_ms)
        entries = self._read(k.instructions, PLANNER_GROUP, block, claim_from_others=False)
        handled = 0
        for entry_id, fields in entries:
            if self.handle(entry_id, fields):
                handled += 1
            else:  # it waits for the executor: read it again once a record is stored
                self._wait_for_record(block)
        return handled

    def _wait_for_record(self, block_ms: int) -> None:
        """Block until a run record is stored (or ``block_ms``), then re-check."""
        k, c = self.conn.keys, self.conn.client
        last = c.xrevrange(k.records, count=1)
        last_id = last[0][0] if last else "0-0"
        if executor_idle(self.conn) or block_ms <= 0:
            return
        c.xread({k.records: last_id}, count=1, block=block_ms)

    def handle(self, entry_id: str, fields: dict[str, str]) -> bool:
        """Plan one queued job (or forward a queued plan); False when it must wait
        for the executor (the entry stays pending and is read again first)."""
        k, c = self.conn.keys, self.conn.client
        job_id = fields.get("id") or m.new_id()
        if c.exists(k.plan(job_id)):  # planned before a crash, not yet acknowledged
            pipe = c.pipeline(transaction=True)
            self._done(pipe, k.instructions, PLANNER_GROUP, entry_id)
            pipe.execute()
            return True
        if fields.get("kind") == m.Source.PLAN.value:
            # a plan queued with submit --plan or published on json_commands: forwarded
            # as it is, in submission order; the executor parses and validates it
            source = (
                m.Source.JSON_COMMANDS
                if fields.get("source") == m.Source.JSON_COMMANDS.value
                else m.Source.PLAN
            )
            self._publish(entry_id, job_id, source, fields.get("data") or "{}", None)
            return True
        if fields.get("kind") == m.PLANNED:
            # planned and previewed by a dashboard or shell: forwarded in submission order;
            # the executor validates it again on the cell as it is then
            self._publish(entry_id, job_id, m.Source.INSTRUCTION, fields.get("data") or "{}", None)
            return True
        if not self.plan_ahead and not executor_idle(self.conn):
            # a job before this one is still queued or running: plan on the scene it leaves
            self._recover = True
            return False
        attempts = self._attempt(k.instructions, entry_id)
        instruction = fields.get("instruction", "")
        dead: str | None = None
        if attempts > MAX_DELIVERIES:
            dead = (
                f"the planner stopped {attempts - 1} times while planning this instruction; "
                f"it was moved to the dead-letter stream {k.dead!r} and is not planned again"
            )
            result = self._refusal(dead, 0.0)
        else:
            try:
                instruction = check_instruction(instruction)
            except InputLimitError as exc:
                result = self._refusal(str(exc), 0.0)
            else:
                scene = m.loads(c.get(k.scene))
                history = [
                    {**m.loads(f["move"]), "job": f.get("id")}
                    for _, f in reversed(c.xrevrange(k.moves, count=HISTORY_LIMIT))
                ]
                result = self._plan(instruction, scene, history, fields.get("planner") or None)
        if len(instruction) > 4000:  # an over-long instruction is not copied everywhere
            instruction = instruction[:4000] + "..."
        payload = {"instruction": instruction, **m.result_to_json(result)}
        self._publish(
            entry_id,
            job_id,
            m.Source.INSTRUCTION,
            m.dumps(payload),
            result,
            dead=(dead, fields) if dead else None,
        )
        return True

    def _publish(
        self,
        entry_id: str,
        job_id: str,
        source: m.Source,
        data: str,
        result: PlanResult | None,
        dead: tuple[str, dict[str, str]] | None = None,
    ) -> None:
        """Publish the plan, store ``P plan:<id>`` and acknowledge the job: one transaction."""
        k, c = self.conn.keys, self.conn.client
        pipe = c.pipeline(transaction=True)
        pipe.set(k.plan(job_id), data, ex=JOB_TTL_S)
        pipe.xadd(k.plans, {"id": job_id, "source": source.value, "data": data})
        job = {"status": m.JobStatus.PLANNED.value, "planned_at": f"{time.time():.6f}"}
        if result is not None:
            job["refused"] = int(result.refused)
        pipe.hset(k.job(job_id), mapping=job)
        if dead is not None:
            self._dead_letter(pipe, k.instructions, entry_id, dead[1], dead[0])
        self._done(pipe, k.instructions, PLANNER_GROUP, entry_id)
        pipe.execute()
        what = "forwarded" if result is None else ("refused" if result.refused else "ok")
        log.info("%s: planned %s (%s)", self.name, job_id, what)

    def _refusal(self, reason: str, seconds: float) -> PlanResult:
        return PlanResult(
            plan=m.refusal(reason),
            planner={"name": type(self.planner).__name__, "model": None},
            planning={
                "attempts": 1,
                "seconds": round(seconds, 6),
                "prompt_tokens": 0,
                "completion_tokens": 0,
            },
        )

    def _plan(
        self,
        instruction: str,
        scene: JSON | None,
        history: list[JSON],
        requested: str | None = None,
    ) -> PlanResult:
        t0 = time.perf_counter()
        planner = self.planner
        try:
            if requested is not None:
                if self.select is None:
                    raise PlanningError(
                        f"the job asks for the {requested!r} planner, but planner service "
                        f"{self.name!r} serves only its own; start it with --planner {requested}"
                    )
                planner = self.select(requested)
            result = planner.plan(instruction, scene, history)
            if not isinstance(result, PlanResult):
                raise TypeError(f"planner returned {type(result).__name__}, not PlanResult")
            return result
        except PlanningError as exc:
            reason = str(exc)
        except LangrobotError as exc:  # the requested planner is not available here
            reason = f"planner {requested!r} is not available: {exc}"
        except Exception as exc:  # a planner bug must not kill the service
            log.exception("%s: planner raised", self.name)
            reason = f"the planner failed: {type(exc).__name__}: {exc}"
        return self._refusal(reason, time.perf_counter() - t0)


class ExecutorService(_Service):
    """Owns one cell: executes plans one at a time, in arrival order, exactly once.

    Only one executor runs per prefix (a lock key with a heartbeat). A plan is marked
    "running" before it starts; its run record, the scene map, the move history and
    the acknowledgement are written in one transaction. A plan found still marked
    running at start-up was interrupted (the executor died): it is reported as
    failed with ``failure_reason`` "interrupted" and not executed again.
    """

    lock_ttl_ms = 10_000

    def __init__(
        self,
        conn: Connection,
        executor: PlanExecutor,
        *,
        name: str = "executor",
        block_ms: int = 1000,
        json_channel: str | None = JSON_COMMANDS,
        stop_poll_s: float = 0.02,
        lock_wait_s: float | None = None,
        halt_on_shutdown: bool = True,
        hooks: ExecutionHooks | None = None,
        records_keep: int = RECORDS_KEEP,
    ) -> None:
        super().__init__(conn, name, block_ms)
        self.executor = executor
        self.records_keep = records_keep
        self.json_channel = json_channel
        self.stop_poll_s = stop_poll_s
        self.lock_wait_s = (self.lock_ttl_ms / 1000 + 1) if lock_wait_s is None else lock_wait_s
        self.halt_on_shutdown = halt_on_shutdown
        self.extra_hooks = hooks
        self.bridge = JsonCommandsBridge(conn, json_channel) if json_channel else None
        self._started = False
        self._token = m.new_id()
        self._lock_lost = threading.Event()
        self._heartbeat_stop = threading.Event()
        self._threads: list[threading.Thread] = []
        self.dropped_events = 0
        self._refresh = conn.client.register_script(
            "local v = redis.call('get', KEYS[1]) "
            "if v and cjson.decode(v)['token'] == ARGV[1] then "
            "return redis.call('pexpire', KEYS[1], ARGV[2]) else return 0 end"
        )
        self._release = conn.client.register_script(
            "local v = redis.call('get', KEYS[1]) "
            "if v and cjson.decode(v)['token'] == ARGV[1] then "
            "return redis.call('del', KEYS[1]) else return 0 end"
        )

    # -- start-up -----------------------------------------------------------------

    def start(self) -> None:
        """Take the cell's lock, create the groups, publish the scene map, take over
        any plan left pending by a previous executor, start heartbeat and bridge."""
        if self._started:
            return
        self._acquire_lock()
        ensure_groups(self.conn)
        self._publish_scene()
        self._claim_all(self.conn.keys.plans, EXECUTOR_GROUP)
        self._recover = True
        self._started = True
        t = threading.Thread(target=self._heartbeat, name=f"{self.name}-heartbeat", daemon=True)
        t.start()
        self._threads.append(t)

    def start_bridge(self, stop_event: threading.Event) -> threading.Thread | None:
        """Listen on ``json_commands`` in a thread until ``stop_event``."""
        if not self.bridge:
            return None
        t = threading.Thread(
            target=self.bridge.serve, args=(stop_event,), name=f"{self.name}-json", daemon=True
        )
        t.start()
        self._threads.append(t)
        return t

    def _lock_value(self) -> str:
        return m.dumps(
            {
                "token": self._token,
                "name": self.name,
                "host": socket.gethostname(),
                "pid": os.getpid(),
                "since": time.time(),
            }
        )

    def _acquire_lock(self) -> None:
        k, c = self.conn.keys, self.conn.client
        deadline = time.monotonic() + self.lock_wait_s
        value = self._lock_value()
        while True:
            if c.set(k.executor_lock, value, nx=True, px=self.lock_ttl_ms):
                return
            with c.pipeline(transaction=True) as pipe:
                try:
                    pipe.watch(k.executor_lock)
                    held = m.loads(pipe.get(k.executor_lock)) or {}
                    dead = held.get("host") == socket.gethostname() and not m.pid_alive(
                        int(held.get("pid", 0))
                    )
                    if dead or not held:
                        pipe.multi()
                        pipe.set(k.executor_lock, value, px=self.lock_ttl_ms)
                        pipe.execute()
                        log.info("%s: took over the lock of dead executor %s", self.name, held)
                        return
                    pipe.unwatch()
                except redis.WatchError:
                    continue
            if time.monotonic() >= deadline:
                raise CellBusyError(
                    f"another executor ({held.get('name')}, pid {held.get('pid')} on "
                    f"{held.get('host')}) owns the cell for prefix {self.conn.prefix!r} at "
                    f"{self.conn.display_url}; stop it, or use another --prefix"
                )
            time.sleep(0.2)

    def _heartbeat(self) -> None:
        k = self.conn.keys
        while not self._heartbeat_stop.wait(self.lock_ttl_ms / 3000):
            try:
                ok = self._refresh(keys=[k.executor_lock], args=[self._token, self.lock_ttl_ms])
                # the key expired (e.g. Redis restarted without it): take it back if free
                if not ok and not self.conn.client.set(
                    k.executor_lock, self._lock_value(), nx=True, px=self.lock_ttl_ms
                ):
                    log.error("%s: another executor took the cell's lock", self.name)
                    self._lock_lost.set()
            except CONNECTION_ERRORS:
                pass
            except redis.RedisError as exc:  # pragma: no cover
                log.warning("%s: heartbeat: %s", self.name, exc)

    def _publish_scene(self) -> None:
        try:
            scene = self.executor.scene_map()
        except Exception:  # pragma: no cover - the executor's problem, keep serving
            log.exception("%s: scene_map() failed", self.name)
            return
        self.conn.client.set(self.conn.keys.scene, m.dumps(scene))

    # -- the loop -------------------------------------------------------------------

    def serve(self, stop_event: threading.Event) -> None:
        self._stop_event = stop_event
        self._retry("start", self.start)
        self.start_bridge(stop_event)
        super().serve(stop_event)

    def run_once(self, block_ms: int | None = None) -> int:
        """Execute at most one plan; returns how many were handled (0 or 1)."""
        if not self._started:
            self.start()
        if self._lock_lost.is_set():
            raise BusError(f"{self.name}: lost the cell's lock to another executor")
        if self._recover:
            ensure_groups(self.conn)
        block = self.block_ms if block_ms is None else block_ms
        entries = self._read(self.conn.keys.plans, EXECUTOR_GROUP, block, claim_from_others=False)
        for entry_id, fields in entries:
            self.handle(entry_id, fields)
        return len(entries)

    def handle(self, entry_id: str, fields: dict[str, str]) -> JSON | None:
        """Execute one plans-stream entry (or report it interrupted); returns the record.

        Nothing in the entry can crash the service: text that cannot be read becomes
        a ``rejected`` record saying why, and an entry whose handling was started
        :data:`MAX_DELIVERIES` times before (the process died each time) goes to the
        dead-letter stream with a ``rejected`` record instead of a fourth try."""
        k, c = self.conn.keys, self.conn.client
        job_id = str(fields.get("id") or m.new_id())
        if c.exists(k.record(job_id)):  # already done: acknowledge, never run twice
            pipe = c.pipeline(transaction=True)
            self._done(pipe, k.plans, EXECUTOR_GROUP, entry_id)
            pipe.execute()
            return None
        attempts = self._attempt(k.plans, entry_id)
        source = str(fields.get("source") or m.Source.INSTRUCTION.value)
        bus = {"id": job_id, "source": source, "executor": self.name}
        if attempts > MAX_DELIVERIES:
            reason = (
                f"the executor stopped {attempts - 1} times while handling this message; "
                f"it was moved to the dead-letter stream {k.dead!r} and not run"
            )
            record = m.bus_record(
                instruction=None,
                result=None,
                plan=None,
                message=f"rejected: {reason}",
                failure_reason=m.DEAD_LETTER,
                status=m.JobStatus.REJECTED.value,
            )
            record["bus"] = bus
            self._finish(entry_id, job_id, record, publish_scene=False, dead=(reason, fields))
            return record
        try:
            data = m.loads(fields.get("data"))
        except ValueError:
            data = None
        if not isinstance(data, dict):  # written by hand? treat it as plan text to validate
            data = {"raw": fields.get("data") or ""}
        instruction = data.get("instruction")
        if not isinstance(instruction, str | None):
            instruction = None
        result, plan = self._plan_of(source, data)
        running = c.get(k.running(job_id))
        if running is not None:
            try:
                info = m.loads(running) or {}
            except ValueError:
                info = {}
            log.warning("%s: plan %s was interrupted (%s)", self.name, job_id, info)
            record = m.bus_record(
                instruction=instruction,
                result=result,
                plan=plan,
                message=(
                    f"interrupted: executor {info.get('executor')} (pid {info.get('pid')}) "
                    "stopped while running this plan; the cell's state is unknown"
                ),
                failure_reason=m.INTERRUPTED,
            )
            record["bus"] = {**bus, "interrupted": info}
            self._finish(entry_id, job_id, record, publish_scene=False)
            return record

        started = {
            "executor": self.name,
            "pid": os.getpid(),
            "host": socket.gethostname(),
            "started_at": time.time(),
        }
        pipe = c.pipeline(transaction=True)
        pipe.set(k.running(job_id), m.dumps(started))
        pipe.set(k.current, job_id)
        pipe.hset(
            k.job(job_id),
            mapping={"status": m.JobStatus.RUNNING.value, "started_at": f"{time.time():.6f}"},
        )
        pipe.xadd(
            k.events,
            {"id": job_id, "type": "plan_started", "data": m.dumps(bus)},
            maxlen=EVENTS_MAXLEN,
            approximate=True,
        )
        pipe.execute()

        hooks = self._hooks(job_id)
        t0 = time.perf_counter()
        try:
            record = self.executor.execute(
                plan, instruction=instruction, planning=result, hooks=hooks.hooks()
            )
        except Exception as exc:
            log.exception("%s: the executor raised on plan %s", self.name, job_id)
            record = m.bus_record(
                instruction=instruction,
                result=result,
                plan=plan,
                message=f"the executor failed: {type(exc).__name__}: {exc}",
                failure_reason=f"error: {type(exc).__name__}: {exc}",
            )
        hooks.flush()
        record = dict(record)
        record["bus"] = {**bus, "seconds": round(time.perf_counter() - t0, 6)}
        self._finish(entry_id, job_id, record, publish_scene=True)
        return record

    def _plan_of(self, source: str, data: JSON) -> tuple[PlanResult, JSON]:
        if "raw" in data or "error" in data:
            if data.get("error"):
                plan, reason = None, str(data["error"])
            else:
                raw = data.get("raw")
                plan, reason = m.parse_plan_text(raw if isinstance(raw, str) else m.dumps(raw))
            if plan is None:
                plan = m.refusal(f"{m.source_label(source)} refused: {reason}")
            result = PlanResult(
                plan=plan,
                planner={"name": "manual" if source == m.Source.PLAN else source, "model": None},
                planning={
                    "attempts": 0,
                    "seconds": 0.0,
                    "prompt_tokens": 0,
                    "completion_tokens": 0,
                },
            )
            return result, plan
        try:
            result = m.result_from_json(data)
            if not isinstance(result.plan, dict):
                raise TypeError("the plan is not a JSON object")
        except Exception as exc:  # a plan result written by hand, malformed
            plan = m.refusal(
                f"{m.source_label(source)} refused: the message is not a plan result "
                f"({type(exc).__name__}: {exc})"
            )
            return self._plan_of(source, {"raw": m.dumps(plan)})
        return result, result.plan

    def _hooks(self, job_id: str) -> _BusHooks:
        return _BusHooks(self, job_id)

    def _finish(
        self,
        entry_id: str,
        job_id: str,
        record: JSON,
        *,
        publish_scene: bool,
        dead: tuple[str, dict[str, str]] | None = None,
    ) -> None:
        k = self.conn.keys
        scene = None
        if publish_scene:
            try:
                scene = self.executor.scene_map()
            except Exception:  # pragma: no cover
                log.exception("%s: scene_map() failed", self.name)
        text = m.dumps(record)
        status = str(record.get("status"))

        def write() -> None:
            c = self.conn.client
            pipe = c.pipeline(transaction=True)
            pipe.set(k.record(job_id), text, ex=JOB_TTL_S)
            pipe.xadd(k.records, {"id": job_id, "status": status, "record": text})
            for move in record.get("moves") or []:
                pipe.xadd(
                    k.moves,
                    {"id": job_id, "move": m.dumps(move)},
                    maxlen=MOVES_MAXLEN,
                    approximate=True,
                )
            if scene is not None:
                pipe.set(k.scene, m.dumps(scene))
            pipe.delete(k.running(job_id), k.stop(job_id))
            pipe.delete(k.current)
            pipe.hset(k.job(job_id), mapping={"status": status, "ended_at": f"{time.time():.6f}"})
            pipe.expire(k.job(job_id), JOB_TTL_S)
            pipe.rpush(k.reply(job_id), status)
            pipe.expire(k.reply(job_id), REPLY_TTL_S)
            pipe.xadd(
                k.events,
                {"id": job_id, "type": "plan_ended", "data": m.dumps({"status": status})},
                maxlen=EVENTS_MAXLEN,
                approximate=True,
            )
            if dead is not None:
                self._dead_letter(pipe, k.plans, entry_id, dead[1], dead[0])
            self._done(pipe, k.plans, EXECUTOR_GROUP, entry_id)
            pipe.publish(k.notify, m.dumps({"type": "record", "id": job_id, "status": status}))
            pipe.execute()

        self._retry(f"store the record of {job_id}", write)
        self._retry("trim old records", lambda: trim_records(self.conn, self.records_keep))
        log.info("%s: %s -> %s", self.name, job_id, status)

    def close(self) -> None:
        self._heartbeat_stop.set()
        if self._started:
            try:
                self._release(keys=[self.conn.keys.executor_lock], args=[self._token])
            except (*CONNECTION_ERRORS, redis.RedisError):
                pass
            self._started = False


class _BusHooks:
    """The executor's hooks for one job: events to ``P events``, the blackboard and the
    tree to ``P blackboard`` / ``P tree``, ``should_stop`` from ``P stop:<id>``.

    Writes are batched so that the bus costs little per tick: events are sent at most
    every :attr:`flush_s` (in one pipeline, in order), the blackboard and tree at most
    every :attr:`flush_s` (the latest tick), and everything left when the plan ends
    (:meth:`flush`, before the record is stored)."""

    flush_s = 0.05

    def __init__(self, service: ExecutorService, job_id: str) -> None:
        self.service = service
        self.job_id = job_id
        self.events: list[JSON] = []
        self.tick: JSON | None = None
        self.last_flush = time.monotonic()
        self.last_poll = 0.0
        self.stop = False
        self.bb: dict[str, str] | None = None

    def hooks(self) -> ExecutionHooks:
        return ExecutionHooks(
            on_event=self.on_event, on_tick=self.on_tick, should_stop=self.should_stop
        )

    def on_event(self, event: JSON) -> None:
        extra = self.service.extra_hooks
        if extra:
            extra.on_event(event)
        self.events.append(event)
        self._maybe_flush()

    def on_tick(self, tick: JSON) -> None:
        extra = self.service.extra_hooks
        if extra:
            extra.on_tick(tick)
        self.tick = tick
        self._maybe_flush()

    def should_stop(self) -> bool:
        service = self.service
        extra = service.extra_hooks
        if extra and extra.should_stop():
            return True
        ev = service._stop_event
        if service.halt_on_shutdown and ev is not None and ev.is_set():
            return True
        if self.stop:
            return True
        now = time.monotonic()
        if now - self.last_poll >= service.stop_poll_s:
            self.last_poll = now
            with contextlib.suppress(CONNECTION_ERRORS):
                self.stop = bool(service.conn.client.exists(service.conn.keys.stop(self.job_id)))
        return self.stop

    def _maybe_flush(self) -> None:
        if time.monotonic() - self.last_flush >= self.flush_s:
            self.flush()

    def flush(self) -> None:
        """Send the buffered events and the latest tick's blackboard and tree."""
        self.last_flush = time.monotonic()
        if not self.events and self.tick is None:
            return
        k = self.service.conn.keys
        events, self.events = self.events, []
        tick, self.tick = self.tick, None
        try:
            pipe = self.service.conn.client.pipeline(transaction=False)
            for event in events:
                pipe.xadd(
                    k.events,
                    {"id": self.job_id, "type": str(event.get("type", "")), "data": m.dumps(event)},
                    maxlen=EVENTS_MAXLEN,
                    approximate=True,
                )
            if tick is not None:
                bb = tick.get("blackboard") or {}
                bb_json = {str(key): m.dumps(v) for key, v in bb.items()}
                if bb_json != self.bb:
                    pipe.delete(k.blackboard)
                    if bb_json:
                        pipe.hset(k.blackboard, mapping=bb_json)
                    self.bb = bb_json
                pipe.set(
                    k.tree,
                    m.dumps(
                        {"id": self.job_id, "tick": tick.get("tick"), "nodes": tick.get("nodes")}
                    ),
                )
            pipe.execute()
        except CONNECTION_ERRORS:
            self.service.dropped_events += len(events)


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
