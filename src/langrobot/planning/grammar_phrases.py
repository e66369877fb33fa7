"""The grammar's primitives, and the phrase rules by name: places, cube phrases and
transfer items.

:class:`PhraseParser` holds the token list and a cursor, and the primitives the
interpreter of the grammar files (:mod:`langrobot.planning.grammar_file`) is built on
(``peek``, ``take``, ``seq``, ``verb``, ``noun`` ...). The phrase rules themselves are
data, in ``planning/english/phrases.grammar`` (actions in :mod:`phrase_actions`); the
methods of the same names (``place("src")``, ``selection()``, ``prepositions(item)``
...) run them for the rules still written in Python. Every rule either consumes the
words it accounts for and returns a frame, or returns None (the position is kept).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

from langrobot.errors import PlanningError
from langrobot.planning.frames import (
    Cubes,
    MoveClause,
    OrderWord,
    Place,
    Transfer,
)
from langrobot.planning.lexicon import EXPRESSIONS, Kind, Token, as_synonym
from langrobot.world.locations import Color

if TYPE_CHECKING:
    from langrobot.planning.grammar_file import GrammarFile

T = TypeVar("T")

PICK_VERBS = frozenset({"pick", "lift", "grab", "take"})
"""Verbs that pick without placing unless a destination follows."""
PUT_VERBS = frozenset(
    {
        "place",
        "put",
        "drop",
        "set",
        "stack",
        "move",
        "bring",
        "stage",
        "return",
        "transfer",
        "gather",
        "collect",
    }
)
"""Verbs that may put down cubes picked by the previous clause."""
UNSTACK_VERBS = frozenset({"unstack", "remove", "unload"})
"""Verbs that take the top cube of a stack."""

_MARKS = {
    "first": "first",
    "firstly": "first",
    "second": "second",
    "secondly": "second",
    "third": "third",
    "thirdly": "third",
    "fourth": "fourth",
    "then": "next",
    "next": "next",
    "finally": "last",
    "lastly": "last",
}
"""Words that mark an item of a written sequence, by the rank they give it."""
_RANKS = {"first": 0, "second": 1, "third": 2, "fourth": 3}


def _without_courtesy(tokens: list[Token]) -> list[Token]:
    """The tokens without the lexicon's courtesy phrases ("for me", "thank you")."""
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        for words in EXPRESSIONS["courtesy"]:
            if tuple(t.text for t in tokens[k : k + len(words)]) == words:
                k += len(words)
                break
        else:
            out.append(tokens[k])
            k += 1
    return out


@dataclass(frozen=True)
class Fork:
    """A point where the words can be read in more than one way (a readings group of a
    grammar file, ``{ a | b }``, where more than one alternative matched)."""

    key: str
    """The group and the position (stable between parses of the same tokens)."""
    chosen: int
    """The alternative this parse took."""
    readings: tuple[tuple[int, str], ...]
    """(alternative, description) of every alternative that matched."""


def apply_order(clause: MoveClause, got: tuple[Any, ...]) -> None:
    """Set the order of ``clause`` as the value of the ``order_words`` rule says."""
    if got[0] == "that":
        clause.order = OrderWord.IN_THAT_ORDER
    elif got[0] == "any":
        if clause.order == OrderWord.IN_THAT_ORDER:
            raise GrammarError("'in any order' contradicts the order written before it")
    elif got[0] == "written":
        if clause.order is None:
            clause.order = OrderWord.IN_THAT_ORDER
    elif got[0] == "reverse":
        clause.order = OrderWord.REVERSE
    else:
        clause.order = OrderWord.COLORS
        clause.order_colors = got[1]


def _grammar() -> GrammarFile:
    """The grammar files, read once (imported here: they are built on this module)."""
    from langrobot.planning.english_grammar import english_grammar

    return english_grammar()


def _just_moved(tokens: list[Token], k: int, kept: list[Token]) -> bool:
    """True for the filler "just" in "the cubes (that) you just moved": there it says which
    cubes (the latest instruction's), so the grammar sees it."""
    if tokens[k].text != "just" or not kept:
        return False
    before = kept[-1]
    after = next((t for t in tokens[k + 1 :] if t.kind != Kind.FILLER), None)
    return (
        (before.noun in ("cube", "one") or before.text in ("that", "which"))
        and after is not None
        and after.text in ("moved", "placed", "put", "stacked")
    )


class GrammarError(PlanningError):
    """The grammar cannot account for the instruction; ``token`` is where it got stuck."""

    def __init__(
        self,
        message: str,
        token: Token | None = None,
        generic: bool = False,
        furthest: Token | None = None,
    ) -> None:
        super().__init__(message)
        self.token = token
        """Where the clause that failed starts."""
        self.generic = generic
        """True when no rule fitted; False when a rule found a specific contradiction."""
        self.furthest = furthest
        """The furthest word any rule reached (None: the end of the text)."""


