"""Client side of the bus: submit work, wait for run records, stop, read the cell's state."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

import redis

from langrobot.bus import messages as m
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.bus.history import session_moves
from langrobot.bus.keys import EXECUTOR_GROUP, PLANNER_GROUP
from langrobot.bus.questions import pending_record, waiting
from langrobot.bus.service import STOP_TTL_S, ensure_groups
from langrobot.errors import BusError
from langrobot.plans.limits import DEFAULT_LIMITS, InputLimitError
from langrobot.runtime import HISTORY_LIMIT, JSON, Pace, PlanResult

T = TypeVar("T")


class BusTimeout(BusError):
    """No run record arrived in time (the job stays queued)."""


def _retrying(conn: Connection, fn: Callable[[], T], attempts: int = 6) -> T:
    """``fn()``, reconnecting (and restarting the embedded server) between attempts.
    ``fn`` must be idempotent: the job id is chosen before the first attempt."""
    delay = 0.05
    for attempt in range(attempts):
        try:
            return fn()
        except CONNECTION_ERRORS:
            if attempt == attempts - 1:
                raise
            time.sleep(delay)
            delay = min(delay * 2, 1.0)
            with contextlib.suppress(*CONNECTION_ERRORS):
                conn.reconnect()
    raise AssertionError("unreachable")  # pragma: no cover


def _enqueue(conn: Connection, stream: str, job_id: str, job: dict, entry: dict) -> None:
    ensure_groups(conn)
    pipe = conn.client.pipeline(transaction=True)
    pipe.hset(conn.keys.job(job_id), mapping=job)
    pipe.xadd(stream, {"id": job_id, **entry})
    pipe.execute()


def submit(
    conn: Connection,
    instruction: str,
    *,
    client: str | None = None,
    planner: str | None = None,
    ask: bool = False,
) -> str:
    """Queue an instruction for the planner; returns its job id (also the plan's and
    the run record's id). Retries across a short Redis outage (should an entry be
    written twice, the same id is still planned and executed once).

    ``planner`` (``rules``, ``llm``, ``auto``) travels with the job: the planner service
    plans it with that planner instead of its own default. With ``ask`` a planner's
    question holds the job (status ``needs_answer``) until someone answers it
    (:func:`langrobot.bus.questions.answer`); without, the refusal is recorded."""
    job_id = m.new_id()
    job = {
        "status": m.JobStatus.QUEUED.value,
        "source": m.Source.INSTRUCTION.value,
        "instruction": instruction,
        "client": client or "",
        "submitted_at": f"{time.time():.6f}",
    }
    entry = {"instruction": instruction, "client": client or ""}
    if planner:
        job["planner"] = planner
        entry["planner"] = planner
    if ask:
        entry["ask"] = "1"
    _retrying(conn, lambda: _enqueue(conn, conn.keys.instructions, job_id, job, entry))
    return job_id


def submit_plan(conn: Connection, plan: JSON | str, *, instruction: str | None = None) -> str:
    """Queue a plan JSON (the durable form of publishing on ``json_commands``); it is
    validated by the executor like any other.

    It joins the same queue as instructions, so jobs execute in submission order
    whatever their kind: the planner forwards it to the executor unplanned. Text
    larger than the plan size limit is refused here (:class:`InputLimitError`)."""
    job_id = m.new_id()
    raw = plan if isinstance(plan, str) else m.dumps(plan)
    size = len(raw.encode("utf-8", "surrogateescape"))
    if size > DEFAULT_LIMITS.max_bytes:
        raise InputLimitError(
            f"the plan is {size:,} bytes; at most {DEFAULT_LIMITS.max_bytes:,} bytes are allowed"
        )
    job = {
        "status": m.JobStatus.QUEUED.value,
        "source": m.Source.PLAN.value,
        "submitted_at": f"{time.time():.6f}",
    }
    entry = {
        "kind": m.Source.PLAN.value,
        "data": m.dumps({"raw": raw, "instruction": instruction}),
    }
    _retrying(conn, lambda: _enqueue(conn, conn.keys.instructions, job_id, job, entry))
    return job_id


def get_record(conn: Connection, job_id: str) -> JSON | None:
    return m.loads(conn.client.get(conn.keys.record(job_id)))


def wait_record(conn: Connection, job_id: str, timeout: float | None = None) -> JSON:
    """Block until the run record of ``job_id`` is stored; survives Redis restarts.

    Raises :class:`BusTimeout` after ``timeout`` seconds (None: wait forever).
    """
    return _wait(conn, job_id, timeout, questions=False)


def wait_outcome(conn: Connection, job_id: str, timeout: float | None = None) -> JSON:
    """:func:`wait_record`, or the job's question when it waits for an answer: then a
    document with ``status`` ``needs_answer`` (:func:`questions.pending_record`)."""
    return _wait(conn, job_id, timeout, questions=True)


def _wait(conn: Connection, job_id: str, timeout: float | None, *, questions: bool) -> JSON:
    deadline = None if timeout is None else time.monotonic() + timeout
    delay = 0.05
    while True:
        try:
            record = get_record(conn, job_id)
            if record is not None:
                conn.client.delete(conn.keys.reply(job_id))
                return record
            held = waiting(conn, job_id) if questions else None
            if held is not None:
                conn.client.delete(conn.keys.reply(job_id))
                return pending_record(held)
            remaining = 5.0 if deadline is None else deadline - time.monotonic()
            if remaining <= 0:
                raise BusTimeout(
                    f"no run record for job {job_id} after {timeout:g} s; it stays queued "
                    f"(is `langrobot executor` running for prefix {conn.prefix!r}?)"
                )
            conn.client.blpop([conn.keys.reply(job_id)], timeout=min(remaining, 5.0))
            delay = 0.05
        except CONNECTION_ERRORS:
            if deadline is not None and time.monotonic() >= deadline:
                raise BusError(f"{conn.where} went away while waiting") from None
            time.sleep(delay)
            delay = min(delay * 2, 2.0)
            with contextlib.suppress(CONNECTION_ERRORS):
                conn.reconnect()


def request_stop(conn: Connection, job_id: str | None = None) -> str | None:
    """Ask the executor to halt the running plan (or ``job_id``) at its next tick.

    Returns the id of the plan asked to stop, or None when nothing is running.
    """
    k, c = conn.keys, conn.client
    target = job_id or c.get(k.current)
    if not target:
        return None
    c.set(k.stop(target), f"{time.time():.6f}", ex=STOP_TTL_S)
    return target


def current(conn: Connection) -> str | None:
    """Id of the plan the executor is running now."""
    return conn.client.get(conn.keys.current)


def scene_map(conn: Connection) -> JSON | None:
    """The executor's latest scene map."""
    return m.loads(conn.client.get(conn.keys.scene))


