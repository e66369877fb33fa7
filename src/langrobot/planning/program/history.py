"""The cell's move history as task-program references ("put it back", "undo that").

A planner is given the cell's latest moves, oldest first, each the run record's move
plus the ``job`` (the instruction) that made it (``InstructionPlanner.plan``). This
module turns them into what a task program may refer to before its first step:

- ``last_move``: the cube of the latest move;
- ``last_instruction``: every cube the latest instruction moved, in the order it first
  moved them;

and, for each cube the history knows, its **origin**: where it was before the latest
instruction that moved it (the ``from`` of its first move in that instruction). A
``return`` to ``origin`` of ``last_instruction`` in ``reverse`` order undoes that
instruction.

An entry may also be an **event** (``{"event": ..., "cube", "color", "from", "to"}``):
the cube came to rest in no location (``to`` is ``"unknown"``), or was taken from
none (``from`` is ``"unknown"``). It is read as a move with that end unknown: a
reference to a cube whose latest entry leaves it nowhere known is refused, and a cube
taken from nowhere known has no origin. An entry that cannot be read at all is
skipped with a warning naming it; it never makes every later instruction fail.

The history comes from the simulator's ground truth and the scene map from the
executor's memory; when they disagree about where a referenced cube now is (the cell
was reset, or something moved it since), the reference is refused rather than guessed.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from langrobot.errors import LangrobotError, PlanningError
from langrobot.planning.program import HistoryLabel
from langrobot.world.locations import Color, Location, parse_location
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)

UNKNOWN = "unknown"
"""An event's ``from`` / ``to`` when the cube was in no location."""


@dataclass(frozen=True)
class HistoryMove:
    """One move of the history."""

    cube: str
    color: Color
    source: Location | None
    """None: the cube was in no location (an event's ``from: unknown``)."""
    destination: Location | None
    """None: the cube came to rest in no location (an event's ``to: unknown``)."""
    job: str | None
    """The job (instruction) that made the move; None when the history does not say."""
    event: str | None = None
    """What the entry says happened when it is not a move between locations."""


@dataclass(frozen=True)
class MoveHistory:
    """The history, read: its moves and the labels it binds."""

    moves: tuple[HistoryMove, ...] = ()
    labels: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    """``last_move``, ``last_instruction`` and ``first_move`` -> cube ids (empty when no
    history)."""
    origins: Mapping[str, Location] = field(default_factory=dict)
    """Cube id -> where it was before the latest instruction that moved it."""
    set_aside: frozenset[str] = frozenset()
    """Cubes the latest instruction that moved them moved more than once (set aside and
    put back): returning each cube once to its origin would not restore that layout
    (a stack would come back in another order), so ``origin`` refuses them."""

    @property
    def empty(self) -> bool:
        return not self.moves

    @property
    def instructions(self) -> int:
        """How many instructions (jobs) the history holds moves of."""
        return len({m.job for m in self.moves})

    def colors_of(self, label: HistoryLabel) -> tuple[Color, ...]:
        color = {m.cube: m.color for m in self.moves}
        return tuple(color[c] for c in self.labels.get(label.value, ()))

    def check_against(self, state: WorldState, label: str) -> None:
        """Refuse when a cube of ``label`` is not where the history's last move of it put it."""
        for cube in self.labels.get(label, ()):
            last = [m for m in self.moves if m.cube == cube][-1]
            now = state.location_of(cube)
            if last.destination is None:
                raise PlanningError(
                    f"the move history says {cube} came to rest in no location (it was "
                    "knocked loose or dropped between places), so where it is now is not known "
                    "from the history and it cannot be referred to; name the cube instead"
                )
            if now != last.destination:
                where = "nowhere in the scene map" if now is None else f"at the {now.value}"
                raise PlanningError(
                    f"the move history says {cube} was last moved to the "
                    f"{last.destination.value}, but it is {where} now; the history no longer "
                    "describes this scene, so it cannot be referred to"
                )


def _end(value: Any, event: str | None) -> Location | None:
    """A move's ``from``/``to``; an event's may be ``unknown`` (None)."""
    if event is not None and str(value) == UNKNOWN:
        return None
    return parse_location(str(value))


def _move(entry: Any, i: int) -> HistoryMove:
    if not isinstance(entry, Mapping):
        raise PlanningError(f"move history entry {i + 1} is not a mapping: {str(entry)[:80]}")
    try:
        job, event = entry.get("job"), entry.get("event")
        event = None if event is None else str(event)
        move = HistoryMove(
            cube=str(entry["cube"]),
            color=Color(str(entry["color"])),
            source=_end(entry["from"], event),
            destination=_end(entry["to"], event),
            job=None if job is None else str(job),
            event=event,
        )
    except (KeyError, ValueError, LangrobotError) as exc:
        raise PlanningError(
            f"move history entry {i + 1} is not a move ({{cube, color, from, to}}): {exc}"
        ) from None
    return move


def _readable(history: Sequence[Any]) -> tuple[HistoryMove, ...]:
    """The entries that can be read; each other one is skipped with a warning."""
    moves: list[HistoryMove] = []
    for i, entry in enumerate(history):
        try:
            moves.append(_move(entry, i))
        except PlanningError as exc:
            job = entry.get("job") if isinstance(entry, Mapping) else None
            log.warning("%s; skipped (job %s), the rest of the history is used", exc, job)
    return tuple(moves)


def read_history(history: Sequence[Any] | None) -> MoveHistory:
    """Read the planner's ``history`` argument (oldest first). Entries that cannot be read
    are skipped with a warning naming them; a ``history`` that is no list at all raises
    :class:`PlanningError`."""
    if history is not None and (
        isinstance(history, str | bytes | Mapping) or not isinstance(history, Sequence)
    ):
        raise PlanningError("the move history is a list of moves, oldest first")
    moves = _readable(history or ())
    if not moves:
        return MoveHistory()
    last_job = moves[-1].job
    job_moves: list[HistoryMove] = []
    for m in reversed(moves):  # the trailing run of moves of the latest job
        if m.job != last_job:
            break
        job_moves.insert(0, m)
    instruction: list[str] = []
    for m in job_moves:
        if m.cube not in instruction:
            instruction.append(m.cube)
    origins: dict[str, Location] = {}
    seen_in_job: dict[str, str | None] = {}
    times: dict[str, int] = {}
    for m in moves:  # the first move of each cube within the latest job that moved it
        if seen_in_job.get(m.cube, object()) != m.job:
            if m.source is not None:
                origins[m.cube] = m.source
            else:  # taken from no location: nothing to return it to
                origins.pop(m.cube, None)
            seen_in_job[m.cube] = m.job
            times[m.cube] = 0
        times[m.cube] += 1
    labels = {
        HistoryLabel.LAST_MOVE.value: (moves[-1].cube,),
        HistoryLabel.LAST_INSTRUCTION.value: tuple(instruction),
        HistoryLabel.FIRST_MOVE.value: (job_moves[0].cube,),
    }
    set_aside = frozenset(cube for cube, n in times.items() if n > 1)
    return MoveHistory(moves, labels, origins, set_aside)


__all__ = ["UNKNOWN", "HistoryMove", "MoveHistory", "read_history"]
