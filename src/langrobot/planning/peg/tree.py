"""The syntax tree of a grammar file, as the notation's parser (:mod:`~langrobot.planning.peg.notation`)
builds it and the engine (:mod:`~langrobot.planning.peg.engine`) compiles it; and the error a
file that cannot be loaded raises. Below both, so neither imports the other's module for them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from langrobot.errors import LangrobotError

__all__ = [
    "GrammarFileError",
    "_Alt",
    "_Bind",
    "_Choice",
    "_Class",
    "_Give",
    "_Guard",
    "_Phrase",
    "_Readings",
    "_Ref",
    "_Unary",
    "_Words",
]


class GrammarFileError(LangrobotError):
    """A grammar file that cannot be loaded: the message says where and why. It is an
    error of the installation, not of the instruction, so it is not a refusal."""


@dataclass(frozen=True)
class _Words:
    words: tuple[str, ...]


@dataclass(frozen=True)
class _Class:
    kind: str
    lemmas: tuple[str, ...] = ()


@dataclass(frozen=True)
class _Ref:
    name: str
    args: tuple[str, ...] = ()


@dataclass(frozen=True)
class _Phrase:
    name: str
    arg: str | None


@dataclass(frozen=True)
class _Unary:
    op: str  # optional, star, plus, ystar, yplus (yielding repetitions), not, and
    inner: Any


@dataclass(frozen=True)
class _Bind:
    name: str
    inner: Any


@dataclass(frozen=True)
class _Give:
    inner: Any


@dataclass(frozen=True)
class _Guard:
    """``<param=word>`` / ``<param!=word>``: after a rule's parameters are replaced by
    their arguments, the alternative is kept only if the two words are (not) the same."""

    left: str
    right: str
    equal: bool


@dataclass(frozen=True)
class _Alt:
    items: tuple[Any, ...]
    action: str | None
    args: tuple[str, ...]
    label: str | None


@dataclass(frozen=True)
class _Choice:
    alts: tuple[_Alt, ...]


@dataclass(frozen=True)
class _Readings:
    choice: _Choice