def blackboard(conn: Connection) -> dict[str, Any]:
    """The running tree's blackboard as of its last tick."""
    return {k: m.loads(v) for k, v in conn.client.hgetall(conn.keys.blackboard).items()}


def pace(conn: Connection) -> Pace:
    """The cell's pace (as fast as possible when none is set)."""
    try:
        return Pace.from_dict(m.loads(conn.client.get(conn.keys.pace)))
    except ValueError:
        return Pace()


def set_pace(conn: Connection, new: Pace) -> Pace:
    """Set the cell's pace: the executor follows it from its next tick (a pause holds the
    run after its current tick; a stop still ends it)."""
    conn.client.set(conn.keys.pace, m.dumps(new.to_dict()))
    return new


def tree(conn: Connection) -> JSON | None:
    """``{"id", "tick", "nodes"}`` of the running tree's last tick."""
    return m.loads(conn.client.get(conn.keys.tree))


def moves(conn: Connection, count: int | None = None) -> list[JSON]:
    """The current cell session's move history, oldest first (``count``: only the last
    ones), each with the ``id`` of the job that made it."""
    return [{**mv, "id": mv.pop("job")} for mv in session_moves(conn, count)]


def records(conn: Connection, count: int | None = None) -> list[JSON]:
    """Run records in the order they were stored."""
    items = conn.client.xrange(conn.keys.records, count=count)
    return [m.loads(f["record"]) for _, f in items]


