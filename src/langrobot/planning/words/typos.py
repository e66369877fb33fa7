"""Misspelt words: an unknown word a small edit away from exactly one vocabulary word is read as it.

The distance is the optimal string alignment distance (Levenshtein plus transpositions,
from rapidfuzz): "cubse" -> "cubes", "sotr" -> "sort", "plaec" -> "place". The bound grows
with the word: none for words of up to three letters, one edit up to seven, two from eight.
Only a word within the bound of *exactly one* vocabulary word is corrected; with two or more
it stays unknown, and the refusal names the candidates.

A correction never produces a colour, number or place word: a wrong guess there would move
other cubes or put them somewhere else ("bleu", "tree", "lefft" are not read as "blue",
"three", "left"). Such a word is refused, and the refusal suggests the word it is close to.
Known words are never changed, whatever class they are in ("yellow" stays a colour the cell
does not have).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import cache

from rapidfuzz import process
from rapidfuzz.distance import OSA

from langrobot.planning.words import lexicon
from langrobot.planning.words.lexicon import Kind, Token, classify


@dataclass(frozen=True)
class Correction:
    """One misspelt word and the word it was read as."""

    word: str
    """The word as typed (lower-cased)."""
    read_as: str
    """The vocabulary word it was read as."""

    def to_dict(self) -> dict[str, str]:
        return {"word": self.word, "read_as": self.read_as}

    def describe(self) -> str:
        """ "read 'cubse' as 'cubes'"."""
        return f"read {self.word!r} as {self.read_as!r}"


def max_edits(word: str) -> int:
    """How many edits a word of this length may be away from the word it is read as."""
    if len(word) <= 3:
        return 0
    return 1 if len(word) <= 7 else 2


@cache
def vocabulary() -> tuple[str, ...]:
    """Every word the lexicon knows, in every class (sorted, for a deterministic search)."""
    words: set[str] = set()
    words.update(lexicon.COLORS)
    words.update(c + "s" for c in lexicon.COLORS)
    words.update(lexicon.NUMBERS, lexicon.ORDINALS, lexicon.ZONES, lexicon.NOUNS, lexicon.VERBS)
    words.update(lexicon.WORDS, lexicon.FILLERS, lexicon.FOREIGN_COLORS)
    words.update(lexicon.UNSUPPORTED_VERBS, lexicon.UNKNOWN_OBJECTS)
    words.update(lexicon.BRITISH_SPELLINGS)
    return tuple(sorted(w for w in words if w.isalpha()))


@cache
def guarded() -> frozenset[str]:
    """Words that name one colour, number or place: never the result of a correction."""
    words: set[str] = set(lexicon.COLORS) | {c + "s" for c in lexicon.COLORS}
    words |= set(lexicon.NUMBERS) | set(lexicon.ORDINALS) | set(lexicon.ZONES)
    words |= set(lexicon.FOREIGN_COLORS)
    words |= {"top", "bottom", "storage", "random", "centre", "center", "yellow"}
    return frozenset(words)


def lemma(word: str) -> str:
    """The word's lemma, so that the forms of one word count as one ("cube", "cubes")."""
    return lexicon.VERBS.get(word) or lexicon.NOUNS.get(word) or word


def candidates(word: str) -> list[str]:
    """The vocabulary words within :func:`max_edits` of ``word``, nearest first."""
    bound = max_edits(word)
    if bound == 0:
        return []
    found = process.extract(word, vocabulary(), scorer=OSA.distance, score_cutoff=bound, limit=None)
    return [w for w, _, _ in sorted(found, key=lambda f: (f[1], f[0]))]


def correction_for(word: str) -> str | None:
    """The word ``word`` is read as, or None (not exactly one candidate word, or a guarded one).

    The forms of one word count as one word; among them the nearest wins, then the one made
    of the same letters ("cubse" is "cubes", not "cube"; "sortt" is "sort", not "sorts")."""
    near = candidates(word)
    if not near or len({lemma(w) for w in near}) != 1:
        return None
    letters = Counter(word)

    def rank(w: str) -> tuple[int, int, str]:
        other = Counter(w)
        return (OSA.distance(word, w), sum(((letters - other) + (other - letters)).values()), w)

    best = min(near, key=rank)
    if best in guarded():
        return None
    return best


def correct_tokens(tokens: list[Token]) -> tuple[list[Token], list[Correction]]:
    """Read each unknown word that is a small misspelling of exactly one known word as that word."""
    out: list[Token] = []
    corrections: list[Correction] = []
    for tok in tokens:
        if tok.kind == Kind.UNKNOWN and tok.text.isalpha():
            fixed = correction_for(tok.text)
            if fixed is not None:
                kind, value = classify(fixed)
                out.append(Token(kind, value, fixed, tok.index))
                corrections.append(Correction(tok.text, fixed))
                continue
        out.append(tok)
    return out, corrections


def suggestion(word: str) -> str | None:
    """For a refusal: 'did you mean ...?' when ``word`` is close to known words."""
    near = candidates(word) or _loose_candidates(word)
    if not near:
        return None
    quoted = " or ".join(repr(w) for w in near[:3])
    if len({lemma(w) for w in near}) == 1 and any(w in guarded() for w in near):
        return f"did you mean {quoted}? (colour, number and place words are never guessed)"
    return f"did you mean {quoted}?"


def _loose_candidates(word: str) -> list[str]:
    """Words one edit further than :func:`max_edits` allows (only suggested, never read)."""
    if len(word) < 3:
        return []
    bound = max_edits(word) + 1
    found = process.extract(word, vocabulary(), scorer=OSA.distance, score_cutoff=bound, limit=None)
    return [w for w, _, _ in sorted(found, key=lambda f: (f[1], f[0]))]
