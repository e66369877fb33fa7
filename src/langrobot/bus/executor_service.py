"""The executor service: owns one cell and runs its plans, one at a time, exactly once."""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import threading
import time

import redis

from langrobot.bus import messages as m
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.history import add_moves, start_cell_session
from langrobot.bus.json_bridge import JsonCommandsBridge
from langrobot.bus.keys import EXECUTOR_GROUP, JSON_COMMANDS
from langrobot.bus.service import (
    EVENTS_MAXLEN,
    JOB_TTL_S,
    MAX_DELIVERIES,
    RECORDS_KEEP,
    REPLY_TTL_S,
    Service,
    ensure_groups,
    trim_records,
)
from langrobot.errors import BusError
from langrobot.runtime import JSON, ExecutionHooks, Pace, PlanExecutor, PlanResult

log = logging.getLogger(__name__)


class CellBusyError(BusError):
    """Another executor owns the cell of this prefix (one executor per cell)."""


class ExecutorService(Service):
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
        stop_poll_s: float = 0.05,
        lock_wait_s: float | None = None,
        halt_on_shutdown: bool = True,
        hooks: ExecutionHooks | None = None,
        records_keep: int = RECORDS_KEEP,
        pace: Pace | None = None,
    ) -> None:
        super().__init__(conn, name, block_ms)
        self.pace = pace or Pace()
        """The pace this executor starts the cell at (``P pace``; a dashboard changes it)."""
        self.executor = executor
        self.records_keep = records_keep
        self.json_channel = json_channel
        self.stop_poll_s = stop_poll_s
        self.lock_wait_s = (self.lock_ttl_ms / 1000 + 1) if lock_wait_s is None else lock_wait_s
        self.halt_on_shutdown = halt_on_shutdown
        self.extra_hooks = hooks
        self.bridge = JsonCommandsBridge(conn, json_channel) if json_channel else None
        self._started = False
        self.cell_session: str | None = None
        """This cell's session (``langrobot.bus.history``): set by :meth:`start`."""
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
        self.new_cell_session()
        self._publish_scene()
        self.conn.client.set(self.conn.keys.pace, m.dumps(self.pace.to_dict()))
        self._claim_all(self.conn.keys.plans, EXECUTOR_GROUP)
        self._recover = True
        self._started = True
        t = threading.Thread(target=self._heartbeat, name=f"{self.name}-heartbeat", daemon=True)
        t.start()
        self._threads.append(t)

    def new_cell_session(self) -> str:
        """A new cell session with an empty history (at start, and after a reset of the
        cell); planners then see only this cell's moves."""
        self.cell_session = start_cell_session(self.conn)
        return self.cell_session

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
        self.stop_when(stop_event)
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
            planner = "manual" if source == m.Source.PLAN else source
            return PlanResult.of(plan, planner=planner, attempts=0), plan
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
        record["cell_session"] = self.cell_session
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
            add_moves(pipe, self.conn, self.cell_session, job_id, record.get("moves") or [])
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
        self.pace_now = Pace()
        """The cell's pace as last read (``P pace``, with the stop poll)."""

    def hooks(self) -> ExecutionHooks:
        return ExecutionHooks(
            on_event=self.on_event,
            on_tick=self.on_tick,
            should_stop=self.should_stop,
            wants_snapshot=self.wants_snapshot,
            pace=self.pace,
        )

    def pace(self) -> Pace:
        return self.pace_now

    def _read_pace(self, text: str | None) -> None:
        try:
            self.pace_now = Pace.from_dict(m.loads(text))
        except ValueError:
            self.pace_now = Pace()

    def wants_snapshot(self) -> bool:
        """Whether the next tick's snapshot will be sent: only a tick that comes when a
        flush is due is published (or one the extra hooks want)."""
        extra = self.service.extra_hooks
        if extra and extra.wants_snapshot():
            return True
        return time.monotonic() - self.last_flush >= self.flush_s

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
        if "nodes" in tick:  # a tick without its snapshot leaves the last one in place
            self.tick = tick
        self._maybe_flush()

    def should_stop(self) -> bool:
        service = self.service
        extra = service.extra_hooks
        if extra and extra.should_stop():
            return True
        if service.halt_on_shutdown and service.stopping:
            return True
        if self.stop:
            return True
        now = time.monotonic()
        if (self.events or self.tick is not None) and now - self.last_flush >= self.flush_s:
            self.flush()  # a paused or paced run still shows its latest events and tree
        elif now - self.last_poll >= service.stop_poll_s:
            self.last_poll = now
            k = service.conn.keys
            with contextlib.suppress(CONNECTION_ERRORS):
                pipe = service.conn.client.pipeline(transaction=False)
                pipe.exists(k.stop(self.job_id))
                pipe.get(k.pace)
                stop, pace = pipe.execute()
                self.stop = bool(stop)
                self._read_pace(pace)
        return self.stop

    def _maybe_flush(self) -> None:
        if time.monotonic() - self.last_flush >= self.flush_s:
            self.flush()

    def flush(self) -> None:
        """Send the buffered events and the latest tick's blackboard and tree; the same
        pipeline looks at ``P stop:<id>`` (so :meth:`should_stop` need not ask apart)."""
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
            pipe.exists(k.stop(self.job_id))
            pipe.get(k.pace)
            polled = time.monotonic()
            replies = pipe.execute()
            self.last_poll = polled
            self.stop = self.stop or bool(replies[-2])
            self._read_pace(replies[-1])
        except CONNECTION_ERRORS:
            self.service.dropped_events += len(events)
