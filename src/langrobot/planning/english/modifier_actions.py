"""The actions of ``planning/english/modifiers.grammar``: modifiers written before the
clause they constrain, and the destination "on the green cube on the blue plate".

A fronted modifier is read as the same words written after the clause: its value is the
clause part those words make there (a part of a sort or an order of a move's cubes), and
:func:`attach_fronted` puts that part after the one clause it opens. A modifier that has
no such clause to attach to makes the clause not fit (the instruction is refused): it is
never dropped, and it never moves a cube of its own.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from langrobot.planning.english.cube_actions import exception_place
from langrobot.planning.english.frames import (
    Clause,
    Composite,
    CompositeClause,
    Cubes,
    MoveClause,
    NoteClause,
    NoteKind,
    Place,
    PlaceKind,
    SameClause,
    SortClause,
)
from langrobot.planning.english.phrases import GrammarError, PhraseParser
from langrobot.planning.peg.engine import Match, by_name
from langrobot.world.locations import Color, Plate

__all__ = ["ACTIONS", "PHRASES", "FrontedParts", "attach_fronted"]

SENTENCE_OPENERS = frozenset(
    {".", ";", ":", "then", "next", "finally", "lastly", "afterwards", "afterward", "that", "now"}
)
"""The words after which a fronted modifier may stand (besides the instruction's start):
a sentence's end, a colon, and the order words that open a clause ("then, starting with
...", "after that, ...")."""


@dataclass(frozen=True)
class FrontedParts:
    """Clause parts written before the clause they constrain, to be read after it."""

    parts: tuple[Clause, ...]
    text: str
    """The words, for a refusal."""


def opens_sentence(p: PhraseParser) -> bool | None:
    """(A phrase) a sentence opens here: nothing before it, the end of a sentence, a
    colon, or an order word and its comma ("then, ...")."""
    i = p.i - 1
    if i >= 0 and p.t[i].text == ",":
        i -= 1
        if i < 0 or p.t[i].text not in SENTENCE_OPENERS - {".", ";", ":"}:
            return None
    return True if i < 0 or p.t[i].text in SENTENCE_OPENERS else None


def fronted_start(m: Match, cubes: Cubes) -> FrontedParts | None:
    """ "starting / beginning with X," before the clause: the part that comes first, as
    ", starting with X" after it (``SortClause.starting``)."""
    if cubes.ref is not None:
        return None
    part = SortClause(cubes, first=True, starting=True)
    return FrontedParts((part,), m.text)


def fronted_start_colors(m: Match, colors: tuple[Color, ...]) -> FrontedParts | None:
    """ "starting with blue," before the clause: the cubes of these colours first."""
    return fronted_start(m, Cubes(" and ".join(c.value for c in colors), colors=colors))


def fronted_part(m: Match, named: tuple[Cubes, bool], word: str) -> FrontedParts | None:
    """ "the blue ones first," / "greens last:" before the clause: the verbless part
    ", the blue ones first" after it."""
    cubes, _ = named
    if not (cubes.colors or cubes.exclude or cubes.source):
        return None
    part_cubes = cubes.with_(count=None, anaphoric=False, exact=False)
    if word == "last":
        part = SortClause(part_cubes, last=True, elliptic=True)
    else:
        part = SortClause(part_cubes, first=True, elliptic=True)
    return FrontedParts((part,), m.text)


def fronted_only(m: Match) -> FrontedParts:
    """ "only move the red cubes ...": the clause, and nothing after it (as "..., and nothing
    else")."""
    return FrontedParts((NoteClause(NoteKind.STOP, text=m.text),), m.text)


def attach_fronted(leads: list[Any], core: list[Clause]) -> list[Clause] | None:
    """The parts of the fronted modifiers among ``leads``, to follow ``core``; None when
    there are some and ``core`` is not one move or sort they can constrain."""
    fronted = [lead for lead in leads if isinstance(lead, FrontedParts)]
    if not fronted:
        return []
    if len(core) != 1 or not _constrainable(core[0]):
        return None
    return [part for lead in fronted for part in lead.parts]


def _constrainable(clause: Clause) -> bool:
    if isinstance(clause, MoveClause):
        return not (clause.pick_only or clause.put_only)
    return isinstance(clause, SortClause) and not (clause.elliptic or clause.starting)


def landing_on(m: Match, color: Color, where: Place) -> tuple[Place, Color] | None:
    """ "on the green cube on the blue plate": onto that plate, landing on a green cube
    (checked against the scene where nothing has moved yet); a plate only."""
    if where.kind != PlaceKind.PLATE or where.plate is None:
        return None
    return where, color


def together_on(m: Match, dest: tuple[Place, Color | None]) -> tuple[str, int, Any] | None:
    """ "together on the storage area": the destination, when it is one plate or zone (all
    the cubes go there anyway); "together on a plate" names no one place and is not read."""
    where, _ = dest
    if not (where.kind == PlaceKind.PLATE and where.plate is not None) and not (
        where.kind == PlaceKind.ZONE and where.zone is not None
    ):
        return None
    return ("dest", m.start, dest)


def move_built_stack(m: Match, target: Plate, kind: Composite) -> CompositeClause:
    """ "move that stack to the red plate": the stack the latest instruction built, whole
    (the builder finds it in the move history)."""
    return CompositeClause(kind, (target,), built_before=True)


def cannot_turn(m: Match, cubes: Cubes) -> None:
    """ "turn the blue cube upside down": refused, saying what the cell can reverse."""
    raise GrammarError(
        f"turning {cubes.text!r} over is not something this cell can do: it only picks cubes "
        "up and places them; it can reverse a stack ('turn the storage stack upside down')",
        m.parser.t[m.start],
    )


def kept_on_table(m: Match, cubes: Cubes) -> NoteClause | None:
    """ "leave the blue cubes on the table": cubes named by colour stay where they are, on
    the table (the builder checks that they are there)."""
    where = cubes.source
    if where is None or where.kind != PlaceKind.SURFACE or cubes.ref is not None:
        return None
    if not (cubes.colors or cubes.exclude):
        return None
    return NoteClause(NoteKind.KEEP, cubes=cubes.with_(source=None), text=m.text, on_table=True)


def relative_not_at(m: Match, where: Place) -> tuple[tuple[Color, ...], Place] | None:
    """ "that is not on a plate": the cubes on the table; "that are not in the center", "that
    is not on the storage area": every cube but those of that zone or plate."""
    if where.kind == PlaceKind.STACKS and set(where.plates) == set(Plate):
        return (), Place(PlaceKind.SURFACE)
    return exception_place(m, where)


def do_same(m: Match, cubes: Cubes) -> SameClause:
    """ "do the same for the blue cubes": the clause before, again, for these cubes."""
    return SameClause(cubes)


def next_one_down(m: Match) -> Cubes:
    """ "the next one down": the one cube that was under the cube just moved."""
    return Cubes(m.text, count=1, source=Place(PlaceKind.UNDER), definite=True)


ACTIONS = by_name(
    fronted_start,
    fronted_start_colors,
    fronted_part,
    fronted_only,
    landing_on,
    kept_on_table,
    move_built_stack,
    cannot_turn,
    together_on,
    relative_not_at,
    do_same,
    next_one_down,
)
"""The actions by the name the grammar uses."""

PHRASES = by_name(opens_sentence)
"""Tests of the words before, called as ``$name``."""
