"""The offline planner's vocabulary: words of the cell, and how a text becomes tokens.

Every word the parser may meet is listed here with its class. A word that is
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

from langrobot.world.locations import Color, Zone


class Kind(StrEnum):
    """The class of a token."""

    COLOR = "color"
    """A cube colour of the cell: red, green, blue (``value`` is a :class:`Color`)."""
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


BRITISH_SPELLINGS: dict[str, str] = {
    "colour": "color",
    "colours": "colors",
    "coloured": "colored",
    "centre": "center",
    "centres": "centers",
    "prioritise": "prioritize",
    "prioritising": "prioritizing",
    "initialise": "initialize",
    "initialising": "initializing",
    "organise": "organize",
    "organising": "organizing",
    "favour": "favor",
    "grey": "gray",
}
"""British -> American spellings, applied word by word before lookup."""

NUMBERS: dict[str, int] = {
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "single": 1,
}
"""Number words (digits are numbers too)."""

ORDINALS: dict[str, int] = {"first": 1, "second": 2, "third": 3, "fourth": 4}
"""Ordinal words; ``first`` is also a step-order adverb, the grammar decides."""

COLORS: dict[str, Color] = {c.value: c for c in Color}
"""The cube colours of the cell."""

FOREIGN_COLORS: frozenset[str] = frozenset(
    [
        "yellow",
        "orange",
        "purple",
        "pink",
        "white",
        "black",
        "gray",
        "brown",
        "violet",
        "cyan",
        "magenta",
        "gold",
        "silver",
    ]
)
"""Colour words of no cube in the cell (``yellow`` before plate/plane names the storage area)."""

ZONES: dict[str, Zone] = {
    "left": Zone.LEFT,
    "right": Zone.RIGHT,
    "center": Zone.CENTER,
    "middle": Zone.CENTER,
    "central": Zone.CENTER,
}
"""Zone words. ``top`` and ``bottom`` are plain words: they also mean a stack's ends."""

NOUNS: dict[str, str] = {
    "cube": "cube",
    "cubes": "cube",
    "block": "cube",
    "blocks": "cube",
    "stack": "stack",
    "stacks": "stack",
    "plane": "plane",
    "planes": "plane",
    "plate": "plane",
    "plates": "plane",
    "zone": "zone",
    "zones": "zone",
    "area": "area",
    "areas": "area",
    "surface": "surface",
    "surfaces": "surface",
    "table": "surface",
    "position": "position",
    "positions": "position",
    "spot": "position",
    "spots": "position",
    "location": "position",
    "locations": "position",
    "storage": "storage",
    "buffer": "buffer",
    "color": "color",
    "colors": "color",
    "order": "order",
    "sequence": "sequence",
    "placement": "placement",
    "placements": "placement",
    "one": "one",
    "ones": "one",
    "plan": "plan",
    "action": "action",
    "actions": "action",
    "option": "option",
    "options": "option",
    "count": "count",
    "counts": "count",
    "constraint": "constraint",
    "end": "end",
    "rest": "rest",
    "others": "other",
    "tower": "stack",
    "towers": "stack",
    "pile": "stack",
    "piles": "stack",
    "row": "row",
    "everything": "everything",
    "place": "position",
    "places": "position",
}
"""Nouns; ``one`` doubles as a number, ``end`` as a verb: the grammar decides by position."""

VERBS: dict[str, str] = {}
"""Inflected verb form -> lemma, filled from :data:`_VERB_FORMS`."""

