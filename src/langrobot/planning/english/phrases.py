"""The English cursor, and the phrase rules still written in Python: places, cube
phrases and transfer items.

:class:`PhraseParser` is the :class:`~langrobot.planning.peg.cursor.Cursor` the English
grammar runs on (fillers and courtesy phrases dropped, synonyms mapped). The phrase rules
themselves are data, in ``planning/english/phrases.grammar`` (actions in
:mod:`langrobot.planning.english.phrase_actions`); the methods of the same names
(``place("src")``, ``selection()``, ``prepositions(item)`` ...) run them through the
cursor's handle (:meth:`~langrobot.planning.peg.cursor.Cursor.rule`) for the rules still
written in Python, so this module imports no grammar. Every rule either consumes the words
it accounts for and returns a frame, or returns None (the position is kept).
"""

from __future__ import annotations

from typing import Any

from langrobot.errors import PlanningError
from langrobot.planning.english.frames import (
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    Transfer,
)
from langrobot.planning.peg.cursor import Cursor, Rules
from langrobot.planning.words.lexicon import (
    EXPRESSIONS,
    JUST_MOVED,
    LIST_MARKS,
    VERB_CLASSES,
    Kind,
    Token,
    as_synonym,
)

PICK_VERBS = VERB_CLASSES["picking"]
"""Verbs that pick without placing unless a destination follows (lexicon.yaml)."""
PUT_VERBS = VERB_CLASSES["putting"]
"""Verbs that may put down cubes picked by the previous clause (lexicon.yaml)."""
UNSTACK_VERBS = VERB_CLASSES["unstacking"]
"""Verbs that take the top cube of a stack (lexicon.yaml)."""
PLACING_VERBS = VERB_CLASSES["placing"]
"""Verbs after which a place right after the cubes is where they go (lexicon.yaml)."""

_MARKS = LIST_MARKS
"""Words that mark an item of a written sequence, by the rank they give it (lexicon.yaml)."""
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
        and after.text in JUST_MOVED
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


class PhraseParser(Cursor):
    """The cursor of the English grammar, and the phrase rules still written in Python
    (no state survives the parse)."""

    def __init__(self, tokens: list[Token], grammar: Rules | None = None) -> None:
        kept: list[Token] = []
        for k, tok in enumerate(tokens):
            if tok.kind != Kind.FILLER or _just_moved(tokens, k, kept):
                kept.append(as_synonym(tok))
        super().__init__(_without_courtesy(kept), grammar)
        self.located: tuple[int, int, int] | None = None
        """Set by the selection rule when a cube phrase ends with where its cubes lie
        ("in the bottom zone"): (phrase start, where those words start, phrase end), which
        :meth:`transfer` may read as where they go."""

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

    # --- places -------------------------------------------------------------------------

    # --- cube phrases -----------------------------------------------------------------

    def transfer(self, verb: str) -> Transfer | None:
        """One item of a move: what it moves (``transfer_item``, or ``transfer_unstacked``
        after "unstack", "remove", "unload"), where from and where to, a parenthesis."""
        self.located = None
        start = self.i
        if verb in UNSTACK_VERBS:
            item = self.rule("transfer_unstacked")
        else:
            item = self.rule("transfer_item")
        located, self.located = self.located, None
        if item is None:
            return None
        cubes = item.cubes
        end = self.i
        self.prepositions(item)
        if (
            item.dest is None
            and item.source is None
            and verb in PLACING_VERBS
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
        additions = self.rule("prepositions")
        stop = apply_prepositions(item, additions)
        if stop is not None:
            self.i = stop

    def parenthetical(self, item: Transfer, verb: str) -> Transfer | None:
        """ "(both from center)" or "(one from center and one from right)"."""
        start = self.i
        got = self.rule("parenthetical")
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

    @staticmethod
    def distribute(items: list[Transfer]) -> None:
        """A source or destination written once at the end applies to earlier items without
        one (:func:`distribute`)."""
        distribute(items)


Addition = tuple[str, int, Any]
"""What one prepositional phrase adds to a transfer item: (what, where it starts, value)."""


def distribute(items: list[Transfer]) -> None:
    """A source or destination written once at the end applies to the earlier items
    without one ("the red cube and the blue cube to the storage area"); a shared source
    is marked, and a reference keeps its own."""
    for attr in ("dest", "source"):
        later = None
        for it in reversed(items):
            value = getattr(it, attr)
            if value is not None:
                later = value
            elif later is not None and not (attr == "source" and it.cubes.ref is not None):
                setattr(it, attr, later)
                if attr == "source":
                    it.shared_source = True


def apply_prepositions(item: Transfer, additions: list[Addition]) -> int | None:
    """Add the prepositional phrases to ``item``, in order. Returns where the phrases stop
    when one contradicts the item (a second source or destination) or names no place:
    the parser goes back there; None when all apply."""
    for what, start, value in additions:
        if what == "source":
            if item.source is not None:
                return start
            item.source = value
        elif what == "dest":
            if value is None or item.dest is not None:
                return start
            item.dest, over = value
            if over is not None:
                item.over = over
        elif what == "each_other":
            each_at, where = value
            if item.dest is not None:
                return start
            if item.cubes.count == 1:
                # one cube: "on top of each": the phrases end before "other"
                item.dest = Place(PlaceKind.EACH)
                return each_at + 1
            if where is None or where.kind != PlaceKind.PLATE:
                return start
            item.dest = where
        elif what == "back":
            if item.dest is None:
                item.dest = Place(PlaceKind.ORIGIN)
            elif value is not None:
                return value  # "where it was" restates a destination already given
        elif what == "rank":
            item.rank = value
    return None
