"""The syntax tree of a grammar file, as the notation's parser (:mod:`~langrobot.planning.peg.notation`)
builds it and the engine (:mod:`~langrobot.planning.peg.engine`) compiles it; and the error a
file that cannot be loaded raises. Below both, so neither imports the other's module for them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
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
    "_Reread",
    "_Unary",
    "_Words",
    "_captures",
    "_check_marks",
    "_rereads",
    "_substitute",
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
    their arguments, the alternative is kept only if the two words are (not) the same;
    ``<param=@class>`` / ``<param!=@class>`` (``right`` is "@class"): only if the word is
    (is not) a verb of that class of the lexicon."""

    left: str
    right: str
    equal: bool


@dataclass(frozen=True)
class _Reread:
    """``@m x``: x read again from the position the capture ``m`` holds (a mark); the
    cursor stays where it was."""

    mark: str
    inner: Any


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


# --- what the engine asks of a tree ---------------------------------------------------


def _substitute(item: Any, env: dict[str, str]) -> Any:
    """``item`` with each parameter of a rule (a key of ``env``) replaced by its argument,
    wherever a word may stand: the argument of a ``$phrase(arg)``, of a rule ``name(arg)``
    and of an action."""
    if isinstance(item, _Ref):
        return replace(item, args=tuple(env.get(a, a) for a in item.args))
    if isinstance(item, _Phrase):
        return replace(item, arg=env.get(item.arg, item.arg) if item.arg else None)
    if isinstance(item, _Unary | _Bind | _Give | _Reread):
        return replace(item, inner=_substitute(item.inner, env))
    if isinstance(item, _Alt):
        items = tuple(_substitute(it, env) for it in item.items)
        return replace(item, items=items, args=tuple(env.get(a, a) for a in item.args))
    if isinstance(item, _Choice):
        return _Choice(tuple(_substitute(a, env) for a in item.alts))
    if isinstance(item, _Guard):
        return replace(item, left=env.get(item.left, item.left))
    if isinstance(item, _Readings):
        return _Readings(_substitute(item.choice, env))
    return item


def _captures(item: Any) -> list[str]:
    """The capture names bound anywhere inside ``item`` (not inside referenced rules)."""
    if isinstance(item, _Bind):
        return [item.name, *_captures(item.inner)]
    if isinstance(item, _Unary | _Give | _Reread):
        return _captures(item.inner)
    if isinstance(item, _Readings):
        return _captures(item.choice)
    if isinstance(item, _Choice):  # an inner alternative with an action takes its own
        return [n for a in item.alts if a.action is None for it in a.items for n in _captures(it)]
    return []


def _rereads(item: Any) -> list[_Reread]:
    """The second readings ``@m x`` anywhere inside ``item`` (not inside referenced rules)."""
    if isinstance(item, _Reread):
        return [item, *_rereads(item.inner)]
    if isinstance(item, _Unary | _Bind | _Give):
        return _rereads(item.inner)
    if isinstance(item, _Readings):
        return _rereads(item.choice)
    if isinstance(item, _Choice):
        return [r for a in item.alts for it in a.items for r in _rereads(it)]
    return []


def _check_marks(alt: _Alt, where: str) -> None:
    """Every ``@m x`` of the alternative reads from a mark an earlier item captures."""
    before: list[str] = []
    for it in alt.items:
        for reread in _rereads(it):
            if reread.mark not in before:
                raise GrammarFileError(
                    f"{where}: @{reread.mark} reads again from a mark, but no item before it "
                    f"captures {reread.mark}"
                )
        before.extend(_captures(it))
