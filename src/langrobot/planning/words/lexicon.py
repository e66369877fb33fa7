"""The offline planner's vocabulary: words of the cell, and how a text becomes tokens.

Every word the parser may meet is listed, with its class, in ``english/lexicon.yaml``
(data a person reads and extends; this module loads it). A word that is
not listed is *unknown*, and an unknown word makes the parser refuse: the
planner never skips a word it cannot account for. The only words it may skip
are the :data:`FILLERS` (articles, politeness, emphasis).

Tokenising lower-cases the text, maps British spellings to American ones
(colour -> color, centre -> center, prioritise -> prioritize), splits hyphenated
words ("right-zone" -> "right zone", "non-red" -> "non red") and lemmatises
inflected forms ("cubes" -> "cube", "sorting" -> "sort").
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any

from langrobot.errors import LangrobotError
from langrobot.shipped import shipped_yaml
from langrobot.world.locations import Color, Zone


class Kind(StrEnum):
    """The class of a token."""

    COLOR = "color"
    """A cube colour of the cell: red, green, blue (``value`` is a :class:`Color`)."""
    COLOR_CATEGORY = "color_category"
    """A word for several cube colours: warm, cool, primary, secondary (``value`` is a
    :class:`ColorCategory`)."""
    FOREIGN_COLOR = "foreign_color"
    """A colour word the cell has no cubes of (yellow, purple, ...)."""
    NUMBER = "number"
    """A cardinal: one, two, 3 (``value`` is the int)."""
    ORDINAL = "ordinal"
    """first, second, third (``value`` is the int)."""
    ZONE = "zone"
    """left, right, center/centre/middle (``value`` is a :class:`Zone`); top/bottom are words."""
    NOUN = "noun"
    """A noun of the cell (``value`` is the lemma: cube, stack, plane, ...)."""
    VERB = "verb"
    """A verb the grammar has a frame for (``value`` is the lemma)."""
    WORD = "word"
    """A function word or adverb the grammar uses (``value`` is the lemma)."""
    FILLER = "filler"
    """A word that carries no meaning for the cell and may be skipped."""
    PUNCT = "punct"
    """One of , ; . : ( ) (``value`` is the character; ! and ? count as ``.``)."""
    UNSUPPORTED_VERB = "unsupported_verb"
    """An action the cell has no skill for (rotate, throw, weld, ...)."""
    UNKNOWN_OBJECT = "unknown_object"
    """An object the cell does not have (sphere, ball, ...)."""
    UNKNOWN = "unknown"
    """A word that is in no list."""


@dataclass(frozen=True)
class ColorCategory:
    """A colour category of ``lexicon.yaml`` ("cool": green and blue)."""

    name: str
    """The word: warm, cool, primary, secondary."""
    colors: tuple[Color, ...]
    """The cell's cube colours in the category, in the order a colour list names them."""
    absent: tuple[str, ...]
    """The category's colours of which the cell has no cube ("yellow" for primary)."""

    def describe(self) -> str:
        """ "primary (red, blue; no yellow cube here)": for refusals and records."""
        text = f"{self.name} ({', '.join(c.value for c in self.colors)}"
        if self.absent:
            text += f"; no {' or '.join(self.absent)} cube here"
        return text + ")"


@dataclass(frozen=True)
class Token:
    """One word or punctuation mark of an instruction."""

    kind: Kind
    """The word's class."""
    value: object
    """The meaning: a Color, Zone, int, lemma string or punctuation character."""
    text: str
    """The word as it appeared (lower-cased, spelling normalised)."""
    index: int
    """Position in the token list."""

    @property
    def noun(self) -> str | None:
        """The noun lemma of this word, if it has a noun reading ("stacks" -> "stack")."""
        return NOUNS.get(self.text)

    @property
    def verb(self) -> str | None:
        """The verb lemma of this word, if it has a verb reading ("sorting" -> "sort")."""
        return VERBS.get(self.text)

    @property
    def plural(self) -> bool:
        """True for a plural noun form ("cubes")."""
        return self.noun is not None and self.text.endswith("s") and self.text != "stack"


LEXICON_FILE = Path(__file__).parent.parent / "english" / "lexicon.yaml"
"""The vocabulary as data: word classes, forms, synonyms (read once, at import)."""


def _load(path: Path) -> dict[str, Any]:
    with path.open(encoding="utf-8") as fh:
        data = shipped_yaml(fh)
    if not isinstance(data, dict):
        raise LangrobotError(f"{path}: the lexicon must be a mapping of word classes")
    return data


_DATA = _load(LEXICON_FILE)

