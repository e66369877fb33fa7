"""Misspelt words: an unknown word a small edit away from vocabulary words, and its readings.

The distance is the Damerau-Levenshtein distance (edits and transpositions, from rapidfuzz):
"cubse" -> "cubes", "sotr" -> "sort", "gren" -> "green". The bound grows with the word: none
for a word of one letter, one edit up to seven letters, two from eight.

The candidates of a word are grouped by meaning: the forms of one word are one meaning (the
nearest wins, then the one made of the same letters: "cubse" is "cubes", "sortt" is "sort"),
and so are the British and American spellings of a word ("colur": "colour" or "color").
:func:`meanings` gives one word per meaning. The parser (``parser.understand``) tries each
reading of the sentence and reads the word as the one meaning that fits it (the sentence
parses and builds a program): "gren" is "green", not "grey" (no grey cube), and "want" is
not "went". When two meanings fit with different programs ("tree": "three" or "free"), it
asks, naming both. Known words are never changed, whatever class they are in ("yellow"
stays a colour the cell does not have).
"""

from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass
from functools import cache

from rapidfuzz import process
from rapidfuzz.distance import DamerauLevenshtein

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
    if len(word) <= 1:
        return 0
    return 1 if len(word) <= 7 else 2


@cache
def vocabulary() -> tuple[str, ...]:
    """Every word the lexicon knows, in every class (sorted, for a deterministic search)."""
    words: set[str] = set()
    words.update(lexicon.COLORS)
    words.update(c + "s" for c in lexicon.COLORS)
    words.update(lexicon.COLOR_CATEGORIES)
    words.update(lexicon.NUMBERS, lexicon.ORDINALS, lexicon.ZONES, lexicon.NOUNS, lexicon.VERBS)
    words.update(lexicon.WORDS, lexicon.FILLERS, lexicon.FOREIGN_COLORS)
    words.update(lexicon.UNSUPPORTED_VERBS, lexicon.UNKNOWN_OBJECTS)
    words.update(lexicon.BRITISH_SPELLINGS)
    return tuple(sorted(w for w in words if w.isalpha()))


@cache
def guarded() -> frozenset[str]:
    """Words that name one colour, number or place: read only when the sentence fits (a
    wrong guess there would move other cubes or put them elsewhere), never from the word
    alone."""
    words: set[str] = set(lexicon.COLORS) | {c + "s" for c in lexicon.COLORS}
    words |= set(lexicon.NUMBERS) | set(lexicon.ORDINALS) | set(lexicon.ZONES)
    words |= set(lexicon.FOREIGN_COLORS) | set(lexicon.COLOR_CATEGORIES)
    words |= {"top", "bottom", "storage", "random", "centre", "center", "yellow"}
    return frozenset(words)


def lemma(word: str) -> str:
    """The word's meaning key: its lemma ("cube", "cubes"), one for both spellings
    ("colour", "color")."""
    word = lexicon.BRITISH_SPELLINGS.get(word, word)
    return lexicon.VERBS.get(word) or lexicon.NOUNS.get(word) or word


def candidates(word: str) -> list[str]:
    """The vocabulary words within :func:`max_edits` of ``word``, nearest first."""
    bound = max_edits(word.replace("'", ""))
    if bound == 0:
        return []
    found = process.extract(
        word, vocabulary(), scorer=DamerauLevenshtein.distance, score_cutoff=bound, limit=None
    )
    return [w for w, _, _ in sorted(found, key=lambda f: (f[1], f[0])) if w != word]


def meanings(word: str) -> list[str]:
    """The vocabulary words ``word`` may be a misspelling of, nearest first, one per spelling
    ("colour" and "color" are one: the one the lexicon reads).

    Of the forms of one word only the nearest are kept, and of those the ones made of the
    same letters when there are any ("cubse" is "cubes", not "cube"); otherwise each nearest
    form is a reading of its own ("cubev": "cube" or "cubes"), for the sentence to decide."""
    letters = Counter(word)

    def rank(w: str) -> tuple[int, int, str]:
        other = Counter(w)
        diff = sum(((letters - other) + (other - letters)).values())
        return (DamerauLevenshtein.distance(word, w), diff, w)

    spelt: dict[str, str] = {}
    for w in candidates(word):
        american = lexicon.BRITISH_SPELLINGS.get(w, w)
        if classify(american)[0] == Kind.UNKNOWN:
            continue  # a spelling of this very word ("colored" for "coloured")
        if american not in spelt or rank(w) < rank(spelt[american]):
            spelt[american] = w
    groups: dict[str, list[str]] = {}
    for w in spelt.values():
        groups.setdefault(lemma(w), []).append(w)
    out: list[str] = []
    for forms in groups.values():
        nearest = min(rank(w)[0] for w in forms)
        forms = [w for w in forms if rank(w)[0] == nearest]
        anagrams = [w for w in forms if rank(w)[1] == 0]
        out.extend(anagrams or forms)
    return sorted(out, key=rank)


