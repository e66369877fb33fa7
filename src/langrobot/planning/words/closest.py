"""Did you mean? The understood instructions lexically closest to one that was not understood.

The pool is two lists of instructions the offline planner plans: the grammar's own
canonical wordings (``english/wordings.yaml``) and ``understood.yaml`` beside this file
(the shipped suites' instructions that the planner plans correctly, written by
``scripts/understood_wordings.py``; no sentence of the held-out set C is among them).

Both the instruction and each pooled wording are read as a *template*: their places
("the red plate", "the left zone", "the storage area"), colours and counts become slots.
The templates and the words are compared with rapidfuzz (:func:`likeness`); the closest come
back with the instruction's own places, colours and counts written into their slots, in
the order the instruction says them: "put the green cube on the blue plate" is closest to
"Move the red cube to the red plane", offered as "Move the green cube to the blue plane".

Nothing here plans: the caller plans and validates every wording before offering it
(``planning.asking.ask_did_you_mean``).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import NamedTuple

import yaml

from langrobot.planning.words.lexicon import normalize
from langrobot.planning.words.likeness import likeness, meaning, readable, substituted, template
from langrobot.planning.words.mending import Fragments, around_stuck, fragments_of, shortened
from langrobot.planning.words.suggest import WORDINGS_FILE

UNDERSTOOD_FILE = Path(__file__).with_name("understood.yaml")
"""Instructions of the shipped suites the planner plans correctly (not set C)."""

MIN_SCORE = 60.0
"""A wording less alike than this (0-100) is never suggested."""


def _read(path: Path, key: str) -> list[str]:
    with path.open(encoding="utf-8") as fh:
        data = yaml.safe_load(fh) or {}
    return [" ".join(str(w).split()) for w in data.get(key) or []]


@cache
def pool() -> tuple[tuple[str, str], ...]:
    """(wording, its template) for every pooled wording, each wording once."""
    seen: set[str] = set()
    out: list[tuple[str, str]] = []
    for wording in _read(WORDINGS_FILE, "wordings") + _read(UNDERSTOOD_FILE, "understood"):
        key = normalize(wording)
        if key not in seen:
            seen.add(key)
            out.append((wording, template(wording)))
    return tuple(out)


@cache
def fragments() -> Fragments:
    """The parts of the pooled wordings (``mending.fragments_of``)."""
    return fragments_of(wording for wording, _ in pool())


def _ranked(
    instruction: str, texts: list[str], shapes: list[str] | None = None
) -> list[tuple[float, str]]:
    """(likeness, text) for each text alike to ``instruction`` at least
    :data:`MIN_SCORE`, the most alike first (stable); ``shapes``: the texts' templates,
    when known."""
    mine, said = template(instruction), meaning(instruction)
    shapes = shapes if shapes is not None else [template(t) for t in texts]
    scored = [
        (likeness(instruction, mine, t, shape, said), t)
        for t, shape in zip(texts, shapes, strict=True)
    ]
    return sorted((c for c in scored if c[0] >= MIN_SCORE), key=lambda c: -c[0])


class Candidate(NamedTuple):
    """A wording to try for an instruction, and how alike the two are (0-100)."""

    alike: float
    wording: str


def closest(instruction: str, limit: int, stuck_at: int | None = None) -> list[Candidate]:
    """Up to ``limit`` wordings for ``instruction``, most alike first.

    Three kinds of candidate, each ranked by ``likeness.likeness``:

    - a pooled wording, with the instruction's places, colours and counts written into
      its slots (``likeness.substituted``);
    - the instruction with one of its parts left out (``mending.shortened``);
    - when the planner said where it stopped understanding (``stuck_at``, the index of
      the word), the instruction mended there (``mending.around_stuck``).

    They are taken in turn, one of each kind (the kind with the most alike candidate
    first), so that no kind crowds out the others; those taken come back most alike
    first. A mended wording with a word outside the vocabulary is left out, and so is
    any wording alike less than :data:`MIN_SCORE`."""
    # each compared by its own template (with the values in, it is nearly always the same)
    filled = [substituted(w, instruction) for w, _ in pool()]
    whole = _ranked(instruction, filled, [shape for _, shape in pool()])
    shorter = _ranked(instruction, [t for t in shortened(instruction) if readable(t)])
    mends = around_stuck(instruction, stuck_at, fragments()) if stuck_at is not None else []
    mended = _ranked(instruction, [t for t in mends if readable(t)])
    queues = sorted((q for q in (whole, shorter, mended) if q), key=lambda q: -q[0][0])
    taken: list[Candidate] = []
    seen = {normalize(instruction)}
    turn = 0
    while len(taken) < limit and any(queues):
        queue = next(q for q in queues[turn % len(queues) :] + queues if q)
        turn += 1
        alike, wording = queue.pop(0)
        if normalize(wording) not in seen:
            seen.add(normalize(wording))
            taken.append(Candidate(alike, wording))
    return sorted(taken, key=lambda c: -c.alike)


def repairs(instruction: str, wording: str, stuck_at: int, limit: int) -> list[Candidate]:
    """Up to ``limit`` wordings made from ``wording`` (a candidate for ``instruction``
    that the planner stopped understanding at the word ``stuck_at``) by
    ``mending.around_stuck``, the most like ``instruction`` first: a second try at the
    words still not understood."""
    mends = [
        t
        for t in around_stuck(wording, stuck_at, fragments())
        if readable(t) and normalize(t) != normalize(wording)
    ]
    return [Candidate(*c) for c in _ranked(instruction, mends)[:limit]]
