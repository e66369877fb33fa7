"""Mending an instruction that was not understood, for "did you mean?" (``words.closest``).

The instruction's own words are kept where the planner understood them: a part of it
can be left out (:func:`shortened`), and where the planner says it stopped
understanding (the word it got stuck at) the words before are kept and the rest of that
part is left out or put in the words of the understood parts most like it
(:func:`around_stuck`). Nothing here plans: every wording is planned and validated
before it is offered.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from langrobot.planning.words.lexicon import normalize, tokenize
from langrobot.planning.words.likeness import meaning, overlap, score, substituted, template

Fragments = tuple[tuple[str, str], ...]
"""Understood parts of wordings, each with its template (:func:`fragments_of`)."""

FRAGMENTS_PER_PART = 2
"""How many understood parts replace the words not understood (the most alike)."""
SHORTLIST = 60
"""How many understood parts, the most alike in template, are compared by task words."""

CLAUSE_BREAK = re.compile(r"\s*(?:[,;:.]|\b(?:and|but|then)\b)\s*", re.IGNORECASE)
"""Where an instruction can be cut into parts (punctuation and the joining words)."""


def shortened(instruction: str) -> list[str]:
    """``instruction`` with one of its parts left out (the part the planner could not
    account for may be the one left out), longest first."""
    parts = _parts(instruction)
    out: list[str] = []
    for k in range(len(parts)):
        rest = "".join(parts[:k] + parts[k + 1 :]).strip()
        rest = JOINERS_AT_ENDS.sub("", rest).strip(" ,;:")
        if len(rest.split()) >= 3 and rest not in out:
            out.append(rest)
    return sorted(out, key=len, reverse=True)


JOINERS_AT_ENDS = re.compile(
    r"^(?:(?:and|but|then)\b[\s,;:]*)+|(?:[\s,;:]*\b(?:and|but|then)\b)+[\s,;:]*$",
    re.IGNORECASE,
)
"""Joining words left at the start or the end once a part is left out."""


def _parts(text: str) -> list[str]:
    """``text`` cut at its clause breaks, each part with the break that ends it."""
    cuts = [0] + [m.end() for m in CLAUSE_BREAK.finditer(text)] + [len(text)]
    return [text[a:b] for a, b in zip(cuts, cuts[1:], strict=False) if text[a:b].strip()]


_PART = re.compile(
    r"^(?P<body>.*?)(?P<end>(?:\s*(?:[,;:.!?]|\b(?:and|but|then)\b))*\s*)$",
    re.IGNORECASE | re.DOTALL,
)
"""A part's words and the break that ends it."""


def _split_part(part: str) -> tuple[str, str]:
    """(the part's words, the break that ends it)."""
    m = _PART.match(part)
    assert m is not None  # the pattern matches any text
    return m.group("body").strip(), m.group("end")


def fragments_of(wordings: Iterable[str]) -> Fragments:
    """(part, its template) for every part of two words or more of ``wordings`` (cut at
    their clause breaks), each part once."""
    seen: set[str] = set()
    out: list[tuple[str, str]] = []
    for wording in wordings:
        for part in _parts(wording):
            bare = _split_part(part)[0]
            bare = re.sub(r"^(?:first|then|after that|and|but)\b[\s,]*", "", bare, flags=re.I)
            key = normalize(bare)
            if len(bare.split()) >= 2 and key not in seen:
                seen.add(key)
                out.append((bare, template(bare)))
    return tuple(out)


BREAKS = frozenset({",", ";", ".", ":", "and", "but", "then"})
"""The words and marks between an instruction's parts."""
DANGLING = frozenset({"the", "a", "an", "of", "with", "in", "on", "onto", "from", "to", "at"})
DANGLING |= frozenset({"except", "but", "and", "then", "so", "that", "while", "until"})
"""Words a part cannot end with (what they lead to was cut off)."""


def _said(words: list[str]) -> str:
    """Words as a sentence: no space before a mark, the first letter upper case."""
    text = re.sub(r" ([,;.:)])", r"\1", " ".join(words)).replace("( ", "(")
    return text[:1].upper() + text[1:]


def _trimmed(words: list[str]) -> list[str]:
    """``words`` without the breaks and dangling words they end with."""
    out = list(words)
    while out and (out[-1] in BREAKS or out[-1] in DANGLING):
        out.pop()
    return out


def _mends(span: str, parts: Fragments, limit: int) -> list[str]:
    """The ``limit`` parts of ``parts`` most like ``span`` (by template, then among the
    :data:`SHORTLIST` closest by template and task words), with the span's places,
    colours and counts in their slots, each once."""
    shape, said = template(span), meaning(span)
    shaped = sorted(parts, key=lambda p: -score(shape, p[1]))[:SHORTLIST]
    scored = []
    for fragment, fragment_shape in shaped:
        filled = substituted(fragment, span)
        scored.append((score(shape, fragment_shape) + overlap(said, meaning(filled)), filled))
    scored.sort(key=lambda c: -c[0])
    out: list[str] = []
    for _, filled in scored:
        if normalize(filled) not in {normalize(o) for o in out}:
            out.append(filled[:1].lower() + filled[1:])
        if len(out) == limit:
            break
    return out


def around_stuck(instruction: str, stuck_at: int, parts: Fragments) -> list[str]:
    """Wordings made of what the planner understood of ``instruction`` before the word
    where it stopped (``stuck_at``, as :func:`tokenize` counts words):

    - the instruction without that word;
    - the words before it, or before the part it stands in, alone and followed by the
      parts after that part;
    - the words from it (or from the start of its part) to the end of its part replaced
      by the understood ``parts`` most like them (:data:`FRAGMENTS_PER_PART` each, with
      the replaced words' places, colours and counts in their slots).

    In the instruction's words as the planner reads them (lower case, American spelling;
    the first letter upper case)."""
    words = [t.text for t in tokenize(instruction)]
    if not 0 <= stuck_at < len(words):
        return []
    start = stuck_at
    while start > 0 and words[start - 1] not in BREAKS:
        start -= 1
    end = stuck_at
    while end < len(words) and (end == stuck_at or words[end] not in BREAKS):
        end += 1
    rest = words[end:]
    out: list[str] = []
    if words[stuck_at] not in BREAKS and len(words) > 3:
        out.append(_said(words[:stuck_at] + words[stuck_at + 1 :]))
    for cut in dict.fromkeys((stuck_at, start)):  # the words before it, or before its part
        prefix = _trimmed(words[:cut])
        if len(prefix) >= 3:
            out.append(_said([*prefix, "."]))
            tail = _trimmed(rest) if rest and rest[0] in BREAKS else []
            if len(tail) > 1:
                out.append(_said([*prefix, *rest]))
    for s in dict.fromkeys((stuck_at, start)):
        span = " ".join(w for w in words[s:end] if w not in BREAKS)
        if len(span.split()) < 1:
            continue
        for mend in _mends(span, parts, FRAGMENTS_PER_PART):
            out.append(_said([*words[:s], mend, *rest]))
    return out