def events(conn: Connection, job_id: str | None = None) -> list[JSON]:
    """Execution events (of one job), oldest first: ``{"id", "type", ...event}``."""
    out = []
    for entry_id, f in conn.client.xrange(conn.keys.events):
        if job_id is None or f.get("id") == job_id:
            out.append(
                {"entry": entry_id, "id": f.get("id"), "type": f.get("type"), **_obj(f.get("data"))}
            )
    return out


def _obj(text: str | None) -> dict[str, Any]:
    value = m.loads(text)
    return value if isinstance(value, dict) else {"data": value}


def status(conn: Connection) -> JSON:
    """Queue lengths and who is serving (for ``submit`` warnings and dashboards)."""
    k, c = conn.keys, conn.client
    out: JSON = {"executor": m.loads(c.get(k.executor_lock)), "current": c.get(k.current)}
    out["planners"] = [key.rsplit(":", 1)[-1] for key in c.scan_iter(k.planner_alive("*"))]
    for stream, group, name in (
        (k.instructions, PLANNER_GROUP, "instructions"),
        (k.plans, EXECUTOR_GROUP, "plans"),
    ):
        try:
            pending = [g for g in c.xinfo_groups(stream) if g["name"] == group]
            out[f"{name}_pending"] = int(pending[0]["pending"]) if pending else 0
        except redis.ResponseError:
            out[f"{name}_pending"] = 0
    return out


def events_position(conn: Connection) -> str:
    """The id of the newest event: :func:`follow` from here sees only later ones."""
    last = conn.client.xrevrange(conn.keys.events, count=1)
    return last[0][0] if last else "0-0"


def follow(
    conn: Connection, job_id: str, *, after: str = "0-0", timeout: float | None = None
) -> Iterator[JSON]:
    """Yield the execution events of ``job_id`` as they arrive, until its
    ``plan_ended`` event (or ``timeout``; raises :class:`BusTimeout`)."""
    deadline = None if timeout is None else time.monotonic() + timeout
    position = after
    while True:
        remaining = 1.0 if deadline is None else deadline - time.monotonic()
        if remaining <= 0:
            raise BusTimeout(f"job {job_id} did not end within {timeout:g} s")
        try:
            reply = conn.client.xread(
                {conn.keys.events: position}, count=100, block=int(min(remaining, 1.0) * 1000) or 1
            )
        except CONNECTION_ERRORS:
            time.sleep(0.2)
            with contextlib.suppress(*CONNECTION_ERRORS):
                conn.reconnect()
            continue
        for _stream, items in reply or []:
            for entry_id, fields in items:
                position = entry_id
                if fields.get("id") != job_id:
                    continue
                event = {"type": fields.get("type"), **_obj(fields.get("data"))}
                yield event
                if fields.get("type") == "plan_ended":
                    return


def submit_planned(
    conn: Connection, instruction: str, result: PlanResult, *, client: str | None = None
) -> str:
    """Queue an instruction that is already planned (a dashboard's or shell's preview).

    It joins the instructions queue like any job, so jobs run in submission order; the
    planner service forwards it unchanged (the record keeps the planner's name, program
    and verdict), and the executor validates the plan again on the cell as it is when
    the plan's turn comes."""
    job_id = m.new_id()
    payload = m.dumps({"instruction": instruction, **m.result_to_json(result)})
    job = {
        "status": m.JobStatus.QUEUED.value,
        "source": m.Source.INSTRUCTION.value,
        "instruction": instruction,
        "client": client or "",
        "submitted_at": f"{time.time():.6f}",
    }
    entry = {"kind": m.PLANNED, "instruction": instruction, "client": client or "", "data": payload}
    _retrying(conn, lambda: _enqueue(conn, conn.keys.instructions, job_id, job, entry))
    return job_id


def history(conn: Connection, count: int = HISTORY_LIMIT) -> list[JSON]:
    """The current cell session's latest moves as planners get them (oldest first, each
    with its ``job``)."""
    return session_moves(conn, count)


def job(conn: Connection, job_id: str) -> JSON:
    """The ``P job:<id>`` hash (empty when the job is unknown)."""
    return dict(conn.client.hgetall(conn.keys.job(job_id)))
