"""The English cursor, the error of an instruction the grammar cannot account for, and the
helpers the clause actions share (order words, a place written once for several items).

:class:`PhraseParser` is the :class:`~langrobot.planning.peg.cursor.Cursor` the English
grammar runs on (fillers and courtesy phrases dropped, synonyms mapped). The phrase rules
are data, in ``planning/english/phrases.grammar`` (places, cube phrases, transfer items
and their prepositional phrases; actions in
:mod:`langrobot.planning.english.phrase_actions` and
:mod:`~langrobot.planning.english.transfer_actions`); no rule is written in Python, so
this module imports no grammar.
"""

from __future__ import annotations

from typing import Any

from langrobot.errors import PlanningError
from langrobot.planning.english.frames import (
    MoveClause,
    OrderWord,
    Transfer,
)
from langrobot.planning.peg.cursor import Cursor, Rules
from langrobot.planning.words.lexicon import (
    EXPRESSIONS,
    JUST_MOVED,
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
    """The cursor of the English grammar (no state survives the parse)."""

    def __init__(self, tokens: list[Token], grammar: Rules | None = None) -> None:
        kept: list[Token] = []
        for k, tok in enumerate(tokens):
            if tok.kind != Kind.FILLER or _just_moved(tokens, k, kept):
                kept.append(as_synonym(tok))
        super().__init__(_without_courtesy(kept), grammar)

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

    @staticmethod
    def distribute(items: list[Transfer]) -> None:
        """A source or destination written once at the end applies to earlier items without
        one (:func:`distribute`)."""
        distribute(items)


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