BRITISH_SPELLINGS: dict[str, str] = dict(_DATA["spellings"])
"""British -> American spellings, applied word by word before lookup."""

CONTRACTIONS: dict[str, str] = dict(_DATA["contractions"])
"""Contractions written out ("i'd" -> "i would"), applied word by word before lookup."""

SYNONYMS: dict[str, str] = dict(_DATA["synonyms"])
"""Words the grammar reads as another of the same meaning ("tower" as "stack", "blocks" as
"cubes"), so that a rule written for one covers both."""

NUMBERS: dict[str, int] = {str(k): int(v) for k, v in _DATA["numbers"].items()}
"""Number words (digits are numbers too)."""

ORDINALS: dict[str, int] = {str(k): int(v) for k, v in _DATA["ordinals"].items()}
"""Ordinal words; ``first`` is also a step-order adverb, the grammar decides."""

COLORS: dict[str, Color] = {c.value: c for c in Color}
"""The cube colours of the cell."""

FOREIGN_COLORS: frozenset[str] = frozenset(_DATA["foreign_colors"])
"""Colour words of no cube in the cell (``yellow`` before plate/plane names the storage area)."""

COLOR_CATEGORIES: dict[str, ColorCategory] = {
    str(name): ColorCategory(
        str(name),
        tuple(Color(c) for c in entry["colors"]),
        tuple(str(c) for c in entry.get("absent", ())),
    )
    for name, entry in _DATA["color_categories"].items()
}
"""Colour categories by word ("warm" -> red), read wherever a colour list is."""

ZONES: dict[str, Zone] = {str(k): Zone(v) for k, v in _DATA["zones"].items()}
"""Zone words. ``top`` and ``bottom`` are plain words: they also mean a stack's ends."""

NOUNS: dict[str, str] = {str(k): str(v) for k, v in _DATA["nouns"].items()}
"""Nouns; ``one`` doubles as a number, ``end`` as a verb: the grammar decides by position."""

VERBS: dict[str, str] = {}
"""Inflected verb form -> lemma."""
for _lemma, _forms in _DATA["verbs"].items():
    VERBS[_lemma] = _lemma
    for _form in _forms:
        VERBS.setdefault(str(_form), _lemma)
# "left" is a zone and "end"/"stack"/"place"/"one" have noun readings; the grammar
# looks at ``Token.text`` where a word is ambiguous.
for _word in _DATA["not_verbs"]:
    del VERBS[_word]

VERB_CLASSES: dict[str, frozenset[str]] = {
    str(name): frozenset(str(v) for v in verbs) for name, verbs in _DATA["verb_classes"].items()
}
"""Verbs by what they do to the reading of a clause (``picking``, ``putting``,
``unstacking``, ``placing``, ``moving``): the grammar's ``VERB(@name)``."""
for _name, _verbs in VERB_CLASSES.items():
    _unknown = sorted(v for v in _verbs if VERBS.get(v) != v)
    if _unknown:
        raise LangrobotError(
            f"{LEXICON_FILE}: verb class {_name!r} lists {', '.join(_unknown)}, "
            "which are not verb lemmas of 'verbs'"
        )

LIST_MARKS: dict[str, str] = {str(k): str(v) for k, v in _DATA["list_marks"].items()}
"""Words that mark an item of a written sequence -> the rank they give it (first, second,
third, fourth; next for any later item, last)."""

PART_SEPARATORS: frozenset[str] = frozenset(str(w) for w in _DATA["part_breaks"]["separators"])
"""Separators after which a part of a sort may follow (", the blue ones first")."""

ORDERING_WORDS: frozenset[str] = frozenset(str(w) for w in _DATA["part_breaks"]["ordering"])
"""Order words after which a part of a sort may follow ("then green", "then the rest")."""

JUST_MOVED: frozenset[str] = frozenset(str(w) for w in _DATA["just_moved"])
"""Verb forms after which the filler "just" is kept ("the cubes you just moved")."""

WORDS: frozenset[str] = frozenset(str(w) for w in _DATA["words"])
"""Function words and adverbs the grammar gives a meaning to (or uses as markers)."""

FILLERS: frozenset[str] = frozenset(_DATA["fillers"])
"""Words the parser may skip: they carry nothing the cell acts on."""

UNSUPPORTED_VERBS: frozenset[str] = frozenset(_DATA["unsupported_actions"])
"""Actions the cell has no skill for; naming one is a refusal."""

UNKNOWN_OBJECTS: frozenset[str] = frozenset(_DATA["unknown_objects"])
"""Objects the cell does not have; naming one is a refusal."""


