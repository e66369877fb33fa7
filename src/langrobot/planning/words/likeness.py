"""How alike two wordings are, for "did you mean?" (``words.closest``).

A wording is read as a *template*: its places ("the red plate", "the left zone", "the
storage area"), colours and counts become slots (:func:`template`), and another
wording's values can be written into them (:func:`substituted`). Two wordings are
compared three ways (:func:`likeness`): their templates and their words (rapidfuzz's
token-sort and token-set ratios) and the task words they share (:func:`meaning`: the
colours, places, counts, objects, actions and words of order and exception the lexicon
reads in them, by meaning, so "blocks" and "cubes" are one word).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from rapidfuzz import fuzz

from langrobot.planning.words.lexicon import Kind, as_synonym, normalize, tokenize
from langrobot.planning.words.typos import correct_tokens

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


@dataclass(frozen=True)
class Slot:
    kind: str
    start: int
    end: int
    text: str


@lru_cache(maxsize=8192)
def slots(text: str) -> tuple[Slot, ...]:
    """The places, colours and counts of ``text``, left to right."""
    found: list[Slot] = []
    taken: list[tuple[int, int]] = []
    for kind, pattern in SLOTS:
        for m in pattern.finditer(text):
            if any(m.start() < e and s < m.end() for s, e in taken):
                continue
            taken.append((m.start(), m.end()))
            found.append(Slot(kind, m.start(), m.end(), m.group(0)))
    return tuple(sorted(found, key=lambda s: s.start))


@lru_cache(maxsize=8192)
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


def score(a: str, b: str) -> float:
    """How alike two templates are (0-100): the mean of rapidfuzz's token-sort and
    token-set ratios (word order matters some, shared words most)."""
    return (fuzz.token_sort_ratio(a, b) + fuzz.token_set_ratio(a, b)) / 2


LEMMA_KINDS = frozenset({Kind.VERB, Kind.NOUN, Kind.COLOR})
"""Kinds of word compared as their lemma ("sorted" -> "sort", "blocks" -> "cube")."""

STRUCTURE = frozenset(
    {"a", "an", "the", "to", "of", "on", "onto", "in", "into", "from", "at", "by", "with"}
    | {"and", "then", "it", "its", "them", "their", "they", "that", "this", "these", "those"}
    | {"i", "me", "us", "let", "want", "like", "need", "so", "up", "out", "there", "here"}
)
"""Lexicon words that join a sentence's parts but say nothing of the task."""

MEANING_KINDS = frozenset(
    {Kind.COLOR, Kind.COLOR_CATEGORY, Kind.ZONE, Kind.NUMBER, Kind.ORDINAL, Kind.NOUN}
    | {Kind.VERB, Kind.WORD}
)
"""The kinds of token that carry the task: colours, places, counts, objects, actions and
the words of order and exception ("first", "except", "top")."""


@lru_cache(maxsize=8192)
def _read(text: str) -> tuple[str, frozenset[str]]:
    """:func:`words` and :func:`meaning` of ``text``, from one reading of its tokens."""
    said: list[str] = []
    task: set[str] = set()
    seen: dict[str, int] = {}
    for tok in map(as_synonym, tokenize(text)):
        if tok.text not in FILLER and re.fullmatch(r"[a-z0-9']+", tok.text):
            said.append(str(tok.value) if tok.kind in LEMMA_KINDS else tok.text)
        if tok.kind in MEANING_KINDS and tok.text not in STRUCTURE:
            word = f"{tok.kind.value}:{tok.value}"
            seen[word] = seen.get(word, 0) + 1
            task.add(f"{word}#{seen[word]}")
    return " ".join(said), frozenset(task)


def words(text: str) -> str:
    """``text`` normalised, fillers and punctuation dropped (slot values kept), verbs,
    nouns and colours as their lemmas ("sorted" -> "sort", "blocks" -> "cube")."""
    return _read(text)[0]


def meaning(text: str) -> frozenset[str]:
    """The words of ``text`` the lexicon reads as part of the task, as their meanings
    (synonyms as the word they stand for: "block" -> "cube", "tower" -> "stack"), each
    with how many times it was said so far ("color:blue#2": the second "blue"), so that
    a wording saying a colour once is less alike to an instruction saying it twice."""
    return _read(text)[1]


UNREADABLE = frozenset({Kind.UNKNOWN, Kind.UNKNOWN_OBJECT, Kind.UNSUPPORTED_VERB})
"""Kinds of word the planner refuses wherever they stand."""


def readable(text: str) -> bool:
    """Whether every word of ``text`` is in the planner's vocabulary once misspellings are
    read as the words they are close to (a wording with a word outside it is refused, so
    it is not worth a plan)."""
    tokens, _ = correct_tokens(tokenize(text))
    return not any(tok.kind in UNREADABLE for tok in tokens)


def overlap(a: frozenset[str], b: frozenset[str]) -> float:
    """How many of the task words two texts share (0-100, the Dice coefficient; a word
    said twice in both counts twice)."""
    if not a or not b:
        return 0.0
    return 200 * len(a & b) / (len(a) + len(b))


def likeness(
    instruction: str, shape: str, wording: str, wording_shape: str, said: frozenset[str]
) -> float:
    """How alike a candidate wording is to the instruction (0-100): the mean of
    :func:`score` on their templates, on their words (with the slot values in), and the
    :func:`overlap` of their task words (``said``: the instruction's)."""
    return (
        score(shape, wording_shape)
        + score(words(instruction), words(wording))
        + overlap(said, meaning(wording))
    ) / 3