class PhraseParser:
    """Phrase rules over one token list (no state survives the parse)."""

    def __init__(self, tokens: list[Token]) -> None:
        kept: list[Token] = []
        for k, tok in enumerate(tokens):
            if tok.kind != Kind.FILLER or _just_moved(tokens, k, kept):
                kept.append(as_synonym(tok))
        self.t = _without_courtesy(kept)
        self.i = 0
        self.stuck = 0
        self.located: tuple[int, int, int] | None = None
        """Set by the selection rule when a cube phrase ends with where its cubes lie
        ("in the bottom zone"): (phrase start, where those words start, phrase end), which
        :meth:`transfer` may read as where they go."""
        self.forks: list[Fork] = []
        """Where a readings group of a grammar file matched in more than one way."""
        self.choices: dict[str, int] = {}
        """Which alternative a readings group takes where (fork key -> index); the first
        that matches, elsewhere."""

    # --- primitives -------------------------------------------------------------------

    def peek(self, k: int = 0) -> Token | None:
        j = self.i + k
        return self.t[j] if j < len(self.t) else None

    def at(self, *words: str, k: int = 0) -> bool:
        tok = self.peek(k)
        return tok is not None and tok.text in words

    def take(self, *words: str) -> Token | None:
        tok = self.peek()
        if tok is not None and tok.text in words:
            self.i += 1
            return tok
        self.note()
        return None

    def expression(self, meaning: str) -> bool:
        """Consume one of the fixed expressions the lexicon lists under ``meaning``."""
        return any(self.seq(*words) for words in EXPRESSIONS[meaning])

    def seq(self, *words: str) -> bool:
        """Consume exactly this word sequence (each item may be 'a|b' alternatives)."""
        for k, alts in enumerate(words):
            if not self.at(*alts.split("|"), k=k):
                self.stuck = max(self.stuck, self.i + k)
                return False
        self.i += len(words)
        return True

    def opt(self, *words: str) -> bool:
        return self.take(*words) is not None

    def note(self) -> None:
        self.stuck = max(self.stuck, self.i)

    def attempt(self, rule: Callable[[], T | None]) -> T | None:
        """Run a rule; on failure rewind to where it started."""
        start = self.i
        out = rule()
        if out is None:
            self.note()
            self.i = start
        return out

    def end(self) -> bool:
        return self.i >= len(self.t)

    def kind(self, k: int = 0) -> Kind | None:
        tok = self.peek(k)
        return tok.kind if tok else None

    def verb(self, *lemmas: str) -> str | None:
        tok = self.peek()
        if tok is not None and tok.verb in lemmas:
            self.i += 1
            return tok.verb
        self.note()
        return None

    def noun(self, *lemmas: str) -> Token | None:
        tok = self.peek()
        if tok is not None and tok.noun in lemmas and tok.kind != Kind.NUMBER:
            self.i += 1
            return tok
        self.note()
        return None

    def number(self) -> int | None:
        tok = self.peek()
        if tok is not None and tok.kind == Kind.NUMBER:
            self.i += 1
            return int(tok.value)  # type: ignore[call-overload]
        self.note()
        return None

    def color(self) -> Color | None:
        tok = self.peek()
        if tok is not None and tok.kind == Kind.COLOR:
            self.i += 1
            return tok.value  # type: ignore[return-value]
        self.note()
        return None

    def list_mark(self) -> str | None:
        """The marker before an item of a written sequence, read as its rank ("first",
        "second", "third", "fourth"; "then"/"next" for any later item, "finally"/"lastly"
        for the last), or None; a comma after it is part of it ("first, move ...")."""
        self.opt("and")
        tok = self.peek()
        rank = _MARKS.get(tok.text) if tok is not None else None
        if rank is not None:
            self.i += 1
            self.opt(",")
        return rank

    @staticmethod
    def marks_fit(marks: list[str | None]) -> bool:
        """Whether the markers of a sequence agree with where their items are written."""
        for pos, mark in enumerate(marks):
            if mark is None:
                continue
            if mark in _RANKS and _RANKS[mark] != pos:
                return False
            if mark in ("next", "last") and pos == 0:
                return False
            if mark == "last" and pos != len(marks) - 1:
                return False
        return True

    def text_from(self, start: int) -> str:
        return " ".join(tok.text for tok in self.t[start : self.i])

    # --- places -------------------------------------------------------------------------

    def place(self, role: str) -> Place | None:
        """A location phrase; ``role`` is 'src' or 'dst'."""
        if role == "src":
            return _grammar().run("place_src", self)
        return _grammar().run("place_dst", self)

    def color_list(self, allow_then: bool = False) -> tuple[Color, ...]:
        """COLOR ((, | and | , and | or) COLOR)*; with ``allow_then`` "then" and "followed
        by" separate too. No colour: ()."""
        if allow_then:
            return _grammar().run("color_list_then", self) or ()
        return _grammar().run("color_list", self) or ()

    # --- cube phrases -----------------------------------------------------------------

    def selection(self) -> Cubes | None:
        """Quantity, adjectives, head noun and post-modifiers: "both center red cubes",
        "the other blue cube", "two of the red cubes", "the one in the left zone", "the reds"."""
        return _grammar().run("selection", self)

    def exception(self) -> tuple[tuple[Color, ...], Place | None] | None:
        """ "except the blue cubes", "other than red", "except the ones in the right zone"."""
        return _grammar().run("exception", self)

    def transfer(self, verb: str) -> Transfer | None:
        """One item of a move: what it moves (``transfer_item``, or ``transfer_unstacked``
        after "unstack", "remove", "unload"), where from and where to, a parenthesis."""
        self.located = None
        start = self.i
        if verb in UNSTACK_VERBS:
            item = _grammar().run("transfer_unstacked", self)
        else:
            item = _grammar().run("transfer_item", self)
        located, self.located = self.located, None
        if item is None:
            return None
        cubes = item.cubes
        end = self.i
        self.prepositions(item)
        if (
            item.dest is None
            and item.source is None
            and verb in ("put", "place", "set", "drop")
            and located is not None
            and located[0] == start
            and located[2] == end
        ):
            # "put a red cube in the bottom zone": with no other destination, the place
            # after the cubes is where they go (where they lie would leave them nowhere)
            self.i = located[1]
            placed = Transfer(cubes.with_(source=None, text=self.text_from(start)))
            self.i = located[1]
            self.prepositions(placed)
            if placed.dest is not None and self.i == end:
                item = placed
            else:
                self.i = end
                self.prepositions(item)
        if self.at("("):
            return self.parenthetical(item, verb)
        return item

    def prepositions(self, item: Transfer) -> None:
        """The prepositional phrases after a cube phrase ("from the right zone to the red
        plane"), added to ``item``; they stop before one that contradicts it."""
        from langrobot.planning.phrase_actions import apply_prepositions

        additions = _grammar().run("prepositions", self)
        stop = apply_prepositions(item, additions)
        if stop is not None:
            self.i = stop

    def parenthetical(self, item: Transfer, verb: str) -> Transfer | None:
        """ "(both from center)" or "(one from center and one from right)"."""
        start = self.i
        got = _grammar().run("parenthetical", self)
        if got is None:
            return None
        what, value = got
        if what == "source":
            item.source = value
        elif what == "split":
            total = sum(s.cubes.count or 0 for s in value)
            if item.cubes.count is not None and total != item.cubes.count:
                raise GrammarError(
                    f"the parenthesis splits {item.cubes.text!r} into {total} cubes, "
                    f"but the phrase names {item.cubes.count}",
                    self.t[start],
                )
            split = tuple((s.cubes.count, s.source) for s in value)
            item.cubes = item.cubes.with_(split=split)  # type: ignore[call-arg]
        return item

    def marked_colors(self, noun: str = "cube") -> tuple[Color, ...] | None:
        """A sequence of colours with markers, the first marked: "first the blue ones, then
        the green ones, then the red ones", "first a red cube, second a blue cube, third a
        green cube"; with ``noun="plane"``: "first the red plate, second the green plate"."""
        colors: list[Color] = []
        marks: list[str | None] = []
        while True:
            marks.append(self.list_mark())
            self.opt("the", "a", "an")
            color = self.color()
            if color is None:
                return None
            if noun == "plane":
                if self.noun("plane") is None:
                    return None
            else:
                self.noun("cube", "one")
            colors.append(color)
            save = self.i
            if not self.take(",", "and", ";"):
                break
            if self.kind() != Kind.COLOR and not self.at(*_MARKS, "and", "the", "a", "an"):
                self.i = save
                break
        if len(colors) < 2 or marks[0] != "first" or not self.marks_fit(marks):
            return None
        return tuple(colors)

    @staticmethod
    def distribute(items: list[Transfer]) -> None:
        """A source or destination written once at the end applies to earlier items without
        one (:func:`~langrobot.planning.phrase_actions.distribute`)."""
        from langrobot.planning.phrase_actions import distribute

        distribute(items)
