"""The cursor a grammar runs on: the token list, the position, and the primitives every
rule is built of (``peek``, ``take``, ``seq``, ``verb``, ``noun`` ...).

A :class:`Cursor` knows tokens and word classes (:mod:`langrobot.planning.words.lexicon`),
nothing of English phrases. The grammar it runs (:class:`Rules`, a
:class:`~langrobot.planning.peg.engine.GrammarFile`) is handed to it: the engine sets
:attr:`Cursor.grammar` when it starts a rule, so Python (a test, a caller of the parser)
runs a rule by name through :meth:`Cursor.rule`, never through an import of the grammar.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar

from langrobot.planning.words.lexicon import EXPRESSIONS, Kind, Token
from langrobot.world.locations import Color

__all__ = ["Cursor", "Fork", "Rules"]

T = TypeVar("T")


class Rules(Protocol):
    """A grammar, as a cursor sees it: rules run by name."""

    def run(self, rule: str, parser: Any) -> Any:
        """Match ``rule`` at the parser's position: its value, or None (position kept)."""
        ...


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


class Cursor:
    """A position in one token list, and the primitives that read from it (no state
    survives the parse)."""

    def __init__(self, tokens: list[Token], grammar: Rules | None = None) -> None:
        self.t = tokens
        self.i = 0
        self.stuck = 0
        """The furthest position a rule reached (where the parse got stuck)."""
        self.forks: list[Fork] = []
        """Where a readings group of a grammar file matched in more than one way."""
        self.choices: dict[str, int] = {}
        """Which alternative a readings group takes where (fork key -> index); the first
        that matches, elsewhere."""
        self.grammar = grammar
        """The grammar this cursor is read by (set by the engine when a rule starts)."""

    def rule(self, name: str) -> Any:
        """Run the grammar's rule ``name`` here: its value, or None (position kept)."""
        if self.grammar is None:
            raise RuntimeError(f"rule {name!r} asked for before any grammar runs on this cursor")
        return self.grammar.run(name, self)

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

    def text_from(self, start: int) -> str:
        return " ".join(tok.text for tok in self.t[start : self.i])
