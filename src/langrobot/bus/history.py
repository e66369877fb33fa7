"""The cell's move history in Redis: one history per cell session.

A **cell session** is one life of one simulated cell. It begins when an executor
service builds its cell (``langrobot run``, ``langrobot executor``, the shell's or
the dashboard's own cell) and again at each reset; its id (a job-style id,
:func:`langrobot.bus.messages.new_id`) is in ``P cell_session`` and in every run
record the cell writes (``cell_session``). The session's moves are the stream
``P moves:<session>``, one entry per move (``{id: job, move: JSON}``). Starting a
session deletes the moves of the one before: that cell no longer exists, so its
moves describe nothing a planner could refer to (docs/redis.md "Move history").

Every entry written is one the history can read back. A move between two
locations is written as the run record has it, ``{cube, color, from, to}``. A
cube that ended off every location (knocked loose, dropped between places), or
was taken from no location, is written as an **event** saying so, with the
ground-truth location where there is one and ``"unknown"`` where there is none:
``{event: "left_locations", cube, color, from: "red plane", to: "unknown"}``.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from enum import StrEnum
from typing import Any

from langrobot.bus import messages as m
from langrobot.bus.connection import Connection
from langrobot.errors import LangrobotError
from langrobot.runtime import HISTORY_LIMIT, JSON
from langrobot.world.locations import parse_location

log = logging.getLogger(__name__)

UNKNOWN = "unknown"
"""An event's ``from`` or ``to`` when the cube was in no location."""
MOVES_MAXLEN = 10_000
"""A session's moves stream is trimmed (approximately) to this many moves."""


class HistoryEvent(StrEnum):
    """What an entry that is not a move between two locations says happened."""

    LEFT_LOCATIONS = "left_locations"
    """The cube came to rest in no location (``to`` is ``unknown``)."""
    RETURNED = "returned"
    """A cube that was in no location was placed in one (``from`` is ``unknown``)."""


def _location_or_unknown(name: Any) -> str:
    try:
        return parse_location(str(name)).value
    except LangrobotError:
        return UNKNOWN


def history_entry(move: Mapping[str, Any]) -> JSON:
    """The history's form of one run-record move: the move itself when both ends are
    locations, else an event (``left_locations`` / ``returned``) with ``unknown`` for
    the end that is no location."""
    src, dst = _location_or_unknown(move.get("from")), _location_or_unknown(move.get("to"))
    entry: JSON = {"cube": str(move.get("cube")), "color": str(move.get("color"))}
    entry.update({"from": src, "to": dst})
    if dst == UNKNOWN:
        entry["event"] = HistoryEvent.LEFT_LOCATIONS.value
    elif src == UNKNOWN:
        entry["event"] = HistoryEvent.RETURNED.value
    return entry


def cell_session(conn: Connection) -> str | None:
    """The id of the prefix's current cell session; None before any cell started."""
    return conn.client.get(conn.keys.cell_session)


def start_cell_session(conn: Connection) -> str:
    """Begin a new cell session (a new cell, or a reset): a new id in ``P cell_session``
    and an empty history; the previous session's moves are deleted (so are those of the
    single ``P moves`` stream older versions kept for every cell)."""
    k, c = conn.keys, conn.client
    session = m.new_id()
    previous = c.get(k.cell_session)
    pipe = c.pipeline(transaction=True)
    pipe.set(k.cell_session, session)
    if previous:
        pipe.delete(k.moves(previous))
    pipe.delete(k.moves_before_sessions)
    pipe.execute()
    log.info("cell session %s begins (after %s)", session, previous or "none")
    return session


def add_moves(pipe: Any, conn: Connection, session: str, job_id: str, moves: Sequence[Any]) -> None:
    """Queue on ``pipe`` the history entries of one run's ``moves``."""
    for move in moves:
        if not isinstance(move, Mapping):
            continue
        pipe.xadd(
            conn.keys.moves(session),
            {"id": job_id, "move": m.dumps(history_entry(move))},
            maxlen=MOVES_MAXLEN,
            approximate=True,
        )


def session_moves(
    conn: Connection, count: int | None = None, *, session: str | None = None
) -> list[JSON]:
    """The moves of a cell session (default: the current one), oldest first, each with
    its ``job``; ``count``: only the latest ones. An entry that cannot be read is
    skipped with a warning naming it."""
    session = session or cell_session(conn)
    if not session:
        return []
    key, c = conn.keys.moves(session), conn.client
    items = c.xrange(key) if count is None else list(reversed(c.xrevrange(key, count=count)))
    out: list[JSON] = []
    for entry_id, fields in items:
        try:
            move = m.loads(fields.get("move"))
            if not isinstance(move, dict):
                raise ValueError("not a JSON object")
        except ValueError as exc:
            log.warning("skipping move history entry %s of %s: %s", entry_id, key, exc)
            continue
        out.append({**move, "job": fields.get("id")})
    return out


def planner_history(conn: Connection) -> list[JSON]:
    """What a planner gets as ``history``: the current session's latest moves."""
    return session_moves(conn, HISTORY_LIMIT)


__all__ = [
    "UNKNOWN",
    "HistoryEvent",
    "add_moves",
    "cell_session",
    "history_entry",
    "planner_history",
    "session_moves",
    "start_cell_session",
]
