"""Helpful refusals: the supported wording closest to words the grammar could not account for.

``english/wordings.yaml`` lists instructions the offline planner accepts (a test plans each
one). When no grammar rule accounts for a stretch of an instruction, :func:`close_wording`
looks for the stretch of a listed wording that is most like it (rapidfuzz's partial ratio
with its alignment) and, when it is close enough, the refusal suggests it: "when both
options exist" -> "whenever both options exist".
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

from rapidfuzz import fuzz

from langrobot.planning.words.lexicon import normalize
from langrobot.shipped import shipped_yaml

WORDINGS_FILE = Path(__file__).parent.parent / "english" / "wordings.yaml"
"""Instructions the planner accepts, as examples of the wordings it supports."""

MIN_SCORE = 80.0
"""How alike (0-100, rapidfuzz partial ratio) a stretch must be to be suggested."""


@cache
def wordings() -> tuple[str, ...]:
    """The supported wordings, normalised like instructions (lower case, American spelling)."""
    with WORDINGS_FILE.open(encoding="utf-8") as fh:
        data = shipped_yaml(fh)
    return tuple(normalize(w) for w in data["wordings"])


def _widen(text: str, start: int, end: int) -> str:
    """``text[start:end]`` widened to whole words."""
    while start > 0 and text[start - 1].isalnum():
        start -= 1
    while end < len(text) and text[end].isalnum():
        end += 1
    return re.sub(r" ([,;:.])", r"\1", text[start:end]).strip(" ,;.:")


def close_wording(fragment: str) -> str | None:
    """The stretch of a supported wording most like ``fragment``, or None when none is close
    (or when the closest is the fragment itself: then the words are not the problem)."""
    words = normalize(fragment).strip(" ,;.:")
    if len(words.split()) < 2:
        return None
    best: tuple[float, str] | None = None
    for wording in wordings():
        got = fuzz.partial_ratio_alignment(words, wording, score_cutoff=MIN_SCORE)
        if got is None:
            continue
        stretch = _widen(wording, got.dest_start, got.dest_end)
        if best is None or got.score > best[0]:
            best = (got.score, stretch)
    if best is None or _same(best[1], words):
        return None
    return best[1]


def _same(a: str, b: str) -> bool:
    squash = re.compile(r"[^a-z0-9]+")
    return squash.sub(" ", a).strip() == squash.sub(" ", b).strip()