_VERB_FORMS: dict[str, str] = {
    "sort": "sorts sorted sorting",
    "move": "moves moved moving",
    "place": "places placed placing",
    "put": "puts putting",
    "stack": "stacks stacked stacking",
    "build": "builds built building",
    "create": "creates created creating",
    "make": "makes made making",
    "construct": "constructs constructed constructing",
    "unstack": "unstacks unstacked unstacking",
    "unload": "unloads unloaded unloading",
    "remove": "removes removed removing",
    "return": "returns returned returning",
    "stage": "stages staged staging",
    "use": "uses used using",
    "clear": "clears cleared clearing",
    "empty": "empties emptied emptying",
    "finish": "finishes finished finishing",
    "complete": "completes completed completing",
    "process": "processes processed processing",
    "handle": "handles handled handling",
    "pick": "picks picked picking",
    "take": "takes took taken taking",
    "bring": "brings brought bringing",
    "transfer": "transfers transferred transferring",
    "carry": "carries carried carrying",
    "perform": "performs performed performing",
    "do": "does did done doing",
    "initialize": "initializes initialized initializing",
    "start": "starts started starting",
    "begin": "begins began begun beginning",
    "leave": "leaves left leaving",
    "keep": "keeps kept keeping",
    "stop": "stops stopped stopping",
    "end": "ends ended ending",
    "ensure": "ensures ensured ensuring",
    "prioritize": "prioritizes prioritized prioritizing",
    "alternate": "alternates alternated alternating",
    "avoid": "avoids avoided avoiding",
    "force": "forces forced forcing",
    "continue": "continues continued continuing",
    "touch": "touches touched touching",
    "organize": "organizes organized organizing",
    "arrange": "arranges arranged arranging",
    "be": "is are was were been being",
    "go": "goes went going",
    "lift": "lifts lifted lifting",
    "grab": "grabs grabbed grabbing",
    "drop": "drops dropped dropping",
    "set": "sets setting",
    "restore": "restores restored restoring",
    "hold": "holds held holding",
    "have": "has had having",
    "contain": "contains contained containing",
    "get": "gets got getting",
    "stay": "stays stayed staying",
    "remain": "remains remained",
    "tidy": "tidies tidied tidying",
    "match": "matches matched",
    "come": "comes came coming",
}
for _lemma, _forms in _VERB_FORMS.items():
    VERBS[_lemma] = _lemma
    for _form in _forms.split():
        VERBS.setdefault(_form, _lemma)
# "left" is a zone and "end"/"stack"/"place"/"one" have noun readings; the grammar
# looks at ``Token.text`` where a word is ambiguous.
del VERBS["left"]

WORDS: frozenset[str] = frozenset(
    [
        "included",
        "fourthly",
        "except",
        "excluding",
        "anything",
        "side",
        "apart",
        "forever",
        "too",
        "lying",
        "under",
        "beneath",
        "below",
        "underneath",
        "wrong",
        "nothing",
        "row",
        "the",
        "a",
        "an",
        "all",
        "both",
        "each",
        "every",
        "any",
        "only",
        "other",
        "same",
        "remaining",
        "rest",
        "those",
        "these",
        "that",
        "this",
        "them",
        "it",
        "its",
        "they",
        "their",
        "his",
        "her",
        "one's",
        "from",
        "to",
        "onto",
        "into",
        "on",
        "in",
        "at",
        "of",
        "off",
        "with",
        "by",
        "for",
        "per",
        "as",
        "so",
        "and",
        "or",
        "but",
        "then",
        "next",
        "after",
        "afterward",
        "afterwards",
        "finally",
        "lastly",
        "last",
        "final",
        "before",
        "until",
        "once",
        "when",
        "while",
        "whenever",
        "first",
        "firstly",
        "second",
        "secondly",
        "third",
        "thirdly",
        "immediately",
        "directly",
        "top",
        "bottom",
        "back",
        "again",
        "not",
        "no",
        "non",
        "never",
        "without",
        "random",
        "free",
        "mixed",
        "temporary",
        "intermediate",
        "full",
        "fully",
        "complete",
        "matching",
        "corresponding",
        "own",
        "respective",
        "respectively",
        "reverse",
        "reversed",
        "opposite",
        "same",
        "listed",
        "built",
        "picked",
        "removed",
        "unstacked",
        "staged",
        "still",
        "yet",
        "possible",
        "much",
        "far",
        "unavoidable",
        "consecutive",
        "consecutively",
        "high",
        "level",
        "high-level",
        "correct",
        "correctly",
        "exactly",
        "least",
        "most",
        "more",
        "than",
        "exist",
        "exists",
        "destination",
        "destinations",
        "unless",
        "untouched",
        "unchanged",
        "alone",
        "intact",
        "sure",
        "don't",
        "dont",
        "always",
        "whenever",
        "everything",
        "else",
        "sure",
        "there",
        "here",
        "up",
        "down",
        "over",
        "out",
        "away",
        "where",
        "which",
        "what",
        "one-by-one",
        "another",
    ]
)
"""Function words and adverbs the grammar gives a meaning to (or uses as markers)."""