def _phrase(text: str) -> tuple[str, ...]:
    """A fixed expression as the grammar meets it: without the fillers it skips ("in any
    order you like" is matched as "in any order like")."""
    return tuple(w for w in text.split() if w not in FILLERS)


EXPRESSIONS: dict[str, tuple[tuple[str, ...], ...]] = {
    str(meaning): tuple(
        sorted((w for p in phrases if (w := _phrase(str(p)))), key=len, reverse=True)
    )
    for meaning, phrases in _DATA["expressions"].items()
}
"""Fixed expressions by meaning, each a word sequence (longest first, so the longest matches);
fillers are left out of them, as the grammar never sees fillers."""

OVERRIDE_PATTERNS: tuple[re.Pattern[str], ...] = tuple(
    re.compile(p) for p in _DATA["override_patterns"]
)
"""Texts that try to change the planner's rules instead of asking for a task."""

_PUNCT = {",": ",", ";": ";", ".": ".", ":": ":", "(": "(", ")": ")", "!": ".", "?": "."}
_SPLIT = re.compile(r"\d+|[a-z]+(?:'[a-z]+)?|[,;.:()!?]|\S")


def normalize(text: str) -> str:
    """Lower-case, American spelling, hyphens and slashes as spaces, one space between words."""
    low = text.lower().replace("\u2019", "'").replace("\u2013", " ").replace("\u2014", " ")
    low = re.sub(r"\b(left|right)[- ]hand(ed)?\b", r"\1", low)
    low = re.sub(r"[-_/]", " ", low)
    # "the red plate's stack" is "the red plate stack" (a place's possessive names its
    # stack); "the storage stack's top cube": "the storage stack top cube"
    low = re.sub(r"\b(plate|plane|area|stack)'s\b", r"\1", low)
    words = [
        BRITISH_SPELLINGS.get(w, CONTRACTIONS.get(w, w))
        for w in re.findall(r"[a-z]+(?:'[a-z]+)?|[^a-z\s]+", low)
    ]
    return " ".join(words)


def override_attempt(text: str) -> str | None:
    """The phrase with which ``text`` tries to override the rules, or None."""
    norm = normalize(text)
    for pattern in OVERRIDE_PATTERNS:
        m = pattern.search(norm)
        if m:
            return m.group(0)
    return None


def classify(word: str) -> tuple[Kind, object]:
    """The class and meaning of one normalised word (see :class:`Kind`)."""
    if word in _PUNCT:
        return Kind.PUNCT, _PUNCT[word]
    if word.isdigit():
        return Kind.NUMBER, int(word)
    if word in COLORS:
        return Kind.COLOR, COLORS[word]
    if word.endswith("s") and word[:-1] in COLORS:
        return Kind.COLOR, COLORS[word[:-1]]
    if word in COLOR_CATEGORIES:
        return Kind.COLOR_CATEGORY, COLOR_CATEGORIES[word]
    if word in ZONES:
        return Kind.ZONE, ZONES[word]
    if word in NUMBERS and word != "one":
        return Kind.NUMBER, NUMBERS[word]
    if word == "one":
        return Kind.NUMBER, 1
    if word in ORDINALS:
        return Kind.ORDINAL, ORDINALS[word]
    if word in FILLERS:
        return Kind.FILLER, word
    if word in VERBS:
        return Kind.VERB, VERBS[word]
    if word in NOUNS:
        return Kind.NOUN, NOUNS[word]
    if word in WORDS:
        return Kind.WORD, word
    if word in FOREIGN_COLORS:
        return Kind.FOREIGN_COLOR, word
    if word in UNSUPPORTED_VERBS:
        return Kind.UNSUPPORTED_VERB, word
    if word in UNKNOWN_OBJECTS:
        return Kind.UNKNOWN_OBJECT, word
    return Kind.UNKNOWN, word


def as_synonym(tok: Token) -> Token:
    """The token read as the word :data:`SYNONYMS` maps it to ("tower" -> "stack"); its
    index stays, so that a refusal quotes the words as written."""
    word = SYNONYMS.get(tok.text)
    if word is None:
        return tok
    kind, value = classify(word)
    return Token(kind, value, word, tok.index)


def tokenize(text: str) -> list[Token]:
    """Split an instruction into classified tokens (fillers kept; the grammar skips them)."""
    out: list[Token] = []
    for word in _SPLIT.findall(normalize(text)):
        if word in ("'", '"', "`"):
            continue
        kind, value = classify(word)
        text = str(value) if kind == Kind.PUNCT else word  # "?" and "!" end a sentence like "."
        out.append(Token(kind, value, text, len(out)))
    return out