def correction_for(word: str) -> str | None:
    """The word ``word`` is read as when it has exactly one meaning (whatever the sentence),
    or None. A colour, number or place word is read only when the sentence fits it (the
    parser's choice among readings), so it is None here."""
    near = meanings(word)
    if len(near) != 1 or near[0] in guarded():
        return None
    return near[0]


def token_as(tok: Token, word: str) -> Token:
    """The token ``tok`` read as the vocabulary word ``word``."""
    kind, value = classify(lexicon.BRITISH_SPELLINGS.get(word, word))
    return Token(kind, value, lexicon.BRITISH_SPELLINGS.get(word, word), tok.index)


MAX_READINGS = 32
"""At most this many readings of one sentence are tried (the nearest meanings first)."""


def readings(tokens: list[Token]) -> list[tuple[list[Token], list[Correction]]]:
    """Every reading of the sentence's misspelt words: each unknown word that has meanings
    read as one of them (nearest first), with the corrections it makes. The first reading
    takes each word's nearest meaning; a sentence with no such word has one reading."""
    choices: list[tuple[int, list[str]]] = []
    for k, tok in enumerate(tokens):
        if tok.kind == Kind.UNKNOWN and tok.text.isalpha():
            near = meanings(tok.text)
            if near:
                choices.append((k, near))
    out: list[tuple[list[Token], list[Correction]]] = []
    for combo in itertools.islice(itertools.product(*(near for _, near in choices)), MAX_READINGS):
        read = list(tokens)
        corrections = []
        for (k, _), word in zip(choices, combo, strict=True):
            read[k] = token_as(tokens[k], word)
            corrections.append(Correction(tokens[k].text, word))
        out.append((read, corrections))
    return out


def correct_tokens(tokens: list[Token]) -> tuple[list[Token], list[Correction]]:
    """Read each unknown word that has exactly one meaning (not a colour, number or place
    word: those need the sentence, ``parser.understand``) as that word."""
    out: list[Token] = []
    corrections: list[Correction] = []
    for tok in tokens:
        if tok.kind == Kind.UNKNOWN and tok.text.isalpha():
            fixed = correction_for(tok.text)
            if fixed is not None:
                out.append(token_as(tok, fixed))
                corrections.append(Correction(tok.text, fixed))
                continue
        out.append(tok)
    return out, corrections


def suggestion(word: str) -> str | None:
    """For a refusal: 'did you mean ...?' when ``word`` is close to known words (never the
    word itself, nor another spelling of it)."""
    same = lemma(word)
    near = [w for w in candidates(word) or _loose_candidates(word) if lemma(w) != same]
    if not near:
        return None
    quoted = " or ".join(repr(w) for w in near[:3])
    return f"did you mean {quoted}?"


def _loose_candidates(word: str) -> list[str]:
    """Words one edit further than :func:`max_edits` allows (only suggested, never read)."""
    if len(word.replace("'", "")) <= 3:
        return []
    bound = max_edits(word) + 1
    found = process.extract(
        word, vocabulary(), scorer=DamerauLevenshtein.distance, score_cutoff=bound, limit=None
    )
    return [w for w, _, _ in sorted(found, key=lambda f: (f[1], f[0])) if w != word]


LETTERS = "abcdefghijklmnopqrstuvwxyz"


def single_edits(word: str) -> list[str]:
    """Every word one edit from ``word`` (a letter dropped, added or replaced, or two
    neighbours swapped) that is not itself a vocabulary word (a real-word error cannot be
    seen), sorted: the typos that ``tests/planning/test_typo_readings.py`` and
    ``benchmarks/typo_benchmark.py`` type."""
    out: set[str] = set()
    for i in range(len(word)):
        out.add(word[:i] + word[i + 1 :])
        out.update(word[:i] + c + word[i + 1 :] for c in LETTERS)
        if i + 1 < len(word):
            out.add(word[:i] + word[i + 1] + word[i] + word[i + 2 :])
    for i in range(len(word) + 1):
        out.update(word[:i] + c + word[i:] for c in LETTERS)
    known = set(vocabulary())
    return sorted(w for w in out if w != word and w not in known)