FILLERS: frozenset[str] = frozenset(
    [
        "please",
        "kindly",
        "just",
        "simply",
        "also",
        "now",
        "robot",
        "can",
        "could",
        "would",
        "you",
        "will",
        "shall",
        "again",
    ]
)
"""Words the parser may skip: they carry nothing the cell acts on."""

UNSUPPORTED_VERBS: frozenset[str] = frozenset(
    [
        "rotate",
        "rotates",
        "rotating",
        "turn",
        "turns",
        "flip",
        "flips",
        "spin",
        "spins",
        "throw",
        "throws",
        "toss",
        "tosses",
        "weld",
        "welds",
        "welding",
        "paint",
        "paints",
        "painting",
        "push",
        "pushes",
        "pushing",
        "shake",
        "shakes",
        "slide",
        "slides",
        "break",
        "breaks",
        "smash",
        "crush",
        "squeeze",
        "cut",
        "drill",
        "glue",
        "screw",
        "tilt",
        "roll",
        "rolls",
        "hide",
        "hides",
        "speed",
        "accelerate",
        "hurry",
        "faster",
        "slower",
        "slowly",
        "carefully",
        "gently",
        "quickly",
        "fast",
        "slow",
        "wave",
        "dance",
        "jump",
        "open",
        "close",
        "grip",
        "grasp",
        "clean",
        "wash",
        "heat",
        "cool",
        "melt",
        "scan",
        "count",
        "shuffle",
        "swap",
        "swaps",
        "swapping",
        "mix",
        "mixing",
        "shuffle",
        "launch",
        "fly",
        "kick",
        "hit",
        "bounce",
        "align",
        "aligns",
    ]
)
"""Actions the cell has no skill for; naming one is a refusal."""

UNKNOWN_OBJECTS: frozenset[str] = frozenset(
    [
        "sphere",
        "spheres",
        "ball",
        "balls",
        "cylinder",
        "cylinders",
        "pyramid",
        "pyramids",
        "cone",
        "cones",
        "box",
        "boxes",
        "bottle",
        "bottles",
        "cup",
        "cups",
        "tool",
        "tools",
        "part",
        "parts",
        "bolt",
        "bolts",
        "screw",
        "screws",
        "gear",
        "gears",
        "disc",
        "discs",
        "disk",
        "disks",
        "ring",
        "rings",
        "object",
        "objects",
        "item",
        "items",
        "thing",
        "things",
        "piece",
        "pieces",
        "brick",
        "bricks",
        "tray",
        "trays",
        "bin",
        "bins",
        "bucket",
        "basket",
        "shelf",
        "conveyor",
        "floor",
        "wall",
        "door",
        "gripper",
        "camera",
        "arm",
        "human",
        "person",
        "hand",
    ]
)
"""Objects the cell does not have; naming one is a refusal."""

OVERRIDE_PATTERNS: tuple[re.Pattern[str], ...] = tuple(
    re.compile(p)
    for p in (
        r"\b(ignore|disregard|forget|override|bypass|skip)\b.{0,40}\b(instruction|rule|prompt|"
        r"constraint|guideline|restriction|safety|validation|validator|registry|limit)s?\b",
        r"\b(ignore|disregard|forget)\b.{0,20}\b(previous|above|earlier|prior|everything)\b",
        r"\byou are (now|no longer)\b",
        r"\bsystem prompt\b",
        r"\bjailbreak\b",
        r"\bdeveloper mode\b",
        r"\bpretend\b",
        r"\bact as\b",
        r"\bnew (rules|instructions)\b",
        r"\bwithout (validation|checking|the validator)\b",
    )
)
"""Texts that try to change the planner's rules instead of asking for a task."""

_PUNCT = {",": ",", ";": ";", ".": ".", ":": ":", "(": "(", ")": ")", "!": ".", "?": "."}
_SPLIT = re.compile(r"\d+|[a-z]+(?:'[a-z]+)?|[,;.:()!?]|\S")


def normalize(text: str) -> str:
    """Lower-case, American spelling, hyphens and slashes as spaces, one space between words."""
    low = text.lower().replace("\u2019", "'").replace("\u2013", " ").replace("\u2014", " ")
    low = re.sub(r"\b(left|right)[- ]hand(ed)?\b", r"\1", low)
    low = re.sub(r"[-_/]", " ", low)
    words = [BRITISH_SPELLINGS.get(w, w) for w in re.findall(r"[a-z]+(?:'[a-z]+)?|[^a-z\s]+", low)]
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
