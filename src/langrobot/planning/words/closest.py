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

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import yaml
from rapidfuzz import fuzz

from langrobot.planning.words.lexicon import normalize
from langrobot.planning.words.suggest import WORDINGS_FILE

UNDERSTOOD_FILE = Path(__file__).with_name("understood.yaml")
"""Instructions of the shipped suites the planner plans correctly (not set C)."""

SLOTS: tuple[tuple[str, re.Pattern[str]], ...] = (
    (
        "plate",
        re.compile(
            r"\b(?:(?:red|green|blue)[ -](?:plane|plate)|storage(?:[ -](?:area|plane|plate|zone))?)s?\b",
            re.IGNORECASE,
        ),
    ),
    (
        "zone",
        re.compile(
            r"\b(?:left|right|top|bottom)[ -]zones?\b|\b(?:center|centre|middle)(?:[ -]zones?)?\b"
            r"|(?<=\bthe )(?:left|right)\b",
            re.IGNORECASE,
        ),
    ),
    ("color", re.compile(r"\b(?:red|green|blue)s?\b", re.IGNORECASE)),
    ("count", re.compile(r"\b(?:one|two|three|four|five|six|[1-6])\b", re.IGNORECASE)),
)
"""The slot kinds, matched in this order (a place's colour is part of the place)."""

FILLER = frozenset(
    {"please", "could", "would", "can", "you", "will", "kindly", "i", "want", "like"}
    | {"to", "the", "a", "an", "now", "just"}
)
"""Words that say nothing about the task; dropped before comparing."""

MIN_SCORE = 60.0
"""A wording less alike than this (0-100) is never suggested."""


@dataclass(frozen=True)
class Slot:
    kind: str
    start: int
    end: int
    text: str


def slots(text: str) -> list[Slot]:
    """The places, colours and counts of ``text``, left to right."""
    found: list[Slot] = []
    taken: list[tuple[int, int]] = []
    for kind, pattern in SLOTS:
        for m in pattern.finditer(text):
            if any(m.start() < e and s < m.end() for s, e in taken):
                continue
            taken.append((m.start(), m.end()))
            found.append(Slot(kind, m.start(), m.end(), m.group(0)))
    return sorted(found, key=lambda s: s.start)


def template(text: str) -> str:
    """``text`` with its slots as ``<kind>`` markers, normalised, fillers dropped: what
    the similarity compares."""
    out, last = [], 0
    for s in slots(text):
        out += [text[last : s.start], f" {s.kind.upper()}SLOT "]
        last = s.end
    out.append(text[last:])
    words = normalize("".join(out)).split()
    return " ".join(w for w in words if w not in FILLER and re.fullmatch(r"[a-z0-9']+", w))


def _core(slot: Slot) -> str:
    """What a slot's value is, without the form its own words give it: a colour or a
    zone is its first word ("greens" -> "green", "left zone" -> "left"); a place and a
    count are all their words. The rest of the slot's words stay when a value replaces it
    ("greens" with "red" -> "reds")."""
    text = slot.text.lower()
    if slot.kind == "color":
        return text[:-1] if text.endswith("s") else text
    if slot.kind == "zone":
        return re.split(r"[ -]", text)[0]
    return text


def substituted(wording: str, instruction: str) -> str:
    """``wording`` with the instruction's places, colours and counts in its slots: the
    k-th slot of a kind takes the instruction's k-th value of that kind (a slot beyond the
    instruction's values keeps its own)."""
    given: dict[str, list[str]] = {}
    for s in slots(instruction):
        given.setdefault(s.kind, []).append(_core(s))
    used: dict[str, int] = {}
    out, last = [], 0
    for s in slots(wording):
        k = used.get(s.kind, 0)
        used[s.kind] = k + 1
        values = given.get(s.kind, [])
        value = values[k] + s.text[len(_core(s)) :] if k < len(values) else s.text
        out += [wording[last : s.start], value]
        last = s.end
    out.append(wording[last:])
    return "".join(out)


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


def score(a: str, b: str) -> float:
    """How alike two templates are (0-100): the mean of rapidfuzz's token-sort and
    token-set ratios (word order matters some, shared words most)."""
    return (fuzz.token_sort_ratio(a, b) + fuzz.token_set_ratio(a, b)) / 2


def _words(text: str) -> str:
    """``text`` normalised, fillers and punctuation dropped (slot values kept)."""
    return " ".join(
        w for w in normalize(text).split() if w not in FILLER and re.fullmatch(r"[a-z0-9']+", w)
    )


CLAUSE_BREAK = re.compile(r"\s*(?:[,;:.]|\b(?:and|but|then)\b)\s*", re.IGNORECASE)
"""Where an instruction can be cut into parts (punctuation and the joining words)."""


def shortened(instruction: str) -> list[str]:
    """``instruction`` with one of its parts left out (the part the planner could not
    account for may be the one left out), longest first."""
    cuts = [0] + [m.end() for m in CLAUSE_BREAK.finditer(instruction)] + [len(instruction)]
    parts = [instruction[a:b] for a, b in zip(cuts, cuts[1:], strict=False)]
    out = []
    for k in range(len(parts)):
        if not parts[k].strip():
            continue
        rest = "".join(parts[:k] + parts[k + 1 :]).strip()
        rest = re.sub(r"^(?:and|but|then)\b\s*|\s*\b(?:and|but|then)[\s,;:]*$", "", rest)
        rest = rest.strip(" ,;:")
        if len(rest.split()) >= 3 and rest not in out:
            out.append(rest)
    return sorted(out, key=len, reverse=True)


def likeness(instruction: str, shape: str, wording: str, wording_shape: str) -> float:
    """How alike a candidate wording is to the instruction (0-100): the mean of
    :func:`score` on their templates and on their words (with the slot values in)."""
    return (score(shape, wording_shape) + score(_words(instruction), _words(wording))) / 2


def closest(instruction: str, limit: int) -> list[str]:
    """Up to ``limit`` wordings for ``instruction``, most alike first.

    A pooled wording is ranked by how alike its template is to the instruction's and how
    alike it is, with the instruction's slot values written in, to the instruction itself
    (the mean); it is offered with those values written in. The instruction with one of
    its parts left out (:func:`shortened`) is ranked the same way. Wordings alike less
    than :data:`MIN_SCORE` are left out."""
    mine = template(instruction)
    scored: list[tuple[float, int, str]] = []
    for i, (wording, shape) in enumerate(pool()):
        filled = substituted(wording, instruction)
        scored.append((likeness(instruction, mine, filled, shape), i, filled))
    for j, short in enumerate(shortened(instruction)):
        s = likeness(instruction, mine, short, template(short))
        scored.append((s, len(scored) + j, short))
    scored.sort(key=lambda t: (-t[0], t[1]))
    out: list[str] = []
    seen = {normalize(instruction)}
    for s, _, wording in scored:
        if s < MIN_SCORE or len(out) >= limit:
            break
        if normalize(wording) not in seen:
            seen.add(normalize(wording))
            out.append(wording)
    return out
